//! Texture filters (thesis §5) behind one interface: a [`Sampler`] takes the
//! pixel's [`Footprint`] and returns a colour.
//!
//! Footprints are in texel units of the layer (s·W, t·H after repeat and
//! flip); texel centres are at half-integers. Colour arithmetic is fixed
//! point: bilinear weights are 8-bit fractions (x/256), products are summed
//! in u32 and rounded once, so a constant texture comes back exactly.
//! This release has `point` and `bilinear`; the others are added behind the
//! same trait.

use crate::scene::Wrap;
use crate::texture::Texture;

/// Where a pixel looks in a texture: the position of its centre and the
/// derivatives of (s, t) along the screen axes, all in texels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// Texel-space position of the pixel centre.
    pub s: f32,
    /// Texel-space position of the pixel centre (bottom-up).
    pub t: f32,
    /// ∂(s, t)/∂x, texels per pixel.
    pub d_dx: [f32; 2],
    /// ∂(s, t)/∂y, texels per pixel.
    pub d_dy: [f32; 2],
}

/// A texture filter.
pub trait Sampler: Sync {
    /// Whether the filter reads the derivatives; if not, the rasterizer
    /// does not compute them.
    const NEEDS_DERIVATIVES: bool;

    /// The filtered colour of `tex` over `fp`.
    fn sample(&self, tex: &Texture, wrap: Wrap, fp: &Footprint) -> [u8; 3];
}

/// Maps a texel index into `0..n` by the wrap mode.
#[inline]
#[must_use]
pub fn wrap_index(i: i32, n: u32, wrap: Wrap) -> u32 {
    let n = n as i32;
    let k = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as u32
}

/// A texel coordinate as an index, saturating for huge or non-finite
/// values (NaN goes to 0), so that wrapping is always defined.
#[inline]
fn floor_index(x: f32) -> i32 {
    // `as` saturates and maps NaN to 0; keep far from i32 overflow in the
    // +1 of bilinear and the 2n of mirror.
    (x.floor() as i32).clamp(-(1 << 28), 1 << 28)
}

/// Nearest texel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Point;

impl Sampler for Point {
    const NEEDS_DERIVATIVES: bool = false;

    #[inline]
    fn sample(&self, tex: &Texture, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let i = wrap_index(floor_index(fp.s), tex.width(), wrap);
        let k = wrap_index(floor_index(fp.t), tex.height(), wrap);
        tex.texel(i, k)
    }
}

/// Bilinear interpolation of the four texels around the position.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bilinear;

impl Sampler for Bilinear {
    const NEEDS_DERIVATIVES: bool = false;

    #[inline]
    fn sample(&self, tex: &Texture, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let (u, v) = (fp.s - 0.5, fp.t - 0.5);
        let (i0, k0) = (floor_index(u), floor_index(v));
        // 8-bit fractions; NaN positions were sent to index 0, weight 0.
        let fu = (((u - i0 as f32) * 256.0).round() as u32).min(256);
        let fv = (((v - k0 as f32) * 256.0).round() as u32).min(256);
        let (w, h) = (tex.width(), tex.height());
        let (ia, ib) = (
            wrap_index(i0, w, wrap),
            wrap_index(i0.saturating_add(1), w, wrap),
        );
        let (ka, kb) = (
            wrap_index(k0, h, wrap),
            wrap_index(k0.saturating_add(1), h, wrap),
        );
        let (c00, c10, c01, c11) = (
            tex.texel(ia, ka),
            tex.texel(ib, ka),
            tex.texel(ia, kb),
            tex.texel(ib, kb),
        );
        let mut out = [0u8; 3];
        for ch in 0..3 {
            let lo = u32::from(c00[ch]) * (256 - fu) + u32::from(c10[ch]) * fu;
            let hi = u32::from(c01[ch]) * (256 - fu) + u32::from(c11[ch]) * fu;
            out[ch] = ((lo * (256 - fv) + hi * fv + (1 << 15)) >> 16) as u8;
        }
        out
    }
}
