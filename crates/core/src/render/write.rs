//! Writing frames: PNG (8-bit RGB) and OpenEXR (linear float RGB plus the
//! depth channel Z as distance along the line of sight, infinite where
//! nothing was drawn). Files are written atomically.

use std::io::Cursor;
use std::path::Path;

use super::Target;
use crate::error::{Error, Location, Result};
use crate::view::View;

/// The output formats, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FrameFormat {
    /// `.png`
    Png,
    /// `.exr`
    Exr,
}

impl FrameFormat {
    /// The format for `path`'s extension.
    ///
    /// # Errors
    /// An extension other than `.png` or `.exr`.
    pub fn of(path: &Path) -> Result<Self> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Self::Png),
            Some("exr") => Ok(Self::Exr),
            _ => Err(Error::unsupported(
                Location::file(path),
                "output must end in .png or .exr",
            )),
        }
    }
}

/// The sRGB transfer function, decoded: 8-bit code to linear light.
fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes `target` as PNG bytes.
///
/// # Errors
/// An encoder failure (not expected for valid targets).
pub fn png_bytes(target: &Target) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        target.rgb_bytes(),
        target.width(),
        target.height(),
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| Error::input(Location::field("png"), e.to_string()))?;
    Ok(out)
}

/// Encodes `target` as EXR bytes: R, G, B (linear) and Z (distance).
///
/// # Errors
/// An encoder failure (not expected for valid targets).
pub fn exr_bytes(target: &Target, view: &View) -> Result<Vec<u8>> {
    use exr::prelude::{Image, SpecificChannels, WritableImage};
    let w = target.width() as usize;
    let lut: Vec<f32> = (0..=255u8).map(srgb_to_linear).collect();
    let distance = |z: f32| -> f32 {
        if z <= 0.0 {
            f32::INFINITY
        } else if view.axonometric {
            (view.far - f64::from(z) * (view.far - view.near)) as f32
        } else {
            (view.near / f64::from(z)) as f32
        }
    };
    let channels = SpecificChannels::build()
        .with_channel("R")
        .with_channel("G")
        .with_channel("B")
        .with_channel("Z")
        .with_pixel_fn(|pos: exr::math::Vec2<usize>| {
            let i = pos.1 * w + pos.0;
            let [r, g, b] = target.color[i];
            (
                lut[r as usize],
                lut[g as usize],
                lut[b as usize],
                distance(target.depth[i]),
            )
        });
    let image = Image::from_channels((w, target.height() as usize), channels);
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .to_buffered(&mut out)
        .map_err(|e| Error::input(Location::field("exr"), e.to_string()))?;
    Ok(out.into_inner())
}

/// Writes `target` to `path` as PNG or EXR (by extension), atomically.
///
/// # Errors
/// An unknown extension or an I/O failure; nothing is left behind.
pub fn write_frame(path: &Path, target: &Target, view: &View) -> Result<()> {
    let bytes = match FrameFormat::of(path)? {
        FrameFormat::Png => png_bytes(target)?,
        FrameFormat::Exr => exr_bytes(target, view)?,
    };
    crate::io::write_atomic(path, &bytes)
}
