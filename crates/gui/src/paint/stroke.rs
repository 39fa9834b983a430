//! The pen and the duster: a stroke segment is the set of pixels whose
//! centres lie within half the brush size of the segment (a capsule: round
//! caps), its outline scan-converted by tiny-skia without anti-aliasing
//! (indices must not blend), then written through the pattern and the
//! raster operation. In
//! wrap-around mode the capsule wraps across the canvas edges.

use tiny_skia::{FillRule, Mask, PathBuilder, Transform};

use super::canvas::Canvas;
use super::pattern::{Pattern, RasterOp};

/// What the pen paints with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Brush {
    /// The CLUT index painted.
    pub index: u8,
    /// The brush's diameter in pixels: 1, 2, 4, 8, 16 or 32.
    pub size: u32,
    /// Which pixels it paints.
    pub pattern: Pattern,
    /// How the painted index meets the canvas's.
    pub op: RasterOp,
    /// Strokes wrap across the canvas edges.
    pub wrap: bool,
}

/// The brush sizes of the panel.
pub const SIZES: [u32; 6] = [1, 2, 4, 8, 16, 32];

/// Writes `f` over the canvas pixels `x0..x1` (may lie outside it) of row
/// `y`: clipped, or wrapped round the edges in wrap mode.
pub fn span(
    canvas: &mut Canvas,
    wrap: bool,
    y: i64,
    x0: i64,
    x1: i64,
    f: &mut impl FnMut(u32, u32, u8) -> u8,
) {
    let (w, h) = (i64::from(canvas.width()), i64::from(canvas.height()));
    if wrap {
        let y = y.rem_euclid(h) as u32;
        let n = (x1 - x0).min(w);
        let start = x0.rem_euclid(w);
        let first = (start + n).min(w);
        canvas.write_span(y, start as u32, first as u32, |x, old| f(x, y, old));
        if start + n > w {
            canvas.write_span(y, 0, (start + n - w) as u32, |x, old| f(x, y, old));
        }
    } else if (0..h).contains(&y) {
        let (a, b) = (x0.clamp(0, w), x1.clamp(0, w));
        if a < b {
            let y = y as u32;
            canvas.write_span(y, a as u32, b as u32, |x, old| f(x, y, old));
        }
    }
}

/// The capsule of the segment `a`–`b` (canvas coordinates, pixel (x, y)
/// covering [x, x+1) × [y, y+1)) of diameter `size`, as a mask over its
/// bounding box; returns the box's top-left corner and the mask.
fn capsule(a: [f32; 2], b: [f32; 2], size: u32) -> Option<([i64; 2], Mask)> {
    let r = size.max(1) as f32 / 2.0;
    let x0 = (a[0].min(b[0]) - r).floor() - 1.0;
    let y0 = (a[1].min(b[1]) - r).floor() - 1.0;
    let x1 = (a[0].max(b[0]) + r).ceil() + 1.0;
    let y1 = (a[1].max(b[1]) + r).ceil() + 1.0;
    let (mw, mh) = ((x1 - x0) as u32, (y1 - y0) as u32);
    let mut mask = Mask::new(mw, mh)?;
    let (la, lb) = ([a[0] - x0, a[1] - y0], [b[0] - x0, b[1] - y0]);
    let outline = outline(la, lb, r)?;
    mask.fill_path(&outline, FillRule::Winding, false, Transform::identity());
    Some(([x0 as i64, y0 as i64], mask))
}

/// The capsule's outline as a polygon: the two caps are half circles of
/// `STEPS_PER_HALF` chords, so close to the circle (within 0.01 px at the
/// largest brush) that tiny-skia's scan conversion of it — which tests
/// pixel centres against straight edges exactly — paints the capsule's
/// pixels. (Its own round caps are flattened curves, up to 0.13 px off.)
fn outline(a: [f32; 2], b: [f32; 2], r: f32) -> Option<tiny_skia::Path> {
    const STEPS_PER_HALF: u32 = 96;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = (dx * dx + dy * dy).sqrt();
    // The angle of the segment's direction (any, for a dot).
    let phi = if len > 0.0 { dy.atan2(dx) } else { 0.0 };
    let mut pb = PathBuilder::new();
    let half = std::f32::consts::PI;
    let mut first = true;
    // Round b from +90° to −90° about the direction, then a the other half.
    for (c, start) in [(b, phi - half / 2.0), (a, phi + half / 2.0)] {
        for k in 0..=STEPS_PER_HALF {
            let t = start + half * k as f32 / STEPS_PER_HALF as f32;
            let (x, y) = (c[0] + r * t.cos(), c[1] + r * t.sin());
            if first {
                pb.move_to(x, y);
                first = false;
            } else {
                pb.line_to(x, y);
            }
        }
    }
    pb.close();
    pb.finish()
}

/// Paints the segment `a`–`b` with `brush`, writing `index` where the
/// pattern covers (the pen: the brush's index; the duster: the
/// background, solid).
pub fn segment(canvas: &mut Canvas, a: [f32; 2], b: [f32; 2], brush: &Brush, index: u8) {
    let Some(([ox, oy], mask)) = capsule(a, b, brush.size) else {
        return;
    };
    let (mw, data) = (mask.width() as usize, mask.data());
    let mut paint = |x: u32, y: u32, old: u8| {
        if brush.pattern.covers(x, y) {
            brush.op.apply(index, old)
        } else {
            old
        }
    };
    for (j, row) in data.chunks(mw).enumerate() {
        let y = oy + j as i64;
        let mut i = 0;
        while i < mw {
            if row[i] == 0 {
                i += 1;
                continue;
            }
            let start = i;
            while i < mw && row[i] != 0 {
                i += 1;
            }
            span(
                canvas,
                brush.wrap,
                y,
                ox + start as i64,
                ox + i as i64,
                &mut paint,
            );
        }
    }
}
