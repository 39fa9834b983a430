//! The summed-area table's one-pass path: a box inside the texture (for
//! repeat: after whole periods, and ending at most a period past the
//! padding) whose enclosing whole-texel box sums to under 2³¹. A [`Plan`]
//! names the four corner entries (each read with the entry right of it:
//! the 4×4 values S around the four fractional corners), what to add
//! where the box ends past the table, and the edge weights.
//!
//! The integral is Σ wx·wy·S over the 4×4 values at columns i0, i0 + 1,
//! i1, i1 + 1 (and rows likewise), S bilinear between entries; both weight
//! sets sum to zero, so it equals the same weights on the exact box sums
//! D = S − S(i0, ·) − S(·, k0) + S(i0, k0), taken in u32 and weighed in
//! f32 — separably, a row at a time, in the order of [`weigh_lanes`],
//! which the AVX2 code follows operation for operation.

use super::super::Wrap;
use super::super::footprint::Footprint;
use super::pieces::{MAX_PIECES, pieces};
use super::table::SumTable;

/// Most pieces a box split at seams may have for the one-pass path (a
/// corner seam cuts it in four).
pub(crate) const MAX_SPLIT: usize = 4;

/// A box cut at the texture's seams or edges: the weighted plans of its
/// pieces (weights count whole periods and clamped strips), and its area.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    pub(crate) plans: [Option<Plan>; MAX_SPLIT],
    pub(crate) weights: [f32; MAX_SPLIT],
    pub(crate) area: f32,
}

/// Where one box reads the table and how it weights what it reads.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plan {
    /// Entry offsets of the corners (i0, k0), (i1, k0), (i0, k1),
    /// (i1, k1); each is read with the entry right of it. Past the
    /// table (repeat only) i1 and k1 are taken a period back: see `seams`.
    pub(crate) at: [u32; 4],
    /// Bit 0: i1 lies a period past the table's columns, so the right
    /// corners add S at column width to what they read; bit 1: k1 likewise
    /// past its rows, and the top corners add S at row height
    /// ([`with_seams`]).
    pub(crate) seams: u8,
    /// Entries (width, k0), (width, k1), (i0, height), (i1, height) and
    /// (width, height), i1 and k1 taken back; read only across seams.
    pub(crate) extra: [u32; 5],
    /// Weights of columns i0 + 1, i1, i1 + 1 (column i0's is implied).
    pub(crate) wx: [f32; 3],
    /// Weights of rows k0 + 1, k1, k1 + 1.
    pub(crate) wy: [f32; 3],
    pub(crate) area: f32,
}

impl SumTable {
    /// The plan for footprint `fp`'s bounding box (at least a texel each
    /// way), or `None` when the general path must serve it.
    #[inline(always)]
    pub(crate) fn plan(&self, wrap: Wrap, fp: &Footprint) -> Option<Plan> {
        let [hx, hy] = fp.half_box().map(|h| h.max(0.5));
        self.plan_box(wrap, fp.s - hx, fp.s + hx, fp.t - hy, fp.t + hy)
    }

    /// The plan for the box [x0, x1] × [y0, y1] (texel coordinates), or
    /// `None` when the general path must serve it.
    #[inline(always)]
    pub(crate) fn plan_box(&self, wrap: Wrap, x0: f32, x1: f32, y0: f32, y1: f32) -> Option<Plan> {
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
    /// one: the texture's far edges, or for repeat a period past those of
    /// its padding (the corners past the table read a period back).
    #[inline(always)]
    pub(crate) fn ends(&self, wrap: Wrap) -> [u32; 2] {
        if wrap == Wrap::Repeat {
            [2 * self.width + self.pad[0], 2 * self.height + self.pad[1]]
        } else {
            [self.width, self.height]
        }
    }

    /// The plan for a box inside [0, ends[0]] × [0, ends[1]] (the texture,
    /// or for repeat the texture, its padding and a period more), or
    /// `None` if it is not inside, is too thin for f32 or sums too much
    /// for the one-pass path.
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
        // Past the table: a period back (only repeat's ends reach there;
        // i0 and k0 start inside the texture).
        let (sx, sy) = (i1 >= self.width + self.pad[0], k1 >= self.rows());
        let i1 = if sx { i1 - self.width } else { i1 };
        let k1 = if sy { k1 - self.height } else { k1 };
        // Entry offsets fit u32 for tables under 2³² entries (larger ones
        // take the general path).
        let stride = self.stride();
        let at = |i: u32, k: u32| k.checked_mul(stride)?.checked_add(i);
        let (tw, th) = (self.width, self.height);
        Some(Plan {
            at: [at(i0, k0)?, at(i1, k0)?, at(i0, k1)?, at(i1, k1)?],
            seams: u8::from(sx) | u8::from(sy) << 1,
            extra: [
                at(tw, k0)?,
                at(tw, k1)?,
                at(i0, th)?,
                at(i1, th)?,
                at(tw, th)?,
            ],
            wx: [-a0, 1.0 - a1, a1],
            wy: [-b0, 1.0 - b1, b1],
            area: (x1 - x0) * (y1 - y0),
        })
    }

    /// Asks the cache for the lines a plan will read.
    #[inline(always)]
    pub(crate) fn prefetch(&self, plan: &Plan) {
        for at in bytes(plan.at) {
            self.prefetch_corner(at);
        }
    }

    /// Asks the cache for the two entries from byte `at` of the table.
    #[inline(always)]
    pub(crate) fn prefetch_corner(&self, at: usize) {
        let e = self.sums.as_ptr().cast::<u8>().wrapping_add(at);
        crate::sample::simd::prefetch(e);
        crate::sample::simd::prefetch(e.wrapping_add(2 * ENTRY - 1));
    }

    /// The split for footprint `fp`'s bounding box (at least a texel each
    /// way), or `None` when the general path must serve it.
    pub(crate) fn split(&self, wrap: Wrap, fp: &Footprint) -> Option<Split> {
        let [hx, hy] = fp.half_box().map(|h| f64::from(h.max(0.5)));
        let (s, t) = (f64::from(fp.s), f64::from(fp.t));
        self.split_box(wrap, s - hx, s + hx, t - hy, t + hy)
    }

    /// The box [x0, x1] × [y0, y1] cut at seams and edges into weighted
    /// pieces inside the texture ([`pieces`], as the general path cuts
    /// it), each a plan; `None` if there are more than [`MAX_SPLIT`] or a
    /// piece has no plan.
    pub(crate) fn split_box(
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
    pub(crate) fn prefetch_split(&self, split: &Split) {
        for plan in split.plans.iter().flatten() {
            self.prefetch(plan);
        }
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
    // SAFETY: callers pass x in [0, ends] of `plan_inside` (at most
    // 2 · width + pad), finite and under 2³² (its inside test comes
    // first).
    unsafe { x.to_int_unchecked::<u32>() }
}

/// Bytes an entry.
pub(crate) const ENTRY: usize = size_of::<[u32; 8]>();

/// Entry offsets in bytes, as [`weigh_at8`] and
/// [`SumTable::prefetch_corner`] take them.
#[inline(always)]
pub(crate) fn bytes<const N: usize>(at: [u32; N]) -> [usize; N] {
    at.map(|a| a as usize * ENTRY)
}

/// A plan's weights as [`weigh_at8`] and [`weigh_lanes`] take them: wx,
/// then wy.
#[inline(always)]
pub(crate) fn weights(plan: &Plan) -> [f32; 6] {
    let ([x0, x1, x2], [y0, y1, y2]) = (plan.wx, plan.wy);
    [x0, x1, x2, y0, y1, y2]
}

/// S at rows r (0..4: k0, k0 + 1, k1, k1 + 1) and columns c (0..4: i0,
/// i0 + 1, i1, i1 + 1), channel `ch`, of a plan's corners `at`, `seams`
/// and `extra`: with S(i + W, k) = S(i, k) + S(W, k) and S(i, k + H) =
/// S(i, k) + S(i, H) of the repeated texture (W, H its size), wrapping.
pub(crate) fn with_seams(
    sums: &[[u32; 8]],
    at: [u32; 4],
    seams: u8,
    extra: [u32; 5],
) -> impl Fn(usize, usize, usize) -> u32 {
    move |r, c, ch| {
        let e = |i: u32, half: usize| sums[i as usize][4 * half + ch];
        let (right, top, dx, dy) = (c >= 2, r >= 2, c as u32 % 2, r % 2);
        let mut v = e(at[(r / 2) * 2 + c / 2] + dx, dy);
        let (sx, sy) = (right && seams & 1 != 0, top && seams & 2 != 0);
        if sx {
            v = v.wrapping_add(e(extra[usize::from(top)], dy));
        }
        if sy {
            v = v.wrapping_add(e(extra[2 + usize::from(right)] + dx, 0));
            if sx {
                v = v.wrapping_add(e(extra[4], 0));
            }
        }
        v
    }
}

/// Σ wx·wy·D per channel, value by value: the definition. `at`, `seams`
/// and `extra` are those of a [`Plan`], `w` the weights of [`weights`].
pub(crate) fn weigh_lanes(
    sums: &[[u32; 8]],
    at: [u32; 4],
    seams: u8,
    extra: [u32; 5],
    w: [f32; 6],
) -> [f32; 3] {
    let s = with_seams(sums, at, seams, extra);
    [0, 1, 2].map(|ch| {
        // The exact box sum [i0, c) × [k0, r), under 2³¹; 0 in row k0.
        let d = |r: usize, c: usize| {
            let row = s(r, c, ch).wrapping_sub(s(r, 0, ch));
            row.wrapping_sub(s(0, c, ch).wrapping_sub(s(0, 0, ch))) as i32 as f32
        };
        let row = |r: usize| (w[0] * d(r, 1) + w[1] * d(r, 2)) + w[2] * d(r, 3);
        // Rows k0 and k1, rows k0 + 1 and k1 + 1: the vector's two halves.
        let low = w[3] * row(0) + w[4] * row(2);
        let high = w[3] * row(1) + w[5] * row(3);
        low + high
    })
}
