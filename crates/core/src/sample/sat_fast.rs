//! The summed-area table's one-pass path: a box inside the texture (for
//! repeat: after whole periods, and ending in the texture or its padding)
//! whose enclosing whole-texel box sums to under 2³¹. A [`Plan`] names the
//! sixteen entries around the four fractional corners and the edge
//! weights; evaluating it weights nine exact box sums in f32 (SSE2 on
//! x86-64, lane by lane elsewhere, the same operations in the same order).
//! A narrow plan (`Plan::narrow`) is evaluated from the packed table of
//! `sat_pairs.rs` instead, with the same weights.
//!
//! The integral is Σ wx·wy·S over the 4×4 entries at columns i0, i0 + 1,
//! i1, i1 + 1 (and rows likewise), S bilinear between entries; both weight
//! sets sum to zero, so it equals the same weights on the exact box sums
//! D = S − S(i0, ·) − S(·, k0) + S(i0, k0).

use super::Footprint;
use super::pieces::{MAX_PIECES, pieces};
use super::sat::SumTable;
use super::sat_pairs::{NARROW_SPAN, Pairs};
use crate::scene::Wrap;

/// Most pieces a box split at seams may have for the one-pass path (a
/// corner seam cuts it in four).
pub(super) const MAX_SPLIT: usize = 4;

/// A box cut at the texture's seams or edges: the weighted plans of its
/// pieces (weights count whole periods and clamped strips), and its area.
#[derive(Clone, Copy, Debug)]
pub(super) struct Split {
    plans: [Option<Plan>; MAX_SPLIT],
    weights: [f32; MAX_SPLIT],
    area: f32,
}

/// Where one box reads the table and how it weights what it reads.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    /// Entry offsets of rows k0, k0 + 1, k1, k1 + 1.
    pub(super) rows: [u32; 4],
    /// Columns i0, i0 + 1, i1, i1 + 1.
    pub(super) cols: [u32; 4],
    pub(super) wx: [f32; 3],
    pub(super) wy: [f32; 3],
    pub(super) area: f32,
    /// The enclosing whole-texel box holds at most
    /// [`NARROW_SPAN`] texels: the pair table serves it.
    pub(super) narrow: bool,
}

impl SumTable {
    /// The plan for footprint `fp`'s bounding box (at least a texel each
    /// way), or `None` when the general path must serve it.
    #[inline(always)]
    pub(super) fn plan(&self, wrap: Wrap, fp: &Footprint) -> Option<Plan> {
        let [hx, hy] = fp.half_box().map(|h| h.max(0.5));
        self.plan_box(wrap, fp.s - hx, fp.s + hx, fp.t - hy, fp.t + hy)
    }

    /// The plan for the box [x0, x1] × [y0, y1] (texel coordinates), or
    /// `None` when the general path must serve it.
    #[inline(always)]
    pub(super) fn plan_box(&self, wrap: Wrap, x0: f32, x1: f32, y0: f32, y1: f32) -> Option<Plan> {
        let (w, h) = (self.width as f32, self.height as f32);
        // Repeat: move the box by whole periods to start inside.
        let (x0, x1, y0, y1) = if wrap == Wrap::Repeat {
            let (qx, qy) = (floor_rough(x0 / w) * w, floor_rough(y0 / h) * h);
            (x0 - qx, x1 - qx, y0 - qy, y1 - qy)
        } else {
            (x0, x1, y0, y1)
        };
        self.plan_inside(x0, x1, y0, y1, self.ends(wrap))
    }

    /// Where a box (started inside the texture) must end to be read as
    /// one: the texture's far edges, or for repeat those of its padding.
    #[inline(always)]
    pub(super) fn ends(&self, wrap: Wrap) -> [u32; 2] {
        if wrap == Wrap::Repeat {
            [self.width + self.pad[0], self.height + self.pad[1]]
        } else {
            [self.width, self.height]
        }
    }

    /// The plan for a box inside [0, ends[0]] × [0, ends[1]] (the texture,
    /// or for repeat the texture and its padding), or `None` if it is not
    /// inside, is too thin for f32 or sums too much for the one-pass path.
    #[inline(always)]
    fn plan_inside(&self, x0: f32, x1: f32, y0: f32, y1: f32, ends: [u32; 2]) -> Option<Plan> {
        let (w, h) = (ends[0] as f32, ends[1] as f32);
        // Inside, and wide enough that f32 still separates the edges
        // (far from the origin it may not).
        if !(x0 >= 0.0 && y0 >= 0.0 && x1 <= w && y1 <= h && x1 > x0 && y1 > y0) {
            return None;
        }
        // The last cell holds an edge at the end.
        let (i0, i1) = (truncate(x0), truncate(x1).min(ends[0] - 1));
        let (k0, k1) = (truncate(y0), truncate(y1).min(ends[1] - 1));
        let span = u64::from(i1 + 1 - i0) * u64::from(k1 + 1 - k0);
        if span * 255 >= 1 << 31 {
            return None;
        }
        let (a0, a1) = (x0 - i0 as f32, x1 - i1 as f32);
        let (b0, b1) = (y0 - k0 as f32, y1 - k1 as f32);
        // Entry offsets fit u32 for tables under 2³² entries (larger ones
        // take the general path).
        let stride = self.stride();
        let row = |k: u32| k.checked_mul(stride);
        Some(Plan {
            rows: [row(k0)?, row(k0 + 1)?, row(k1)?, row(k1 + 1)?],
            cols: [i0, i0 + 1, i1, i1 + 1],
            wx: [-a0, 1.0 - a1, a1],
            wy: [-b0, 1.0 - b1, b1],
            area: (x1 - x0) * (y1 - y0),
            narrow: span <= NARROW_SPAN,
        })
    }

    /// Asks the cache for the lines a plan will read.
    #[inline(always)]
    pub(super) fn prefetch(&self, plan: &Plan) {
        if plan.narrow {
            for at in Pairs::corners(plan) {
                self.pairs.prefetch(at);
            }
            return;
        }
        for row in plan.rows {
            for col in plan.cols {
                super::prefetch(&raw const self.sums[(row + col) as usize]);
            }
        }
    }

    /// The split for footprint `fp`'s bounding box (at least a texel each
    /// way), or `None` when the general path must serve it.
    pub(super) fn split(&self, wrap: Wrap, fp: &Footprint) -> Option<Split> {
        let [hx, hy] = fp.half_box().map(|h| f64::from(h.max(0.5)));
        let (s, t) = (f64::from(fp.s), f64::from(fp.t));
        self.split_box(wrap, s - hx, s + hx, t - hy, t + hy)
    }

    /// The box [x0, x1] × [y0, y1] cut at seams and edges into weighted
    /// pieces inside the texture ([`pieces`], as the general path cuts
    /// it), each a plan; `None` if there are more than [`MAX_SPLIT`] or a
    /// piece has no plan.
    pub(super) fn split_box(
        &self,
        wrap: Wrap,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    ) -> Option<Split> {
        let mut px = [(0.0, 0.0, 0.0); MAX_PIECES];
        let mut py = [(0.0, 0.0, 0.0); MAX_PIECES];
        let ends = [self.width, self.height];
        let nx = pieces(x0, x1, self.width, wrap, &mut px);
        let ny = pieces(y0, y1, self.height, wrap, &mut py);
        if nx * ny > MAX_SPLIT || nx * ny == 0 {
            return None;
        }
        let mut split = Split {
            plans: [None; MAX_SPLIT],
            weights: [0.0; MAX_SPLIT],
            area: ((x1 - x0) * (y1 - y0)) as f32,
        };
        let mut n = 0;
        for &(ax, bx, wx) in &px[..nx] {
            for &(ay, by, wy) in &py[..ny] {
                split.plans[n] =
                    Some(self.plan_inside(ax as f32, bx as f32, ay as f32, by as f32, ends)?);
                split.weights[n] = (wx * wy) as f32;
                n += 1;
            }
        }
        Some(split)
    }

    /// Asks the cache for the lines a split will read.
    #[inline]
    pub(super) fn prefetch_split(&self, split: &Split) {
        for plan in split.plans.iter().flatten() {
            self.prefetch(plan);
        }
    }

    /// The mean colour a split describes, unrounded.
    #[inline]
    pub(super) fn split_mean(&self, split: &Split) -> [f32; 3] {
        let mut acc = [0f32; 3];
        for (plan, w) in split.plans.iter().zip(split.weights) {
            if let Some(plan) = plan {
                let part = self.weigh(plan);
                for c in 0..3 {
                    acc[c] += w * part[c];
                }
            }
        }
        acc.map(|v| v / split.area)
    }

    /// Σ wx·wy·D per channel (see the module doc), from the pair table
    /// for a narrow plan, else from the wide one.
    #[inline(always)]
    fn weigh(&self, plan: &Plan) -> [f32; 3] {
        if plan.narrow {
            return self.pairs.weigh(plan);
        }
        let acc = weigh(&self.sums, plan);
        [acc[0], acc[1], acc[2]]
    }

    /// The mean colour a plan describes, unrounded.
    #[inline]
    pub(super) fn mean_f32(&self, plan: &Plan) -> [f32; 3] {
        let acc = self.weigh(plan);
        [acc[0] / plan.area, acc[1] / plan.area, acc[2] / plan.area]
    }

    /// The rounded mean colour a plan describes.
    #[inline(always)]
    pub(super) fn mean_of(&self, plan: &Plan) -> [u8; 3] {
        let acc = self.weigh(plan);
        let round = |v: f32| (v / plan.area + 0.5).clamp(0.0, 255.0) as u8;
        [round(acc[0]), round(acc[1]), round(acc[2])]
    }
}

/// floor(x) for |x| < 2³¹, without a libm call or the range checks of
/// `as`; outside that range (and for NaN) a value whose shifted box the
/// inside test of [`SumTable::plan_box`] rejects.
#[inline(always)]
fn floor_rough(x: f32) -> f32 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    // SAFETY: SSE2 is enabled; the intrinsics take no pointers.
    let i = unsafe { std::arch::x86_64::_mm_cvttss_si32(std::arch::x86_64::_mm_set_ss(x)) };
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    let i = x as i32;
    let f = i as f32;
    f - f32::from(u8::from(f > x))
}

/// `x as u32` for x in [0, 2³²), known in range.
#[inline(always)]
fn truncate(x: f32) -> u32 {
    debug_assert!((0.0..4.0e9).contains(&x));
    // SAFETY: callers pass x in [0, width + pad] or [0, height + pad],
    // finite and under 2³² (the inside test of `plan_inside` comes first).
    unsafe { x.to_int_unchecked::<u32>() }
}

/// Σ wx·wy·D per lane (see the module doc).
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline(always)]
fn weigh(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    use std::arch::x86_64::{
        __m128i, _mm_add_ps, _mm_cvtepi32_ps, _mm_loadu_si128, _mm_mul_ps, _mm_set1_ps,
        _mm_setzero_ps, _mm_storeu_ps, _mm_sub_epi32,
    };
    let load = |i: u32| -> __m128i {
        let e: &[u32; 4] = &sums[i as usize];
        // SAFETY: `e` is a live, 16-byte entry; loadu needs no alignment.
        unsafe { _mm_loadu_si128(e.as_ptr().cast()) }
    };
    let [c0, c1, c2, c3] = plan.cols;
    // SAFETY (all below): the intrinsics take no pointers and need only
    // SSE2, which this function is compiled with.
    let row = |base: u32| -> [__m128i; 3] {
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
#[inline(always)]
fn weigh(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    weigh_lanes(sums, plan)
}

/// Σ wx·wy·D per lane (see the module doc), lane by lane: the definition.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
#[inline]
fn weigh_lanes(sums: &[[u32; 4]], plan: &Plan) -> [f32; 4] {
    let row = |base: u32| -> [[u32; 4]; 3] {
        let first = sums[(base + plan.cols[0]) as usize];
        [1, 2, 3].map(|c| {
            let e = sums[(base + plan.cols[c]) as usize];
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
    use crate::sample::{Footprint, SumTable, random_texture, xorshift};
    use crate::scene::Wrap;

    #[test]
    fn vector_weighing_equals_the_lane_by_lane_definition() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let table = SumTable::new(&random_texture(97, 61, &mut x));
        let mut next = || xorshift(&mut x);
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
