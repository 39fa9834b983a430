//! Indexed PNG (a PLTE chunk and 8-bit indices) in and out, so that an
//! 8-bit image opens in any viewer as the palette it is.

use std::io::Cursor;

use super::Indexed8;
use crate::error::{Error, Location, Result};
use crate::limits::MAX_IMAGE_SIDE;

/// The PNG bytes of `img`: 8-bit indexed with its 256-entry palette.
///
/// # Errors
/// Sides the reader refuses, or an encoder failure.
pub fn to_png(img: &Indexed8) -> Result<Vec<u8>> {
    img.check_readable()?;
    let mut out = Vec::new();
    let fail =
        |e: png::EncodingError| Error::input(Location::field("png"), format!("cannot encode: {e}"));
    {
        let mut enc = png::Encoder::new(&mut out, img.width(), img.height());
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        let palette: Vec<u8> = img.clut.iter().flatten().copied().collect();
        enc.set_palette(palette);
        let mut writer = enc.write_header().map_err(fail)?;
        writer.write_image_data(img.index()).map_err(fail)?;
    }
    Ok(out)
}

/// The indexed image in PNG `bytes`, or `None` if the PNG is not
/// palette-based (read it as RGB then).
///
/// # Errors
/// An undecodable PNG, or one beyond the size limit.
pub fn from_png(bytes: &[u8]) -> Result<Option<Indexed8>> {
    let bad =
        |e: png::DecodingError| Error::input(Location::field("png"), format!("cannot decode: {e}"));
    let mut dec = png::Decoder::new(Cursor::new(bytes));
    dec.set_transformations(png::Transformations::IDENTITY);
    let mut reader = dec.read_info().map_err(bad)?;
    let info = reader.info();
    if info.color_type != png::ColorType::Indexed {
        return Ok(None);
    }
    let (w, h, depth) = (info.width, info.height, info.bit_depth);
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(Error::limit(
            Location::field("png"),
            format!("{w}×{h}; the largest side is {MAX_IMAGE_SIDE}"),
        ));
    }
    let mut clut = [[0u8; 3]; 256];
    if let Some(p) = &info.palette {
        for (e, rgb) in clut.iter_mut().zip(p.chunks_exact(3)) {
            *e = [rgb[0], rgb[1], rgb[2]];
        }
    }
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| Error::limit(Location::field("png"), "image too large"))?;
    let mut buf = vec![0u8; size];
    let frame = reader.next_frame(&mut buf).map_err(bad)?;
    // Unpack 1-, 2- and 4-bit indices.
    let bits = match depth {
        png::BitDepth::One => 1,
        png::BitDepth::Two => 2,
        png::BitDepth::Four => 4,
        _ => 8,
    };
    let mut index = Vec::with_capacity(w as usize * h as usize);
    for row in buf[..frame.buffer_size()].chunks(frame.line_size) {
        for x in 0..w as usize {
            let bit = x * bits;
            let byte = row[bit / 8];
            let shift = 8 - bits - bit % 8;
            index.push((byte >> shift) & ((1u16 << bits) - 1) as u8);
        }
    }
    Ok(Indexed8::new(w, h, clut, index))
}
