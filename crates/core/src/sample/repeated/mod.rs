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

pub(crate) mod table;

use super::footprint::Footprint;
use super::params::Order;
use super::round::{Unrounded, round_byte32};
use super::tables::{Kernel, Needs, Tables};
use super::{Wrap, floor_index};
use table::{MAX_WIDTH, pad};

/// Boxes are at least this wide before the next level is taken.
const MIN_WIDTH: f32 = 4.0;

/// A level coordinate folded by the wrap mode into where the padded table
/// can centre a kernel: [0, n) for repeat, [0, n] for mirror (the kernel
/// is symmetric, so a mirrored position gives the same sum), and within
/// `q` texels of the texture for clamp (beyond that every texel is the
/// edge texel). Coordinates too large for `f32` to resolve a period
/// (past about 2²⁴ periods) still land inside the table, at some texel.
fn fold(u: f32, n: u32, wrap: Wrap, q: f32) -> f32 {
    let n = n as f32;
    let folded = match wrap {
        Wrap::Repeat => u - floor_index(u / n) as f32 * n,
        Wrap::Mirror => {
            let m = u - floor_index(u / (2.0 * n)) as f32 * (2.0 * n);
            if m > n { 2.0 * n - m } else { m }
        }
        Wrap::Clamp => return u.clamp(-q, n + q),
    };
    // NaN-free: `floor_index` maps NaN to 0, and `clamp` of NaN is NaN.
    if folded.is_nan() {
        0.0
    } else {
        folded.clamp(0.0, n)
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
        repeated(tables, wrap, fp).rounded(wrap, |v| round_byte32(v as f32))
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
