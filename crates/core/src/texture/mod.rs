//! Texture images in memory: RGB8 texels, stored bottom row first so that
//! texel (i, k) with k counted from the bottom covers
//! s ∈ [i/W, (i+1)/W), t ∈ [k/H, (k+1)/H) (DESIGN.md's convention: row 0 of
//! an image file is the top, t = 1). Each texel is one `u32` word,
//! `0x00BBGGRR`, so that a filter loads a texel with one read. The file
//! readers are in `load.rs`.

mod load;

use std::path::Path;

use crate::error::{Error, Location, Result};
use crate::limits::MAX_TEXTURE_SIDE;

/// An RGB8 texture.
///
/// # Guarantees
/// `width` and `height` are at least 1 and at most
/// [`MAX_TEXTURE_SIDE`]; there are `width × height` texels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    width: u32,
    height: u32,
    /// Rows from the bottom (t = 0) up, one [`pack`]ed word a texel.
    texels: Vec<u32>,
}

impl Texture {
    /// A texture from rows given top first, as in image files.
    ///
    /// # Errors
    /// A size of 0 or over [`MAX_TEXTURE_SIDE`], or a texel count that does
    /// not match.
    pub fn from_top_rows(width: u32, height: u32, top_first: &[[u8; 3]]) -> Result<Self> {
        let at = Location::field("texture");
        if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(Error::limit(
                at,
                format!("{width}×{height} texels; sides must be 1 to {MAX_TEXTURE_SIDE}"),
            ));
        }
        if top_first.len() != width as usize * height as usize {
            return Err(Error::input(at, "texel count does not match the size"));
        }
        let texels = top_first
            .chunks(width as usize)
            .rev()
            .flatten()
            .map(|&c| pack(c))
            .collect();
        Ok(Self {
            width,
            height,
            texels,
        })
    }

    /// The size of the image file at `path`, read from its header alone
    /// (no texel is decoded): what a memory budget weighs before loading.
    ///
    /// # Errors
    /// As [`Texture::load`], for a header.
    pub fn file_dimensions(path: &Path) -> Result<(u32, u32)> {
        load::dimensions(path)
    }

    /// Heap bytes held: four a texel.
    #[must_use]
    pub fn heap_bytes(&self) -> u64 {
        4 * self.texels.len() as u64
    }

    /// A texture of [`pack`]ed words, rows from the bottom up.
    ///
    /// # Panics
    /// If the word count is not `width × height` or a side is 0.
    pub(crate) fn from_words(width: u32, height: u32, texels: Vec<u32>) -> Self {
        assert!(width > 0 && height > 0 && texels.len() == width as usize * height as usize);
        Self {
            width,
            height,
            texels,
        }
    }

    /// `checker:SIZE:CHECKS` (see [`crate::scene::TextureSource::Checker`]).
    #[must_use]
    pub fn checker(size: u32, checks: u32) -> Self {
        let size = size.clamp(1, MAX_TEXTURE_SIDE);
        let checks = checks.clamp(1, size);
        let cell = |k: u32| u64::from(k) * u64::from(checks) / u64::from(size);
        let mut texels = Vec::with_capacity(size as usize * size as usize);
        // Rows bottom first: bottom row k is image row j = size − 1 − k.
        for k in 0..size {
            let j = size - 1 - k;
            for i in 0..size {
                let white = (cell(i) + cell(j)) % 2 == 0;
                texels.push(if white { pack([255; 3]) } else { 0 });
            }
        }
        Self {
            width: size,
            height: size,
            texels,
        }
    }

    /// `zoneplate:SIZE` (see [`crate::scene::TextureSource::Zoneplate`]).
    #[must_use]
    pub fn zoneplate(size: u32) -> Self {
        let size = size.clamp(2, MAX_TEXTURE_SIDE);
        let c = f64::from(size) / 2.0;
        let mut texels = Vec::with_capacity(size as usize * size as usize);
        // The plate is symmetric top to bottom: row order does not matter.
        for k in 0..size {
            for i in 0..size {
                let (x, y) = (f64::from(i) + 0.5 - c, f64::from(k) + 0.5 - c);
                let phase = std::f64::consts::PI * (x * x + y * y) / f64::from(size);
                let v = (127.5 + 127.5 * phase.cos()).round() as u8;
                texels.push(pack([v; 3]));
            }
        }
        Self {
            width: size,
            height: size,
            texels,
        }
    }

    /// Reads an image file as RGB8: PNG or JPEG, OpenEXR (linear light,
    /// encoded to sRGB) or the thesis's indexed format (`.txi`), by
    /// extension.
    ///
    /// # Errors
    /// I/O failure, an undecodable file, or a size beyond the limit; the
    /// error names the file.
    pub fn load(path: &Path) -> Result<Self> {
        load::load(path)
    }

    /// Decodes the bytes of an image file whose extension is `ext` (`txi`,
    /// `exr`, else PNG or JPEG by content), as [`Texture::load`] does.
    ///
    /// # Errors
    /// As [`Texture::load`], without the file's name.
    pub fn decode(bytes: Vec<u8>, ext: &str) -> Result<Self> {
        load::decode(bytes, &ext.to_ascii_lowercase())
    }

    /// Width in texels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Texel `i` along s of row `k` counted from the bottom (t = 0).
    ///
    /// # Panics
    /// If out of range.
    #[inline]
    #[must_use]
    pub fn texel(&self, i: u32, k: u32) -> [u8; 3] {
        unpack(self.word(i, k))
    }

    /// Texel `i` of row `k` as its packed word (see [`pack`]).
    ///
    /// # Panics
    /// If out of range.
    #[inline]
    #[must_use]
    pub fn word(&self, i: u32, k: u32) -> u32 {
        self.texels[k as usize * self.width as usize + i as usize]
    }

    /// All texels as packed words, rows from the bottom up.
    #[inline]
    #[must_use]
    pub fn words(&self) -> &[u32] {
        &self.texels
    }
}

/// An RGB8 colour as the word `0x00BBGGRR`.
#[inline]
#[must_use]
pub fn pack(c: [u8; 3]) -> u32 {
    u32::from_le_bytes([c[0], c[1], c[2], 0])
}

/// The RGB8 colour of a [`pack`]ed word.
#[inline]
#[must_use]
pub fn unpack(w: u32) -> [u8; 3] {
    let [r, g, b, _] = w.to_le_bytes();
    [r, g, b]
}
