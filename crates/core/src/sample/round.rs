//! Rounding to a byte, in one place: [`round_byte`] for f64 means,
//! [`round_byte32`] for f32 ones (the vector paths round the same way lane
//! by lane), [`Unrounded`], a mean or a bilinear fallback before its
//! rounding, and [`div_even`], an integer mean's ties to even
//! ([`div256_even`] for the 8-bit fixed-point steps).

use super::Wrap;
use super::bilinear::{bilinear, bilinear_mean};
use crate::texture::Texture;

/// A filter's result before its final rounding: the mean it computed, or
/// a position where it reconstructs bilinearly instead (magnified
/// footprints, missing tables, empty kernels).
pub(crate) enum Unrounded<'a> {
    Mean([f64; 3]),
    Bilinear(&'a Texture, f32, f32),
}

impl Unrounded<'_> {
    /// The value unrounded, as [`Kernel::mean`] returns it.
    pub(crate) fn mean(self, wrap: Wrap) -> [f32; 3] {
        match self {
            Self::Mean(m) => m.map(|v| v as f32),
            Self::Bilinear(tex, s, t) => bilinear_mean(tex, wrap, s, t),
        }
    }

    /// The value rounded by `round` (a mean) or bilinearly.
    pub(crate) fn rounded(self, wrap: Wrap, round: impl Fn(f64) -> u8) -> [u8; 3] {
        match self {
            Self::Mean(m) => m.map(round),
            Self::Bilinear(tex, s, t) => bilinear(tex, wrap, s, t),
        }
    }
}

/// `v.round().clamp(0.0, 255.0) as u8` (halves away from zero, NaN to 0)
/// without the libm call `round` is on x86-64's baseline: the truncation
/// and the exact remainder.
#[inline]
pub(crate) fn round_byte(v: f64) -> u8 {
    // Clamped first so that the integer part is small and exact (NaN
    // stays NaN, and truncates to 0).
    let v = v.clamp(-1.0, 256.0);
    let i = v as i32;
    let up = v - f64::from(i) >= 0.5;
    (i + i32::from(up)).clamp(0, 255) as u8
}

/// `v` rounded to a byte in f32, as the f32 filters (`sat`, `ri2`–`ri4`)
/// and their vector lanes round: v + 0.5 in f32, truncated, clamped to
/// 0–255, NaN to 0. It is [`round_byte`] except where the f32 sum itself
/// rounds up to a whole number (v just under a half: 0.49999997 gives 1),
/// so the two cannot be merged without moving pixels of the reference
/// images.
#[inline(always)]
pub(crate) fn round_byte32(v: f32) -> u8 {
    (v + 0.5).clamp(0.0, 255.0) as u8
}

/// `t`/`d` rounded to nearest, ties to even (`d` > 0). Ties up (+ d/2,
/// then the division) brightened whatever ties often: a grey of 128 lit at
/// an odd step of intensity ties at every pixel, a blend of 127 and 128
/// half and half too, supersampling's mean of an even count once in `d`.
#[inline(always)]
pub(crate) const fn div_even(t: u32, d: u32) -> u32 {
    // Below half of d rounds down and above it up; exactly half (d even)
    // goes up by the parity of the quotient. No exact halves when d is odd.
    (t + (d - 1) / 2 + (1 - d % 2) * ((t / d) & 1)) / d
}

/// [`div_even`] by 256, the 8-bit fixed-point steps' rounding (mip level
/// blend, light, layer blend): an add and two shifts once inlined.
#[inline(always)]
pub(crate) const fn div256_even(t: u32) -> u32 {
    div_even(t, 256)
}

#[cfg(test)]
mod tests {
    use super::{div256_even, round_byte, round_byte32};
    use crate::sample::testing::xorshift;

    /// Against f64 division and rounding half to even, every t up to 2²¹
    /// (the light's largest sum is under 2²⁰) and the top of the range.
    #[test]
    fn div256_even_rounds_ties_to_even() {
        let check = |t: u32| {
            let exact = f64::from(t) / 256.0;
            assert_eq!(f64::from(div256_even(t)), exact.round_ties_even(), "{t}");
        };
        (0..1u32 << 21).for_each(check);
        (u32::MAX - 255 - (1 << 16)..=u32::MAX - 255).for_each(check);
        assert_eq!([128, 384, 383, 385].map(div256_even), [0, 2, 1, 2]);
    }

    /// The definition it replaces, libm's `round` and a clamp.
    fn by_libm(v: f64) -> u8 {
        v.round().clamp(0.0, 255.0) as u8
    }

    #[test]
    fn round_byte_is_round_and_clamp() {
        let halfway = 0.5f64;
        let mut cases = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            -0.0,
            halfway.next_down(),
            255.5f64.next_down(),
            254.5f64.next_up(),
        ];
        cases.extend((-40..=1100).map(|k| f64::from(k) * 0.25));
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        cases.extend(
            (0..100_000)
                .map(|_| (xorshift(&mut x) >> 11) as f64 / (1u64 << 53) as f64 * 300.0 - 20.0),
        );
        // f32 values, as the filters' means are.
        cases.extend(
            (0..100_000)
                .map(|_| f64::from((xorshift(&mut x) >> 40) as f32 / (1u32 << 24) as f32 * 256.0)),
        );
        for v in cases {
            assert_eq!(round_byte(v), by_libm(v), "{v:e}");
        }
    }

    /// f32 rounding agrees with f64 rounding on every f32 but those just
    /// under a half whose f32 sum rounds up: the reason for two functions.
    #[test]
    fn round_byte32_is_round_byte_but_where_the_f32_sum_rounds_up() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut cases: Vec<f32> = vec![f32::NAN, f32::INFINITY, -f32::INFINITY, -0.0, 300.0];
        cases.extend((-40..=1100).map(|k| k as f32 * 0.25));
        cases.extend(
            (0..200_000).map(|_| (xorshift(&mut x) >> 40) as f32 / (1u32 << 24) as f32 * 256.0),
        );
        for v in cases {
            let (a, b) = (round_byte32(v), round_byte(f64::from(v)));
            let sum_rounds_up = (f64::from(v) + 0.5) != f64::from(v + 0.5);
            assert!(a == b || (sum_rounds_up && a == b + 1), "{v:e}: {a} {b}");
        }
        assert_eq!(
            (round_byte32(0.499_999_97), round_byte(0.499_999_97)),
            (1, 0)
        );
    }
}
