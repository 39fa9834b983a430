//! Texture files: PNG and JPEG (through `image`), OpenEXR (linear light,
//! encoded to sRGB bytes) and the thesis's indexed format `.txi`. Every
//! reader reads at most [`crate::limits::MAX_FILE_BYTES`] and checks the
//! image's size before it allocates the texels.

use std::io::Cursor;
use std::path::Path;

use super::Texture;
use crate::color_space::srgb_encode;
use crate::error::{Error, Location, Result};
use crate::io::read_bytes;
use crate::limits::MAX_TEXTURE_SIDE;

/// Reads `path` by its extension.
pub(super) fn load(path: &Path) -> Result<Texture> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = read_bytes(path)?;
    let texture = match ext.as_deref() {
        Some("txi") => txi(&bytes),
        Some("exr") => exr(bytes),
        _ => raster(&bytes),
    };
    texture.map_err(|e| e.in_file(path))
}

fn too_big(width: usize, height: usize) -> Option<Error> {
    let side = MAX_TEXTURE_SIDE as usize;
    (width == 0 || height == 0 || width > side || height > side).then(|| {
        Error::limit(
            Location::field("texture"),
            format!("{width}×{height} texels; sides must be 1 to {MAX_TEXTURE_SIDE}"),
        )
    })
}

fn undecodable(message: impl std::fmt::Display) -> Error {
    Error::input(
        Location::field("texture"),
        format!("cannot decode image: {message}"),
    )
}

/// PNG or JPEG: the format from the bytes, the size from the header
/// before any texel is decoded.
fn raster(bytes: &[u8]) -> Result<Texture> {
    let reader = || {
        image::ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(undecodable)
    };
    let (w, h) = reader()?.into_dimensions().map_err(undecodable)?;
    if let Some(e) = too_big(w as usize, h as usize) {
        return Err(e);
    }
    let rgb = reader()?.decode().map_err(undecodable)?.to_rgb8();
    let texels: Vec<[u8; 3]> = rgb.pixels().map(|p| p.0).collect();
    Texture::from_top_rows(rgb.width(), rgb.height(), &texels)
}

/// The thesis's indexed image: each pixel its CLUT entry's colour.
fn txi(bytes: &[u8]) -> Result<Texture> {
    let img = crate::colormap::from_bytes(bytes)?;
    Texture::from_top_rows(img.width(), img.height(), &img.to_rgb())
}

/// OpenEXR: the first RGB(A) layer at full resolution; linear values are
/// clamped to [0, 1] and sRGB-encoded to bytes.
fn exr(bytes: Vec<u8>) -> Result<Texture> {
    use exr::prelude::{MetaData, ReadChannels, ReadLayers};
    let meta = MetaData::read_from_buffered(Cursor::new(&bytes), false).map_err(undecodable)?;
    let size = meta
        .headers
        .first()
        .ok_or_else(|| undecodable("no layer"))?
        .layer_size;
    if let Some(e) = too_big(size.width(), size.height()) {
        return Err(e);
    }
    let code = |l: f32| -> u8 {
        let l = if l.is_nan() { 0.0 } else { l.clamp(0.0, 1.0) };
        (srgb_encode(f64::from(l)) * 255.0).round() as u8
    };
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| (res.width(), vec![[0u8; 3]; res.width() * res.height()]),
            move |(w, px): &mut (usize, Vec<[u8; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * *w + pos.x()] = [code(r), code(g), code(b)];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(undecodable)?;
    let (w, px) = image.layer_data.channel_data.pixels;
    let h = px.len() / w.max(1);
    Texture::from_top_rows(w as u32, h as u32, &px)
}
