//! Glassner's adaptive refinement of the summed-area table (thesis §5.2,
//! fig. 5.4): the footprint's parallelogram is approximated by rectangles
//! rather than by one bounding box.
//!
//! The parallelogram is cut into horizontal strips; each strip is the
//! rectangle of the parallelogram's cross-section at its mid-height,
//! integrated exactly by the table (fractional edges, across seams). The
//! area such a strip gets wrong is at most half its height times how far
//! its left and right ends range across it (found at the strip's edges and
//! at any corner of the parallelogram inside it); the strip count
//! doubles (1, 2, 4, … [`MAX_STRIPS`]) until the bound falls under
//! [`TOLERANCE`] of the footprint's area. Every strip and the footprint as
//! a whole are at least one texel across, so thin footprints do not alias.

use super::Wrap;

use super::sat::Way;

use super::footprint::{Footprint, clean};
use super::round::{Unrounded, round_byte};
use super::tables::{Kernel, Needs, Tables};

/// Most strips per footprint.
pub(crate) const MAX_STRIPS: usize = 32;

/// Largest share of the footprint's area the rectangles may get wrong.
pub(crate) const TOLERANCE: f64 = 1.0 / 64.0;

/// Glassner's adaptive summed-area-table filter.
#[derive(Clone, Copy, Debug, Default)]
pub struct SatAdaptive;

/// The x-range of the convex polygon `p` at height `y` (its nearest
/// vertex's x if the line misses it).
fn cross_section(p: &[[f64; 2]; 4], y: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..4 {
        let (a, b) = (p[k], p[(k + 1) % 4]);
        let (ya, yb) = (a[1].min(b[1]), a[1].max(b[1]));
        if y >= ya && y <= yb {
            let x = if yb > ya {
                a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1])
            } else {
                a[0].min(b[0])
            };
            let x2 = if yb > ya { x } else { a[0].max(b[0]) };
            lo = lo.min(x.min(x2));
            hi = hi.max(x.max(x2));
        }
    }
    if lo > hi {
        let v = p
            .iter()
            .min_by(|a, b| (a[1] - y).abs().total_cmp(&(b[1] - y).abs()))
            .copied()
            .unwrap_or([0.0; 2]);
        (v[0], v[0])
    } else {
        (lo, hi)
    }
}

/// Widens [a, b] about its centre to at least one unit.
fn at_least_one(a: f64, b: f64) -> (f64, f64) {
    if b - a >= 1.0 {
        (a, b)
    } else {
        let c = 0.5 * (a + b);
        (c - 0.5, c + 0.5)
    }
}

impl Kernel for SatAdaptive {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs::SAT
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        adaptive(tables, wrap, fp).rounded(wrap, round_byte)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        adaptive(tables, wrap, fp).mean(wrap)
    }
}

/// The area-weighted mean of the strips' rectangles.
fn adaptive<'a>(tables: &'a Tables, wrap: Wrap, fp: &Footprint) -> Unrounded<'a> {
    let tex = &tables.texture;
    let Some(table) = tables.sat.as_ref().filter(|_| fp.is_minified()) else {
        return Unrounded::Bilinear(tex, fp.s, fp.t);
    };
    let (dx, dy) = (clean(fp.d_dx).map(f64::from), clean(fp.d_dy).map(f64::from));
    let (s, t) = (f64::from(fp.s), f64::from(fp.t));
    let corner = |a: f64, b: f64| [s + a * dx[0] + b * dy[0], t + a * dx[1] + b * dy[1]];
    let poly = [
        corner(-0.5, -0.5),
        corner(0.5, -0.5),
        corner(0.5, 0.5),
        corner(-0.5, 0.5),
    ];
    let y_lo = poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let y_hi = poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let (y0, y1) = at_least_one(y_lo, y_hi);
    let area = (dx[0] * dy[1] - dx[1] * dy[0]).abs().max(1.0);
    let mut strips = 1;
    while strips < MAX_STRIPS {
        let h = (y1 - y0) / strips as f64;
        let range: f64 = (0..strips)
            .map(|k| {
                let (ya, yb) = (y0 + k as f64 * h, y0 + (k + 1) as f64 * h);
                let at = |y: f64| cross_section(&poly, y.max(y_lo).min(y_hi));
                let corners = poly.iter().map(|p| p[1]).filter(|&y| y > ya && y < yb);
                let (mut l, mut r) = (
                    (f64::INFINITY, f64::NEG_INFINITY),
                    (f64::INFINITY, f64::NEG_INFINITY),
                );
                for y in [ya, yb].into_iter().chain(corners) {
                    let (a, b) = at(y);
                    l = (l.0.min(a), l.1.max(a));
                    r = (r.0.min(b), r.1.max(b));
                }
                (l.1 - l.0) + (r.1 - r.0)
            })
            .sum();
        if 0.5 * h * range <= TOLERANCE * area {
            break;
        }
        strips *= 2;
    }
    let h = (y1 - y0) / strips as f64;
    // Every strip's box first, with its table lines asked for, so the
    // reads of all strips overlap; then the sums.
    let mut boxes = [[0.0; 4]; MAX_STRIPS];
    let mut ways = [Way::General; MAX_STRIPS];
    for k in 0..strips {
        let (ya, yb) = (y0 + k as f64 * h, y0 + (k + 1) as f64 * h);
        let (l, r) = cross_section(&poly, (0.5 * (ya + yb)).max(y_lo).min(y_hi));
        let (l, r) = at_least_one(l, r);
        boxes[k] = [l, r, ya, yb];
        ways[k] = table.way_box(wrap, l, r, ya, yb);
    }
    let (mut sum, mut total) = ([0.0f64; 3], 0.0f64);
    for (b, way) in boxes.iter().zip(&ways).take(strips) {
        let m = table.way_mean(tex, wrap, way, *b);
        let a = (b[1] - b[0]) * (b[3] - b[2]);
        for c in 0..3 {
            sum[c] += m[c] * a;
        }
        total += a;
    }
    Unrounded::Mean(sum.map(|v| v / total))
}
