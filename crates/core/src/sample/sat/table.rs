//! The summed-area table itself: its exact u32 entries with the coarse
//! u64 blocks, built once, and exact box sums and area integrals.

use super::super::Wrap;
use super::pieces::{MAX_PIECES, pieces};
use crate::texture::Texture;

/// Block side of the coarse table.
const BLOCK: u32 = 64;

/// Texels of the repeated texture the table runs on past the right and top
/// edges (at most the texture's own width or height).
pub(crate) const PAD: u32 = 256;

/// A summed-area table of an RGB8 texture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SumTable {
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// Texels of the repeated texture past the right and the top edge.
    pub(crate) pad: [u32; 2],
    /// (width + pad + 1) × (height + pad) entries of the repeated
    /// texture: entry (i, k) is S(i, k) in lanes 0..3 and S(i, k + 1) in
    /// lanes 4..7 (lanes 3 and 7 are 0).
    pub(crate) sums: Vec<[u32; 8]>,
    /// Exact sums over whole blocks: (bw + 1) × (bh + 1) entries.
    coarse: Vec<[u64; 3]>,
    coarse_width: u32,
}

impl SumTable {
    /// Heap bytes [`SumTable::new`] takes for a `w × h` texture at its
    /// peak (the table, the coarse blocks and the row being summed).
    pub(crate) fn bytes_for(w: u32, h: u32) -> u64 {
        let stride = u64::from(w + PAD.min(w)) + 1;
        let rows = u64::from(h + PAD.min(h));
        let coarse = u64::from(w / BLOCK + 1) * u64::from(h / BLOCK + 1);
        32 * stride * rows + 16 * stride + 24 * coarse
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> u64 {
        (32 * self.sums.len() + 24 * self.coarse.len()) as u64
    }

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
    pub(crate) fn stride(&self) -> u32 {
        self.width + self.pad[0] + 1
    }

    /// Rows of entries: S runs to row `rows` in the upper halves of the
    /// last.
    #[inline]
    pub(crate) fn rows(&self) -> u32 {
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
