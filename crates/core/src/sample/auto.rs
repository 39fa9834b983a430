//! `auto`: a filter per pixel, chosen from the footprint at one of five
//! quality levels (thesis ch. 6: "the chance to select between the quality
//! and the speed").
//!
//! A magnified footprint takes bilinear. A minified one is judged by its
//! anisotropy (axes within [`ANISOTROPIC`] : 1 or not) and by how well its
//! axis-aligned bounding box fits it (the parallelogram's area over the
//! box's: 1 when aligned, ½ for a square at 45°; at least [`FITS`] or
//! not), and takes by level:
//!
//! | level | takes |
//! |---|---|
//! | 0 | bilinear |
//! | 1, 2 | `sat` |
//! | 3 | `sat` when its box fits; else `super:4` when near-isotropic, else `jitter:4` |
//! | 4 | `super:4`; past [`STRONG`] : 1 and [`WIDE`] texels long, `sat` when its box fits, else `sat-adaptive` |
//!
//! Level 1 once took trilinear for near-isotropic footprints; since the
//! SAT's batch went to eight lanes it is faster than trilinear on every
//! harness scene, with less error, so level 1 is `sat` too. The SAT's
//! box is exact for aligned footprints and over-blurs rotated ones;
//! supersamples follow any shape at a fixed cost — a regular grid is the
//! cheaper, jittered ones do not alias with regular textures along long
//! footprints (but blur more elsewhere); Glassner's strips pay off on
//! long, wide footprints. Level 4 is the best error the harness found at
//! the least time: `super:4` beats the SAT's box wherever footprints are
//! short, long thin ones need the strips. Level 0 equals `bilinear`, and
//! levels 1 and 2 `sat` (which falls back to bilinear when magnified),
//! and the renderer uses them so. The tables built are those of the
//! filters a level can pick. The harness (`txtmp quality`) measures each level against the
//! fixed filters' time–error frontier.
//!
//! A batch is split by choice, each part through its filter's own batch
//! path, and put back in order: on stack arrays, nothing allocated.

use super::Wrap;

use super::bilinear::{bilinear, bilinear_mean};
use super::footprint::Footprint;
use super::tables::{Kernel, Needs, Tables};
use super::{Bilinear, Jitter, Level, Samples, Sat, SatAdaptive, Super};

/// Anisotropy (major over minor axis of the footprint's parallelogram)
/// from which a footprint counts as anisotropic.
pub(crate) const ANISOTROPIC: f32 = 2.0;

/// The least box fit (footprint area over bounding-box area) for which
/// levels 3 and 4 take `sat`.
pub(crate) const FITS: f32 = 0.75;

/// Anisotropy from which level 4 takes `sat` or `sat-adaptive` …
pub(crate) const STRONG: f32 = 8.0;

/// … for footprints at least this many texels long.
pub(crate) const WIDE: f32 = 32.0;

/// The `auto` filter at one level (0 = fastest … 4 = best).
#[derive(Clone, Copy, Debug)]
pub struct Auto {
    pub(crate) level: u8,
}

impl Auto {
    /// `auto` at `level`.
    #[must_use]
    pub const fn new(level: Level) -> Self {
        Self { level: level.get() }
    }
}

/// What one footprint is served by.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Choice {
    Bilinear,
    Sat,
    Super,
    Jitter,
    Adaptive,
}

impl Choice {
    const ALL: [Self; 5] = [
        Self::Bilinear,
        Self::Sat,
        Self::Super,
        Self::Jitter,
        Self::Adaptive,
    ];
}

const FOUR: Samples = Samples::new(4).unwrap();

const SUPER: Super = Super::new(FOUR);

const JITTER: Jitter = Jitter::new(FOUR);

impl Auto {
    fn choose(self, fp: &Footprint) -> Choice {
        if self.level == 0 {
            return Choice::Bilinear;
        }
        if !fp.is_minified() {
            return Choice::Bilinear;
        }
        match self.level {
            1 | 2 => Choice::Sat,
            3 => {
                if box_fit(fp) >= FITS {
                    Choice::Sat
                } else if anisotropy(fp) <= ANISOTROPIC {
                    Choice::Super
                } else {
                    Choice::Jitter
                }
            }
            _ => {
                if anisotropy(fp) <= STRONG || fp.width() < WIDE {
                    Choice::Super
                } else if box_fit(fp) >= FITS {
                    Choice::Sat
                } else {
                    Choice::Adaptive
                }
            }
        }
    }
}

/// Major over minor axis of the footprint's parallelogram: its longer
/// side squared over its area (1 for a square; ∞ for a line).
fn anisotropy(fp: &Footprint) -> f32 {
    let [a, b] = [fp.d_dx, fp.d_dy];
    let (la, lb) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1]);
    let area = (a[0] * b[1] - a[1] * b[0]).abs();
    let ratio = la.max(lb) / area;
    if ratio.is_nan() { f32::INFINITY } else { ratio }
}

/// The footprint parallelogram's area over its bounding box's (1 when
/// aligned with the texel grid; 0 for a degenerate footprint).
fn box_fit(fp: &Footprint) -> f32 {
    let [a, b] = [fp.d_dx, fp.d_dy];
    let area = (a[0] * b[1] - a[1] * b[0]).abs();
    let bbox = (a[0].abs() + b[0].abs()) * (a[1].abs() + b[1].abs());
    let fit = area / bbox;
    if fit.is_finite() { fit } else { 0.0 }
}

impl Kernel for Auto {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs {
            sat: self.level > 0,
            ..Needs::default()
        }
    }

    fn sample(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        match self.choose(fp) {
            Choice::Bilinear => bilinear(&tex.texture, wrap, fp.s, fp.t),
            Choice::Sat => Sat.sample(tex, wrap, fp),
            Choice::Super => SUPER.sample(tex, wrap, fp),
            Choice::Jitter => JITTER.sample(tex, wrap, fp),
            Choice::Adaptive => SatAdaptive.sample(tex, wrap, fp),
        }
    }

    fn mean(&self, tex: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        match self.choose(fp) {
            Choice::Bilinear => bilinear_mean(&tex.texture, wrap, fp.s, fp.t),
            Choice::Sat => Sat.mean(tex, wrap, fp),
            Choice::Super => SUPER.mean(tex, wrap, fp),
            Choice::Jitter => JITTER.mean(tex, wrap, fp),
            Choice::Adaptive => SatAdaptive.mean(tex, wrap, fp),
        }
    }

    /// A chunk that chose one filter takes its vector path whole.
    #[inline]
    fn lanes(&self, _: &Tables) -> usize {
        crate::sample::simd::batch_lanes()
    }

    fn sample_batch(&self, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        const CHUNK: usize = 64;
        for (fps, out) in fps.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            let mut choice = [Choice::Bilinear; CHUNK];
            let mut seen = 0u8;
            for (c, fp) in choice.iter_mut().zip(fps) {
                *c = self.choose(fp);
                seen |= 1 << *c as u8;
            }
            if seen.count_ones() == 1 {
                // One filter for the whole chunk (the common case in a
                // coherent region): no sorting out.
                batch(choice[0], tex, wrap, fps, out);
                continue;
            }
            let choice = &choice[..fps.len()];
            // One filter at a time over the footprints that chose it.
            let mut part = [Footprint::default(); CHUNK];
            let mut got = [[0u8; 3]; CHUNK];
            let mut index = [0usize; CHUNK];
            for which in Choice::ALL
                .into_iter()
                .filter(|&c| seen & 1 << c as u8 != 0)
            {
                let mut n = 0;
                for (i, (c, fp)) in choice.iter().zip(fps).enumerate() {
                    if *c == which {
                        part[n] = *fp;
                        index[n] = i;
                        n += 1;
                    }
                }
                let (p, g) = (&part[..n], &mut got[..n]);
                batch(which, tex, wrap, p, g);
                for (&i, g) in index[..n].iter().zip(g.iter()) {
                    out[i] = *g;
                }
            }
        }
    }
}

/// The footprints `fps` through the chosen filter's batch path.
fn batch(which: Choice, tex: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    match which {
        Choice::Bilinear => Bilinear.sample_batch(tex, wrap, fps, out),
        Choice::Sat => Sat.sample_batch(tex, wrap, fps, out),
        Choice::Super => SUPER.sample_batch(tex, wrap, fps, out),
        Choice::Jitter => JITTER.sample_batch(tex, wrap, fps, out),
        Choice::Adaptive => SatAdaptive.sample_batch(tex, wrap, fps, out),
    }
}

#[cfg(test)]
mod tests {
    use super::{Auto, Choice, anisotropy, box_fit};
    use crate::sample::Footprint;

    fn fp(d_dx: [f32; 2], d_dy: [f32; 2]) -> Footprint {
        Footprint {
            s: 100.5,
            t: 50.25,
            d_dx,
            d_dy,
        }
    }

    #[test]
    fn shape_measures() {
        let (c, s) = (
            std::f32::consts::FRAC_1_SQRT_2,
            std::f32::consts::FRAC_1_SQRT_2,
        );
        assert_eq!(box_fit(&fp([4.0, 0.0], [0.0, 9.0])), 1.0);
        assert!((box_fit(&fp([4.0 * c, 4.0 * s], [-4.0 * s, 4.0 * c])) - 0.5).abs() < 1e-6);
        assert_eq!(box_fit(&fp([0.0, 0.0], [0.0, 0.0])), 0.0);
        assert!((anisotropy(&fp([4.0, 0.0], [0.0, 16.0])) - 4.0).abs() < 1e-6);
        assert_eq!(anisotropy(&fp([4.0, 4.0], [8.0, 8.0])), f32::INFINITY);
    }

    #[test]
    fn each_level_picks_as_its_table_says() {
        let (c, s) = (0.8f32, 0.6f32); // a rotation by about 37°
        let rot = |w: f32, h: f32| fp([w * c, w * s], [-h * s, h * c]);
        let magnified = fp([0.5, 0.0], [0.0, 0.7]);
        let iso_aligned = fp([4.0, 0.0], [0.0, 4.0]);
        let iso_rotated = rot(4.0, 4.0);
        let aniso_aligned = fp([4.0, 0.0], [0.0, 24.0]);
        let aniso_rotated = rot(4.0, 12.0);
        let long_rotated = rot(4.0, 40.0);
        let long_aligned = fp([4.0, 0.0], [0.0, 64.0]);
        use Choice::{Adaptive, Bilinear, Jitter, Sat, Super};
        let cases = [
            (0, [Bilinear; 7]),
            (1, [Bilinear, Sat, Sat, Sat, Sat, Sat, Sat]),
            (2, [Bilinear, Sat, Sat, Sat, Sat, Sat, Sat]),
            (3, [Bilinear, Sat, Super, Sat, Jitter, Jitter, Sat]),
            (4, [Bilinear, Super, Super, Super, Super, Adaptive, Sat]),
        ];
        let fps = [
            magnified,
            iso_aligned,
            iso_rotated,
            aniso_aligned,
            aniso_rotated,
            long_rotated,
            long_aligned,
        ];
        for (level, want) in cases {
            for (k, (f, w)) in fps.iter().zip(want).enumerate() {
                assert!(
                    Auto { level }.choose(f) == w,
                    "level {level}, footprint {k}"
                );
            }
        }
    }
}
