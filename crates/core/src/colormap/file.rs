//! The thesis's image file (§2): the image's size, the 256-entry CLUT,
//! then the 2-D array of indices. Layout, all integers little-endian:
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 8 | magic `TXMP8\x1a\n\0` (the `\x1a\n` catches text-mode mangling) |
//! | 8 | 2 | version, 1 |
//! | 10 | 2 | reserved, 0 |
//! | 12 | 4 | width, 1 to [`MAX_IMAGE_SIDE`] |
//! | 16 | 4 | height, 1 to [`MAX_IMAGE_SIDE`] |
//! | 20 | 768 | CLUT: 256 × (R, G, B) |
//! | 788 | width × height | indices, rows from the top, left to right |
//!
//! Nothing may follow the indices. A reader checks the header against the
//! file's length before it allocates anything.

use std::path::Path;

use super::Indexed8;
use crate::error::{Error, Location, Result};
use crate::io::{read_bytes, write_atomic};
use crate::limits::MAX_IMAGE_SIDE;

/// The file's first eight bytes.
pub const MAGIC: [u8; 8] = *b"TXMP8\x1a\n\0";

/// The layout version this code reads and writes.
pub const VERSION: u16 = 1;

const HEADER: usize = 20;
const CLUT_BYTES: usize = 768;

/// The file's bytes for `img`.
#[must_use]
pub fn to_bytes(img: &Indexed8) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + CLUT_BYTES + img.index().len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&img.width().to_le_bytes());
    out.extend_from_slice(&img.height().to_le_bytes());
    for e in &img.clut {
        out.extend_from_slice(e);
    }
    out.extend_from_slice(img.index());
    out
}

/// Writes `img` to `path` atomically.
///
/// # Errors
/// Sides the reader refuses (nothing is written), or I/O failure.
pub fn write_indexed(path: &Path, img: &Indexed8) -> Result<()> {
    img.check_readable().map_err(|e| e.in_file(path))?;
    write_atomic(path, &to_bytes(img))
}

/// Reads the file at `path`.
///
/// # Errors
/// I/O failure, or a file that is not a valid image of this layout (each
/// error says what is wrong and where).
pub fn read_indexed(path: &Path) -> Result<Indexed8> {
    let bytes = read_bytes(path)?;
    from_bytes(&bytes).map_err(|e| e.in_file(path))
}

/// The width and height a file's header gives (its first 20 bytes).
///
/// # Errors
/// Bytes that do not start with the magic number, or are too short.
pub(crate) fn header_size(head: &[u8]) -> Result<(u32, u32)> {
    if head.len() < HEADER || head[..MAGIC.len()] != MAGIC {
        return Err(Error::input(
            Location::field("magic"),
            "not a txtmp indexed image (wrong magic number, or shorter than its header)",
        ));
    }
    let u32_at = |k: usize| u32::from_le_bytes([head[k], head[k + 1], head[k + 2], head[k + 3]]);
    Ok((u32_at(12), u32_at(16)))
}

/// Parses the file's bytes.
///
/// # Errors
/// As [`read_indexed`].
pub fn from_bytes(bytes: &[u8]) -> Result<Indexed8> {
    let bad = |field: &str, message: String| Error::input(Location::field(field), message);
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(bad(
            "magic",
            "not a txtmp indexed image (wrong magic number)".into(),
        ));
    }
    if bytes.len() < HEADER + CLUT_BYTES {
        return Err(bad(
            "header",
            format!(
                "truncated: {} bytes, the header and CLUT take {}",
                bytes.len(),
                HEADER + CLUT_BYTES
            ),
        ));
    }
    let version = u16::from_le_bytes([bytes[8], bytes[9]]);
    if version != VERSION {
        return Err(Error::unsupported(
            Location::field("version"),
            format!("version {version}; this txtmp reads version {VERSION}"),
        ));
    }
    let (width, height) = header_size(bytes)?;
    for (field, v) in [("width", width), ("height", height)] {
        if !(1..=MAX_IMAGE_SIDE).contains(&v) {
            return Err(Error::limit(
                Location::field(field),
                format!("must be from 1 to {MAX_IMAGE_SIDE}, got {v}"),
            ));
        }
    }
    // Both sides are at most 2¹⁴: the product fits easily.
    let pixels = width as usize * height as usize;
    let have = bytes.len() - HEADER - CLUT_BYTES;
    if have != pixels {
        let what = if have < pixels {
            "shorter than"
        } else {
            "longer than"
        };
        return Err(bad(
            "index",
            format!(
                "the index array is {what} the header says: {width}×{height} = {pixels} bytes, found {have}"
            ),
        ));
    }
    let mut clut = [[0u8; 3]; 256];
    for (k, e) in clut.iter_mut().enumerate() {
        let at = HEADER + 3 * k;
        *e = [bytes[at], bytes[at + 1], bytes[at + 2]];
    }
    let index = bytes[HEADER + CLUT_BYTES..].to_vec();
    Ok(Indexed8::new(width, height, clut, index).expect("length checked"))
}
