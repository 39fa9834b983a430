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
    decode(bytes, ext.as_deref().unwrap_or("")).map_err(|e| e.in_file(path))
}

/// Decodes a file's bytes by its (lower-case) extension: `txi`, `exr`,
/// else PNG or JPEG by content.
pub(super) fn decode(bytes: Vec<u8>, ext: &str) -> Result<Texture> {
    match ext {
        "txi" => txi(&bytes),
        "exr" => exr(bytes),
        _ => raster(&bytes),
    }
}

/// The size of the image in `path` from its header, reading no texels.
pub(super) fn dimensions(path: &Path) -> Result<(u32, u32)> {
    crate::io::regular_file(path)?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let size = match ext.as_deref() {
        Some("txi") => {
            use std::io::Read;
            let mut head = Vec::with_capacity(20);
            std::fs::File::open(path)
                .and_then(|f| f.take(20).read_to_end(&mut head))
                .map_err(|e| Error::io(path, "read", e))?;
            crate::colormap::header_size(&head)
        }
        Some("exr") => exr::prelude::MetaData::read_from_file(path, false)
            .map_err(undecodable)
            .and_then(|m| {
                let size = m
                    .headers
                    .first()
                    .ok_or_else(|| undecodable("no layer"))?
                    .layer_size;
                Ok((size.width() as u32, size.height() as u32))
            }),
        _ => image::ImageReader::open(path)
            .map_err(|e| Error::io(path, "read", e))?
            .with_guessed_format()
            .map_err(undecodable)?
            .into_dimensions()
            .map_err(undecodable),
    };
    size.map_err(|e| e.in_file(path))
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
    let (w, h, texels) = crate::io::raster::decode_rgb8(bytes, MAX_TEXTURE_SIDE, "texture")?;
    Texture::from_top_rows(w, h, &texels)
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
