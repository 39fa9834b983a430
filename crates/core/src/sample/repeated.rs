//! Heckbert's repeated integration (thesis §5.2, fig. 5.3): `ri2`–`ri4`,
//! B-spline filters of order n from n-fold integrated tables (`ri1` is
//! the summed-area table, [`super::Sat`]).
//!
//! Kernel: per axis the n-fold discrete convolution of a box `w` texels
//! wide (support n(w − 1) + 1 texels, weights summing to wⁿ), on the mip
//! level where w is 4–8 texels (or on the base, for smaller footprints),
//! with w = (footprint box side)/√n so that every order has the box
//! filter's variance. Widths are whole texels at the level and the kernel
//! starts at a whole texel: the four results around the exact position
//! are blended bilinearly.
//!
//! Tables: Pₓⁿ P_yⁿ f, where P is the exclusive prefix sum, over the level
//! padded by [`pad`] texels of wrapped texels on every side; then the
//! n-th forward difference with step w along each axis is the kernel sum.
//! Bit budget: a kernel sum is at most 255 · w²ⁿ ≤ 255 · 8⁸ < 2³², so u32
//! entries with wrapping arithmetic give every kernel sum exactly (the
//! entries themselves overflow; the differences do not care). One table
//! per wrap mode in use; memory is 16 bytes per padded entry over all
//! levels (about 28 MB for a 1024² texture at order 4).

use super::Wrap;
use super::mip::MipPyramid;
use super::{Footprint, Kernel, Needs, Order, Tables, Unrounded, floor_index, wrap_index};
use crate::texture::Texture;

/// Widest box at a level, in texels.
pub const MAX_WIDTH: u32 = 8;

/// Boxes are at least this wide before the next level is taken.
const MIN_WIDTH: f32 = 4.0;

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
struct Level {
    width: u32,
    height: u32,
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
    order: u32,
    /// c_l · c_j of the n-th difference along both axes, as wrapping u32.
    coef: [[u32; 5]; 5],
    wrap: Wrap,
    levels: Vec<Level>,
}

impl RepeatedTable {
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
    fn sum_at(&self, lv: &Level, x: usize, y: usize, wx: usize, wy: usize) -> [u32; 4] {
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

/// A level coordinate folded by the wrap mode into where the padded table
/// can centre a kernel: [0, n) for repeat, [0, n] for mirror (the kernel
/// is symmetric, so a mirrored position gives the same sum), and within
/// `q` texels of the texture for clamp (beyond that every texel is the
/// edge texel).
fn fold(u: f32, n: u32, wrap: Wrap, q: f32) -> f32 {
    let n = n as f32;
    match wrap {
        Wrap::Repeat => u - floor_index(u / n) as f32 * n,
        Wrap::Mirror => {
            let m = u - floor_index(u / (2.0 * n)) as f32 * (2.0 * n);
            if m > n { 2.0 * n - m } else { m }
        }
        Wrap::Clamp => u.clamp(-q, n + q),
    }
}

/// Heckbert's repeated-integration filter of order 2–4 (order 1 is
/// [`super::Sat`]), read from the table of its order.
#[derive(Clone, Copy, Debug)]
pub struct Repeated {
    pub(crate) order: Order,
}

impl Repeated {
    /// The filter of order `order`.
    #[must_use]
    pub const fn new(order: Order) -> Self {
        Self { order }
    }
}

impl Kernel for Repeated {
    const NEEDS_DERIVATIVES: bool = true;

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        repeated(tables, wrap, fp).rounded(wrap, |v| (v as f32 + 0.5).clamp(0.0, 255.0) as u8)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        repeated(tables, wrap, fp).mean(wrap)
    }

    fn needs(&self) -> Needs {
        Needs {
            mips: true,
            repeated: Some(self.order),
            ..Needs::default()
        }
    }
}

/// The kernel-weighted mean around the footprint.
fn repeated<'a>(tables: &'a Tables, wrap: Wrap, fp: &Footprint) -> Unrounded<'a> {
    let base = &tables.texture;
    let (Some(table), Some(mips), true) = (
        tables.repeated.iter().find(|t| t.wrap == wrap),
        tables.mips.as_ref(),
        fp.is_minified(),
    ) else {
        return Unrounded::Bilinear(base, fp.s, fp.t);
    };
    let n = table.order;
    let root = (n as f32).sqrt();
    let [wx, wy] = fp.half_box().map(|h| 2.0 * h.max(0.5) / root);
    let lod = (wx.max(wy) / MIN_WIDTH).log2().floor().max(0.0);
    let l = (lod as usize).min(table.levels.len() - 1);
    let (_, [sx, sy]) = mips.scaled_level(base, l);
    let lv = &table.levels[l];
    let width = |w: f32| (w.round() as u32).clamp(1, MAX_WIDTH);
    let (wxl, wyl) = (width(wx * sx), width(wy * sy));
    let p = pad(n) as f32;
    let q = (n * MAX_WIDTH / 2) as f32;
    // Kernel start (texel index in the padded table), fractional.
    let start =
        |u: f32, size: u32, w: u32| p + fold(u, size, wrap, q) - 0.5 - (n * (w - 1)) as f32 / 2.0;
    let (x, y) = (
        start(fp.s * sx, lv.width, wxl),
        start(fp.t * sy, lv.height, wyl),
    );
    let (x0, y0) = (floor_index(x) as f32, floor_index(y) as f32);
    let (a, b) = (x - x0, y - y0);
    let (xi, yi) = (x0 as usize, y0 as usize);
    let (wxu, wyu) = (wxl as usize, wyl as usize);
    let sum = |dx: usize, dy: usize| table.sum_at(lv, xi + dx, yi + dy, wxu, wyu);
    let (s00, s10, s01, s11) = (sum(0, 0), sum(1, 0), sum(0, 1), sum(1, 1));
    let norm = ((wxl.pow(n) as f32) * (wyl.pow(n) as f32)).recip();
    Unrounded::Mean([0, 1, 2].map(|c| {
        let lo = s00[c] as f32 * (1.0 - a) + s10[c] as f32 * a;
        let hi = s01[c] as f32 * (1.0 - a) + s11[c] as f32 * a;
        f64::from((lo * (1.0 - b) + hi * b) * norm)
    }))
}
