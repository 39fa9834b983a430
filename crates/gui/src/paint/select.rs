//! Scissors: a rectangular selection, and cut, copy, paste and move
//! through a clipboard of indices. Paste goes through the raster
//! operation and, in wrap-around mode, wraps across the canvas edges;
//! pasting again and again replicates a figure (thesis A.3).

use super::canvas::{Canvas, Rect};
use super::pattern::RasterOp;
use super::stroke::span;

/// Copied indices, row by row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Clip {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// `width × height` indices.
    pub data: Vec<u8>,
}

/// The rectangle spanned by two corners, clipped to the canvas; `None`
/// when empty.
#[must_use]
pub fn rect(canvas: &Canvas, a: [u32; 2], b: [u32; 2]) -> Option<Rect> {
    let r = Rect {
        x0: a[0].min(b[0]).min(canvas.width()),
        y0: a[1].min(b[1]).min(canvas.height()),
        x1: (a[0].max(b[0]) + 1).min(canvas.width()),
        y1: (a[1].max(b[1]) + 1).min(canvas.height()),
    };
    (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
}

/// The indices inside `r`.
#[must_use]
pub fn copy(canvas: &Canvas, r: Rect) -> Clip {
    let mut data = Vec::with_capacity(r.area() as usize);
    for y in r.y0..r.y1 {
        data.extend((r.x0..r.x1).map(|x| canvas.at(x, y)));
    }
    Clip {
        width: r.x1 - r.x0,
        height: r.y1 - r.y0,
        data,
    }
}

/// Copies `r` and leaves the background there.
pub fn cut(canvas: &mut Canvas, r: Rect) -> Clip {
    let clip = copy(canvas, r);
    let bg = canvas.background;
    for y in r.y0..r.y1 {
        canvas.write_span(y, r.x0, r.x1, |_, _| bg);
    }
    clip
}

/// Pastes `clip` with its top-left corner at (x, y) through `op`.
pub fn paste(canvas: &mut Canvas, clip: &Clip, x: i64, y: i64, op: RasterOp, wrap: bool) {
    let w = clip.width as usize;
    // A canvas pixel px of the span is the clip's column px − x; wrapped,
    // modulo the canvas width (spans wrap there and are never wider).
    let period = i64::from(canvas.width());
    for (j, row) in clip.data.chunks(w.max(1)).enumerate() {
        let mut f = |px: u32, _py: u32, old: u8| {
            let d = i64::from(px) - x;
            let k = if wrap { d.rem_euclid(period) } else { d } as usize;
            op.apply(row[k.min(w - 1)], old)
        };
        span(canvas, wrap, y + j as i64, x, x + w as i64, &mut f);
    }
}

/// Moves the pixels of `r` so its top-left corner lands at (x, y): a cut
/// then a paste (COPY), as one change.
pub fn move_to(canvas: &mut Canvas, r: Rect, x: i64, y: i64, wrap: bool) -> Clip {
    let clip = cut(canvas, r);
    paste(canvas, &clip, x, y, RasterOp::Copy, wrap);
    clip
}
