//! Environments (thesis §4, lines ~474–483): a lat-long image indexed by
//! world direction with z up ([`lat_long`], DESIGN.md's rule), and the
//! diffuse surface's view of it — the Lambert-weighted hemisphere about
//! the normal — as the order-2 spherical-harmonic irradiance of
//! Ramamoorthi and Hanrahan ([`Irradiance`]).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DVec2, DVec3};

use crate::color_space::{srgb_decode, srgb_encode};
use crate::texture::Texture;

/// The lat-long (s, t) of direction `d` (need not be unit):
/// s = (atan2(d.y, d.x) + π)/2π, t = (asin(d.z/|d|) + π/2)/π.
#[must_use]
pub fn lat_long(d: DVec3) -> DVec2 {
    let len = d.length().max(f64::MIN_POSITIVE);
    DVec2::new(
        longitude(d),
        ((d.z / len).clamp(-1.0, 1.0).asin() + FRAC_PI_2) / PI,
    )
}

/// The s of [`lat_long`] alone: (atan2(d.y, d.x) + π)/2π.
#[must_use]
pub fn longitude(d: DVec3) -> f64 {
    (d.y.atan2(d.x) + PI) / TAU
}

/// Rows a lat-long image of `height` rows gains past each pole when it is
/// filtered ([`pad_poles`]): ⌈height/8⌉, 22.5° of latitude.
#[must_use]
pub fn pole_rows(height: u32) -> u32 {
    height.div_ceil(8)
}

/// `env` with [`pole_rows`] rows added past each pole, each the row as
/// far on the other side of the pole, half way round: crossing a pole
/// goes on down the opposite meridian. So a footprint that crosses a pole
/// reads what lies beyond it, not the other pole (which a repeating t
/// would), while s still repeats. The mapping's t moves to
/// [`padded_t`].
///
/// # Errors
/// A padded height beyond the texture limits.
pub fn pad_poles(env: &Texture) -> crate::error::Result<Texture> {
    let (w, h) = (env.width(), env.height());
    let p = pole_rows(h);
    let half = w / 2;
    let mut rows = Vec::with_capacity(w as usize * (h + 2 * p) as usize);
    // Top first: padded row r from the top is original row k from the
    // bottom with k = h − 1 − (r − p); past the top (k ≥ h) it is row
    // 2h − 1 − k turned half way round, past the bottom (k < 0) row −1 − k.
    for r in 0..h + 2 * p {
        let k = i64::from(h) - 1 - (i64::from(r) - i64::from(p));
        let (row, turn) = if k >= i64::from(h) {
            (2 * i64::from(h) - 1 - k, half)
        } else if k < 0 {
            (-1 - k, half)
        } else {
            (k, 0)
        };
        let row = row.clamp(0, i64::from(h) - 1) as u32;
        rows.extend((0..w).map(|i| env.texel((i + turn) % w, row)));
    }
    Texture::from_top_rows(w, h + 2 * p, &rows)
}

/// The t of a [`pad_poles`] texture of `height` original rows for the
/// lat-long `t`, and the factor its derivatives take.
#[must_use]
pub fn padded_t(t: f64, height: u32) -> (f64, f64) {
    let (h, p) = (f64::from(height), f64::from(pole_rows(height)));
    let total = h + 2.0 * p;
    ((t * h + p) / total, h / total)
}

/// The unit direction whose [`lat_long`] is (s, t).
#[must_use]
pub fn direction(st: DVec2) -> DVec3 {
    let (phi, lat) = (st.x * TAU - PI, st.y * PI - FRAC_PI_2);
    DVec3::new(lat.cos() * phi.cos(), lat.cos() * phi.sin(), lat.sin())
}

/// The nine real spherical harmonics of order ≤ 2 at unit `n`, in the
/// order Y₀₀, Y₁₋₁, Y₁₀, Y₁₁, Y₂₋₂, Y₂₋₁, Y₂₀, Y₂₁, Y₂₂.
fn harmonics(n: DVec3) -> [f64; 9] {
    let (x, y, z) = (n.x, n.y, n.z);
    [
        0.282_095,
        0.488_603 * y,
        0.488_603 * z,
        0.488_603 * x,
        1.092_548 * x * y,
        1.092_548 * y * z,
        0.315_392 * (3.0 * z * z - 1.0),
        1.092_548 * x * z,
        0.546_274 * (x * x - y * y),
    ]
}

/// The Lambert convolution's factors per band l = 0, 1, 2: π, 2π/3, π/4.
const BAND: [f64; 9] = [
    PI,
    TAU / 3.0,
    TAU / 3.0,
    TAU / 3.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
];

/// A lat-long environment's irradiance, prefiltered: the radiance's
/// projection on the harmonics of order ≤ 2, in linear light, already
/// multiplied by the Lambert factors and 1/π — so [`Irradiance::at`] is
/// the radiance a white diffuse surface sends back.
#[derive(Clone, Debug, PartialEq)]
pub struct Irradiance {
    coefficients: [[f64; 3]; 9],
}

impl Irradiance {
    /// Projects `env` (a lat-long image, sRGB) over its texels' centres,
    /// each weighted by its solid angle (2π/W)(π/H)·cos(latitude).
    #[must_use]
    pub fn of(env: &Texture) -> Self {
        let (w, h) = (env.width(), env.height());
        let cell = (TAU / f64::from(w)) * (PI / f64::from(h));
        Self::project((0..h).flat_map(|k| {
            let t = (f64::from(k) + 0.5) / f64::from(h);
            let weight = cell * (t * PI - FRAC_PI_2).cos();
            (0..w).map(move |i| {
                let s = (f64::from(i) + 0.5) / f64::from(w);
                (direction(DVec2::new(s, t)), weight, env.texel(i, k))
            })
        }))
    }

    /// Projects a cube's faces over their texels' centres, each weighted
    /// by its solid angle (2/N)²/(1 + a² + b²)^{3/2} at face coordinates
    /// (a, b) ∈ [−1, 1]².
    #[must_use]
    pub fn of_cube(cube: &super::cube::Cube) -> Self {
        let n = cube.size;
        let texel = (2.0 / f64::from(n)).powi(2);
        Self::project((0..6).flat_map(move |f| {
            (0..n * n).map(move |k| {
                let (i, j) = (k % n, k / n);
                let st = DVec2::new(
                    (f64::from(i) + 0.5) / f64::from(n),
                    (f64::from(j) + 0.5) / f64::from(n),
                );
                let c = super::cube::direction(f, st);
                let weight = texel / c.length_squared().powf(1.5);
                let d = super::cube::world_from_cube(c).normalize();
                (d, weight, cube.faces[f].texel(i, n - 1 - j))
            })
        }))
    }

    /// The projection of radiance samples: (unit world direction, solid
    /// angle, sRGB texel).
    fn project(samples: impl Iterator<Item = (DVec3, f64, [u8; 3])>) -> Self {
        let decode: Vec<f64> = (0..=255)
            .map(|c| srgb_decode(f64::from(c) / 255.0))
            .collect();
        let mut sum = [[0.0; 3]; 9];
        for (d, weight, texel) in samples {
            let y = harmonics(d);
            let c = texel.map(|v| decode[usize::from(v)] * weight);
            for (acc, yk) in sum.iter_mut().zip(y) {
                for ch in 0..3 {
                    acc[ch] += c[ch] * yk;
                }
            }
        }
        for (acc, a) in sum.iter_mut().zip(BAND) {
            for v in acc.iter_mut() {
                *v *= a / PI;
            }
        }
        Self { coefficients: sum }
    }

    /// The radiance (linear RGB) a white Lambert surface facing unit `n`
    /// sends back: E(n)/π.
    #[must_use]
    pub fn at(&self, n: DVec3) -> [f64; 3] {
        let y = harmonics(n);
        let mut out = [0.0; 3];
        for (c, yk) in self.coefficients.iter().zip(y) {
            for ch in 0..3 {
                out[ch] += c[ch] * yk;
            }
        }
        out
    }

    /// [`Irradiance::at`] encoded as sRGB bytes (clamped to [0, 1]).
    #[must_use]
    pub fn color(&self, n: DVec3) -> [u8; 3] {
        self.at(n)
            .map(|l| (srgb_encode(l.clamp(0.0, 1.0)) * 255.0 + 0.5) as u8)
    }
}

/// `sky:SIZE` (see [`crate::scene::TextureSource::Sky`]): a 2·SIZE × SIZE
/// lat-long environment, SIZE clamped to 2 ..= MAX_TEXTURE_SIDE/2.
///
/// # Errors
/// None in practice: the size is clamped within the texture limits.
pub fn sky(size: u32) -> crate::error::Result<Texture> {
    let size = size.clamp(2, crate::limits::MAX_TEXTURE_SIDE / 2);
    let (w, h) = (2 * size, size);
    let sun = DVec3::new(-0.6, -0.45, 0.66).normalize();
    let mut rows = Vec::with_capacity(w as usize * h as usize);
    // Top row first: row k from the bottom is t = (k + ½)/H.
    for k in (0..h).rev() {
        for i in 0..w {
            let st = DVec2::new(
                (f64::from(i) + 0.5) / f64::from(w),
                (f64::from(k) + 0.5) / f64::from(h),
            );
            let d = direction(st);
            let c = if d.z >= 0.0 {
                let up = d.z.sqrt();
                if d.dot(sun) > 0.9985 {
                    [1.0, 0.97, 0.85]
                } else {
                    [0.78 - 0.55 * up, 0.86 - 0.40 * up, 0.97 - 0.12 * up]
                }
            } else if ((st.x * 24.0).floor() + (st.y * 12.0).floor()).rem_euclid(2.0) == 0.0 {
                [0.42, 0.36, 0.28]
            } else {
                [0.20, 0.26, 0.16]
            };
            rows.push(c.map(|v| (v * 255.0 + 0.5) as u8));
        }
    }
    Texture::from_top_rows(w, h, &rows)
}
