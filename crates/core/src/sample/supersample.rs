//! Supersampling (thesis §5.1): N×N bilinear samples spread over the
//! pixel's footprint parallelogram (taken as one batch), averaged — on a
//! regular grid (`super:N`) or stratified with a random offset in each
//! cell (`jitter:N`). The jitter is a hash of the pixel's texture position and
//! the sample's index, so frames stay deterministic and identical for any
//! thread count.

use super::Wrap;

use super::bilinear::{bilinear, bilinear_mean};
use super::footprint::{Footprint, clean};
use super::tables::{Kernel, Tables};
use super::{Bilinear, Samples, div_even};

/// Regular N×N supersampling.
#[derive(Clone, Copy, Debug)]
pub struct Super {
    pub(crate) n: Samples,
}

impl Super {
    /// N×N samples.
    #[must_use]
    pub const fn new(n: Samples) -> Self {
        Self { n }
    }
}

/// Stratified (jittered) N×N supersampling.
#[derive(Clone, Copy, Debug)]
pub struct Jitter {
    pub(crate) n: Samples,
}

impl Jitter {
    /// N×N samples.
    #[must_use]
    pub const fn new(n: Samples) -> Self {
        Self { n }
    }
}

/// SplitMix64: a well-mixed 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Sub-sample footprints of cell offsets `offset(i, j)` in [0, 1)² of the
/// parallelogram of a minified `fp`, `n × n` of them, handed to `each` in
/// groups of up to sixteen; returns the count.
fn sub_samples(
    fp: &Footprint,
    n: u8,
    offset: impl Fn(u32, u32) -> (f32, f32),
    mut each: impl FnMut(&[Footprint]),
) -> u32 {
    const GROUP: usize = 16;
    let (dx, dy) = (clean(fp.d_dx), clean(fp.d_dy));
    let n = u32::from(n.clamp(1, 16));
    let count = n * n;
    let mut subs = [Footprint::default(); GROUP];
    for first in (0..count).step_by(GROUP) {
        let m = (count - first).min(GROUP as u32) as usize;
        for (k, sub) in subs[..m].iter_mut().enumerate() {
            let index = first + k as u32;
            let (i, j) = (index % n, index / n);
            let (a, b) = offset(i, j);
            let (fx, fy) = (
                (i as f32 + a) / n as f32 - 0.5,
                (j as f32 + b) / n as f32 - 0.5,
            );
            sub.s = fp.s + fx * dx[0] + fy * dy[0];
            sub.t = fp.t + fx * dx[1] + fy * dy[1];
        }
        each(&subs[..m]);
    }
    count
}

/// The rounded mean of the rounded bilinear sub-samples (each group one
/// bilinear batch), ties to even: an even count of samples ties once in
/// `count` sums, and rounding those up brightened every frame by 1/(2n²)
/// of a level (+0.03 at 4×4).
fn average(
    tables: &Tables,
    wrap: Wrap,
    fp: &Footprint,
    n: u8,
    offset: impl Fn(u32, u32) -> (f32, f32),
) -> [u8; 3] {
    if !fp.is_minified() {
        return bilinear(&tables.texture, wrap, fp.s, fp.t);
    }
    let mut colors = [[0u8; 3]; 16];
    let mut acc = [0u32; 3];
    let count = sub_samples(fp, n, offset, |subs| {
        let colors = &mut colors[..subs.len()];
        Bilinear.sample_batch(tables, wrap, subs, colors);
        for c in colors.iter() {
            for ch in 0..3 {
                acc[ch] += u32::from(c[ch]);
            }
        }
    });
    acc.map(|v| div_even(v, count) as u8)
}

/// The mean of the unrounded bilinear sub-samples.
fn average_mean(
    tables: &Tables,
    wrap: Wrap,
    fp: &Footprint,
    n: u8,
    offset: impl Fn(u32, u32) -> (f32, f32),
) -> [f32; 3] {
    let tex = &tables.texture;
    if !fp.is_minified() {
        return bilinear_mean(tex, wrap, fp.s, fp.t);
    }
    let mut acc = [0f32; 3];
    let count = sub_samples(fp, n, offset, |subs| {
        for sub in subs {
            let c = bilinear_mean(tex, wrap, sub.s, sub.t);
            for ch in 0..3 {
                acc[ch] += c[ch];
            }
        }
    });
    acc.map(|v| v / count as f32)
}

/// The centres of the cells.
fn centres(_: u32, _: u32) -> (f32, f32) {
    (0.5, 0.5)
}

/// A random offset in cell (i, j), seeded by the footprint's position.
fn jittered(fp: &Footprint) -> impl Fn(u32, u32) -> (f32, f32) {
    let seed = mix((u64::from(fp.s.to_bits()) << 32) | u64::from(fp.t.to_bits()));
    move |i, j| {
        let h = mix(seed ^ (u64::from(j) << 16 | u64::from(i)));
        let unit = |bits: u64| (bits & 0xff_ffff) as f32 / (1 << 24) as f32;
        (unit(h), unit(h >> 24))
    }
}

impl Kernel for Super {
    const NEEDS_DERIVATIVES: bool = true;

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        average(tables, wrap, fp, self.n.get(), centres)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        average_mean(tables, wrap, fp, self.n.get(), centres)
    }
}

impl Kernel for Jitter {
    const NEEDS_DERIVATIVES: bool = true;

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        average(tables, wrap, fp, self.n.get(), jittered(fp))
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        average_mean(tables, wrap, fp, self.n.get(), jittered(fp))
    }
}
