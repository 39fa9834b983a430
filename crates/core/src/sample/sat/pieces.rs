//! Splitting an interval of texel coordinates into pieces inside the
//! texture, by wrap mode, so that table filters can integrate across seams.
//!
//! A piece `(lo, hi, weight)` with 0 ≤ lo < hi ≤ n stands for
//! `weight × ∫_lo^hi f`: the integral of the wrapped texture over [a, b]
//! is the sum over pieces. Repeat and mirror fold whole periods into one
//! piece with a count; clamp stretches the edge texel.

use super::super::Wrap;

/// At most this many pieces per interval.
pub(crate) const MAX_PIECES: usize = 5;

/// Collects pieces into a fixed array.
struct Collect<'a> {
    out: &'a mut [(f64, f64, f64); MAX_PIECES],
    k: usize,
    n: f64,
}

impl Collect<'_> {
    fn push(&mut self, lo: f64, hi: f64, w: f64) {
        if hi > lo && w > 0.0 && self.k < MAX_PIECES {
            self.out[self.k] = (lo, hi, w);
            self.k += 1;
        }
    }

    /// A sub-interval [lo, hi] of one mirror period [0, 2n), mapped into
    /// the texture: the part past n is reflected.
    fn fold_mirror(&mut self, lo: f64, hi: f64) {
        let n = self.n;
        if hi <= n {
            self.push(lo, hi, 1.0);
        } else if lo >= n {
            self.push(2.0 * n - hi, 2.0 * n - lo, 1.0);
        } else {
            self.push(lo, n, 1.0);
            self.push(2.0 * n - hi, n, 1.0);
        }
    }

    fn fold(&mut self, wrap: Wrap, lo: f64, hi: f64) {
        if wrap == Wrap::Mirror {
            self.fold_mirror(lo, hi);
        } else {
            self.push(lo, hi, 1.0);
        }
    }
}

/// The pieces of [a, b] (a < b) for a texture `n` texels long; returns the
/// count.
pub(crate) fn pieces(
    a: f64,
    b: f64,
    n: u32,
    wrap: Wrap,
    out: &mut [(f64, f64, f64); MAX_PIECES],
) -> usize {
    let n = f64::from(n);
    let mut c = Collect { out, k: 0, n };
    match wrap {
        Wrap::Clamp => {
            if a < 0.0 {
                c.push(0.0, 1.0_f64.min(n), b.min(0.0) - a);
            }
            c.push(a.max(0.0), b.min(n), 1.0);
            if b > n {
                c.push((n - 1.0).max(0.0), n, b - a.max(n));
            }
        }
        Wrap::Repeat | Wrap::Mirror => {
            let period = if wrap == Wrap::Repeat { n } else { 2.0 * n };
            let (q0, q1) = ((a / period).floor(), (b / period).floor());
            if q0 == q1 {
                c.fold(wrap, a - q0 * period, b - q0 * period);
            } else {
                c.fold(wrap, a - q0 * period, period);
                // Whole periods cover the texture once (repeat) or twice
                // (mirror) each.
                let full = q1 - q0 - 1.0;
                let per = if wrap == Wrap::Repeat { 1.0 } else { 2.0 };
                c.push(0.0, n, full * per);
                c.fold(wrap, 0.0, b - q1 * period);
            }
        }
    }
    c.k
}
