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
//! case) the one-pass path of `sat_fast.rs` serves it with the same eight
//! loads at any size, a few more where it ends past the padding; other
//! rectangles across edges or seams as up to four such pieces. Otherwise
//! the general path splits it at wrap seams and works in f64. Batches go
//! eight at a time through `sat8.rs` where the CPU has AVX2.

use super::Wrap;
use super::pieces::{MAX_PIECES, pieces};
use super::sat_fast::Plan;
use super::{Footprint, Kernel, Needs, Tables, bilinear, bilinear_mean, round_byte};
use crate::texture::Texture;

/// Block side of the coarse table.
const BLOCK: u32 = 64;

/// Texels of the repeated texture the table runs on past the right and top
/// edges (at most the texture's own width or height).
pub const PAD: u32 = 256;

/// A summed-area table of an RGB8 texture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SumTable {
    pub(super) width: u32,
    pub(super) height: u32,
    /// Texels of the repeated texture past the right and the top edge.
    pub(super) pad: [u32; 2],
    /// (width + pad + 1) × (height + pad) entries of the repeated
    /// texture: entry (i, k) is S(i, k) in lanes 0..3 and S(i, k + 1) in
    /// lanes 4..7 (lanes 3 and 7 are 0).
    pub(super) sums: Vec<[u32; 8]>,
    /// Exact sums over whole blocks: (bw + 1) × (bh + 1) entries.
    coarse: Vec<[u64; 3]>,
    coarse_width: u32,
}

impl SumTable {
    /// Builds the table of `tex`.
    #[must_use]
    pub fn new(tex: &Texture) -> Self {
        let (w, h) = (tex.width(), tex.height());
        let pad = [PAD.min(w), PAD.min(h)];
        let stride = (w + pad[0]) as usize + 1;
        let rows = (h + pad[1]) as usize;
        let mut sums = vec![[0u32; 8]; stride * rows];
        crate::huge_pages::advise(&mut sums);
        let words = tex.words();
        // S at row k, columns 0.., becoming S at row k + 1 as the row goes.
        let mut below = vec![[0u32; 4]; stride];
        for k in 0..rows {
            // The texture's row k mod h, then its first pad texels again.
            let src = &words[(k % h as usize) * w as usize..][..w as usize];
            let texels = src.iter().chain(&src[..pad[0] as usize]);
            let line = &mut sums[k * stride..][..stride];
            let mut run = [0u32; 4];
            for ((t, down), out) in texels.zip(&mut below[1..]).zip(&mut line[1..]) {
                let [r, g, b, _] = t.to_le_bytes();
                let mut up = [0u32; 4];
                for (c, v) in [r, g, b].into_iter().enumerate() {
                    run[c] = run[c].wrapping_add(u32::from(v));
                    up[c] = down[c].wrapping_add(run[c]);
                }
                let [d0, d1, d2, _] = *down;
                *out = [d0, d1, d2, 0, up[0], up[1], up[2], 0];
                *down = up;
            }
        }
        let (bw, bh) = (w / BLOCK, h / BLOCK);
        let cstride = bw as usize + 1;
        let mut coarse = vec![[0u64; 3]; cstride * (bh as usize + 1)];
        for bk in 0..bh as usize {
            let mut row = [0u64; 3];
            for bi in 0..bw as usize {
                let mut block = [0u64; 3];
                for k in bk * BLOCK as usize..(bk + 1) * BLOCK as usize {
                    for i in bi * BLOCK as usize..(bi + 1) * BLOCK as usize {
                        let t = tex.texel(i as u32, k as u32);
                        for c in 0..3 {
                            block[c] += u64::from(t[c]);
                        }
                    }
                }
                for c in 0..3 {
                    row[c] += block[c];
                    coarse[(bk + 1) * cstride + bi + 1][c] =
                        coarse[bk * cstride + bi + 1][c] + row[c];
                }
            }
        }
        Self {
            width: w,
            height: h,
            pad,
            sums,
            coarse,
            coarse_width: bw,
        }
    }

    /// Entries a row.
    #[inline]
    pub(super) fn stride(&self) -> u32 {
        self.width + self.pad[0] + 1
    }

    /// Rows of entries: S runs to row `rows` in the upper halves of the
    /// last.
    #[inline]
    pub(super) fn rows(&self) -> u32 {
        self.height + self.pad[1]
    }

    /// S(i, k) per channel.
    #[inline]
    fn at(&self, i: u32, k: u32) -> [u32; 3] {
        let (row, half) = if k < self.rows() { (k, 0) } else { (k - 1, 4) };
        let e = &self.sums[row as usize * self.stride() as usize + i as usize];
        [e[half], e[half + 1], e[half + 2]]
    }

    /// The exact sum of texels [x0, x1) × [y0, y1) (rows from the bottom)
    /// per channel. Needs x0 ≤ x1 ≤ width and y0 ≤ y1 ≤ height.
    ///
    /// # Panics
    /// If the box is outside the table.
    #[must_use]
    pub fn box_sum(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> [u64; 3] {
        assert!(
            x0 <= x1 && x1 <= self.width && y0 <= y1 && y1 <= self.height,
            "box outside the table"
        );
        let (a, b, c, d) = (
            self.at(x1, y1),
            self.at(x0, y1),
            self.at(x1, y0),
            self.at(x0, y0),
        );
        let modular = [0, 1, 2].map(|ch| {
            a[ch]
                .wrapping_sub(b[ch])
                .wrapping_sub(c[ch])
                .wrapping_add(d[ch])
        });
        let area = u64::from(x1 - x0) * u64::from(y1 - y0);
        if area * 255 < 1 << 32 {
            return modular.map(u64::from);
        }
        // The exact block-aligned interior, and half the most the rest can
        // add: an estimate within 2³¹ of the truth (the rest is a border
        // under 64 texels wide, at most 2·64·(w + h)·255 < 2³¹ for sides
        // up to 2¹⁶).
        let (bx0, by0) = (x0.div_ceil(BLOCK), y0.div_ceil(BLOCK));
        let (bx1, by1) = (x1 / BLOCK, y1 / BLOCK);
        let (inner, inner_area) = if bx0 < bx1 && by0 < by1 {
            let cs = self.coarse_width as usize + 1;
            let at = |i: u32, k: u32| self.coarse[k as usize * cs + i as usize];
            let (a, b, c, d) = (at(bx1, by1), at(bx0, by1), at(bx1, by0), at(bx0, by0));
            let area = u64::from((bx1 - bx0) * BLOCK) * u64::from((by1 - by0) * BLOCK);
            ([0, 1, 2].map(|ch| a[ch] - b[ch] - c[ch] + d[ch]), area)
        } else {
            ([0; 3], 0)
        };
        let rest = (area - inner_area) as f64;
        [0, 1, 2].map(|ch| {
            let estimate = inner[ch] as f64 + rest * 127.5;
            let low = f64::from(modular[ch]);
            let wraps = ((estimate - low) / 4_294_967_296.0).round().max(0.0) as u64;
            u64::from(modular[ch]) + (wraps << 32)
        })
    }

    /// ∫∫ of the texture over [x0, x1] × [y0, y1] ⊂ [0, W] × [0, H], real
    /// bounds, per channel: exact box sums weighted by the fractional
    /// coverage of the edge rows, columns and corners.
    fn integral(&self, tex: &Texture, x0: f64, x1: f64, y0: f64, y1: f64) -> [f64; 3] {
        let (w, h) = (self.width, self.height);
        let cell = |v: f64, n: u32| (v.floor().max(0.0) as u32).min(n - 1);
        let (i0, i1) = (cell(x0, w), cell(x1.max(x0), w));
        let (k0, k1) = (cell(y0, h), cell(y1.max(y0), h));
        // Coverage cut off at the start of the first and the end of the
        // last cell, along each axis.
        let (cut_x0, cut_x1) = (x0 - f64::from(i0), f64::from(i1 + 1) - x1);
        let (cut_y0, cut_y1) = (y0 - f64::from(k0), f64::from(k1 + 1) - y1);
        let full = self.box_sum(i0, k0, i1 + 1, k1 + 1);
        let col0 = self.box_sum(i0, k0, i0 + 1, k1 + 1);
        let col1 = self.box_sum(i1, k0, i1 + 1, k1 + 1);
        let row0 = self.box_sum(i0, k0, i1 + 1, k0 + 1);
        let row1 = self.box_sum(i0, k1, i1 + 1, k1 + 1);
        let t = |i, k| tex.texel(i, k).map(f64::from);
        let (c00, c10, c01, c11) = (t(i0, k0), t(i1, k0), t(i0, k1), t(i1, k1));
        [0, 1, 2].map(|c| {
            full[c] as f64
                - cut_x0 * col0[c] as f64
                - cut_x1 * col1[c] as f64
                - cut_y0 * row0[c] as f64
                - cut_y1 * row1[c] as f64
                + cut_x0 * cut_y0 * c00[c]
                + cut_x1 * cut_y0 * c10[c]
                + cut_x0 * cut_y1 * c01[c]
                + cut_x1 * cut_y1 * c11[c]
        })
    }

    /// The mean of the wrapped texture over [x0, x1] × [y0, y1] (texel
    /// coordinates, rows from the bottom, any real bounds with x0 < x1,
    /// y0 < y1), per channel.
    #[must_use]
    pub fn mean(&self, tex: &Texture, wrap: Wrap, x0: f64, x1: f64, y0: f64, y1: f64) -> [f64; 3] {
        let mut px = [(0.0, 0.0, 0.0); MAX_PIECES];
        let mut py = [(0.0, 0.0, 0.0); MAX_PIECES];
        let nx = pieces(x0, x1, self.width, wrap, &mut px);
        let ny = pieces(y0, y1, self.height, wrap, &mut py);
        let mut sum = [0.0f64; 3];
        for &(ax, bx, wx) in &px[..nx] {
            for &(ay, by, wy) in &py[..ny] {
                let part = self.integral(tex, ax, bx, ay, by);
                for c in 0..3 {
                    sum[c] += wx * wy * part[c];
                }
            }
        }
        let area = (x1 - x0) * (y1 - y0);
        sum.map(|s| s / area)
    }
}

/// Crow's summed-area-table filter over the footprint's bounding box.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sat;

/// How a box is served. A split carries nothing: it is cut again when
/// evaluated (rare, and it keeps the batch's array of ways small).
#[derive(Clone, Copy)]
pub(super) enum Way {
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
    pub(super) fn way_box(&self, wrap: Wrap, x0: f64, x1: f64, y0: f64, y1: f64) -> Way {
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
    pub(super) fn way_mean(&self, tex: &Texture, wrap: Wrap, way: &Way, b: [f64; 4]) -> [f64; 3] {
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

/// Rounds a mean in texel units.
#[inline]
fn round(m: [f32; 3]) -> [u8; 3] {
    m.map(|v| (v + 0.5).clamp(0.0, 255.0) as u8)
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

impl Kernel for Sat {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs {
            sat: true,
            ..Needs::default()
        }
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
        if std::arch::is_x86_feature_detected!("avx2") && table.sums.len() < 1 << 27 {
            let scalar = |fp: &Footprint| self.sample(tables, wrap, fp);
            // SAFETY: the CPU has AVX2 (checked just now), and the table
            // has under 2²⁷ entries.
            unsafe { super::sat8::sample_batch8(table, &tables.texture, wrap, fps, out, scalar) };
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
