//! `adaptive`: a palette chosen for the image — Wu's variance-minimising
//! cuts of the colour cube (Wu 1991, on a 32³ histogram of moments), then
//! Lloyd (k-means) rounds on the image's distinct colours at full
//! precision, each colour moved to its nearest entry and each entry to
//! the mean of its colours (integer sums, rounded half up), the nearest
//! entries found on the coarse grid, prepared only where the colours are.
//! (Gathering colours in 6-bit buckets first is a third faster but loses
//! 0.1 dB, which drops chelsea below pngquant.) Deterministic: fixed
//! order, integer arithmetic after Wu's f64 moments.

use super::nearest::{Cells, Grid, Nearest};
use crate::texture::pack;

/// Lloyd rounds after Wu's cuts.
pub const ROUNDS: usize = 4;

/// Bins per axis of Wu's histogram (5 bits), plus the zero border.
const B: usize = 33;

/// Cumulative moments over the histogram, `B³` each.
struct Moments {
    w: Vec<f64>,
    r: Vec<f64>,
    g: Vec<f64>,
    b: Vec<f64>,
    q: Vec<f64>,
}

#[inline]
fn at(r: usize, g: usize, b: usize) -> usize {
    (r * B + g) * B + b
}

/// A box of bins (r0, r1] × (g0, g1] × (b0, b1].
#[derive(Clone, Copy, Default)]
struct Cube {
    lo: [usize; 3],
    hi: [usize; 3],
}

impl Moments {
    fn new(colours: &[([u8; 3], u32)]) -> Self {
        let n = B * B * B;
        let mut m = Self {
            w: vec![0.0; n],
            r: vec![0.0; n],
            g: vec![0.0; n],
            b: vec![0.0; n],
            q: vec![0.0; n],
        };
        for &(c, count) in colours {
            let i = at(
                usize::from(c[0] >> 3) + 1,
                usize::from(c[1] >> 3) + 1,
                usize::from(c[2] >> 3) + 1,
            );
            let (k, [r, g, b]) = (f64::from(count), c.map(f64::from));
            m.w[i] += k;
            m.r[i] += k * r;
            m.g[i] += k * g;
            m.b[i] += k * b;
            m.q[i] += k * (r * r + g * g + b * b);
        }
        // Prefix sums along each axis.
        for table in [&mut m.w, &mut m.r, &mut m.g, &mut m.b, &mut m.q] {
            for r in 1..B {
                for g in 1..B {
                    for b in 1..B {
                        table[at(r, g, b)] += table[at(r, g, b - 1)];
                    }
                }
            }
            for r in 1..B {
                for b in 1..B {
                    for g in 1..B {
                        table[at(r, g, b)] += table[at(r, g - 1, b)];
                    }
                }
            }
            for g in 1..B {
                for b in 1..B {
                    for r in 1..B {
                        table[at(r, g, b)] += table[at(r - 1, g, b)];
                    }
                }
            }
        }
        m
    }

    /// Σ of a table over the cube.
    fn vol(t: &[f64], c: &Cube) -> f64 {
        let ([r0, g0, b0], [r1, g1, b1]) = (c.lo, c.hi);
        t[at(r1, g1, b1)] - t[at(r1, g1, b0)] - t[at(r1, g0, b1)] + t[at(r1, g0, b0)]
            - t[at(r0, g1, b1)]
            + t[at(r0, g1, b0)]
            + t[at(r0, g0, b1)]
            - t[at(r0, g0, b0)]
    }

    /// The four moments (w, r, g, b) of a cube.
    fn sums(&self, c: &Cube) -> [f64; 4] {
        [
            Self::vol(&self.w, c),
            Self::vol(&self.r, c),
            Self::vol(&self.g, c),
            Self::vol(&self.b, c),
        ]
    }

    /// Σ |x − mean|² over the cube's colours.
    fn variance(&self, c: &Cube) -> f64 {
        let [w, r, g, b] = self.sums(c);
        if w <= 0.0 {
            return 0.0;
        }
        Self::vol(&self.q, c) - (r * r + g * g + b * b) / w
    }

    /// The best cut of `c` along `axis`: the position and the score
    /// Σ over both halves of |Σx|²/w (larger is less variance).
    fn best_cut(&self, c: &Cube, axis: usize) -> Option<(usize, f64)> {
        let whole = self.sums(c);
        let mut best: Option<(usize, f64)> = None;
        for cut in c.lo[axis] + 1..c.hi[axis] {
            let mut half = *c;
            half.hi[axis] = cut;
            let low = self.sums(&half);
            let high = [0, 1, 2, 3].map(|k| whole[k] - low[k]);
            if low[0] <= 0.0 || high[0] <= 0.0 {
                continue;
            }
            let score = |s: [f64; 4]| (s[1] * s[1] + s[2] * s[2] + s[3] * s[3]) / s[0];
            let total = score(low) + score(high);
            if best.is_none_or(|(_, b)| total > b) {
                best = Some((cut, total));
            }
        }
        best
    }
}

/// Wu's palette of at most `k` entries for the weighted colours.
fn wu(colours: &[([u8; 3], u32)], k: usize) -> Vec<[u8; 3]> {
    let m = Moments::new(colours);
    let mut cubes = vec![Cube {
        lo: [0; 3],
        hi: [B - 1; 3],
    }];
    let mut variance = vec![m.variance(&cubes[0])];
    while cubes.len() < k {
        // The cube of largest variance that can still be cut.
        let Some((i, _)) = variance
            .iter()
            .enumerate()
            .filter(|(_, v)| **v > 0.0)
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
        else {
            break;
        };
        let c = cubes[i];
        let cut = (0..3)
            .filter_map(|axis| m.best_cut(&c, axis).map(|(at, s)| (axis, at, s)))
            .max_by(|a, b| a.2.total_cmp(&b.2).then(b.0.cmp(&a.0)));
        let Some((axis, pos, _)) = cut else {
            variance[i] = 0.0;
            continue;
        };
        let (mut low, mut high) = (c, c);
        low.hi[axis] = pos;
        high.lo[axis] = pos;
        cubes[i] = low;
        variance[i] = m.variance(&low);
        cubes.push(high);
        variance.push(m.variance(&high));
    }
    cubes
        .iter()
        .filter_map(|c| {
            let [w, r, g, b] = m.sums(c);
            (w > 0.0).then(|| [r, g, b].map(|v| (v / w).round().clamp(0.0, 255.0) as u8))
        })
        .collect()
}

/// The image's distinct colours with their counts, in order of first
/// appearance: an open-addressing table keyed by the 24-bit colour, at
/// most half full.
fn distinct(rgb: &[[u8; 3]]) -> Vec<([u8; 3], u32)> {
    let slots = (2 * rgb.len()).next_power_of_two().clamp(1024, 1 << 25);
    let (mask, shift) = (slots - 1, 64 - slots.trailing_zeros());
    // Slot: colour + 1 (0 empty) and its place in `out`.
    let mut table = vec![(0u32, 0u32); slots];
    let mut out: Vec<([u8; 3], u32)> = Vec::new();
    for &c in rgb {
        let key = pack(c) + 1;
        // Fibonacci hashing: the product's high bits.
        let mut h = (u64::from(key).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> shift) as usize;
        loop {
            match table[h] {
                (0, _) => {
                    table[h] = (key, out.len() as u32);
                    out.push((c, 1));
                    break;
                }
                (k, i) if k == key => {
                    out[i as usize].1 += 1;
                    break;
                }
                _ => h = (h + 1) & mask,
            }
        }
    }
    out
}

/// A palette for `rgb` of at most `k` (1–256) entries, and how many it
/// has: the image's own colours when there are at most `k`, else Wu's
/// cuts refined by [`ROUNDS`] Lloyd rounds.
#[must_use]
pub fn palette(rgb: &[[u8; 3]], k: usize) -> ([[u8; 3]; 256], usize) {
    let k = k.clamp(1, 256);
    let colours = distinct(rgb);
    let mut clut = [[0u8; 3]; 256];
    if colours.len() <= k {
        for (e, (c, _)) in clut.iter_mut().zip(&colours) {
            *e = *c;
        }
        return (clut, colours.len().max(1));
    }
    let start = wu(&colours, k);
    let used = start.len();
    clut[..used].copy_from_slice(&start);
    let (only, cells) = (
        colours.iter().map(|c| c.0).collect::<Vec<_>>(),
        Cells::of(Grid::COARSE, colours.iter().map(|c| c.0), false),
    );
    let mut nearest = vec![0u8; only.len()];
    for _ in 0..ROUNDS {
        Nearest::with_cells(&clut, used, &cells).find_into(&only, &mut nearest);
        let mut sums = vec![[0u64; 4]; used];
        for (&k, &(c, count)) in nearest.iter().zip(&colours) {
            let s = &mut sums[usize::from(k)];
            let n = u64::from(count);
            s[0] += n;
            for ch in 0..3 {
                s[ch + 1] += n * u64::from(c[ch]);
            }
        }
        for (e, s) in clut.iter_mut().zip(&sums) {
            if s[0] > 0 {
                // The mean, rounded half up.
                *e = [1, 2, 3].map(|ch| ((2 * s[ch] + s[0]) / (2 * s[0])) as u8);
            }
        }
    }
    (clut, used)
}
