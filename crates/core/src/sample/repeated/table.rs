//! Heckbert's n-fold integrated tables, one level of the pyramid at a
//! time, padded for one wrap mode (see the module above).

use super::super::mip::pyramid::MipPyramid;
use super::super::params::Order;
use super::super::{Wrap, wrap_index};
use crate::texture::Texture;

/// Widest box at a level, in texels.
pub const MAX_WIDTH: u32 = 8;

/// Padding in texels on each side of a level for order `n`: room for the
/// kernel's support from any position the sampler starts at.
#[must_use]
pub const fn pad(n: u32) -> u32 {
    n * (MAX_WIDTH + 1) + 2
}

/// (−1)ⁿ⁻ʲ C(n, j) for j = 0..=n, the n-th forward difference (zero past
/// n).
fn difference(n: u32) -> [i32; 5] {
    let mut c = [0i32; 5];
    let mut binom = 1i32;
    for j in 0..=n as i32 {
        c[j as usize] = if (n as i32 - j) % 2 == 0 {
            binom
        } else {
            -binom
        };
        binom = binom * (n as i32 - j) / (j + 1);
    }
    c
}

/// One level's padded, n-fold integrated table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Level {
    pub(crate) width: u32,
    pub(crate) height: u32,
    stride: usize,
    sums: Vec<[u32; 4]>,
}

impl Level {
    fn new(tex: &Texture, n: u32, wrap: Wrap) -> Self {
        let p = pad(n);
        let (lx, ly) = (
            (tex.width() + 2 * p) as usize,
            (tex.height() + 2 * p) as usize,
        );
        let stride = lx + 1;
        let mut sums = vec![[0u32; 4]; stride * (ly + 1)];
        crate::huge_pages::advise(&mut sums);
        for k in 0..ly {
            let tk = wrap_index(k as i32 - p as i32, tex.height(), wrap);
            for i in 0..lx {
                let ti = wrap_index(i as i32 - p as i32, tex.width(), wrap);
                let [r, g, b] = tex.texel(ti, tk);
                sums[k * stride + i] = [u32::from(r), u32::from(g), u32::from(b), 0];
            }
        }
        for _ in 0..n {
            for row in sums.chunks_exact_mut(stride) {
                let mut acc = [0u32; 4];
                for e in row {
                    let v = *e;
                    *e = acc;
                    for l in 0..4 {
                        acc[l] = acc[l].wrapping_add(v[l]);
                    }
                }
            }
            let mut acc = vec![[0u32; 4]; stride];
            for row in sums.chunks_exact_mut(stride) {
                for (e, a) in row.iter_mut().zip(&mut acc) {
                    let v = *e;
                    *e = *a;
                    for l in 0..4 {
                        a[l] = a[l].wrapping_add(v[l]);
                    }
                }
            }
        }
        Self {
            width: tex.width(),
            height: tex.height(),
            stride,
            sums,
        }
    }
}

/// The n-fold integrated tables of every mip level, for one wrap mode.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RepeatedTable {
    pub(crate) order: u32,
    /// c_l · c_j of the n-th difference along both axes, as wrapping u32.
    coef: [[u32; 5]; 5],
    pub(crate) wrap: Wrap,
    pub(crate) levels: Vec<Level>,
}

impl RepeatedTable {
    /// Heap bytes [`RepeatedTable::new`] of order `n` (2–4) takes for a
    /// `w × h` base: one padded table a level, and one row of running sums.
    pub(crate) fn bytes_for(w: u32, h: u32, n: u32) -> u64 {
        let p = u64::from(pad(n));
        let level =
            |(a, b): (u32, u32)| 16 * (u64::from(a) + 2 * p + 1) * (u64::from(b) + 2 * p + 1);
        let stride = 16 * (u64::from(w) + 2 * p + 1);
        std::iter::once((w, h))
            .chain(super::super::mip::pyramid::level_sides(w, h))
            .map(level)
            .sum::<u64>()
            + stride
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> u64 {
        self.levels.iter().map(|l| 16 * l.sums.len() as u64).sum()
    }

    /// Tables of order `order` for `base` and its pyramid (order 1, which
    /// the summed-area table serves, builds order 2).
    #[must_use]
    pub fn new(base: &Texture, mips: &MipPyramid, order: Order, wrap: Wrap) -> Self {
        let n = u32::from(order.get().max(2));
        let levels = (0..mips.len())
            .map(|l| Level::new(mips.level(base, l), n, wrap))
            .collect();
        let c = difference(n);
        Self {
            order: n,
            coef: c.map(|cl| c.map(|cj| (cl * cj) as u32)),
            wrap,
            levels,
        }
    }

    /// The order n.
    #[must_use]
    pub fn order(&self) -> u32 {
        self.order
    }

    /// The wrap mode the padding was filled with.
    #[must_use]
    pub fn wrap(&self) -> Wrap {
        self.wrap
    }

    /// Σ f(i + a, k + b) · Bx(a) · By(b) over level `level`'s wrapped
    /// texels, Bx and By the n-fold convolutions of boxes `wx` and `wy`
    /// texels wide (1 to [`MAX_WIDTH`]), starting at texel (i, k), which
    /// must lie within the padding: −pad + 1 ≤ i ≤ width + pad − n·(w + 1).
    /// Exact (see the module doc).
    ///
    /// # Panics
    /// If a width or the start is out of range.
    #[must_use]
    pub fn kernel_sum(&self, level: usize, i: i64, k: i64, wx: u32, wy: u32) -> [u32; 3] {
        assert!((1..=MAX_WIDTH).contains(&wx) && (1..=MAX_WIDTH).contains(&wy));
        let lv = &self.levels[level];
        let p = i64::from(pad(self.order));
        let (x, y) = (i + p, k + p);
        assert!(x >= 0 && y >= 0, "kernel start outside the padding");
        let s = self.sum_at(lv, x as usize, y as usize, wx as usize, wy as usize);
        [s[0], s[1], s[2]]
    }

    /// The kernel sum from padded table position (x, y).
    #[inline]
    pub(crate) fn sum_at(&self, lv: &Level, x: usize, y: usize, wx: usize, wy: usize) -> [u32; 4] {
        let n = self.order as usize;
        let mut acc = [0u32; 4];
        for (l, coefs) in self.coef.iter().enumerate().take(n + 1) {
            let row = &lv.sums[(y + l * wy) * lv.stride..][..lv.stride];
            for (j, &coef) in coefs.iter().enumerate().take(n + 1) {
                let e = row[x + j * wx];
                for q in 0..4 {
                    acc[q] = acc[q].wrapping_add(e[q].wrapping_mul(coef));
                }
            }
        }
        acc
    }
}
