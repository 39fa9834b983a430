//! The 8-bit display of the thesis (§2, §2.1): every image went through a
//! 256-entry colour lookup table (CLUT). [`Indexed8`] is such an image;
//! [`Nearest`] finds the true nearest entry of a colour; the strategies
//! (`fill`, `uniform`, `adaptive`) choose a CLUT for an image and
//! [`quantize`] maps it, with or without dithering; `file.rs` holds the
//! thesis's image file.
//! Integer arithmetic throughout: results are identical on every run.

mod adaptive;
mod difference;
mod file;
mod map;
mod nearest;
mod png_indexed;
mod strategy;

pub use adaptive::{ROUNDS, palette as adaptive_palette};
pub use difference::{ciede2000, lab, psnr_and_delta_e};
pub(crate) use file::header_size;
pub use file::{MAGIC, VERSION, from_bytes, read_indexed, to_bytes, write_indexed};
pub use map::{AMPLITUDE, display, quantize};
pub use nearest::Nearest;
pub use png_indexed::{from_png, to_png};
pub use strategy::{UNIFORM_LEVELS, fill_palette, uniform_palette};

/// An indexed image: 256 RGB8 CLUT entries and one index per pixel.
///
/// # Guarantees
/// `index.len() == width × height`, rows from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Indexed8 {
    width: u32,
    height: u32,
    /// The colour lookup table.
    pub clut: [[u8; 3]; 256],
    index: Vec<u8>,
}

impl Indexed8 {
    /// An image of `width × height` with `clut` and `index` (rows from
    /// the top), or `None` if the index count does not match.
    #[must_use]
    pub fn new(width: u32, height: u32, clut: [[u8; 3]; 256], index: Vec<u8>) -> Option<Self> {
        (index.len() as u64 == u64::from(width) * u64::from(height)).then_some(Self {
            width,
            height,
            clut,
            index,
        })
    }

    /// Whether txtmp's readers take an image of this size back (sides 1
    /// to [`crate::limits::MAX_IMAGE_SIDE`]): the writers check it.
    ///
    /// # Errors
    /// The size and the limit.
    pub fn check_readable(&self) -> crate::Result<()> {
        let max = crate::limits::MAX_IMAGE_SIDE;
        if (1..=max).contains(&self.width) && (1..=max).contains(&self.height) {
            Ok(())
        } else {
            Err(crate::Error::limit(
                crate::Location::field("size"),
                format!(
                    "{}×{} pixels; images are read with sides of 1 to {max}",
                    self.width, self.height
                ),
            ))
        }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The CLUT index of each pixel, rows from the top.
    #[must_use]
    pub fn index(&self) -> &[u8] {
        &self.index
    }

    /// The CLUT indices to edit in place (the size stays).
    pub fn index_mut(&mut self) -> &mut [u8] {
        &mut self.index
    }

    /// The image as the display shows it: each pixel its entry's colour.
    #[must_use]
    pub fn to_rgb(&self) -> Vec<[u8; 3]> {
        self.index
            .iter()
            .map(|&i| self.clut[usize::from(i)])
            .collect()
    }
}
