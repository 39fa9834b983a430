//! Elliptical weighted average (Greene & Heckbert, thesis §5.2) over the
//! mip pyramid.
//!
//! The footprint's derivatives define an ellipse (taken as its axes, as
//! PBRT does); a unit texel is added to both (the reconstruction filter),
//! eccentricity is capped at [`MAX_ANISOTROPY`] by lengthening the
//! shorter axis, and the level is chosen so that the minor axis spans
//! about one texel there — so a sample costs about `2·MAX_ANISOTROPY`
//! texels at most. Texels inside the ellipse are weighted by a Gaussian
//! `e^(−α r²) − e^(−α)` (α = 2) from a lookup table of [`WEIGHTS`]
//! entries indexed by r² (made of two factor tables, see [`Factors`]).
//! The walk takes eight columns of a row at a step, each lane summing on
//! its own, the lanes added pairwise at the end (`ewa8.rs` does the same
//! with AVX2 where the CPU has it, to the same bits). Batches are set up
//! eight footprints at a time in `ewa_batch8.rs`, again to the same bits.

use std::sync::OnceLock;

use super::Wrap;
use super::mip::MipPyramid;
use super::{
    Footprint, Kernel, Needs, Tables, Unrounded, clean, floor_index, round_byte, wrap_index,
};
use crate::texture::Texture;

/// Largest major/minor axis ratio filtered as is.
pub const MAX_ANISOTROPY: f32 = 16.0;

/// Entries of the Gaussian weight table.
pub const WEIGHTS: usize = 128;

/// Falloff of the Gaussian.
const ALPHA: f32 = 2.0;

/// The weight table in two factors, e^(−α r²) = e^(−α·8h/127) · e^(−α·l/127)
/// for entry i = 8h + l: entry i is `max(coarse[h] · fine[l] − floor, 0)`
/// in f32 (floor = e^(−α)), so that vector code can look weights up by
/// permuting registers instead of gathering, to the same bits.
pub(super) struct Factors {
    pub(super) coarse: [f32; WEIGHTS / 8],
    pub(super) fine: [f32; 8],
    pub(super) floor: f32,
}

const _: () = assert!(WEIGHTS == 128, "the vector lookup holds 16 coarse factors");

pub(super) fn factors() -> &'static Factors {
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

pub(super) fn weights() -> &'static [f32; WEIGHTS] {
    static TABLE: OnceLock<[f32; WEIGHTS]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let f = factors();
        std::array::from_fn(|i| (f.coarse[i / 8] * f.fine[i % 8] - f.floor).max(0.0))
    })
}

/// Columns of a box wrapped ahead of the walk (wider boxes wrap each
/// texel as it goes).
pub(super) const COLUMNS: usize = 128;

/// Texels a step of the walk: lanes of one row, summed lane by lane.
pub(super) const LANES: usize = 8;

/// One footprint's ellipse at its level: `a u² + b u v + c v² < 1` with
/// u = i − s, v = k − t, over texel columns and rows (inclusive).
pub(super) struct Walk {
    pub(super) a: f32,
    pub(super) b: f32,
    pub(super) c: f32,
    pub(super) s: f32,
    pub(super) t: f32,
    pub(super) cols: (i32, i32),
    pub(super) rows: (i32, i32),
}

impl Walk {
    /// The steps of [`LANES`] columns a row takes, or `None` if the box is
    /// empty.
    #[inline(always)]
    pub(super) fn steps(&self) -> Option<usize> {
        let span = i64::from(self.cols.1) - i64::from(self.cols.0) + 1;
        (span > 0 && self.rows.0 <= self.rows.1).then(|| (span as usize).div_ceil(LANES))
    }
}

/// Fills `wrapped` with a walk's columns, wrapped once (the last repeated
/// to fill its `steps`), if they are at most [`COLUMNS`]; whether they
/// were.
#[inline(always)]
pub(super) fn columns(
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

/// Σ w·texel and Σ w over the texels of the box inside the ellipse.
fn walk(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just now).
        return unsafe { super::ewa8::walk8(e, tex, wrap) };
    }
    walk_lanes(e, tex, wrap)
}

/// The walk, [`LANES`] columns of a row at a step, each lane with its own
/// sums, added up pairwise at the end (a fixed order, so every build
/// gives the same bits). Lanes past the box or outside the ellipse weigh
/// zero.
pub(super) fn walk_lanes(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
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

/// The EWA filter.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ewa;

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

impl Kernel for Ewa {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs {
            mips: true,
            ..Needs::default()
        }
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        ewa(tables, wrap, fp).rounded(wrap, round_byte)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        ewa(tables, wrap, fp).mean(wrap)
    }

    fn sample_batch(&self, tables: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just now).
            unsafe { super::ewa_batch8::sample_batch8(tables, wrap, fps, out) };
            return;
        }
        for (o, fp) in out.iter_mut().zip(fps) {
            *o = self.sample(tables, wrap, fp);
        }
    }
}

/// The weighted mean over the footprint's ellipse.
fn ewa<'a>(tables: &'a Tables, wrap: Wrap, fp: &Footprint) -> Unrounded<'a> {
    let base = &tables.texture;
    let Some(mips) = tables.mips.as_ref().filter(|_| fp.is_minified()) else {
        return Unrounded::Bilinear(base, fp.s, fp.t);
    };
    let (level, e) = setup(mips, base, fp);
    let tex = mips.level(base, level);
    mean(tex, &e, walk(&e, tex, wrap))
}

/// A minified footprint's level and its ellipse there.
pub(super) fn setup(mips: &MipPyramid, base: &Texture, fp: &Footprint) -> (usize, Walk) {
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
pub(super) fn level_of(minor: f32, levels: usize) -> usize {
    let octave = (minor.max(1.0).to_bits() >> 23) as usize - 127;
    octave.min(levels - 1)
}

/// The longest axis a footprint keeps at level `tex`: twice its size.
#[inline]
pub(super) fn limit_of(tex: &Texture) -> f32 {
    2.0 * tex.width().max(tex.height()) as f32
}

/// The colour from a walk's sums over `tex`, or bilinear at the ellipse's
/// centre when no texel weighed anything.
#[inline]
pub(super) fn mean<'a>(tex: &'a Texture, e: &Walk, (sum, total): ([f32; 3], f32)) -> Unrounded<'a> {
    if total <= 0.0 {
        return Unrounded::Bilinear(tex, e.s + 0.5, e.t + 0.5);
    }
    Unrounded::Mean(sum.map(|v| f64::from(v / total)))
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(table[0] > 0.86 && table[WEIGHTS - 1] < 1e-6);
    }

    /// Footprints far wider than the texture (which once cost a 10⁵-texel
    /// square walk at the coarsest level) average to the mean, at once.
    #[test]
    fn huge_footprints_give_the_mean() {
        let t = crate::texture::Texture::checker(16, 4);
        let tables = Tables::for_filter(t, crate::scene::Filter::Ewa);
        for d in [[1e6f32, 1e6], [1e6, 0.0], [3e5, 2e5]] {
            for dy in [[0.0f32, 0.0], d, [-d[1], d[0]]] {
                let fp = Footprint {
                    s: 3.0,
                    t: 4.0,
                    d_dx: d,
                    d_dy: dy,
                };
                assert_eq!(Ewa.sample(&tables, Wrap::Repeat, &fp), [128; 3], "{fp:?}");
            }
        }
    }
}
