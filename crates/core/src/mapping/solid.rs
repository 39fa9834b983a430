//! Solid textures (thesis §4, lines ~485–502): ρ(x, y, z) evaluated at
//! the object-space point — Perlin's gradient noise (his 2002 "improved"
//! form, permutation seeded), turbulence, marble, wood and a 3-D checker.
//!
//! Anti-aliased by frequency clamping: a component whose frequency f
//! (cycles per unit) meets a footprint of width w fades to its mean as
//! f·w goes from ¼ to ½ (the Nyquist rate of the footprint), so a
//! minified solid texture converges to its average instead of aliasing;
//! the checker is box-filtered exactly instead.

use glam::DVec3;

/// Octaves of noise summed at most (frequencies f, 2f, … 2⁵f).
pub const OCTAVES: u32 = 6;

/// The mean of |noise| over space, what a turbulence octave fades to
/// (measured over 4·10⁵ points; the test `turbulence_mean…` checks it).
pub const MEAN_ABS_NOISE: f64 = 0.219;

/// Which solid texture, with its parameters (in units of the template:
/// the model's bounding box's longest side is 1 by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolidKind {
    /// `noise:FREQ[:SEED]`: grey fractal noise of base frequency FREQ.
    Noise,
    /// `marble:FREQ[:SEED]`: veins across x, FREQ per unit, bent by
    /// turbulence.
    Marble,
    /// `wood:RINGS[:SEED]`: rings about the template's axis, RINGS per
    /// unit of radius, wobbled by noise.
    Wood,
    /// `checker3d:CHECKS`: cubes of side 1/CHECKS, white where
    /// ⌊x·C⌋ + ⌊y·C⌋ + ⌊z·C⌋ is even.
    Checker,
}

/// A solid texture as a layer names it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    /// Which.
    pub kind: SolidKind,
    /// Its frequency (checks, rings or cycles per unit).
    pub frequency: f64,
    /// The noise's seed.
    pub seed: u32,
}

/// Largest frequency a solid texture takes.
const MAX_FREQUENCY: f64 = 1e6;

impl Solid {
    /// Parses `noise:F[:SEED]`, `marble:F[:SEED]`, `wood:F[:SEED]` or
    /// `checker3d:F`; `None` if `text` names none of them.
    ///
    /// # Errors
    /// A malformed description.
    pub fn parse(text: &str) -> Option<Result<Self, String>> {
        let (name, rest) = text.split_once(':')?;
        let kind = match name {
            "noise" => SolidKind::Noise,
            "marble" => SolidKind::Marble,
            "wood" => SolidKind::Wood,
            "checker3d" => SolidKind::Checker,
            _ => return None,
        };
        let seeded = kind != SolidKind::Checker;
        let bad = || {
            let form = if seeded { "FREQUENCY[:SEED]" } else { "CHECKS" };
            format!(
                "\"{text}\": expected {name}:{form} with 0 < FREQUENCY ≤ {MAX_FREQUENCY}{}",
                if seeded { " and SEED an integer" } else { "" }
            )
        };
        let mut parts = rest.split(':');
        let frequency: f64 = match parts.next().map(str::parse) {
            Some(Ok(f)) if f > 0.0 && f <= MAX_FREQUENCY => f,
            _ => return Some(Err(bad())),
        };
        let seed = match (parts.next(), seeded) {
            (None, _) => 0,
            (Some(s), true) => match s.parse() {
                Ok(s) => s,
                Err(_) => return Some(Err(bad())),
            },
            (Some(_), false) => return Some(Err(bad())),
        };
        if parts.next().is_some() {
            return Some(Err(bad()));
        }
        Some(Ok(Self {
            kind,
            frequency,
            seed,
        }))
    }
}

impl std::fmt::Display for Solid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = match self.kind {
            SolidKind::Noise => "noise",
            SolidKind::Marble => "marble",
            SolidKind::Wood => "wood",
            SolidKind::Checker => "checker3d",
        };
        write!(f, "{name}:{}", self.frequency)?;
        if self.kind != SolidKind::Checker {
            write!(f, ":{}", self.seed)?;
        }
        Ok(())
    }
}

/// Perlin's gradient noise with a seeded permutation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Noise {
    perm: [u8; 512],
}

/// Perlin's quintic fade 6t⁵ − 15t⁴ + 10t³.
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// The dot product with one of the twelve cube-edge gradients.
fn grad(hash: u8, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

impl Noise {
    /// The noise of `seed`: a Fisher–Yates shuffle of 0..256 driven by
    /// splitmix64.
    #[must_use]
    pub fn new(seed: u32) -> Self {
        let mut state = u64::from(seed) ^ 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let mut p: [u8; 256] = std::array::from_fn(|i| i as u8);
        for i in (1..256).rev() {
            let j = (next() % (i as u64 + 1)) as usize;
            p.swap(i, j);
        }
        let mut perm = [0; 512];
        for (i, v) in perm.iter_mut().enumerate() {
            *v = p[i & 255];
        }
        Self { perm }
    }

    /// The noise at `p`: 0 at integer points, within about ±1, C² across
    /// lattice cells.
    #[must_use]
    pub fn at(&self, p: DVec3) -> f64 {
        let f = p.floor();
        // The lattice wraps every 256 cells.
        let [xi, yi, zi] = [f.x, f.y, f.z].map(|c| (c.rem_euclid(256.0)) as usize);
        let (x, y, z) = (p.x - f.x, p.y - f.y, p.z - f.z);
        let (u, v, w) = (fade(x), fade(y), fade(z));
        let pm = &self.perm;
        let a = usize::from(pm[xi]) + yi;
        let (aa, ab) = (usize::from(pm[a]) + zi, usize::from(pm[a + 1]) + zi);
        let b = usize::from(pm[xi + 1]) + yi;
        let (ba, bb) = (usize::from(pm[b]) + zi, usize::from(pm[b + 1]) + zi);
        lerp(
            w,
            lerp(
                v,
                lerp(u, grad(pm[aa], x, y, z), grad(pm[ba], x - 1.0, y, z)),
                lerp(
                    u,
                    grad(pm[ab], x, y - 1.0, z),
                    grad(pm[bb], x - 1.0, y - 1.0, z),
                ),
            ),
            lerp(
                v,
                lerp(
                    u,
                    grad(pm[aa + 1], x, y, z - 1.0),
                    grad(pm[ba + 1], x - 1.0, y, z - 1.0),
                ),
                lerp(
                    u,
                    grad(pm[ab + 1], x, y - 1.0, z - 1.0),
                    grad(pm[bb + 1], x - 1.0, y - 1.0, z - 1.0),
                ),
            ),
        )
    }
}

/// How much of a component of frequency `f` survives a footprint of
/// width `w`: 1 up to f·w = ¼, 0 from ½ on, linear between.
#[must_use]
pub fn clamp_weight(f: f64, w: f64) -> f64 {
    ((0.5 - f * w) * 4.0).clamp(0.0, 1.0)
}

/// A solid texture ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidTexture {
    solid: Solid,
    noise: Noise,
}

impl SolidTexture {
    /// `solid` with its noise built.
    #[must_use]
    pub fn new(solid: Solid) -> Self {
        Self {
            solid,
            noise: Noise::new(solid.seed),
        }
    }

    /// Σ 2⁻ⁱ·noise(2ⁱ·f·p) over the octaves the footprint `w` resolves
    /// (`abs`: of |noise|, each faded to its mean), adding the octaves
    /// evaluated to `octaves`.
    fn fractal(&self, p: DVec3, f: f64, w: f64, abs: bool, octaves: &mut u64) -> f64 {
        let (mut sum, mut freq, mut amp) = (0.0, f, 1.0);
        let mean = if abs { MEAN_ABS_NOISE } else { 0.0 };
        for i in 0..OCTAVES {
            let k = clamp_weight(freq, w);
            if k == 0.0 {
                // This and every finer octave (frequencies only rise):
                // their means, Σ amp·2⁻ʲ·mean.
                let left = (OCTAVES - i) as i32;
                return sum + mean * amp * 2.0 * (1.0 - 0.5f64.powi(left));
            }
            let n = self.noise.at(p * freq);
            *octaves += 1;
            let n = if abs { n.abs() } else { n };
            sum += amp * (k * n + (1.0 - k) * mean);
            freq *= 2.0;
            amp *= 0.5;
        }
        sum
    }

    /// The texture's value in [0, 1] at `p` (template units) over a
    /// footprint of width `w`, and the colour it maps to.
    #[must_use]
    pub fn color(&self, p: DVec3, w: f64, octaves: &mut u64) -> [u8; 3] {
        use std::f64::consts::TAU;
        let f = self.solid.frequency;
        let (v, dark, light) = match self.solid.kind {
            SolidKind::Noise => {
                let n = self.fractal(p, f, w, false, octaves);
                (0.5 + 0.35 * n, [0.0; 3], [1.0; 3])
            }
            SolidKind::Marble => {
                let turb = self.fractal(p, f, w, true, octaves);
                let s = (TAU * f * p.x + 6.0 * turb).sin() * clamp_weight(f, w);
                (0.5 + 0.5 * s, [0.30, 0.30, 0.38], [0.96, 0.94, 0.90])
            }
            SolidKind::Wood => {
                let wobble = self.fractal(p * DVec3::new(1.0, 1.0, 0.25), 1.5, w, false, octaves);
                let r = (p.x * p.x + p.y * p.y).sqrt() * f + 0.6 * wobble;
                // A sharpened ring, ((1 + cos)/2)², of mean 3/8.
                let g = (0.5 + 0.5 * (TAU * r).cos()).powi(2);
                (
                    0.375 + (g - 0.375) * clamp_weight(f, w),
                    [0.50, 0.30, 0.14],
                    [0.86, 0.66, 0.42],
                )
            }
            SolidKind::Checker => {
                let c = checker(p, f, w);
                (c, [0.0; 3], [1.0; 3])
            }
        };
        let v = v.clamp(0.0, 1.0);
        std::array::from_fn(|c| ((dark[c] + (light[c] - dark[c]) * v) * 255.0 + 0.5) as u8)
    }
}

/// The 3-D checker of `checks` cubes per unit, box-filtered over a cube of
/// side `w` about `p`: the box filter of a product of square waves is the
/// product of their filtered values.
#[must_use]
pub fn checker(p: DVec3, checks: f64, w: f64) -> f64 {
    // ∫₀ˣ of the square wave (−1)^⌊u⌋, in cells: 1 − |(u mod 2) − 1|.
    let integral = |u: f64| 1.0 - ((u.rem_euclid(2.0)) - 1.0).abs();
    let wave = |x: f64| {
        let (u, b) = (x * checks, w * checks);
        if b < 1e-9 {
            if u.floor().rem_euclid(2.0) == 0.0 {
                1.0
            } else {
                -1.0
            }
        } else {
            (integral(u + b / 2.0) - integral(u - b / 2.0)) / b
        }
    };
    0.5 * (1.0 + wave(p.x) * wave(p.y) * wave(p.z))
}
