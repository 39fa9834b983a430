//! The true nearest CLUT entry of a colour: least squared RGB distance,
//! ties to the lowest index — exact, by Heckbert's locally sorted search.
//!
//! The RGB cube is cut into 16³ cells of 16³ colours. A cell keeps the
//! entries whose least distance to the cell is at most the least over all
//! entries of their greatest distance to it: any colour in the cell is at
//! most that far from that entry, so its nearest entry (and every entry
//! tied with it) is on the list. The list is sorted by that least
//! distance, so a lookup stops at the first entry that cannot come
//! within the best distance found; ties go to the lower index. The thesis hashed colours to
//! the same end; this finds the same entries as a scan of all 256.

/// Cells per axis.
const CELLS: usize = 16;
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
    /// Per cell, (least squared distance to the cell, entry), ascending.
    list: Vec<(i32, u8)>,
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
        // Per axis, per cell along it and per value: the least and the
        // greatest squared offset of the cell's values from the value.
        let mut near = vec![[0i32; 256]; CELLS];
        let mut far = vec![[0i32; 256]; CELLS];
        for k in 0..CELLS {
            let (lo, hi) = (k as i32 * SIDE, k as i32 * SIDE + SIDE - 1);
            for v in 0..256i32 {
                let d = (lo - v).max(v - hi).max(0);
                near[k][v as usize] = d * d;
                let f = (v - lo).abs().max((hi - v).abs());
                far[k][v as usize] = f * f;
            }
        }
        let mut start = Vec::with_capacity(CELLS * CELLS * CELLS + 1);
        let mut list = Vec::new();
        for cell in 0..CELLS * CELLS * CELLS {
            let [kr, kg, kb] = [cell / (CELLS * CELLS), cell / CELLS % CELLS, cell % CELLS];
            let sum = |t: &[[i32; 256]], e: &[u8; 3]| {
                t[kr][usize::from(e[0])] + t[kg][usize::from(e[1])] + t[kb][usize::from(e[2])]
            };
            let bound = entries.iter().map(|e| sum(&far, e)).min().unwrap_or(0);
            let first = list.len();
            start.push(first as u32);
            for (k, e) in entries.iter().enumerate() {
                let least = sum(&near, e);
                if least <= bound {
                    list.push((least, k as u8));
                }
            }
            list[first..].sort_unstable();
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
        for &(least, k) in &self.list[a..b] {
            // Every later entry is at least `least` away (a tie may still
            // come at equal distance).
            if least > best.0 {
                break;
            }
            let d = dist2(p, self.clut[usize::from(k)]);
            if d < best.0 || (d == best.0 && k < best.1) {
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
