//! Point sampling's texel indices eight at a time with AVX2, when all
//! eight texels are inside the texture; the same indices as `index`.

use super::super::footprint::Footprint;
use crate::texture::Texture;

/// `index` of eight footprints by vector floors and one multiply-add, when
/// every texel is inside the texture (no wrapping to do); `false` (and
/// `at` untouched) otherwise, for the caller to take lane by lane.
#[target_feature(enable = "avx2")]
pub(crate) fn indices8(tex: &Texture, fps: &[Footprint; 8], at: &mut [u32; 8]) -> bool {
    use super::super::simd::lanes::{all_below, floor_clamped8, positions, row_major};
    let (s, t) = positions(fps);
    let floor = |v| floor_clamped8(v, super::super::INDEX_LIMIT);
    let (x, y) = (floor(s), floor(t));
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    let inside = all_below(x, y, w, h);
    if inside {
        // Inside, so non-negative.
        *at = row_major(x, y, w).map(i32::cast_unsigned);
    }
    inside
}
