//! The level of detail of a footprint, in 256ths of a level: round(256 ·
//! log2 w), w the derivatives' root-mean-square length in base texels
//! (Ewins et al. 1998 compare such rules), from w²'s bits and a short
//! series — operations that `avx2.rs` repeats lane by lane, so that both
//! paths pick the same levels and weights (libm's log2 has no vector twin,
//! and cost a call a pixel).

use super::super::footprint::{Footprint, MAX_FOOTPRINT};

/// 2/ln 2, the first coefficient of log2 m = (2/ln 2)·atanh z, z = (m −
/// 1)/(m + 1), as z + z³/3 + z⁵/5 + z⁷/7.
pub(super) const C1: f32 = 2.885_39;
pub(super) const C3: f32 = 0.961_796_7;
pub(super) const C5: f32 = 0.577_078_04;
pub(super) const C7: f32 = 0.412_198_57;

/// The bits of √½: a float's bits minus these, shifted down by 23, are the
/// exponent k that leaves the mantissa x/2ᵏ in [√½, √2).
pub(super) const SQRT_HALF_BITS: i32 = 0x3f35_04f3;

/// The mean of the derivatives' squared lengths, each non-finite one as 0
/// and clamped to [`MAX_FOOTPRINT`]². Against the longer one alone it
/// keeps an isotropic footprint's level and takes a long, thin one's up
/// to half a level finer (the box no longer blurs its short side as much
/// as its long one): trilinear's error fell on all 19 quality scenes, by
/// 0.06–2.6 dB, where a uniform −¼ level lost 2 dB on the reflection map.
#[inline]
pub(super) fn width2(fp: &Footprint) -> f32 {
    let len2 = |d: [f32; 2]| {
        let l2 = d[0] * d[0] + d[1] * d[1];
        if l2.is_finite() {
            l2.min(MAX_FOOTPRINT * MAX_FOOTPRINT)
        } else {
            0.0
        }
    };
    (len2(fp.d_dx) + len2(fp.d_dy)) * 0.5
}

/// round(128 · log2 x) (that is, 256 · log2 √x) for a finite x > 0, at
/// least 0 (so 0 for x ≤ 1: a minified footprint's mean may be under 1).
/// With |z| ≤ 0.172 the series' first dropped term is under 5·10⁻⁸ of a
/// level, far below the 1/512 the rounding allows.
#[inline]
pub(super) fn lod256(x: f32) -> i32 {
    let bits = x.to_bits().cast_signed();
    let k = (bits - SQRT_HALF_BITS) >> 23;
    let m = f32::from_bits((bits - (k << 23)).cast_unsigned());
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let log2m = z * (C1 + z2 * (C3 + z2 * (C5 + z2 * C7)));
    // Non-negative after the max, so truncation floors and + ½ rounds.
    ((128.0 * (k as f32 + log2m)).max(0.0) + 0.5) as i32
}

#[cfg(test)]
mod tests {
    use super::lod256;

    /// Against f64's log2 over widths from 1 to 10⁶ texels: every code is
    /// the rounded exact value, but where the exact value is within 10⁻³
    /// of a rounding boundary (f32's own error there).
    #[test]
    fn lod_codes_round_the_exact_level() {
        let mut x = 1.0f32;
        let mut checked = 0;
        while x < 1.0e12 {
            let exact = 128.0 * f64::from(x).log2();
            let code = lod256(x);
            if (exact.fract() - 0.5).abs() > 1e-3 {
                assert_eq!(f64::from(code), exact.round(), "w² = {x}");
                checked += 1;
            } else {
                assert!((f64::from(code) - exact).abs() < 0.51, "w² = {x}");
            }
            x = f32::from_bits(x.to_bits() + 997);
        }
        assert!(checked > 100_000, "{checked}");
        assert_eq!(lod256(1.0), 0);
        assert_eq!(lod256(4.0), 256);
        assert_eq!(lod256(1.0e12), (128.0 * 1.0e12f64.log2()).round() as i32);
    }
}
