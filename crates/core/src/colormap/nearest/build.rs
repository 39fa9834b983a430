//! Building a [`Nearest`]: which cells, and their candidate lists found
//! coarse to fine — each box's candidates from its parent box's, down
//! to single cells — then cut into blocks.

use super::{Block, Grid, LANES, Nearest};

/// Which cells of a grid to prepare.
pub(in crate::colormap) struct Cells {
    pub(super) grid: Grid,
    pub(super) marks: Vec<bool>,
}

impl Cells {
    /// Every cell.
    pub(super) fn all(grid: Grid) -> Self {
        Self {
            grid,
            marks: vec![true; grid.cube()],
        }
    }

    /// The cells where `colours` fall, and with `neighbours` the cells
    /// next to those, one each way.
    pub(in crate::colormap) fn of(
        grid: Grid,
        colours: impl IntoIterator<Item = [u8; 3]>,
        neighbours: bool,
    ) -> Self {
        let n = grid.per_axis();
        let mut marks = vec![false; grid.cube()];
        for c in colours {
            marks[grid.cell_of(c)] = true;
        }
        if neighbours {
            let near = marks.clone();
            for cell in (0..grid.cube()).filter(|&cell| near[cell]) {
                let k = [cell / (n * n), cell / n % n, cell % n];
                let span = |k: usize| k.saturating_sub(1)..=(k + 1).min(n - 1);
                for r in span(k[0]) {
                    for g in span(k[1]) {
                        for b in span(k[2]) {
                            marks[(r * n + g) * n + b] = true;
                        }
                    }
                }
            }
        }
        Self { grid, marks }
    }
}

/// `keys` (squared distance · 256 + index, ascending) as blocks, the
/// last padded with copies of its first candidate; each block's least
/// key goes to `least`.
pub(super) fn push_blocks(
    clut: &[[u8; 3]],
    keys: &[u32],
    blocks: &mut Vec<Block>,
    least: &mut Vec<u32>,
) {
    for chunk in keys.chunks(LANES) {
        let mut block = Block::default();
        for j in 0..LANES {
            let k = chunk.get(j).unwrap_or(&chunk[0]) & 255;
            let e = clut[k as usize];
            block.rg[2 * j] = i16::from(e[0]);
            block.rg[2 * j + 1] = i16::from(e[1]);
            block.bk[2 * j] = i16::from(e[2]);
            block.bk[2 * j + 1] = k as i16;
        }
        blocks.push(block);
        least.push(chunk[0] & !255);
    }
}

/// Entries as columns: channels and CLUT indices.
#[derive(Default)]
struct Columns {
    r: Vec<i32>,
    g: Vec<i32>,
    b: Vec<i32>,
    k: Vec<u32>,
}

impl Columns {
    fn set(&mut self, clut: &[[u8; 3]], keys: impl IntoIterator<Item = u32>) {
        for v in [&mut self.r, &mut self.g, &mut self.b] {
            v.clear();
        }
        self.k.clear();
        for key in keys {
            let k = key & 255;
            let e = clut[k as usize];
            self.r.push(i32::from(e[0]));
            self.g.push(i32::from(e[1]));
            self.b.push(i32::from(e[2]));
            self.k.push(k);
        }
    }
}

/// The candidates among `from` of the box of colours `lo ..= lo + side −
/// 1` — each entry whose least distance to the box is at most the least
/// greatest distance of any — as keys (least distance · 256 + index) in
/// `keys`, unsorted; returns how many.
#[inline(always)]
fn box_keys(lo: [i32; 3], side: i32, from: &Columns, keys: &mut [u32; 256]) -> usize {
    let hi = lo.map(|lo| lo + side - 1);
    let far = |v: i32, a: usize| {
        let f = (v - lo[a]).max(hi[a] - v);
        f * f
    };
    let near = |v: i32, a: usize| {
        let d = (lo[a] - v).max(v - hi[a]).max(0);
        d * d
    };
    let m = from.r.len().min(256);
    let (r, g, b, k) = (&from.r[..m], &from.g[..m], &from.b[..m], &from.k[..m]);
    let mut bound = i32::MAX;
    for e in 0..m {
        bound = bound.min(far(r[e], 0) + far(g[e], 1) + far(b[e], 2));
        let least = near(r[e], 0) + near(g[e], 1) + near(b[e], 2);
        keys[e] = (least as u32) << 8 | k[e];
    }
    // Keep those within the bound, in place (a key moves only down).
    let (bound, mut n) = ((bound as u32) << 8 | 255, 0);
    for e in 0..m {
        let key = keys[e];
        keys[n & 255] = key;
        n += usize::from(key <= bound);
    }
    n
}

/// Colour values per axis of the coarsest boxes, whose candidates come
/// from every entry.
const TOP_SIDE: usize = 32;

/// Prepares the marked cells, coarse to fine: the candidates of each box
/// of 32³ colours from every entry, of its eight halves from the box's,
/// and so on down to single cells. A box's candidates hold every cell
/// candidate inside it (a child's least distances only grow and its
/// greatest only shrink), so nothing is lost. Depth first, so that each
/// level's candidates stay in place while its boxes are done.
#[inline(always)]
pub(super) fn prepare(n: &mut Nearest, cells: &Cells) {
    let grid = cells.grid;
    let (per_axis, side) = (grid.per_axis(), grid.side());
    let top = TOP_SIDE / side as usize;
    let mut columns: Vec<Columns> = (0..=top.ilog2() + 1).map(|_| Columns::default()).collect();
    columns[0].set(&n.clut[..n.used], 0..n.used as u32);
    let boxes = per_axis / top;
    // (first cell, cells per axis, level); the level's candidates are
    // those of the box's parent.
    let mut stack: Vec<([usize; 3], usize, usize)> = (0..boxes * boxes * boxes)
        .rev()
        .map(|j| {
            let k = [j / (boxes * boxes), j / boxes % boxes, j % boxes];
            (k.map(|k| k * top), top, 0)
        })
        .collect();
    let mut keys = [0u32; 256];
    let at = |k: [usize; 3]| (k[0] * per_axis + k[1]) * per_axis + k[2];
    while let Some((lo, size, level)) = stack.pop() {
        let marked = (0..size * size * size).any(|j| {
            cells.marks[at([
                lo[0] + j / (size * size),
                lo[1] + j / size % size,
                lo[2] + j % size,
            ])]
        });
        if !marked {
            continue;
        }
        let start = lo.map(|v| v as i32 * side);
        let len = box_keys(start, size as i32 * side, &columns[level], &mut keys);
        if size == 1 {
            keys[..len].sort_unstable();
            let first = n.blocks.len() as u32;
            push_blocks(&n.clut[..n.used], &keys[..len], &mut n.blocks, &mut n.least);
            n.range[at(lo)] = (first, n.blocks.len() as u32);
            continue;
        }
        columns[level + 1].set(&n.clut, keys[..len].iter().copied());
        let half = size / 2;
        for j in (0..8).rev() {
            let k = [0, 1, 2].map(|a| lo[a] + half * (j >> (2 - a) & 1));
            stack.push((k, half, level + 1));
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn prepare_avx2(n: &mut Nearest, cells: &Cells) {
    prepare(n, cells);
}
