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

#[cfg(test)]
mod tests {
    use super::super::index;
    use super::indices8;
    use crate::sample::testing::{random_texture, unit_f32};
    use crate::sample::{Footprint, Wrap};

    /// Where all eight texels are inside, the vector indices are `index`'s
    /// (for any wrap); where one is not, the group is left to the caller
    /// untouched.
    #[test]
    fn avx2_indices_equal_index() {
        crate::sample::simd::require_avx2();
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let tex = random_texture(53, 29, &mut x);
        let (mut served, mut left) = (0, 0);
        for round in 0..4000 {
            // Mostly inside; now and then a lane past an edge.
            let fps: [Footprint; 8] = std::array::from_fn(|_| {
                let spread = if round % 3 == 0 { 1.2 } else { 0.999 };
                Footprint {
                    s: unit_f32(&mut x) * 53.0 * spread,
                    t: unit_f32(&mut x) * 29.0 * spread,
                    ..Footprint::default()
                }
            });
            let inside = fps
                .iter()
                .all(|f| (0.0..53.0).contains(&f.s.floor()) && (0.0..29.0).contains(&f.t.floor()));
            let mut at = [u32::MAX; 8];
            // SAFETY: require_avx2 passed.
            let done = unsafe { indices8(&tex, &fps, &mut at) };
            assert_eq!(done, inside, "{fps:?}");
            if done {
                served += 1;
                for (a, fp) in at.iter().zip(&fps) {
                    for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
                        assert_eq!(*a, index(&tex, wrap, fp), "{fp:?}");
                    }
                }
            } else {
                left += 1;
                assert_eq!(at, [u32::MAX; 8], "a group it did not serve was written");
            }
        }
        assert!(served > 100 && left > 100, "{served} served, {left} left");
    }
}
