//! The true nearest CLUT entry of a colour: least squared RGB distance,
//! ties to the lowest index — exact, by Heckbert's locally sorted search.
//!
//! The RGB cube is cut into cells (32³ cells of 8³ colours; 16³ of 16³
//! where building must be cheap). A cell keeps the entries whose least
//! distance to the cell is at most the least over all entries of their
//! greatest distance to it: any colour in the cell is at most that far
//! from that entry, so its nearest entry (and every entry tied with it)
//! is on the list. The list is sorted by that least distance and cut into
//! blocks of eight, weighed without branches (distance and index packed
//! in one key, so the least key is the nearest entry, lowest index
//! first); a lookup stops before a block whose least key is above the
//! best found. The thesis hashed colours to the same end; this finds the
//! same entries as a scan of all 256.
//!
//! Cells may be prepared only where given colours fall
//! ([`Nearest::for_colours`]); a colour in any other cell is weighed
//! against every entry — slower, the same answer.

#[cfg(target_arch = "x86_64")]
mod avx2;
mod build;

pub(super) use build::Cells;

/// Candidates per block.
const LANES: usize = 8;

/// How finely the cube is cut: 2^bits cells per axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Grid {
    bits: u32,
}

impl Grid {
    /// 16³ cells: about a fifth of the fine grid's cost to build, lookups
    /// up to twice as slow where entries crowd.
    pub(super) const COARSE: Self = Self { bits: 4 };
    /// 32³ cells.
    pub(super) const FINE: Self = Self { bits: 5 };

    fn per_axis(self) -> usize {
        1 << self.bits
    }

    fn cube(self) -> usize {
        1 << (3 * self.bits)
    }

    /// Colour values per cell per axis.
    fn side(self) -> i32 {
        256 >> self.bits
    }

    /// The cell of a colour.
    #[inline(always)]
    fn cell_of(self, c: [u8; 3]) -> usize {
        let k = c.map(|v| usize::from(v) >> (8 - self.bits));
        (k[0] << (2 * self.bits)) | (k[1] << self.bits) | k[2]
    }
}

/// Eight candidates, laid out for 16-bit multiply-adds: (r, g) pairs and
/// (b, CLUT index) pairs.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
struct Block {
    rg: [i16; 2 * LANES],
    bk: [i16; 2 * LANES],
}

/// A CLUT prepared for nearest-entry lookups.
#[derive(Clone, Debug)]
pub struct Nearest {
    clut: [[u8; 3]; 256],
    /// Number of entries in use (the first `used` of the CLUT).
    used: usize,
    grid: Grid,
    /// Per cell, its blocks in `blocks`; a cell not prepared has the
    /// first blocks, every entry in use.
    range: Vec<(u32, u32)>,
    blocks: Vec<Block>,
    /// Per block, the least key it can hold: its first entry's least
    /// distance to the cell · 256 (0 for the blocks of every entry).
    least: Vec<u32>,
}

/// The least key — squared distance · 256 + index — of a block's
/// candidates for `c`.
#[inline(always)]
fn block_min(block: &Block, c: [i32; 3]) -> u32 {
    let mut best = u32::MAX;
    for j in 0..LANES {
        let dr = i32::from(block.rg[2 * j]) - c[0];
        let dg = i32::from(block.rg[2 * j + 1]) - c[1];
        let db = i32::from(block.bk[2 * j]) - c[2];
        let d = (dr * dr + dg * dg + db * db) as u32;
        best = best.min(d << 8 | block.bk[2 * j + 1] as u32);
    }
    best
}

/// Whether this CPU runs the AVX2 builds (the crate's one check).
pub(super) fn avx2() -> bool {
    crate::sample::simd::avx2()
}

impl Nearest {
    /// Prepares the first `used` entries of `clut` (1 to 256; the rest
    /// are never returned) for lookups of any colour.
    ///
    /// # Panics
    /// If `used` is 0 or over 256.
    #[must_use]
    pub fn new(clut: &[[u8; 3]; 256], used: usize) -> Self {
        Self::with_cells(clut, used, &Cells::all(Grid::FINE))
    }

    /// As [`Nearest::new`], with the cells prepared only where `colours`
    /// fall — and around them, one cell each way, with `neighbours` (for
    /// dithered colours, which stray). A lookup elsewhere is as exact and
    /// slower.
    ///
    /// # Panics
    /// If `used` is 0 or over 256.
    #[must_use]
    pub fn for_colours(
        clut: &[[u8; 3]; 256],
        used: usize,
        colours: impl IntoIterator<Item = [u8; 3]>,
        neighbours: bool,
    ) -> Self {
        Self::with_cells(clut, used, &Cells::of(Grid::FINE, colours, neighbours))
    }

    /// As [`Nearest::new`], with only `cells` prepared.
    ///
    /// # Panics
    /// If `used` is 0 or over 256.
    pub(super) fn with_cells(clut: &[[u8; 3]; 256], used: usize, cells: &Cells) -> Self {
        assert!((1..=256).contains(&used), "a CLUT of 1 to 256 entries");
        let mut n = Self {
            clut: *clut,
            used,
            grid: cells.grid,
            range: Vec::new(),
            blocks: Vec::new(),
            least: Vec::new(),
        };
        let every: Vec<u32> = (0..used as u32).collect();
        build::push_blocks(&clut[..used], &every, &mut n.blocks, &mut n.least);
        n.least.fill(0);
        n.range = vec![(0, n.blocks.len() as u32); cells.grid.cube()];
        if avx2() {
            // SAFETY: the CPU has AVX2.
            #[cfg(target_arch = "x86_64")]
            unsafe {
                build::prepare_avx2(&mut n, cells);
            }
        } else {
            build::prepare(&mut n, cells);
        }
        n
    }

    /// Entries in use.
    #[must_use]
    pub fn used(&self) -> usize {
        self.used
    }

    /// The index of the entry nearest to `c` (lowest index on ties).
    #[inline(always)]
    #[must_use]
    pub fn find(&self, c: [u8; 3]) -> u8 {
        let (a, b) = self.range[self.grid.cell_of(c)];
        let (a, b) = (a as usize, b as usize);
        let p = c.map(i32::from);
        let mut best = u32::MAX;
        for (block, &floor) in self.blocks[a..b].iter().zip(&self.least[a..b]) {
            // Every later key is at least `floor` (a tie may still come at
            // equal distance, with a higher index).
            if floor > best {
                break;
            }
            best = best.min(block_min(block, p));
        }
        (best & 255) as u8
    }

    /// [`Nearest::find`] of each colour, into `out` (as many as both
    /// have), with AVX2 when the CPU has it.
    pub fn find_into(&self, colours: &[[u8; 3]], out: &mut [u8]) {
        if avx2() {
            // SAFETY: the CPU has AVX2.
            #[cfg(target_arch = "x86_64")]
            unsafe {
                avx2::find_all(self, colours, out);
            }
        } else {
            for (o, &c) in out.iter_mut().zip(colours) {
                *o = self.find(c);
            }
        }
    }

    /// The nearest entry by a scan of every entry in use: the definition,
    /// for tests and as a reference.
    #[must_use]
    pub fn find_by_scan(&self, c: [u8; 3]) -> u8 {
        let p = c.map(i32::from);
        let mut best = (i32::MAX, 0u8);
        for (k, e) in self.clut[..self.used].iter().enumerate() {
            let d = [0, 1, 2].map(|ch| p[ch] - i32::from(e[ch]));
            let d = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if d < best.0 {
                best = (d, k as u8);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::{Cells, Grid, Nearest};

    /// The coarse grid (the integration tests cover the fine one) finds
    /// the entries of a scan, on a crowded palette and a spread one.
    #[test]
    fn the_coarse_grid_finds_the_nearest_entries() {
        let mut x = 0x9e37_79b9u32;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x
        };
        let spread: [[u8; 3]; 256] = std::array::from_fn(|_| [0; 3].map(|_: u8| next() as u8));
        let crowded: [[u8; 3]; 256] =
            std::array::from_fn(|k| [100 + (k % 7) as u8, 90 + (k / 7 % 6) as u8, (k / 42) as u8]);
        for clut in [spread, crowded] {
            let n = Nearest::with_cells(&clut, 256, &Cells::all(Grid::COARSE));
            let colours: Vec<[u8; 3]> = (0..40_000)
                .map(|_| [0; 3].map(|_: u8| next() as u8))
                .collect();
            let mut got = vec![0; colours.len()];
            n.find_into(&colours, &mut got);
            for (&c, &k) in colours.iter().zip(&got) {
                assert_eq!(n.find(c), n.find_by_scan(c), "{c:?}");
                assert_eq!(k, n.find_by_scan(c), "{c:?}");
            }
        }
    }
}
