//! PNG and JPEG decoding through `image`, bounded: the size is read from
//! the header and checked before any texel is decoded, and the decoder's
//! allocation limit is set to what that size needs (its default, 512 MiB,
//! would refuse a true-colour image at the documented 16384² maximum).

use std::io::Cursor;

use crate::error::{Error, Location, Result};

/// Bytes a decoded texel may take inside the decoder: 16-bit RGBA.
const DECODED_TEXEL_BYTES: u64 = 8;

/// The image in `bytes` (PNG or JPEG, by content) as RGB8 rows top first,
/// with its width and height, if both sides are 1 to `max_side`. Errors
/// are at `field`.
///
/// # Errors
/// An undecodable image, or a side out of range (said with the size).
pub fn decode_rgb8(bytes: &[u8], max_side: u32, field: &str) -> Result<(u32, u32, Vec<[u8; 3]>)> {
    let undecodable = |e: image::ImageError| {
        Error::input(Location::field(field), format!("cannot decode image: {e}"))
    };
    let reader = || {
        image::ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| undecodable(e.into()))
    };
    let (w, h) = reader()?.into_dimensions().map_err(undecodable)?;
    if w == 0 || h == 0 || w > max_side || h > max_side {
        return Err(Error::limit(
            Location::field(field),
            format!("{w}×{h} pixels; sides must be 1 to {max_side}"),
        ));
    }
    let max_alloc = u64::from(w) * u64::from(h) * DECODED_TEXEL_BYTES + (64 << 20);
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(max_side);
    limits.max_image_height = Some(max_side);
    limits.max_alloc = Some(max_alloc);
    let mut decoder = reader()?;
    decoder.limits(limits);
    let rgb = decoder
        .decode()
        .map_err(|e| match e {
            image::ImageError::Limits(_) => Error::limit(
                Location::field(field),
                format!(
                    "decoding this {w}×{h} image needs more than the {} the decoder is allowed",
                    crate::memory::format_bytes(max_alloc)
                ),
            ),
            other => undecodable(other),
        })?
        .into_rgb8();
    let (w, h) = rgb.dimensions();
    let texels = rgb
        .into_raw()
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    Ok((w, h, texels))
}
