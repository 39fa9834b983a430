//! Williams's pyramid: level l + 1 halves level l (sides floored, at least
//! 1), each texel the rounded mean of the level below over its own area:
//! the 2×2 block beneath it along an even side, and along an odd side of
//! 2n + 1 texels the three texels its 1/n-wider interval overlaps, weighted
//! by the overlaps (n − i, n, i + 1)/(2n + 1) — the box filter of
//! non-power-of-two mipmaps, so that every level covers the base exactly.
//! Means round to nearest, a tie up or down by the new texel's parity
//! ((i + k) odd up), so that the levels carry no bias.

use crate::texture::{Texture, pack};

/// Levels 1, 2, … of a texture (level 0 is the texture itself).
#[derive(Clone, Debug, PartialEq)]
pub struct MipPyramid {
    levels: Vec<Texture>,
    /// The base's sides, and for each level (0 the base) the factors that
    /// take base-texel coordinates to its texels, divided once here.
    base: [u32; 2],
    scales: Vec<[f32; 2]>,
}

/// The texels of a side of `n` texels that texel `i` one level down
/// covers, with their integer weights, and the weights' sum: (2i, 2i + 1)
/// each 1 of 2 for an even side; (2i, 2i + 1, 2i + 2) weighted n' − i,
/// n', i + 1 of 2n' + 1 for an odd side of 2n' + 1; the one texel of a
/// side of 1.
fn taps(i: u32, n: u32) -> ([(u32, u64); 3], u64) {
    if n == 1 {
        return ([(0, 1), (0, 0), (0, 0)], 1);
    }
    let j = 2 * i;
    if n.is_multiple_of(2) {
        return ([(j, 1), (j + 1, 1), (j, 0)], 2);
    }
    let half = u64::from(n / 2);
    let i = u64::from(i);
    ([(j, half - i), (j + 1, half), (j + 2, i + 1)], u64::from(n))
}

/// v/d rounded to the nearest integer, a tie up if `up`: rounding ties
/// always up (a 2×2 sum ≡ 2 mod 4, a quarter of all texels) would brighten
/// every level by 1/8 of a level on average, and the levels compound;
/// ties to even do no better where a level is all ties (a checker's
/// 127.5 grey stays 128 down the pyramid). Alternating by texel parity
/// keeps a level's mean that of the level below.
fn round_tie(v: u64, d: u64, up: bool) -> u64 {
    let (q, r) = (v / d, v % d);
    if 2 * r > d || (2 * r == d && up) {
        q + 1
    } else {
        q
    }
}

/// One level down from a `width × height` grid (rows bottom first) whose
/// texel (i, k) is `at(i, k)`: each new texel the rounded mean of the
/// texels beneath its area (see the module doc); returns the new sides
/// and texels, rows bottom first.
pub(crate) fn halve<T>(
    width: u32,
    height: u32,
    at: impl Fn(u32, u32) -> [u32; 3],
    make: impl Fn([u32; 3]) -> T,
) -> (u32, u32, Vec<T>) {
    let (w, h) = ((width / 2).max(1), (height / 2).max(1));
    let mut out = Vec::with_capacity(w as usize * h as usize);
    for k in 0..h {
        let (rows, dy) = taps(k, height);
        for i in 0..w {
            let (cols, dx) = taps(i, width);
            let mut sum = [0u64; 3];
            for &(b, wy) in rows.iter().filter(|t| t.1 > 0) {
                for &(a, wx) in cols.iter().filter(|t| t.1 > 0) {
                    let c = at(a, b);
                    for ch in 0..3 {
                        sum[ch] += u64::from(c[ch]) * wx * wy;
                    }
                }
            }
            let d = dx * dy;
            let up = (i + k) % 2 == 1;
            out.push(make(sum.map(|v| round_tie(v, d, up) as u32)));
        }
    }
    (w, h, out)
}

/// One level down: the rounded mean of each 2×2 block.
fn half(t: &Texture) -> Texture {
    let (w, h, words) = halve(
        t.width(),
        t.height(),
        |i, k| t.texel(i, k).map(u32::from),
        |c| pack(c.map(|v| v as u8)),
    );
    Texture::from_words(w, h, words)
}

/// The sides of levels 1, 2, … of a `w × h` texture, down to 1×1, as
/// [`halve`] makes them.
pub(crate) fn level_sides(w: u32, h: u32) -> impl Iterator<Item = (u32, u32)> {
    std::iter::successors(Some((w, h)), |&(w, h)| {
        (w > 1 || h > 1).then(|| ((w / 2).max(1), (h / 2).max(1)))
    })
    .skip(1)
}

impl MipPyramid {
    /// Heap bytes [`MipPyramid::new`] takes for a `w × h` base.
    pub(crate) fn bytes_for(w: u32, h: u32) -> u64 {
        level_sides(w, h)
            .map(|(a, b)| 4 * u64::from(a) * u64::from(b))
            .sum()
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> u64 {
        self.levels.iter().map(Texture::heap_bytes).sum()
    }

    /// Builds every level down to 1×1.
    #[must_use]
    pub fn new(base: &Texture) -> Self {
        let mut levels: Vec<Texture> = Vec::new();
        loop {
            let last = levels.last().unwrap_or(base);
            if last.width() == 1 && last.height() == 1 {
                break;
            }
            let next = half(last);
            levels.push(next);
        }
        Self::from_levels([base.width(), base.height()], levels)
    }

    /// The pyramid of the given levels 1, 2, … (each half the one before)
    /// of a base with sides `base`.
    pub(crate) fn from_levels(base: [u32; 2], levels: Vec<Texture>) -> Self {
        let sides = std::iter::once(base).chain(levels.iter().map(|t| [t.width(), t.height()]));
        let scales = sides
            .map(|[w, h]| [w as f32 / base[0] as f32, h as f32 / base[1] as f32])
            .collect();
        Self {
            levels,
            base,
            scales,
        }
    }

    /// Level `l` (0 is `base`), clamped to the coarsest.
    #[must_use]
    pub fn level<'a>(&'a self, base: &'a Texture, l: usize) -> &'a Texture {
        match l {
            0 => base,
            _ => &self.levels[(l - 1).min(self.levels.len().saturating_sub(1))],
        }
    }

    /// Level `l` (0 is `base`) and the factors that take base-texel
    /// coordinates to its texels.
    #[must_use]
    pub fn scaled_level<'a>(&'a self, base: &'a Texture, l: usize) -> (&'a Texture, [f32; 2]) {
        debug_assert_eq!(
            [base.width(), base.height()],
            self.base,
            "not this pyramid's base"
        );
        (self.level(base, l), self.scales[l.min(self.levels.len())])
    }

    /// Number of levels, the base included.
    #[must_use]
    pub fn len(&self) -> usize {
        self.levels.len() + 1
    }

    /// Always false: a pyramid has its base.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }
}
