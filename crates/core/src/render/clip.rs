//! Homogeneous clipping (thesis §3.3) of triangles against the near plane
//! (z ≤ w), the far plane (z ≥ 0) and a guard band |x|, |y| ≤ G·w that keeps
//! snapped screen coordinates within fixed-point range.
//!
//! Sutherland–Hodgman on fixed-size arrays (no allocation). The point where
//! an edge crosses a plane is computed from its two ends in a canonical
//! order, so two triangles sharing the edge get bit-identical points and
//! the mesh stays watertight after clipping.

use glam::{Vec2, Vec3, Vec4};

/// A vertex in clip space with the attributes interpolated across it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ClipVert {
    /// Clip-space position.
    pub pos: Vec4,
    /// Surface parameters (u, v).
    pub uv: Vec2,
    /// Gouraud's light: diffuse and specular intensity.
    pub shade: Vec2,
    /// World-space normal.
    pub normal: Vec3,
}

impl ClipVert {
    fn lerp(self, other: Self, t: f32) -> Self {
        Self {
            pos: self.pos + (other.pos - self.pos) * t,
            uv: self.uv + (other.uv - self.uv) * t,
            shade: self.shade + (other.shade - self.shade) * t,
            normal: self.normal + (other.normal - self.normal) * t,
        }
    }

    fn key(&self) -> [u32; 4] {
        self.pos.to_array().map(f32::to_bits)
    }
}

/// Most vertices a triangle can have after clipping by six planes.
pub(crate) const MAX_CLIPPED: usize = 9;

/// The six planes' signed distances (inside ≥ 0) for guard band `g`.
#[inline]
fn distances(p: Vec4, g: f32) -> [f32; 6] {
    [
        p.w - p.z,
        p.z,
        p.x + g * p.w,
        g * p.w - p.x,
        p.y + g * p.w,
        g * p.w - p.y,
    ]
}

/// How a triangle relates to the view volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Wholly inside: draw as is.
    Inside,
    /// Wholly outside one plane: skip.
    Outside,
    /// Crosses a plane: clip.
    Crossing,
}

/// A vertex's outcode: bit k (k < 6) when it is outside guard-band plane
/// k (see [`distances`]), bit 6 + k when outside the view volume proper
/// (|x|, |y| ≤ w) on side plane k = 2..6, and [`NAN`] when a distance is
/// not a number. Computed once per vertex; [`classify`] combines three.
#[inline]
pub(crate) fn outcode(p: Vec4, g: f32) -> u16 {
    let mut code = 0;
    for (k, d) in distances(p, g).into_iter().enumerate() {
        code |= u16::from(d < 0.0) << k;
        if d.is_nan() {
            code |= NAN;
        }
    }
    for (k, d) in distances(p, 1.0).into_iter().enumerate().skip(2) {
        code |= u16::from(d < 0.0) << (6 + k);
    }
    code
}

/// The outcode bit of a vertex with a distance that is not a number.
const NAN: u16 = 1 << 15;
/// The outcode bits of the guard-band planes.
const GUARD: u16 = 0b11_1111;
/// The outcode bits of the view volume's side planes.
const SCREEN: u16 = 0b1111 << 8;

/// Classifies a triangle from its vertices' [`outcode`]s without
/// clipping it. A triangle wholly outside the view volume proper (|x|,
/// |y| ≤ w) is outside even within the guard band; a vertex with a
/// distance that is not a number makes it outside, so a broken vertex
/// never reaches setup.
#[inline]
pub(crate) fn classify(codes: [u16; 3]) -> Outcome {
    let all = codes[0] & codes[1] & codes[2];
    let any = codes[0] | codes[1] | codes[2];
    if all & (GUARD | SCREEN) != 0 || any & NAN != 0 {
        Outcome::Outside
    } else if any & GUARD != 0 {
        Outcome::Crossing
    } else {
        Outcome::Inside
    }
}

/// Clips a triangle to the volume; returns the polygon's vertex count
/// (0, or 3 to [`MAX_CLIPPED`]) written to `out`.
pub(crate) fn clip(v: &[ClipVert; 3], g: f32, out: &mut [ClipVert; MAX_CLIPPED]) -> usize {
    let mut a = [ClipVert::default(); MAX_CLIPPED];
    a[..3].copy_from_slice(v);
    let mut n = 3;
    let mut b = [ClipVert::default(); MAX_CLIPPED];
    for k in 0..6 {
        let mut m = 0;
        for i in 0..n {
            let (p, q) = (a[i], a[(i + 1) % n]);
            let (dp, dq) = (distances(p.pos, g)[k], distances(q.pos, g)[k]);
            if dp >= 0.0 {
                b[m] = p;
                m += 1;
            }
            if (dp >= 0.0) != (dq >= 0.0) && m < MAX_CLIPPED {
                // Canonical order: the same edge seen from either
                // triangle gives the same point.
                let (s, e, ds, de) = if p.key() < q.key() {
                    (p, q, dp, dq)
                } else {
                    (q, p, dq, dp)
                };
                b[m] = s.lerp(e, ds / (ds - de));
                m += 1;
            }
        }
        n = m;
        if n < 3 {
            return 0;
        }
        a[..n].copy_from_slice(&b[..n]);
    }
    // Far out of f32 range the interpolated corners overflow: such a
    // polygon cannot be drawn, so it is dropped as if outside.
    if a[..n].iter().any(|v| !v.pos.is_finite()) {
        return 0;
    }
    out[..n].copy_from_slice(&a[..n]);
    n
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::{Outcome, classify, distances, outcode};
    use crate::sample::testing::xorshift;

    /// The classification written out plane by plane on the three
    /// vertices (the rule before outcodes): the independent truth.
    fn classify_directly(v: &[Vec4; 3], g: f32) -> Outcome {
        let screen = v.map(|p| distances(p, 1.0));
        for k in 2..6 {
            if screen.iter().all(|d| d[k] < 0.0) {
                return Outcome::Outside;
            }
        }
        let d = v.map(|p| distances(p, g));
        let mut crossing = false;
        for k in 0..6 {
            let outside = [d[0][k] < 0.0, d[1][k] < 0.0, d[2][k] < 0.0];
            let nan = d.iter().any(|d| d[k].is_nan());
            if nan || outside.iter().all(|&o| o) {
                return Outcome::Outside;
            }
            crossing |= outside.iter().any(|&o| o);
        }
        if crossing {
            Outcome::Crossing
        } else {
            Outcome::Inside
        }
    }

    #[test]
    fn outcodes_classify_as_the_planes_do() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let specials = [
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            0.0,
            -0.0,
            1e30,
            -1e30,
        ];
        let mut seen = [0usize; 3];
        for _ in 0..200_000 {
            let near = xorshift(&mut state).is_multiple_of(2);
            let mut coord = || {
                let r = xorshift(&mut state);
                if r.is_multiple_of(40) {
                    specials[(r >> 8) as usize % specials.len()]
                } else {
                    // Mostly near the volume, so all outcomes occur.
                    ((r >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0) as f32
                }
            };
            // Half the triangles near the volume: |x|, |y| ≲ 1.2·w and
            // z ≈ 0..w, so that inside ones are common.
            let v = [0; 3].map(|_| {
                let p = Vec4::new(coord(), coord(), coord(), coord());
                if near {
                    let w = p.w.abs() + 0.5;
                    Vec4::new(p.x * 0.4 * w, p.y * 0.4 * w, (p.z + 3.0) / 5.5 * w, w)
                } else {
                    p
                }
            });
            for g in [1.0, 2.0, 63.0] {
                let want = classify_directly(&v, g);
                let got = classify(v.map(|p| outcode(p, g)));
                assert_eq!(got, want, "{v:?} with guard band {g}");
                seen[want as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n > 1000), "outcomes seen: {seen:?}");
    }
}
