//! The true nearest CLUT entry of a colour: least squared RGB distance,
//! ties to the lowest index — exact, by Heckbert's locally sorted search.
//!
//! The RGB cube is cut into 32³ cells of 8³ colours. A cell keeps, in
//! index order, the entries whose least distance to the cell is at most
//! the least over all entries of their greatest distance to it: any
//! colour in the cell is at most that far from that entry, so its nearest
//! entry (and every entry tied with it) is on the list. A lookup scans
//! one short list with integer distances. The thesis hashed colours to
//! the same end; this finds the same entries as a scan of all 256.

/// Cells per axis.
const CELLS: usize = 32;
/// Colour values per cell per axis.
const SIDE: i32 = 256 / CELLS as i32;

/// A CLUT prepared for nearest-entry lookups.
#[derive(Clone, Debug)]
pub struct Nearest {
    clut: [[u8; 3]; 256],
    /// Number of entries in use (the first `used` of the CLUT).
    used: usize,
    /// Start of each cell's candidates in `list`, plus the end.
    start: Vec<u32>,
    list: Vec<u8>,
}

/// Squared distance between two colours.
#[inline]
fn dist2(a: [i32; 3], b: [u8; 3]) -> i32 {
    let d = [0, 1, 2].map(|c| a[c] - i32::from(b[c]));
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

impl Nearest {
    /// Prepares the first `used` entries of `clut` (1 to 256; the rest
    /// are never returned).
    ///
    /// # Panics
    /// If `used` is 0 or over 256.
    #[must_use]
    pub fn new(clut: &[[u8; 3]; 256], used: usize) -> Self {
        assert!((1..=256).contains(&used), "a CLUT of 1 to 256 entries");
        let entries = &clut[..used];
        let mut start = Vec::with_capacity(CELLS * CELLS * CELLS + 1);
        let mut list = Vec::new();
        for cell in 0..CELLS * CELLS * CELLS {
            let lo = [cell / (CELLS * CELLS), cell / CELLS % CELLS, cell % CELLS]
                .map(|k| k as i32 * SIDE);
            let hi = lo.map(|v| v + SIDE - 1);
            // Per axis, the least and greatest squared offset of the cell
            // from a value.
            let near = |c: usize, v: i32| {
                let d = if v < lo[c] {
                    lo[c] - v
                } else if v > hi[c] {
                    v - hi[c]
                } else {
                    0
                };
                d * d
            };
            let far = |c: usize, v: i32| {
                let d = (v - lo[c]).abs().max((hi[c] - v).abs());
                d * d
            };
            let bound = entries
                .iter()
                .map(|e| (0..3).map(|c| far(c, i32::from(e[c]))).sum::<i32>())
                .min()
                .unwrap_or(0);
            start.push(list.len() as u32);
            for (k, e) in entries.iter().enumerate() {
                let least: i32 = (0..3).map(|c| near(c, i32::from(e[c]))).sum();
                if least <= bound {
                    list.push(k as u8);
                }
            }
        }
        start.push(list.len() as u32);
        Self {
            clut: *clut,
            used,
            start,
            list,
        }
    }

    /// Entries in use.
    #[must_use]
    pub fn used(&self) -> usize {
        self.used
    }

    /// The index of the entry nearest to `c` (lowest index on ties).
    #[inline]
    #[must_use]
    pub fn find(&self, c: [u8; 3]) -> u8 {
        let cell = (usize::from(c[0]) / SIDE as usize * CELLS + usize::from(c[1]) / SIDE as usize)
            * CELLS
            + usize::from(c[2]) / SIDE as usize;
        let (a, b) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        let p = c.map(i32::from);
        let mut best = (i32::MAX, 0u8);
        for &k in &self.list[a..b] {
            let d = dist2(p, self.clut[usize::from(k)]);
            // The list is in index order: strict < keeps the lowest tie.
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }

    /// The nearest entry by a scan of every entry in use: the definition,
    /// for tests and as a reference.
    #[must_use]
    pub fn find_by_scan(&self, c: [u8; 3]) -> u8 {
        let p = c.map(i32::from);
        let mut best = (i32::MAX, 0u8);
        for (k, e) in self.clut[..self.used].iter().enumerate() {
            let d = dist2(p, *e);
            if d < best.0 {
                best = (d, k as u8);
            }
        }
        best.1
    }
}
