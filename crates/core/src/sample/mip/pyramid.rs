//! Williams's pyramid: level l + 1 halves level l (sides floored, at least
//! 1), each texel the rounded mean of the 2×2 below it, the last row or
//! column repeated for odd sides.

use crate::texture::{Texture, pack};

/// Levels 1, 2, … of a texture (level 0 is the texture itself).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MipPyramid {
    levels: Vec<Texture>,
}

/// One level down from a `width × height` grid (rows bottom first) whose
/// texel (i, k) is `at(i, k)`: the rounded mean of each 2×2 block, the
/// last row or column repeated for odd sides; returns the new sides and
/// texels, rows bottom first.
pub(crate) fn halve<T>(
    width: u32,
    height: u32,
    at: impl Fn(u32, u32) -> [u32; 3],
    make: impl Fn([u32; 3]) -> T,
) -> (u32, u32, Vec<T>) {
    let (w, h) = ((width / 2).max(1), (height / 2).max(1));
    let mut out = Vec::with_capacity(w as usize * h as usize);
    for k in 0..h {
        for i in 0..w {
            let (i0, k0) = (2 * i, 2 * k);
            let (i1, k1) = ((i0 + 1).min(width - 1), (k0 + 1).min(height - 1));
            let c = [(i0, k0), (i1, k0), (i0, k1), (i1, k1)].map(|(a, b)| at(a, b));
            out.push(make(
                [0, 1, 2].map(|ch| (c[0][ch] + c[1][ch] + c[2][ch] + c[3][ch] + 2) / 4),
            ));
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
        Self { levels }
    }

    /// The pyramid of the given levels 1, 2, … (each half the one before).
    pub(crate) fn from_levels(levels: Vec<Texture>) -> Self {
        Self { levels }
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
        let tex = self.level(base, l);
        let scale = [
            tex.width() as f32 / base.width() as f32,
            tex.height() as f32 / base.height() as f32,
        ];
        (tex, scale)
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
