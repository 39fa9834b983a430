//! The EWA filter's definition: the Gaussian weight table, the ellipse
//! and its level from a footprint, and the walk over the ellipse's box
//! that sums weighted texels, lane by lane as the vector walk does.

use std::sync::OnceLock;

use super::super::footprint::{Footprint, clean};
use super::super::mip::pyramid::MipPyramid;
use super::super::round::Unrounded;
use super::super::{Wrap, floor_index, wrap_index};
use crate::texture::Texture;

/// Largest major/minor axis ratio filtered as is.
pub(crate) const MAX_ANISOTROPY: f32 = 16.0;

/// Entries of the Gaussian weight table.
pub(crate) const WEIGHTS: usize = 128;

/// Falloff of the Gaussian.
const ALPHA: f32 = 2.0;

/// The weight table in two factors, e^(−α r²) = e^(−α·8h/127) · e^(−α·l/127)
/// for entry i = 8h + l: entry i is `max(coarse[h] · fine[l] − floor, 0)`
/// in f32 (floor = e^(−α)), but the last, which is 0, so that vector code
/// can look weights up by permuting registers instead of gathering, to
/// the same bits.
pub(crate) struct Factors {
    pub(crate) coarse: [f32; WEIGHTS / 8],
    pub(crate) fine: [f32; 8],
    pub(crate) floor: f32,
}

const _: () = assert!(WEIGHTS == 128, "the vector lookup holds 16 coarse factors");

pub(crate) fn factors() -> &'static Factors {
    static FACTORS: OnceLock<Factors> = OnceLock::new();
    FACTORS.get_or_init(|| {
        let e = |i: usize| (-ALPHA * (i as f32 / (WEIGHTS - 1) as f32)).exp();
        Factors {
            coarse: std::array::from_fn(|h| e(8 * h)),
            fine: std::array::from_fn(e),
            floor: (-ALPHA).exp(),
        }
    })
}

pub(crate) fn weights() -> &'static [f32; WEIGHTS] {
    static TABLE: OnceLock<[f32; WEIGHTS]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let f = factors();
        // The last entry, r² = 1, is the Gaussian's floor: 0 exactly,
        // whatever the factors round to (the vector walk counts on it).
        std::array::from_fn(|i| {
            if i == WEIGHTS - 1 {
                0.0
            } else {
                (f.coarse[i / 8] * f.fine[i % 8] - f.floor).max(0.0)
            }
        })
    })
}

/// Columns of a box wrapped ahead of the walk (wider boxes wrap each
/// texel as it goes).
pub(crate) const COLUMNS: usize = 128;

/// Texels a step of the walk: lanes of one row, summed lane by lane.
pub(crate) const LANES: usize = 8;

/// One footprint's ellipse at its level: `a u² + b u v + c v² < 1` with
/// u = i − s, v = k − t, over texel columns and rows (inclusive).
#[derive(Clone, Debug)]
pub(crate) struct Walk {
    pub(crate) a: f32,
    pub(crate) b: f32,
    pub(crate) c: f32,
    pub(crate) s: f32,
    pub(crate) t: f32,
    pub(crate) cols: (i32, i32),
    pub(crate) rows: (i32, i32),
}

impl Walk {
    /// The steps of [`LANES`] columns a row takes, or `None` if the box is
    /// empty.
    #[inline(always)]
    pub(crate) fn steps(&self) -> Option<usize> {
        let span = i64::from(self.cols.1) - i64::from(self.cols.0) + 1;
        (span > 0 && self.rows.0 <= self.rows.1).then(|| (span as usize).div_ceil(LANES))
    }
}

impl Walk {
    /// The same walk moved by whole periods of the wrap (`Repeat` tiles
    /// every side, `Mirror` every two) so that its centre lies within a
    /// period of the texture's origin: the same texels at the same
    /// u = i − s and v = k − t, so the same sums bit for bit, but rows and
    /// columns that mostly need no wrapping (a tiled texture's far copies
    /// otherwise wrap every row by a division).
    #[must_use]
    #[inline]
    pub(crate) fn near_origin(&self, width: u32, height: u32, wrap: Wrap) -> Walk {
        let periods = match wrap {
            Wrap::Repeat => 1,
            Wrap::Mirror => 2,
            Wrap::Clamp => return self.clone(),
        };
        let (ds, dt) = (
            period_shift(self.s, periods * width),
            period_shift(self.t, periods * height),
        );
        let moved = |(lo, hi): (i32, i32), d: i32| Some((lo.checked_sub(d)?, hi.checked_sub(d)?));
        let (Some(cols), Some(rows)) = (moved(self.cols, ds), moved(self.rows, dt)) else {
            return self.clone();
        };
        Walk {
            s: self.s - ds as f32,
            t: self.t - dt as f32,
            cols,
            rows,
            ..*self
        }
    }
}

/// A multiple d of the period `p` that leaves x − d in [−p, 2p) and exact
/// in f32; 0 for |x| ≥ 2²⁴ (or NaN) or d past it. Exact because x is a
/// multiple of its ulp (at most 1) and so is the integer d, and
/// |x − d| ≤ |x| whenever d ≠ 0: the quotient's truncation is within one
/// of x/p's, toward or past zero only when |x| ≥ p.
#[inline]
fn period_shift(x: f32, p: u32) -> i32 {
    const LIMIT: f32 = (1u32 << 24) as f32;
    if x.abs() >= LIMIT || x.is_nan() || p == 0 {
        return 0;
    }
    let d = (x / p as f32) as i32 as f32 * p as f32;
    if d.abs() < LIMIT { d as i32 } else { 0 }
}

/// Fills `wrapped` with a walk's columns, wrapped once (the last repeated
/// to fill its `steps`), if they are at most [`COLUMNS`]; whether they
/// were.
#[inline(always)]
pub(crate) fn columns(
    e: &Walk,
    steps: usize,
    width: u32,
    wrap: Wrap,
    wrapped: &mut [u32; COLUMNS + LANES],
) -> bool {
    let (i0, i1) = e.cols;
    let listed = i64::from(i1) - i64::from(i0) < COLUMNS as i64;
    if listed {
        for (n, col) in wrapped[..steps * LANES].iter_mut().enumerate() {
            *col = wrap_index((i0 + n as i32).min(i1), width, wrap);
        }
    }
    listed
}

/// The walk, [`LANES`] columns of a row at a step, each lane with its own
/// sums, added up pairwise at the end (a fixed order, so every build
/// gives the same bits). Lanes past the box or outside the ellipse weigh
/// zero. The walk is first moved [`near_origin`](Walk::near_origin).
pub(crate) fn walk_lanes(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    sum_lanes(&e.near_origin(tex.width(), tex.height(), wrap), tex, wrap)
}

/// [`walk_lanes`] where the walk is: the definition of the sums.
pub(crate) fn sum_lanes(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    let table = weights();
    let (width, words) = (tex.width(), tex.words());
    let Some(steps) = e.steps() else {
        return ([0.0; 3], 0.0);
    };
    let mut wrapped = [0u32; COLUMNS + LANES];
    let listed = columns(e, steps, width, wrap, &mut wrapped);
    let ((i0, i1), (k0, k1)) = (e.cols, e.rows);
    let mut acc = [[0f32; LANES]; 4];
    for k in k0..=k1 {
        let v = k as f32 - e.t;
        let row =
            &words[wrap_index(k, tex.height(), wrap) as usize * width as usize..][..width as usize];
        let cvv = e.c * v * v;
        for step in 0..steps {
            let first = i0 + (step * LANES) as i32;
            for l in 0..LANES {
                let i = first + l as i32;
                let u = i as f32 - e.s;
                let r2 = e.a * u * u + e.b * u * v + cvv;
                let w = table[((r2 * (WEIGHTS - 1) as f32) as usize).min(WEIGHTS - 1)];
                let w = if r2 < 1.0 && i <= i1 { w } else { 0.0 };
                let col = if listed {
                    wrapped[step * LANES + l]
                } else {
                    wrap_index(i.min(i1), width, wrap)
                };
                let texel = row[col as usize];
                acc[0][l] += w * (texel & 0xff) as f32;
                acc[1][l] += w * (texel >> 8 & 0xff) as f32;
                acc[2][l] += w * (texel >> 16 & 0xff) as f32;
                acc[3][l] += w;
            }
        }
    }
    // Pairwise, as a vector adds its lanes: ((0 + 1) + (2 + 3)) + ((4 + 5)
    // + (6 + 7)).
    let total =
        |a: &[f32; LANES]| ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
    (
        [total(&acc[0]), total(&acc[1]), total(&acc[2])],
        total(&acc[3]),
    )
}

/// The ellipse of derivatives `dx`, `dy` (texels at some level) after the
/// reconstruction texel is added: coefficients (A, B, C) of
/// `A u² + B u v + C v² < 1`.
pub(crate) fn ellipse(dx: [f32; 2], dy: [f32; 2]) -> (f32, f32, f32) {
    let a = dx[1] * dx[1] + dy[1] * dy[1] + 1.0;
    let b = -2.0 * (dx[0] * dx[1] + dy[0] * dy[1]);
    let c = dx[0] * dx[0] + dy[0] * dy[0] + 1.0;
    let inv_f = 1.0 / (a * c - 0.25 * b * b);
    (a * inv_f, b * inv_f, c * inv_f)
}

/// A minified footprint's level and its ellipse there.
pub(crate) fn setup(mips: &MipPyramid, base: &Texture, fp: &Footprint) -> (usize, Walk) {
    let (mut dx, mut dy) = (clean(fp.d_dx), clean(fp.d_dy));
    // The derivatives as the ellipse's axes, longer first (PBRT's
    // convention); cap the eccentricity by lengthening the shorter.
    let len = |d: [f32; 2]| (d[0] * d[0] + d[1] * d[1]).sqrt();
    if len(dx) < len(dy) {
        std::mem::swap(&mut dx, &mut dy);
    }
    let (major, mut minor) = (len(dx), len(dy));
    if minor * MAX_ANISOTROPY < major {
        let want = major / MAX_ANISOTROPY;
        dy = if minor > 0.0 {
            dy.map(|v| v * want / minor)
        } else {
            [-dx[1] / MAX_ANISOTROPY, dx[0] / MAX_ANISOTROPY]
        };
        minor = want;
    }
    let level = level_of(minor, mips.len());
    let (tex, [sx, sy]) = mips.scaled_level(base, level);
    let (mut dx, mut dy) = ([dx[0] * sx, dx[1] * sy], [dy[0] * sx, dy[1] * sy]);
    // Past the coarsest level a footprint covers the texture more than
    // twice over: shrink it to that, keeping its shape, so the cost stays
    // bounded (a 1×1 level averages everything anyway).
    let limit = limit_of(tex);
    let long2 = (dx[0] * dx[0] + dx[1] * dx[1]).max(dy[0] * dy[0] + dy[1] * dy[1]);
    if long2 > limit * limit {
        let k = limit / long2.sqrt();
        dx = dx.map(|v| v * k);
        dy = dy.map(|v| v * k);
    }
    let (s, t) = (fp.s * sx - 0.5, fp.t * sy - 0.5);
    let (a, b, c) = ellipse(dx, dy);
    let det = 4.0 * a * c - b * b;
    let (du, dv) = (2.0 * (c / det).sqrt(), 2.0 * (a / det).sqrt());
    let (i0, i1) = (floor_index(s - du) + 1, floor_index(s + du));
    let (k0, k1) = (floor_index(t - dv) + 1, floor_index(t + dv));
    let e = Walk {
        a,
        b,
        c,
        s,
        t,
        cols: (i0, i1),
        rows: (k0, k1),
    };
    (level, e)
}

/// The level whose texels the minor axis spans once or twice: floor(log2)
/// of its length from the float's exponent, without a libm call (the max
/// makes it ≥ 1; `clean` keeps it finite), at most the coarsest of
/// `levels`.
#[inline]
pub(crate) fn level_of(minor: f32, levels: usize) -> usize {
    let octave = (minor.max(1.0).to_bits() >> 23) as usize - 127;
    octave.min(levels - 1)
}

/// The longest axis a footprint keeps at level `tex`: twice its size.
#[inline]
pub(crate) fn limit_of(tex: &Texture) -> f32 {
    2.0 * tex.width().max(tex.height()) as f32
}

/// The colour from a walk's sums over `tex`, or bilinear at the ellipse's
/// centre when no texel weighed anything.
#[inline]
pub(crate) fn mean<'a>(tex: &'a Texture, e: &Walk, (sum, total): ([f32; 3], f32)) -> Unrounded<'a> {
    if total <= 0.0 {
        return Unrounded::Bilinear(tex, e.s + 0.5, e.t + 0.5);
    }
    Unrounded::Mean(sum.map(|v| f64::from(v / total)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::testing::{random_texture, unit_f32, xorshift};

    /// A walk moved near the origin sums the same texels to the same bits
    /// as where it was, for centres up to 2²⁴ away in every wrap (tiny
    /// negative ones included, which an upward move would make inexact);
    /// and it is moved: its centre ends within a period of the texture.
    #[test]
    fn walks_moved_near_the_origin_keep_their_sums() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let tex = random_texture(23, 17, &mut x);
        let mut moved = 0;
        for round in 0..4000 {
            let wrap = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror][round % 3];
            let far = 2f32.powf(24.0 * unit_f32(&mut x)) - 1.0;
            let sign = |x: &mut u64| if xorshift(x) & 1 == 0 { 1.0 } else { -1.0 };
            let (s, t) = (sign(&mut x) * far, sign(&mut x) * far * unit_f32(&mut x));
            let (a, b, c) = ellipse(
                [4.0 * unit_f32(&mut x), 3.0 * unit_f32(&mut x)],
                [-2.0 * unit_f32(&mut x), unit_f32(&mut x)],
            );
            let det = 4.0 * a * c - b * b;
            let (du, dv) = (2.0 * (c / det).sqrt(), 2.0 * (a / det).sqrt());
            let walk = Walk {
                a,
                b,
                c,
                s,
                t,
                cols: (floor_index(s - du) + 1, floor_index(s + du)),
                rows: (floor_index(t - dv) + 1, floor_index(t + dv)),
            };
            let near = walk.near_origin(tex.width(), tex.height(), wrap);
            let bits = |(s, t): ([f32; 3], f32)| (s.map(f32::to_bits), t.to_bits());
            assert_eq!(
                bits(sum_lanes(&near, &tex, wrap)),
                bits(sum_lanes(&walk, &tex, wrap)),
                "{wrap:?} {walk:?} {near:?}"
            );
            // Moved exactly: by the columns' and rows' own whole periods
            // (what makes every u and v, so every weight, the same).
            let period = if wrap == Wrap::Mirror { 2.0 } else { 1.0 };
            let by = |from: f32, to: f32, lo: i32, moved_lo: i32, side: f64| {
                let d = f64::from(from) - f64::from(to);
                d == f64::from(lo) - f64::from(moved_lo) && d % (period * side) == 0.0
            };
            assert!(
                by(walk.s, near.s, walk.cols.0, near.cols.0, 23.0)
                    && by(walk.t, near.t, walk.rows.0, near.rows.0, 17.0)
                    && walk.cols.1 - walk.cols.0 == near.cols.1 - near.cols.0
                    && walk.rows.1 - walk.rows.0 == near.rows.1 - near.rows.0,
                "{wrap:?} {walk:?} {near:?}"
            );
            if wrap != Wrap::Clamp
                && f64::from(near.s.abs()) < 2.0 * period * 23.0
                && f64::from(near.t.abs()) < 2.0 * period * 17.0
            {
                moved += 1;
            }
            if wrap == Wrap::Clamp {
                assert_eq!((near.s, near.cols), (walk.s, walk.cols));
            }
        }
        assert!(moved > 2600, "{moved} of 2667 walks moved near the origin");
    }

    /// The factored table is the Gaussian to f32 precision: within 2⁻²²
    /// of `e^(−α r²) − e^(−α)` computed in f64, never negative, falling.
    #[test]
    fn weight_table_is_the_gaussian() {
        let table = weights();
        for (i, &w) in table.iter().enumerate() {
            let r2 = i as f64 / (WEIGHTS - 1) as f64;
            let exact = (-f64::from(ALPHA) * r2).exp() - (-f64::from(ALPHA)).exp();
            assert!(
                (f64::from(w) - exact).abs() < 2f64.powi(-22),
                "{i}: {w} {exact}"
            );
            assert!(w >= 0.0 && (i == 0 || w <= table[i - 1]), "{i}: {w}");
        }
        assert!(table[0] > 0.86);
        // The vector walk relies on this: the product of factors is over
        // the floor at every entry but the last (so its clamp is idle).
        let f = factors();
        for i in 0..WEIGHTS - 1 {
            assert!(f.coarse[i / 8] * f.fine[i % 8] - f.floor > 0.0, "{i}");
        }
    }
}
