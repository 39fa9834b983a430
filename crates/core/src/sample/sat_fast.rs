//! The summed-area table's one-pass path: a box inside the texture (after
//! whole periods for repeat) whose enclosing whole-texel box sums to under
//! 2³¹. A [`Plan`] names the sixteen entries around the four fractional
//! corners and the edge weights; evaluating it weights nine exact box sums
//! in f32 (SSE2 on x86-64, lane by lane elsewhere, the same operations in
//! the same order).
//!
//! The integral is Σ wx·wy·S over the 4×4 entries at columns i0, i0 + 1,
//! i1, i1 + 1 (and rows likewise), S bilinear between entries; both weight
//! sets sum to zero, so it equals the same weights on the exact box sums
//! D = S − S(i0, ·) − S(·, k0) + S(i0, k0).

use super::sat::SumTable;
use super::{Footprint, floor_index};
use crate::scene::Wrap;

/// Where one box reads the table and how it weights what it reads.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    /// Entry offsets of rows k0, k0 + 1, k1, k1 + 1.
    rows: [usize; 4],
    /// Columns i0, i0 + 1, i1, i1 + 1.
    cols: [usize; 4],
    wx: [f32; 3],
    wy: [f32; 3],
    area: f32,
}

impl SumTable {
    /// The plan for footprint `fp`'s bounding box (at least a texel each
    /// way), or `None` when the general path must serve it.
    #[inline]
    pub(super) fn plan(&self, wrap: Wrap, fp: &Footprint) -> Option<Plan> {
        let [hx, hy] = fp.half_box().map(|h| h.max(0.5));
        self.plan_box(wrap, fp.s - hx, fp.s + hx, fp.t - hy, fp.t + hy)
    }

    /// The plan for the box [x0, x1] × [y0, y1] (texel coordinates), or
    /// `None` when the general path must serve it.
    #[inline]
    pub(super) fn plan_box(&self, wrap: Wrap, x0: f32, x1: f32, y0: f32, y1: f32) -> Option<Plan> {
        let (w, h) = (self.width as f32, self.height as f32);
        // Repeat: move the box by whole periods to start inside.
        let (x0, x1, y0, y1) = if wrap == Wrap::Repeat {
            // floor without a libm call (baseline x86-64 has no rounding
            // instruction).
            let (qx, qy) = (
                floor_index(x0 / w) as f32 * w,
                floor_index(y0 / h) as f32 * h,
            );
            (x0 - qx, x1 - qx, y0 - qy, y1 - qy)
        } else {
            (x0, x1, y0, y1)
        };
        // Inside, and wide enough that f32 still separates the edges
        // (far from the origin it may not).
        if !(x0 >= 0.0 && y0 >= 0.0 && x1 <= w && y1 <= h && x1 > x0 && y1 > y0) {
            return None;
        }
        // In range, so `as` floors; the last cell holds an edge at W.
        let (i0, i1) = (x0 as u32, (x1 as u32).min(self.width - 1));
        let (k0, k1) = (y0 as u32, (y1 as u32).min(self.height - 1));
        let span = u64::from(i1 + 1 - i0) * u64::from(k1 + 1 - k0);
        if span * 255 >= 1 << 31 {
            return None;
        }
        let (a0, a1) = (x0 - i0 as f32, x1 - i1 as f32);
        let (b0, b1) = (y0 - k0 as f32, y1 - k1 as f32);
        let stride = self.width as usize + 1;
        let (i0, i1, k0, k1) = (i0 as usize, i1 as usize, k0 as usize, k1 as usize);
        Some(Plan {
            rows: [
                k0 * stride,
                (k0 + 1) * stride,
                k1 * stride,
                (k1 + 1) * stride,
            ],
            cols: [i0, i0 + 1, i1, i1 + 1],
            wx: [-a0, 1.0 - a1, a1],
            wy: [-b0, 1.0 - b1, b1],
            area: (x1 - x0) * (y1 - y0),
        })
    }

    /// Asks the cache for the lines a plan will read.
    #[inline]
    pub(super) fn prefetch(&self, plan: &Plan) {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
        for row in plan.rows {
            for col in plan.cols {
                let e: *const [u32; 4] = &self.sums[row + col];
                // SAFETY: a prefetch only hints; it reads nothing and
                // cannot fault, and the address is of a live entry.
                unsafe {
                    std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                        e.cast::<i8>(),
                    );
                }
            }
        }
        #[cfg(not(all(target_arch = "x86_64", target_feature = "sse")))]
        let _ = plan;
    }

    /// The mean colour a plan describes, unrounded.
    #[inline]
    pub(super) fn mean_f32(&self, plan: &Plan) -> [f32; 3] {
        let acc = weigh(&self.sums, plan);
        [acc[0] / plan.area, acc[1] / plan.area, acc[2] / plan.area]
    }

    /// The rounded mean colour a plan describes.
    #[inline]
    pub(super) fn mean_of(&self, plan: &Plan) -> [u8; 3] {
        let acc = weigh(&self.sums, plan);
        let round = |v: f32| (v / plan.area + 0.5).clamp(0.0, 255.0) as u8;
        [round(acc[0]), round(acc[1]), round(acc[2])]
    }
}

/// Σ wx·wy·D per lane (see the module doc).
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline]
fn weigh(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    use std::arch::x86_64::{
        __m128i, _mm_add_ps, _mm_cvtepi32_ps, _mm_loadu_si128, _mm_mul_ps, _mm_set1_ps,
        _mm_setzero_ps, _mm_storeu_ps, _mm_sub_epi32,
    };
    let load = |i: usize| -> __m128i {
        let e: &[u32; 4] = &sums[i];
        // SAFETY: `e` is a live, 16-byte entry; loadu needs no alignment.
        unsafe { _mm_loadu_si128(e.as_ptr().cast()) }
    };
    let [c0, c1, c2, c3] = plan.cols;
    // SAFETY (all below): the intrinsics take no pointers and need only
    // SSE2, which this function is compiled with.
    let row = |base: usize| -> [__m128i; 3] {
        let first = load(base + c0);
        unsafe {
            [
                _mm_sub_epi32(load(base + c1), first),
                _mm_sub_epi32(load(base + c2), first),
                _mm_sub_epi32(load(base + c3), first),
            ]
        }
    };
    let bottom = row(plan.rows[0]);
    let mut out = [0.0f32; 4];
    unsafe {
        let mut acc = _mm_setzero_ps();
        for r in 0..3 {
            let this = row(plan.rows[r + 1]);
            for c in 0..3 {
                // Exact box sum [i0, cx) × [k0, cy), under 2³¹.
                let d = _mm_cvtepi32_ps(_mm_sub_epi32(this[c], bottom[c]));
                acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(plan.wx[c] * plan.wy[r]), d));
            }
        }
        _mm_storeu_ps(out.as_mut_ptr(), acc);
    }
    out
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline]
fn weigh(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    weigh_lanes(sums, plan)
}

/// Σ wx·wy·D per lane (see the module doc), lane by lane: the definition.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
#[inline]
fn weigh_lanes(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    let row = |base: usize| -> [[u32; 4]; 3] {
        let first = sums[base + plan.cols[0]];
        [1, 2, 3].map(|c| {
            let e = sums[base + plan.cols[c]];
            [0, 1, 2, 3].map(|l| e[l].wrapping_sub(first[l]))
        })
    };
    let bottom = row(plan.rows[0]);
    let mut acc = [0.0f32; 4];
    for r in 0..3 {
        let this = row(plan.rows[r + 1]);
        for c in 0..3 {
            let weight = plan.wx[c] * plan.wy[r];
            for l in 0..4 {
                acc[l] += weight * this[c][l].wrapping_sub(bottom[c][l]) as i32 as f32;
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::{weigh, weigh_lanes};
    use crate::sample::{Footprint, SumTable, xorshift};
    use crate::scene::Wrap;
    use crate::texture::Texture;

    #[test]
    fn vector_weighing_equals_the_lane_by_lane_definition() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || xorshift(&mut x);
        let texels: Vec<[u8; 3]> = (0..97 * 61)
            .map(|_| [0; 3].map(|_: u8| next() as u8))
            .collect();
        let table = SumTable::new(&Texture::from_top_rows(97, 61, &texels).unwrap());
        let mut planned = 0;
        for _ in 0..5000 {
            let r = next();
            let fp = Footprint {
                s: (r % 9700) as f32 / 100.0,
                t: ((r >> 16) % 6100) as f32 / 100.0,
                d_dx: [((r >> 32) % 400) as f32 / 10.0, 0.3],
                d_dy: [-0.2, ((r >> 44) % 300) as f32 / 10.0],
            };
            if let Some(plan) = table.plan(Wrap::Repeat, &fp) {
                planned += 1;
                let (a, b) = (weigh(&table.sums, &plan), weigh_lanes(&table.sums, &plan));
                assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "{fp:?}");
            }
        }
        assert!(planned > 1000, "{planned} boxes took the one-pass path");
    }
}
