//! Mathematical textures (thesis ch. 6): checker, stripes, zone plate,
//! Perlin noise and turbulence, marble and wood as 2-D slices — each a
//! value in [0, 1] per pixel, written as the index round(255·value) with a
//! CLUT ramp chosen for it, so the result is an ordinary indexed canvas.

use txtmp_core::colormap::Indexed8;

/// A generator and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Generator {
    /// `checks` × `checks` squares.
    Checker {
        /// Squares along each side.
        checks: u32,
    },
    /// Sine stripes of `period` pixels at `angle_deg`.
    Stripes {
        /// Pixels per cycle.
        period: f64,
        /// Direction of the stripes' normal, degrees.
        angle_deg: f64,
    },
    /// The zone plate: cos(π r²/side), rings rising to the Nyquist limit
    /// at the edges' middles.
    Zoneplate,
    /// Perlin gradient noise summed over octaves (fractal when `turbulence`
    /// is off, Perlin's turbulence Σ|noise| when on).
    Noise {
        /// Cells of the first octave across the canvas.
        scale: f64,
        /// Octaves, 1 to 8.
        octaves: u32,
        /// Σ|n| instead of Σn.
        turbulence: bool,
        /// The permutation's seed.
        seed: u64,
    },
    /// Marble: sin(x·freq + turbulence·strength), veins across x.
    Marble {
        /// Veins across the canvas.
        veins: f64,
        /// How much turbulence bends them.
        strength: f64,
        /// Seed.
        seed: u64,
    },
    /// Wood: rings round the centre, perturbed by noise.
    Wood {
        /// Rings from the centre to the edge.
        rings: f64,
        /// How much noise bends them.
        strength: f64,
        /// Seed.
        seed: u64,
    },
}

/// Perlin's improved noise (2002) in 2-D, from a seeded permutation.
struct Perlin {
    perm: [u8; 512],
}

impl Perlin {
    fn new(seed: u64) -> Self {
        let mut p: [u8; 256] = std::array::from_fn(|k| k as u8);
        let mut s = seed ^ 0x9e37_79b9_7f4a_7c15;
        for k in (1..256).rev() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            p.swap(k, (s % (k as u64 + 1)) as usize);
        }
        Self {
            perm: std::array::from_fn(|k| p[k % 256]),
        }
    }

    /// Noise in about [−1, 1] at (x, y), periodic with period `period`
    /// cells in both directions (so the texture tiles).
    fn at(&self, x: f64, y: f64, period: u32) -> f64 {
        let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
        let grad = |h: u8, x: f64, y: f64| match h & 7 {
            0 => x + y,
            1 => -x + y,
            2 => x - y,
            3 => -x - y,
            4 => x,
            5 => -x,
            6 => y,
            _ => -y,
        };
        let period = period.max(1) as i64;
        let (xi, yi) = (x.floor() as i64, y.floor() as i64);
        let (xf, yf) = (x - xi as f64, y - yi as f64);
        let h = |i: i64, j: i64| {
            let (i, j) = (
                i.rem_euclid(period) as usize % 256,
                j.rem_euclid(period) as usize % 256,
            );
            self.perm[usize::from(self.perm[i]) + j]
        };
        let (u, v) = (fade(xf), fade(yf));
        let lerp = |t: f64, a: f64, b: f64| a + t * (b - a);
        let n00 = grad(h(xi, yi), xf, yf);
        let n10 = grad(h(xi + 1, yi), xf - 1.0, yf);
        let n01 = grad(h(xi, yi + 1), xf, yf - 1.0);
        let n11 = grad(h(xi + 1, yi + 1), xf - 1.0, yf - 1.0);
        lerp(v, lerp(u, n00, n10), lerp(u, n01, n11))
    }

    /// Octaves of noise at canvas fraction (s, t), first octave `scale`
    /// cells across; Σ|n| for turbulence. About [−1, 1] (or [0, 1]).
    fn fractal(&self, s: f64, t: f64, scale: f64, octaves: u32, turbulence: bool) -> f64 {
        let (mut sum, mut amp, mut norm) = (0.0, 1.0, 0.0);
        let mut cells = scale.max(1.0).round();
        for _ in 0..octaves.clamp(1, 8) {
            let n = self.at(s * cells, t * cells, cells as u32);
            sum += amp * if turbulence { n.abs() } else { n };
            norm += amp;
            amp *= 0.5;
            cells *= 2.0;
        }
        sum / norm
    }
}

impl Generator {
    /// The value in [0, 1] at canvas fraction (s, t) ∈ [0, 1)².
    fn value(&self, perlin: &Perlin, s: f64, t: f64, side: f64) -> f64 {
        use std::f64::consts::{PI, TAU};
        let v = match *self {
            Generator::Checker { checks } => {
                let c = f64::from(checks.max(1));
                f64::from(((s * c).floor() + (t * c).floor()) as i64 % 2 == 0)
            }
            Generator::Stripes { period, angle_deg } => {
                let (sin, cos) = angle_deg.to_radians().sin_cos();
                let d = (s * cos + t * sin) * side / period.max(1.0);
                0.5 + 0.5 * (TAU * d).sin()
            }
            Generator::Zoneplate => {
                let (x, y) = ((s - 0.5) * side, (t - 0.5) * side);
                0.5 + 0.5 * (PI * (x * x + y * y) / side).cos()
            }
            Generator::Noise {
                scale,
                octaves,
                turbulence,
                ..
            } => {
                let n = perlin.fractal(s, t, scale, octaves, turbulence);
                if turbulence { n } else { 0.5 + 0.5 * n }
            }
            Generator::Marble {
                veins, strength, ..
            } => {
                let turb = perlin.fractal(s, t, 4.0, 5, true);
                0.5 + 0.5 * (TAU * (s * veins + strength * turb)).sin()
            }
            Generator::Wood {
                rings, strength, ..
            } => {
                let (x, y) = (s - 0.5, t - 0.5);
                let r = (x * x + y * y).sqrt() * 2.0 * rings
                    + strength * perlin.fractal(s, t, 4.0, 3, false);
                r - r.floor()
            }
        };
        v.clamp(0.0, 1.0)
    }

    fn seed(&self) -> u64 {
        match *self {
            Generator::Noise { seed, .. }
            | Generator::Marble { seed, .. }
            | Generator::Wood { seed, .. } => seed,
            _ => 0,
        }
    }

    /// The CLUT ramp from value 0 (entry 0) to 1 (entry 255).
    fn ramp(&self) -> [[u8; 3]; 256] {
        let (lo, hi): ([f64; 3], [f64; 3]) = match self {
            Generator::Marble { .. } => ([70.0, 70.0, 85.0], [245.0, 243.0, 236.0]),
            Generator::Wood { .. } => ([110.0, 62.0, 28.0], [214.0, 160.0, 96.0]),
            _ => ([0.0; 3], [255.0; 3]),
        };
        std::array::from_fn(|k| {
            let t = k as f64 / 255.0;
            std::array::from_fn(|c| (lo[c] + t * (hi[c] - lo[c])).round() as u8)
        })
    }

    /// The texture at `width × height`.
    #[must_use]
    pub fn image(&self, width: u32, height: u32) -> Indexed8 {
        let perlin = Perlin::new(self.seed());
        let side = f64::from(width.max(height));
        let mut index = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                let (s, t) = (
                    (f64::from(x) + 0.5) / f64::from(width),
                    (f64::from(y) + 0.5) / f64::from(height),
                );
                index.push((self.value(&perlin, s, t, side) * 255.0).round() as u8);
            }
        }
        Indexed8::new(width, height, self.ramp(), index).expect("sizes match")
    }
}
