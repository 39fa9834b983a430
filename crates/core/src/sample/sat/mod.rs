//! Crow's summed-area table (thesis §5.2, fig. 5.2) and the `sat` filter.
//!
//! S(i, k) is the sum of texels [0, i) × [0, k) per channel, in u32 with
//! wrapping arithmetic: the four-corner difference of any box is then its
//! sum modulo 2³². Entry (i, k) holds S(i, k) and S(i, k + 1), so that two
//! 32-byte loads at columns i and i + 1 (one 64-byte span) give the 2×2
//! values around a fractional corner. Sums of boxes over 2³² (8-bit boxes
//! of more than 2²⁴ texels) get their high bits from a second, coarse
//! table of exact u64 sums over 64×64 blocks: the block-aligned interior
//! is exact and the rest of the box is bounded, which pins the multiple of
//! 2³² — so every box sum is exact, bit for bit, for textures up to 8192²
//! (and far beyond).
//!
//! For repeat, the table runs on past the right and top edges by up to
//! [`PAD`] texels of the repeated texture, so a box that crosses a seam by
//! less than that is one box of the table, not four.
//!
//! The filter averages the footprint's bounding rectangle (at least one
//! texel each way) with fractional, sub-texel edges: the exact area
//! integral of the piecewise-constant texture over the rectangle, from
//! integer box sums and the texels at its corners, divided once. When the
//! rectangle lies inside the texture (for repeat: starts in it and ends at
//! most a period past the padding) and its sums stay under 2³¹ (the common
//! case) the one-pass path of `plan.rs` serves it with the same eight
//! loads at any size, a few more where it ends past the padding; other
//! rectangles across edges or seams as up to four such pieces. Otherwise
//! the general path splits it at wrap seams and works in f64. Batches go
//! eight at a time through `avx2.rs` where the CPU has AVX2.

#[cfg(target_arch = "x86_64")]
mod avx2;
pub(crate) mod pieces;
pub(crate) mod plan;
pub(crate) mod table;

use super::Wrap;
use super::bilinear::{bilinear, bilinear_mean};
use super::footprint::Footprint;
use super::round::{round_byte, round_byte32};
use super::tables::{Kernel, Needs, Tables};
use crate::texture::Texture;
use plan::{Plan, Split, bytes, weigh_lanes, weights};
use table::SumTable;

/// Crow's summed-area-table filter over the footprint's bounding box.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sat;

/// How a box is served. A split carries nothing: it is cut again when
/// evaluated (rare, and it keeps the batch's array of ways small).
#[derive(Clone, Copy)]
pub(crate) enum Way {
    Magnified,
    Planned(Plan),
    Split,
    General,
}

impl SumTable {
    /// How a minified footprint's box is served (one plan, a split at
    /// seams, or the general path), its reads asked for.
    #[inline(always)]
    fn way(&self, wrap: Wrap, fp: &Footprint) -> Way {
        if let Some(plan) = self.plan(wrap, fp) {
            self.prefetch(&plan);
            return Way::Planned(plan);
        }
        self.split(wrap, fp).map_or(Way::General, |s| {
            self.prefetch_split(&s);
            Way::Split
        })
    }

    /// How the box [x0, x1] × [y0, y1] is served, its reads asked for.
    pub(crate) fn way_box(&self, wrap: Wrap, x0: f64, x1: f64, y0: f64, y1: f64) -> Way {
        if let Some(plan) = self.plan_box(wrap, x0 as f32, x1 as f32, y0 as f32, y1 as f32) {
            self.prefetch(&plan);
            return Way::Planned(plan);
        }
        self.split_box(wrap, x0, x1, y0, y1)
            .map_or(Way::General, |s| {
                self.prefetch_split(&s);
                Way::Split
            })
    }

    /// The unrounded mean a way gives for the box [x0, x1] × [y0, y1].
    pub(crate) fn way_mean(&self, tex: &Texture, wrap: Wrap, way: &Way, b: [f64; 4]) -> [f64; 3] {
        let [x0, x1, y0, y1] = b;
        match way {
            Way::Planned(p) => self.mean_f32(p).map(f64::from),
            Way::Split => match self.split_box(wrap, x0, x1, y0, y1) {
                Some(s) => self.split_mean(&s).map(f64::from),
                None => self.mean(tex, wrap, x0, x1, y0, y1),
            },
            _ => self.mean(tex, wrap, x0, x1, y0, y1),
        }
    }

    /// The unrounded mean of a minified footprint's box served by `way`.
    #[inline]
    fn footprint_mean(&self, tex: &Texture, wrap: Wrap, way: &Way, fp: &Footprint) -> [f32; 3] {
        match way {
            Way::Planned(p) => self.mean_f32(p),
            Way::Split => match self.split(wrap, fp) {
                Some(s) => self.split_mean(&s),
                None => general_mean(self, tex, wrap, fp).map(|v| v as f32),
            },
            _ => general_mean(self, tex, wrap, fp).map(|v| v as f32),
        }
    }

    /// [`SumTable::footprint_mean`], rounded.
    #[inline(always)]
    fn footprint_colour(&self, tex: &Texture, wrap: Wrap, way: &Way, fp: &Footprint) -> [u8; 3] {
        match way {
            Way::Planned(p) => self.mean_of(p),
            Way::Split => match self.split(wrap, fp) {
                Some(s) => round(self.split_mean(&s)),
                None => general(self, tex, wrap, fp),
            },
            _ => general(self, tex, wrap, fp),
        }
    }
}

impl SumTable {
    /// The mean colour a split describes, unrounded.
    #[inline]
    pub(crate) fn split_mean(&self, split: &Split) -> [f32; 3] {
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

    /// Σ wx·wy·D per channel (see the module doc).
    #[inline(always)]
    fn weigh(&self, plan: &Plan) -> [f32; 3] {
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2() {
            let mut out = [0f32; 4];
            // SAFETY: the CPU has AVX2 (checked just now); a plan's corners
            // and extra entries, and the entries right of them, lie in the
            // table; `out` is four f32.
            unsafe {
                let (at, extra) = (bytes(plan.at), bytes(plan.extra));
                let v = avx2::weigh_at8::<true>(&self.sums, at, plan.seams, extra, weights(plan));
                std::arch::x86_64::_mm_storeu_ps(out.as_mut_ptr(), v);
            }
            return [out[0], out[1], out[2]];
        }
        weigh_lanes(&self.sums, plan.at, plan.seams, plan.extra, weights(plan))
    }

    /// The mean colour a plan describes, unrounded.
    #[inline]
    pub(crate) fn mean_f32(&self, plan: &Plan) -> [f32; 3] {
        let acc = self.weigh(plan);
        [acc[0] / plan.area, acc[1] / plan.area, acc[2] / plan.area]
    }

    /// The rounded mean colour a plan describes.
    #[inline(always)]
    pub(crate) fn mean_of(&self, plan: &Plan) -> [u8; 3] {
        let acc = self.weigh(plan);
        acc.map(|v| round_byte32(v / plan.area))
    }
}

/// Rounds a mean in texel units.
#[inline]
fn round(m: [f32; 3]) -> [u8; 3] {
    m.map(round_byte32)
}

/// The general path for a minified footprint's box: split at seams, f64.
fn general_mean(table: &SumTable, tex: &Texture, wrap: Wrap, fp: &Footprint) -> [f64; 3] {
    let [hx, hy] = fp.half_box().map(|h| f64::from(h.max(0.5)));
    let (s, t) = (f64::from(fp.s), f64::from(fp.t));
    table.mean(tex, wrap, s - hx, s + hx, t - hy, t + hy)
}

/// [`general_mean`], rounded.
fn general(table: &SumTable, tex: &Texture, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
    general_mean(table, tex, wrap, fp).map(round_byte)
}

/// Whether `sample_batch` takes `table` eight footprints at a time: the
/// CPU has AVX2 and the table under 2²⁷ entries (its indices fit the
/// vector path's lanes).
#[inline]
fn vector_path(table: &SumTable) -> bool {
    crate::sample::simd::avx2() && table.sums.len() < 1 << 27
}

impl Kernel for Sat {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs::SAT
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        let tex = &tables.texture;
        let Some(table) = tables.sat.as_ref().filter(|_| fp.is_minified()) else {
            return bilinear(tex, wrap, fp.s, fp.t);
        };
        table.footprint_colour(tex, wrap, &table.way(wrap, fp), fp)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        let tex = &tables.texture;
        let Some(table) = tables.sat.as_ref().filter(|_| fp.is_minified()) else {
            return bilinear_mean(tex, wrap, fp.s, fp.t);
        };
        table.footprint_mean(tex, wrap, &table.way(wrap, fp), fp)
    }

    #[inline]
    fn lanes(&self, tables: &Tables) -> usize {
        match &tables.sat {
            Some(table) if vector_path(table) => 8,
            _ => 1,
        }
    }

    /// Plans a group of footprints and asks for their table rows first,
    /// so that the memory reads of the group overlap; then evaluates.
    fn sample_batch(&self, tables: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        const GROUP: usize = 16;
        let Some(table) = tables.sat.as_ref() else {
            for (o, fp) in out.iter_mut().zip(fps) {
                *o = self.sample(tables, wrap, fp);
            }
            return;
        };
        #[cfg(target_arch = "x86_64")]
        if vector_path(table) {
            let scalar = |fp: &Footprint| self.sample(tables, wrap, fp);
            // SAFETY: the CPU has AVX2 (checked just now), and the table
            // has under 2²⁷ entries.
            unsafe { avx2::sample_batch8(table, &tables.texture, wrap, fps, out, scalar) };
            return;
        }
        let tex = &tables.texture;
        for (f, o) in fps.chunks(GROUP).zip(out.chunks_mut(GROUP)) {
            // Per footprint: magnified, planned (and prefetched), or left
            // to the general path.
            let mut ways = [Way::Magnified; GROUP];
            for (way, fp) in ways.iter_mut().zip(f) {
                if fp.is_minified() {
                    *way = table.way(wrap, fp);
                }
            }
            for ((way, fp), o) in ways.iter().zip(f).zip(o) {
                *o = match way {
                    Way::Magnified => bilinear(tex, wrap, fp.s, fp.t),
                    _ => table.footprint_colour(tex, wrap, way, fp),
                };
            }
        }
    }
}
