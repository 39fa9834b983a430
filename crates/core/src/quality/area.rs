//! The exact area integral of a piecewise-constant texture over a convex
//! polygon in texel coordinates, in f64 — the ground truth the filters are
//! judged by, written without any of their code.
//!
//! The polygon is cut into texel rows. Within a row's strip the polygon's
//! height h(x) is piecewise linear, with breaks at the strip's vertices;
//! a texel column then contributes its value times ∫h over the column.
//! Between breaks, whole columns are summed at once from per-row prefix
//! sums of v and of i·v (exact integers), so the cost grows with the
//! polygon's perimeter in texels, not its area. Wrap modes map columns and
//! rows into the texture; a run of columns is split at the periods.

use glam::DVec2;

use crate::scene::Wrap;
use crate::texture::Texture;

/// Most vertices a clipped polygon can have here (a quadrilateral cut by
/// two lines gains at most two).
const MAX_VERTS: usize = 16;

/// A texture with the row prefix sums the integral reads.
#[derive(Clone, Debug)]
pub struct AreaTexture {
    width: u32,
    height: u32,
    /// Per row (bottom first), per channel: Σ v over columns [0, i), for
    /// i = 0..=W.
    sum: Vec<[u64; 3]>,
    /// Likewise Σ i·v.
    moment: Vec<[u64; 3]>,
}

impl AreaTexture {
    /// Prefix sums of `tex`.
    #[must_use]
    pub fn new(tex: &Texture) -> Self {
        let (w, h) = (tex.width(), tex.height());
        let n = (w as usize + 1) * h as usize;
        let (mut sum, mut moment) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..h {
            let (mut s, mut m) = ([0u64; 3], [0u64; 3]);
            sum.push(s);
            moment.push(m);
            for i in 0..w {
                let v = tex.texel(i, k);
                for c in 0..3 {
                    s[c] += u64::from(v[c]);
                    m[c] += u64::from(i) * u64::from(v[c]);
                }
                sum.push(s);
                moment.push(m);
            }
        }
        Self {
            width: w,
            height: h,
            sum,
            moment,
        }
    }

    /// ∫∫ texture over the convex polygon `poly` (either orientation), per
    /// channel, and the polygon's area. Coordinates are texels, bottom-up.
    #[must_use]
    pub fn integrate(&self, wrap: Wrap, poly: &[DVec2]) -> ([f64; 3], f64) {
        let mut acc = [0.0; 3];
        let (lo, hi) = poly
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.y), b.max(p.y))
            });
        if !(lo.is_finite() && hi.is_finite()) || poly.len() < 3 || poly.len() > 8 {
            return (acc, 0.0);
        }
        let mut area = 0.0;
        for k in (lo.floor() as i64)..(hi.ceil() as i64) {
            let mut strip = [DVec2::ZERO; MAX_VERTS];
            let n = clip_rows(poly, k as f64, k as f64 + 1.0, &mut strip);
            if n < 3 {
                continue;
            }
            let row = wrap_index(k, self.height, wrap);
            area += self.strip(wrap, row, &strip[..n], &mut acc);
        }
        (acc, area)
    }

    /// Adds one strip's integral to `acc`; returns its area.
    fn strip(&self, wrap: Wrap, row: u32, strip: &[DVec2], acc: &mut [f64; 3]) -> f64 {
        let mut xs = [0.0; MAX_VERTS];
        for (x, p) in xs.iter_mut().zip(strip) {
            *x = p.x;
        }
        let xs = &mut xs[..strip.len()];
        xs.sort_by(f64::total_cmp);
        let mut area = 0.0;
        for pair in xs.windows(2) {
            let (xa, xb) = (pair[0], pair[1]);
            if xb <= xa {
                continue;
            }
            // h is linear on [xa, xb]: h(x) = alpha + beta·x.
            let (ha, hb) = (height(strip, xa, xa, xb), height(strip, xb, xa, xb));
            let beta = (hb - ha) / (xb - xa);
            let alpha = ha - beta * xa;
            let h_at = |x: f64| alpha + beta * x;
            let (ca, cb) = (xa.floor(), xb.floor());
            if ca == cb {
                // Within one column.
                let part = 0.5 * (ha + hb) * (xb - xa);
                self.add_texel(wrap, row, ca as i64, part, acc);
                area += part;
                continue;
            }
            // Left partial column [xa, ca + 1), whole columns, right
            // partial [cb, xb).
            let left = 0.5 * (ha + h_at(ca + 1.0)) * (ca + 1.0 - xa);
            self.add_texel(wrap, row, ca as i64, left, acc);
            let right = 0.5 * (h_at(cb) + hb) * (xb - cb);
            self.add_texel(wrap, row, cb as i64, right, acc);
            area += left + right;
            let (i0, i1) = (ca as i64 + 1, cb as i64);
            if i1 > i0 {
                area += self.add_columns(wrap, row, i0, i1, alpha, beta, acc);
            }
        }
        area
    }

    /// Adds `weight` × texel (column i, row) to `acc`.
    fn add_texel(&self, wrap: Wrap, row: u32, i: i64, weight: f64, acc: &mut [f64; 3]) {
        if weight == 0.0 {
            return;
        }
        let col = wrap_index(i, self.width, wrap) as usize;
        let base = row as usize * (self.width as usize + 1);
        let (a, b) = (self.sum[base + col], self.sum[base + col + 1]);
        for c in 0..3 {
            acc[c] += weight * (b[c] - a[c]) as f64;
        }
    }

    /// Adds Σ over columns i ∈ [i0, i1) of v(i)·∫ᵢⁱ⁺¹ h, h(x) = alpha +
    /// beta·x (so the weight of column i is alpha + beta·(i + ½)); returns
    /// the area of those columns.
    #[allow(clippy::too_many_arguments)]
    fn add_columns(
        &self,
        wrap: Wrap,
        row: u32,
        i0: i64,
        i1: i64,
        alpha: f64,
        beta: f64,
        acc: &mut [f64; 3],
    ) -> f64 {
        let w = i64::from(self.width);
        let base = row as usize * (self.width as usize + 1);
        let weight = |i: f64| alpha + beta * (i + 0.5);
        let area = (i1 - i0) as f64 * weight(0.5 * (i0 + i1 - 1) as f64);
        let mut i = i0;
        while i < i1 {
            // One period [p·W, (p + 1)·W) at a time.
            let p = i.div_euclid(w);
            let end = i1.min((p + 1) * w);
            let (j0, j1) = ((i - p * w) as usize, (end - p * w) as usize);
            let count = (end - i) as f64;
            match wrap {
                Wrap::Clamp if p != 0 => {
                    // Every column is the edge texel.
                    let edge = if p < 0 { 0 } else { self.width as usize - 1 };
                    let mid = weight(0.5 * (i + end - 1) as f64);
                    let (a, b) = (self.sum[base + edge], self.sum[base + edge + 1]);
                    for c in 0..3 {
                        acc[c] += count * mid * (b[c] - a[c]) as f64;
                    }
                }
                Wrap::Mirror if p.rem_euclid(2) == 1 => {
                    // Column i holds texel W − 1 − (i − pW): texels
                    // [W − j1, W − j0), column = pW + W − 1 − j.
                    let (t0, t1) = (self.width as usize - j1, self.width as usize - j0);
                    let (s, m) = self.range(base, t0, t1);
                    let origin = (p * w + w - 1) as f64;
                    for c in 0..3 {
                        acc[c] += (alpha + beta * (origin + 0.5)) * s[c] - beta * m[c];
                    }
                }
                _ => {
                    // Column i holds texel j = i − pW.
                    let (s, m) = self.range(base, j0, j1);
                    let origin = (p * w) as f64;
                    for c in 0..3 {
                        acc[c] += (alpha + beta * (origin + 0.5)) * s[c] + beta * m[c];
                    }
                }
            }
            i = end;
        }
        area
    }

    /// Σ v and Σ j·v over texels [j0, j1) of the row at `base`.
    fn range(&self, base: usize, j0: usize, j1: usize) -> ([f64; 3], [f64; 3]) {
        let (s0, s1) = (self.sum[base + j0], self.sum[base + j1]);
        let (m0, m1) = (self.moment[base + j0], self.moment[base + j1]);
        (
            [0, 1, 2].map(|c| (s1[c] - s0[c]) as f64),
            [0, 1, 2].map(|c| (m1[c] - m0[c]) as f64),
        )
    }
}

/// Texel index `i` of a texture `n` wide under `wrap` (kept apart from the
/// samplers' own on purpose: the truth shares no code with what it judges).
fn wrap_index(i: i64, n: u32, wrap: Wrap) -> u32 {
    let n = i64::from(n);
    let k = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as u32
}

/// The polygon's vertical extent at x (x within [lo, hi], the current
/// interval between breaks: the edges crossing it are evaluated at x,
/// edges only touching it are ignored, so the result is the linear
/// function's value even at the ends).
fn height(poly: &[DVec2], x: f64, lo: f64, hi: f64) -> f64 {
    let (mut top, mut bottom) = (f64::NEG_INFINITY, f64::INFINITY);
    for (k, a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        let (l, r) = if a.x <= b.x { (*a, b) } else { (b, *a) };
        // The edge spans the whole interval [lo, hi].
        if l.x <= lo && r.x >= hi && r.x > l.x {
            let y = l.y + (r.y - l.y) * (x - l.x) / (r.x - l.x);
            top = top.max(y);
            bottom = bottom.min(y);
        }
    }
    if top >= bottom { top - bottom } else { 0.0 }
}

/// Clips a convex polygon to the strip y0 ≤ y ≤ y1; returns the vertex
/// count written to `out`.
fn clip_rows(poly: &[DVec2], y0: f64, y1: f64, out: &mut [DVec2; MAX_VERTS]) -> usize {
    let mut tmp = [DVec2::ZERO; MAX_VERTS];
    let n = clip_half(poly, |p| p.y - y0, &mut tmp);
    clip_half(&tmp[..n], |p| y1 - p.y, out)
}

/// Sutherland–Hodgman against the half-plane `inside(p) ≥ 0`.
fn clip_half(poly: &[DVec2], inside: impl Fn(DVec2) -> f64, out: &mut [DVec2; MAX_VERTS]) -> usize {
    let mut n = 0;
    for (k, &a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        let (da, db) = (inside(a), inside(b));
        if da >= 0.0 {
            out[n] = a;
            n += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            out[n] = a + (b - a) * (da / (da - db));
            n += 1;
        }
    }
    n
}
