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
use crate::texture::{pack, unpack};

/// Lloyd rounds after Wu's cuts.
pub const ROUNDS: usize = 4;

/// Bins per axis of Wu's histogram (5 bits), plus the zero border.
const B: usize = 33;

/// Cumulative moments over the histogram, `B³` each: (w, Σr, Σg, Σb) per
/// bin side by side (one cache line a corner), and Σ|x|². All are sums of
/// integers below 2⁵³, so every sum and difference of them is exact.
struct Moments {
    m: Vec<Four>,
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

/// Prefix sums of a `B³` table along each axis: within each row (b),
/// then row onto row (g), then plane onto plane (r).
fn cumulate<T: Copy + std::ops::AddAssign>(table: &mut [T]) {
    for row in table.chunks_exact_mut(B) {
        for b in 1..B {
            let prev = row[b - 1];
            row[b] += prev;
        }
    }
    add_onto_next(table, B);
    add_onto_next(table, B * B);
}

/// Adds each run of `len` items of `table` onto the next, within each
/// `B · len` group (so that runs do not cross a plane).
fn add_onto_next<T: Copy + std::ops::AddAssign>(table: &mut [T], len: usize) {
    for group in table.chunks_exact_mut(B * len) {
        for k in 1..B {
            let (done, rest) = group.split_at_mut(k * len);
            for (x, &prev) in rest[..len].iter_mut().zip(&done[(k - 1) * len..]) {
                *x += prev;
            }
        }
    }
}

/// Four moments, added lane by lane.
#[derive(Clone, Copy, Default)]
struct Four([f64; 4]);

impl std::ops::AddAssign for Four {
    fn add_assign(&mut self, o: Self) {
        for k in 0..4 {
            self.0[k] += o.0[k];
        }
    }
}

impl Moments {
    fn new(colours: &[([u8; 3], u32)]) -> Self {
        let n = B * B * B;
        let (mut m, mut q) = (vec![Four::default(); n], vec![0.0; n]);
        for &(c, count) in colours {
            let i = at(
                usize::from(c[0] >> 3) + 1,
                usize::from(c[1] >> 3) + 1,
                usize::from(c[2] >> 3) + 1,
            );
            let (k, [r, g, b]) = (f64::from(count), c.map(f64::from));
            m[i] += Four([k, k * r, k * g, k * b]);
            q[i] += k * (r * r + g * g + b * b);
        }
        cumulate(&mut m);
        cumulate(&mut q);
        Self { m, q }
    }

    /// Σ of the squares over the cube.
    fn vol_q(&self, c: &Cube) -> f64 {
        let ([r0, g0, b0], [r1, g1, b1]) = (c.lo, c.hi);
        let t = &self.q;
        t[at(r1, g1, b1)] - t[at(r1, g1, b0)] - t[at(r1, g0, b1)] + t[at(r1, g0, b0)]
            - t[at(r0, g1, b1)]
            + t[at(r0, g1, b0)]
            + t[at(r0, g0, b1)]
            - t[at(r0, g0, b0)]
    }

    /// The four moments (w, r, g, b) of the cube's bins up to `pos` along
    /// `axis` from the histogram's start (the cube's other two sides).
    #[inline]
    fn slab(&self, c: &Cube, axis: usize, pos: usize) -> [f64; 4] {
        let ([r0, g0, b0], [r1, g1, b1]) = (c.lo, c.hi);
        let [p, n0, n1, m0] = match axis {
            0 => [
                at(pos, g1, b1),
                at(pos, g1, b0),
                at(pos, g0, b1),
                at(pos, g0, b0),
            ],
            1 => [
                at(r1, pos, b1),
                at(r1, pos, b0),
                at(r0, pos, b1),
                at(r0, pos, b0),
            ],
            _ => [
                at(r1, g1, pos),
                at(r1, g0, pos),
                at(r0, g1, pos),
                at(r0, g0, pos),
            ],
        };
        let t = &self.m;
        [0, 1, 2, 3].map(|k| t[p].0[k] - t[n0].0[k] - t[n1].0[k] + t[m0].0[k])
    }

    /// The four moments (w, r, g, b) of a cube.
    fn sums(&self, c: &Cube) -> [f64; 4] {
        let (top, bottom) = (self.slab(c, 0, c.hi[0]), self.slab(c, 0, c.lo[0]));
        [0, 1, 2, 3].map(|k| top[k] - bottom[k])
    }

    /// Σ |x − mean|² over the cube's colours.
    fn variance(&self, c: &Cube) -> f64 {
        let [w, r, g, b] = self.sums(c);
        if w <= 0.0 {
            return 0.0;
        }
        self.vol_q(c) - (r * r + g * g + b * b) / w
    }

    /// The best cut of `c` along `axis`: the position and the score
    /// Σ over both halves of |Σx|²/w (larger is less variance).
    fn best_cut(&self, c: &Cube, axis: usize) -> Option<(usize, f64)> {
        let whole = self.sums(c);
        let bottom = self.slab(c, axis, c.lo[axis]);
        let mut best: Option<(usize, f64)> = None;
        for cut in c.lo[axis] + 1..c.hi[axis] {
            let top = self.slab(c, axis, cut);
            let low = [0, 1, 2, 3].map(|k| top[k] - bottom[k]);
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

/// The image's distinct colours with their counts, in ascending order of
/// their packed words: the packed colours radix-sorted, 12 bits a pass
/// (no table to hash into, two sequential passes), then each run counted.
fn distinct(rgb: &[[u8; 3]]) -> Vec<([u8; 3], u32)> {
    const BUCKETS: usize = 1 << 12;
    let (mut low, mut high) = (vec![0usize; BUCKETS], vec![0usize; BUCKETS]);
    let mut keys: Vec<u32> = rgb
        .iter()
        .map(|&c| {
            let key = pack(c);
            low[key as usize % BUCKETS] += 1;
            high[key as usize / BUCKETS] += 1;
            key
        })
        .collect();
    // Bucket counts to first places.
    for counts in [&mut low, &mut high] {
        let mut at = 0;
        for c in counts.iter_mut() {
            (*c, at) = (at, at + *c);
        }
    }
    let mut by_low = vec![0u32; keys.len()];
    for &key in &keys {
        let place = &mut low[key as usize % BUCKETS];
        by_low[*place] = key;
        *place += 1;
    }
    for &key in &by_low {
        let place = &mut high[key as usize / BUCKETS];
        keys[*place] = key;
        *place += 1;
    }
    // Runs counted without a branch, in place: a new colour moves on to
    // the next place (in `keys`; its count in `by_low`).
    let Some(&first) = keys.first() else {
        return Vec::new();
    };
    let (mut at, mut last) = (0, first);
    by_low[0] = 0;
    for i in 0..keys.len() {
        let key = keys[i];
        let new = usize::from(key != last);
        at += new;
        last = key;
        keys[at] = key;
        // All ones to keep the count, zero to start one (saturating: a
        // colour seen 2³² times counts as 2³² − 1).
        let keep = (new as u32).wrapping_sub(1);
        by_low[at] = (by_low[at] & keep).saturating_add(1);
    }
    keys[..=at]
        .iter()
        .zip(&by_low)
        .map(|(&key, &n)| (unpack(key), n))
        .collect()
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
    let only: Vec<[u8; 3]> = colours.iter().map(|c| c.0).collect();
    let cells = Cells::of(Grid::COARSE, only.iter().copied(), false);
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

#[cfg(test)]
mod tests {
    use super::distinct;
    use std::collections::BTreeMap;

    /// Distinct colours and counts equal a count in an ordered map, on
    /// runs, repeats and colours that differ in one channel only.
    #[test]
    fn distinct_colours_are_counted_exactly() {
        let mut x = 0x2545_f491u32;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x
        };
        let mut rgb: Vec<[u8; 3]> = (0..50_000)
            .map(|_| {
                let v = next();
                [v as u8, (v >> 8) as u8 & 0x0f, (v >> 16) as u8 & 0x3f]
            })
            .collect();
        rgb.extend([[7, 7, 7]; 300]);
        rgb.extend([[0, 0, 0], [255, 255, 255], [0, 0, 1], [1, 0, 0]]);
        let mut want: BTreeMap<u32, u32> = BTreeMap::new();
        for c in &rgb {
            *want.entry(crate::texture::pack(*c)).or_default() += 1;
        }
        let got = distinct(&rgb);
        assert_eq!(got.len(), want.len());
        for ((c, n), (&key, &m)) in got.iter().zip(&want) {
            assert_eq!((crate::texture::pack(*c), *n), (key, m));
        }
        assert!(distinct(&[]).is_empty());
    }
}
