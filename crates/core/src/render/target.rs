//! The frame a render writes: 8-bit RGB colour and depth per pixel, plus
//! the scratch memory the renderer reuses from frame to frame (so that a
//! render allocates nothing once a target has seen a scene).

use super::raster::RasterTri;
use crate::error::{Error, Location, Result};
use crate::limits::MAX_IMAGE_SIDE;

/// Sets every pixel of `dst` to `c`: a byte fill (`memset`) for a grey,
/// else one pixel copied to twice the span at each step (`memcpy`), both
/// far quicker than storing three bytes a pixel.
pub(crate) fn fill_rgb(dst: &mut [[u8; 3]], c: [u8; 3]) {
    if c[0] == c[1] && c[1] == c[2] {
        dst.as_flattened_mut().fill(c[0]);
        return;
    }
    let Some(first) = dst.first_mut() else {
        return;
    };
    *first = c;
    let mut done = 1;
    while done < dst.len() {
        let n = done.min(dst.len() - done);
        dst.copy_within(..n, done);
        done += n;
    }
}

/// Per-frame working memory, kept between frames.
#[derive(Clone, Default)]
pub(crate) struct Scratch {
    /// Clip-space vertices of every model, concatenated.
    pub verts: Vec<super::clip::ClipVert>,
    /// Each vertex's projection (meaningful where it is in front of the eye).
    pub screen: Vec<super::raster::ScreenVert>,
    /// Each vertex's outcode (`clip::outcode`).
    pub codes: Vec<u16>,
    /// Triangles after culling and clipping, one list per geometry chunk.
    pub chunks: Vec<Vec<RasterTri>>,
    /// Draw order as (chunk, index) pairs: chunk order, or painter's
    /// order for the depth sort.
    pub order: Vec<(u32, u32)>,
    /// Sort keys for the depth sort.
    pub keys: Vec<(u32, u32, u32)>,
    /// Start of each band's list in `bin`, plus one end.
    pub bin_start: Vec<u32>,
    /// Each band's triangles in draw order, as (chunk, index) pairs.
    pub bin: Vec<(u32, u32)>,
}

/// An output frame.
///
/// # Guarantees
/// `width` and `height` are 1 to [`MAX_IMAGE_SIDE`]; `color` and `depth`
/// hold `width × height` values, row 0 at the top.
#[derive(Clone)]
pub struct Target {
    width: u32,
    height: u32,
    pub(crate) color: Vec<[u8; 3]>,
    pub(crate) depth: Vec<f32>,
    pub(crate) coverage: Vec<u16>,
    pub(crate) scratch: Scratch,
}

impl Target {
    /// A black frame of `width × height`.
    ///
    /// # Errors
    /// A side of 0 or over [`MAX_IMAGE_SIDE`].
    pub fn new(width: u32, height: u32) -> Result<Self> {
        check_size(width, height)?;
        let n = width as usize * height as usize;
        Ok(Self {
            width,
            height,
            color: vec![[0; 3]; n],
            depth: vec![0.0; n],
            coverage: Vec::new(),
            scratch: Scratch::default(),
        })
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

    /// 8-bit RGB, `width × height` of them, row by row from the top.
    #[must_use]
    pub fn color(&self) -> &[[u8; 3]] {
        &self.color
    }

    /// The colours, to change in place (say, to the colormap's display):
    /// the size stays `width × height`.
    pub fn color_mut(&mut self) -> &mut [[u8; 3]] {
        &mut self.color
    }

    /// Depth z/w per pixel, `width × height` of them: 1 at the near plane,
    /// towards 0 far away, 0 where nothing was drawn.
    #[must_use]
    pub fn depth(&self) -> &[f32] {
        &self.depth
    }

    /// Hits per pixel after [`crate::render::Renderer::coverage`] (then
    /// `width × height` of them); empty otherwise.
    #[must_use]
    pub fn coverage(&self) -> &[u16] {
        &self.coverage
    }

    /// The colour buffer as bytes (RGB, row 0 at the top).
    #[must_use]
    pub fn rgb_bytes(&self) -> &[u8] {
        self.color.as_flattened()
    }
}

/// Checks an output size against the limits.
///
/// # Errors
/// A side of 0 or over [`MAX_IMAGE_SIDE`].
pub fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::input(
            Location::field("size"),
            format!("{width}×{height}: both sides must be at least 1"),
        ));
    }
    if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(Error::limit(
            Location::field("size"),
            format!("{width}×{height}: the largest side is {MAX_IMAGE_SIDE}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::fill_rgb;

    /// Every pixel is the colour, grey or not, at every length to past a
    /// few doublings (and nothing is written past the slice).
    #[test]
    fn fill_rgb_sets_every_pixel_and_no_other() {
        for c in [[0, 0, 0], [7, 7, 7], [1, 2, 3], [255, 0, 128]] {
            for len in 0..70 {
                let mut buf = vec![[9u8, 8, 7]; len + 2];
                fill_rgb(&mut buf[1..=len], c);
                assert_eq!(buf[0], [9, 8, 7]);
                assert_eq!(buf[len + 1], [9, 8, 7]);
                assert!(buf[1..=len].iter().all(|&p| p == c), "{c:?} {len}");
            }
        }
    }
}
