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

/// In wrap-around mode: the rectangle spanned by two corners anywhere
/// (canvas pixels, possibly outside it), as a rectangle whose top-left
/// corner lies in the canvas and which may run past the right and bottom
/// edges (at most one canvas wide and high), its pixels taken modulo the
/// canvas size.
#[must_use]
pub fn rect_wrapped(canvas: &Canvas, a: [i64; 2], b: [i64; 2]) -> Rect {
    let (w, h) = (i64::from(canvas.width()), i64::from(canvas.height()));
    let (x0, y0) = (a[0].min(b[0]), a[1].min(b[1]));
    let (nw, nh) = (
        ((a[0] - b[0]).abs() + 1).min(w),
        ((a[1] - b[1]).abs() + 1).min(h),
    );
    let (x0, y0) = (x0.rem_euclid(w), y0.rem_euclid(h));
    Rect {
        x0: x0 as u32,
        y0: y0 as u32,
        x1: (x0 + nw) as u32,
        y1: (y0 + nh) as u32,
    }
}

/// Whether canvas pixel (x, y) lies in `r` (taken modulo the canvas when
/// `r` runs past its edges).
#[must_use]
pub fn contains(canvas: &Canvas, r: Rect, x: u32, y: u32) -> bool {
    let (w, h) = (canvas.width(), canvas.height());
    let inside = |v: u32, a: u32, b: u32, n: u32| (a..b).contains(&v) || (a..b).contains(&(v + n));
    inside(x, r.x0, r.x1, w) && inside(y, r.y0, r.y1, h)
}

/// The indices inside `r` (modulo the canvas where `r` runs past it).
#[must_use]
pub fn copy(canvas: &Canvas, r: Rect) -> Clip {
    let (w, h) = (canvas.width(), canvas.height());
    let mut data = Vec::with_capacity(r.area() as usize);
    for y in r.y0..r.y1 {
        data.extend((r.x0..r.x1).map(|x| canvas.at(x % w, y % h)));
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
    let wraps = r.x1 > canvas.width() || r.y1 > canvas.height();
    for y in r.y0..r.y1 {
        let mut f = |_: u32, _: u32, _: u8| bg;
        span(
            canvas,
            wraps,
            i64::from(y),
            i64::from(r.x0),
            i64::from(r.x1),
            &mut f,
        );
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
