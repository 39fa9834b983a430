//! The colour spaces a filter can average in (thesis §5.3): the texels' own
//! RGB values, linear light, and the CIE 1964 U\*V\*W\* space the thesis
//! proposes.
//!
//! Texels are taken as sRGB-encoded. Linear light is the sRGB decoding.
//! U\*V\*W\* follows the thesis's eq. (1) and (2) from linear RGB (the
//! matrix maps tristimulus values, which are linear), with reference white
//! u₀ = 0.201, v₀ = 0.307. CIE defines W\* for luminance from 1 % up; below
//! 100·Y = 1.0612 (where W\* = 8.5) it continues with the tangent through
//! the origin, W\* = 8.0097·100·Y (C¹, as CIELAB's L\* does), so that W\*
//! is positive for every colour but black and chroma never flips sign.
//!
//! Filters average *working values*: each channel of a space mapped
//! affinely to 0 … 65535 (an affine map commutes with averaging, so the
//! average is the space's own). Every 8-bit colour survives the round trip
//! through working values, also after an error of half a unit (tested).

use std::sync::OnceLock;

use crate::named::named_enum;

/// Largest working value.
pub const WORK_MAX: f64 = 65535.0;

named_enum! {
    /// The colour space a filter averages in (thesis §5.3).
    FilterSpace {
        /// The texels' own (sRGB-encoded) values, channel by channel.
        Rgb = "rgb",
        /// Linear light: the sRGB decoding.
        Linear = "linear",
        /// CIE U*V*W*, from linear light (thesis eq. (1), (2)).
        Uvw = "uvw",
    }
}

/// The sRGB decoding of an encoded value in [0, 1].
#[must_use]
pub fn srgb_decode(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encoding of a linear value in [0, 1].
#[must_use]
pub fn srgb_encode(l: f64) -> f64 {
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// Thesis eq. (1): CIE 1960 U, V, W from linear R, G, B.
pub const UVW_FROM_RGB: [[f64; 3]; 3] = [
    [0.405, 0.116, 0.133],
    [0.299, 0.587, 0.114],
    [0.145, 0.827, 0.627],
];

/// The inverse of [`UVW_FROM_RGB`].
pub const RGB_FROM_UVW: [[f64; 3]; 3] = inverse(UVW_FROM_RGB);

/// Reference white's chromaticity (thesis eq. (2)).
pub const WHITE_UV: [f64; 2] = [0.201, 0.307];

/// Where W\* leaves the CIE formula for its tangent through the origin:
/// 100·Y = (51/50)³, W\* = 8.5.
const KNEE: f64 = 1.061_208;
/// The tangent's slope, (25/3)·KNEE^(−2/3) = 8.5 / KNEE.
const SLOPE: f64 = 8.5 / KNEE;

/// Working-value ranges of U\*, V\*, W\* (covering every sRGB colour with
/// a margin; tested).
const UVW_RANGE: [[f64; 2]; 3] = [[-140.0, 230.0], [-100.0, 90.0], [0.0, 100.0]];

/// The cofactor of entry (r, k) of a 3×3 matrix.
const fn cofactor(m: &[[f64; 3]; 3], r: usize, k: usize) -> f64 {
    let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
    let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
    m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
}

/// The inverse of a 3×3 matrix: the transposed cofactors over the
/// determinant.
const fn inverse(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det =
        m[0][0] * cofactor(&m, 0, 0) + m[0][1] * cofactor(&m, 0, 1) + m[0][2] * cofactor(&m, 0, 2);
    let mut out = [[0.0; 3]; 3];
    let mut r = 0;
    while r < 3 {
        let mut k = 0;
        while k < 3 {
            out[r][k] = cofactor(&m, k, r) / det;
            k += 1;
        }
        r += 1;
    }
    out
}

fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// W\* of luminance `y` in [0, 1] (with the tangent below the knee).
#[must_use]
pub fn w_star(y: f64) -> f64 {
    let x = 100.0 * y;
    if x < KNEE {
        SLOPE * x
    } else {
        25.0 * x.cbrt() - 17.0
    }
}

/// The luminance whose [`w_star`] is `w`.
#[must_use]
pub fn luminance_of_w_star(w: f64) -> f64 {
    let x = if w < 8.5 {
        w / SLOPE
    } else {
        let c = (w + 17.0) / 25.0;
        c * c * c
    };
    x / 100.0
}

/// (U\*, V\*, W\*) of linear RGB in [0, 1]³ (black's chromaticity is
/// taken as white's).
#[must_use]
pub fn uvw_star(rgb: [f64; 3]) -> [f64; 3] {
    let [u, v, w] = apply(&UVW_FROM_RGB, rgb);
    let sum = u + v + w;
    let ws = w_star(v);
    if sum <= 0.0 {
        return [0.0, 0.0, ws];
    }
    [
        13.0 * ws * (u / sum - WHITE_UV[0]),
        13.0 * ws * (v / sum - WHITE_UV[1]),
        ws,
    ]
}

/// Linear RGB of (U\*, V\*, W\*), not clamped (a filtered value may lie
/// outside the RGB cube).
#[must_use]
pub fn rgb_of_uvw_star(p: [f64; 3]) -> [f64; 3] {
    let [us, vs, ws] = p;
    if ws <= 0.0 {
        return [0.0; 3];
    }
    let y = luminance_of_w_star(ws);
    let u = us / (13.0 * ws) + WHITE_UV[0];
    // A chromaticity v ≤ 0 has no colour; the least positive stands in.
    let v = (vs / (13.0 * ws) + WHITE_UV[1]).max(1e-6);
    let sum = y / v;
    apply(&RGB_FROM_UVW, [u * sum, y, sum - u * sum - y])
}

/// Working values of an 8-bit sRGB texel in `space` (RGB: the value × 257).
#[must_use]
pub fn encode(space: FilterSpace, c: [u8; 3]) -> [u16; 3] {
    let lin = || c.map(|v| srgb_decode(f64::from(v) / 255.0));
    match space {
        FilterSpace::Rgb => c.map(|v| u16::from(v) * 257),
        FilterSpace::Linear => lin().map(|l| (l * WORK_MAX).round() as u16),
        FilterSpace::Uvw => {
            let p = uvw_star(lin());
            [0, 1, 2].map(|k| {
                let [lo, hi] = UVW_RANGE[k];
                ((p[k] - lo) / (hi - lo) * WORK_MAX)
                    .round()
                    .clamp(0.0, WORK_MAX) as u16
            })
        }
    }
}

/// The 8-bit sRGB code of linear light `l` (clamped to [0, 1]), from a
/// table of every 16-bit linear value: `l` is rounded to 1/65535 first, a
/// hundredth of the finest 8-bit step (tested by the round trips).
#[inline]
fn code_of_linear(l: f64) -> u8 {
    static TABLE: OnceLock<Box<[u8]>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        (0..=65535)
            .map(|i| (srgb_encode(f64::from(i) / WORK_MAX) * 255.0).round() as u8)
            .collect()
    });
    // In range, so `as` rounds a non-negative value by truncation.
    table[(l.clamp(0.0, 1.0) * WORK_MAX + 0.5) as usize]
}

/// The 8-bit sRGB colour of (unrounded) working values in `space`, each
/// channel clamped to [0, 255].
#[must_use]
pub fn decode(space: FilterSpace, work: [f32; 3]) -> [u8; 3] {
    let unit = work.map(|w| f64::from(w) / WORK_MAX);
    match space {
        FilterSpace::Rgb => unit.map(|v| (v * 255.0).round().clamp(0.0, 255.0) as u8),
        FilterSpace::Linear => unit.map(code_of_linear),
        FilterSpace::Uvw => {
            let p = [0, 1, 2].map(|k| {
                let [lo, hi] = UVW_RANGE[k];
                lo + unit[k] * (hi - lo)
            });
            rgb_of_uvw_star(p).map(code_of_linear)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_matrix_inverts() {
        for (r, row) in RGB_FROM_UVW.iter().enumerate() {
            for k in 0..3 {
                let p: f64 = row.iter().zip(&UVW_FROM_RGB).map(|(a, m)| a * m[k]).sum();
                let want = if r == k { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-12, "{r} {k}: {p}");
            }
        }
    }

    #[test]
    fn w_star_is_continuous_and_smooth_at_the_knee() {
        let (a, b) = (w_star(KNEE / 100.0 * (1.0 - 1e-9)), w_star(KNEE / 100.0));
        assert!((a - 8.5).abs() < 1e-6 && (b - 8.5).abs() < 1e-6, "{a} {b}");
        let slope = |y: f64| (w_star(y + 1e-9) - w_star(y - 1e-9)) / 2e-9 / 100.0;
        let (l, r) = (slope(KNEE / 100.0 - 1e-6), slope(KNEE / 100.0 + 1e-6));
        assert!((l - r).abs() < 1e-2, "{l} {r}");
        for y in [0.0, 1e-5, 0.003, 0.2, 1.0] {
            let back = luminance_of_w_star(w_star(y));
            assert!((back - y).abs() < 1e-12, "{y} {back}");
        }
    }

    /// Every 8-bit colour whose channels are all in `values`.
    fn colours(values: &[u8]) -> impl Iterator<Item = [u8; 3]> + '_ {
        values.iter().flat_map(move |&r| {
            values
                .iter()
                .flat_map(move |&g| values.iter().map(move |&b| [r, g, b]))
        })
    }

    /// All dark values and a spread of the rest.
    fn some_values() -> Vec<u8> {
        (0..=24).chain((25..=255).step_by(7)).chain([255]).collect()
    }

    #[test]
    fn white_is_achromatic_and_the_primaries_are_where_the_formulas_put_them() {
        // White's chromaticity is (0.20104, 0.30741): the thesis's
        // three-digit u₀, v₀ leave a U*, V* under 1 (of a range of 300).
        let [u, v, w] = uvw_star([1.0; 3]);
        assert!(u.abs() < 0.1 && v.abs() < 0.6, "{u} {v}");
        assert!((w - (25.0 * 100f64.cbrt() - 17.0)).abs() < 1e-9, "{w}");
        // Red by hand: U, V, W = 0.405, 0.299, 0.145.
        let s = 0.405 + 0.299 + 0.145;
        let ws = 25.0 * 29.9f64.cbrt() - 17.0;
        let want = [
            13.0 * ws * (0.405 / s - 0.201),
            13.0 * ws * (0.299 / s - 0.307),
            ws,
        ];
        let got = uvw_star([1.0, 0.0, 0.0]);
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-9, "{got:?} {want:?}");
        }
        assert!((srgb_decode(0.5) - 0.214_041_140_5).abs() < 1e-9);
        assert!((srgb_encode(srgb_decode(0.3)) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn every_colour_lies_inside_the_working_ranges() {
        // The cube's faces (where U* and V* take their extremes) and a
        // spread of the inside.
        let faces = (0..=255u8).flat_map(|a| {
            (0..=255u8).flat_map(move |b| {
                [
                    [0, a, b],
                    [255, a, b],
                    [a, 0, b],
                    [a, 255, b],
                    [a, b, 0],
                    [a, b, 255],
                ]
            })
        });
        let values = some_values();
        for c in faces.chain(colours(&values)) {
            let p = uvw_star(c.map(|v| srgb_decode(f64::from(v) / 255.0)));
            for k in 0..3 {
                let [lo, hi] = UVW_RANGE[k];
                // W* starts at black's 0; U* and V* keep a margin.
                let margin = if k == 2 { 0.0 } else { 0.02 * (hi - lo) };
                assert!(p[k] >= lo + margin && p[k] <= hi - margin, "{c:?} {p:?}");
            }
        }
    }

    #[test]
    fn every_colour_survives_the_round_trip_also_half_a_unit_off() {
        let values = some_values();
        for space in [FilterSpace::Rgb, FilterSpace::Linear, FilterSpace::Uvw] {
            for c in colours(&values) {
                let w = encode(space, c).map(f32::from);
                assert_eq!(decode(space, w), c, "{space} {c:?}");
                for k in 0..3 {
                    for d in [-0.5, 0.5] {
                        let mut v = w;
                        v[k] += d;
                        assert_eq!(decode(space, v), c, "{space} {c:?} channel {k} {d:+}");
                    }
                }
            }
        }
    }
}
