//! The surface at a pixel as the mappings see it: the world point, unit
//! normal and unit view direction, each with its derivatives along the
//! screen's x and y ([`Surface`]), recovered from the pixel's position,
//! depth and interpolated normal by [`Eye::surface`].

use glam::{DMat4, DVec3, DVec4, Vec2, Vec3};

use crate::view::View;

/// A point of the surface: where, which way it faces, which way it is seen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    /// World position.
    pub p: DVec3,
    /// Unit normal.
    pub n: DVec3,
    /// Unit direction from the eye to the point.
    pub v: DVec3,
}

/// A surface point and its first-order change per pixel step in x and y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Surface {
    /// At the pixel centre.
    pub at: Point,
    /// ∂/∂x of each part.
    pub dx: Point,
    /// ∂/∂y of each part.
    pub dy: Point,
}

impl Surface {
    /// The surface point `ex` pixels along x and `ey` along y, to first
    /// order (normal and view direction made unit again).
    #[must_use]
    pub fn offset(&self, ex: f64, ey: f64) -> Point {
        let (a, x, y) = (&self.at, &self.dx, &self.dy);
        Point {
            p: a.p + x.p * ex + y.p * ey,
            n: (a.n + x.n * ex + y.n * ey).normalize_or(a.n),
            v: (a.v + x.v * ex + y.v * ey).normalize_or(a.v),
        }
    }
}

/// What recovers the surface from a pixel: the inverse of the view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    /// World from normalised device coordinates (x, y, z/w, 1).
    world_from_ndc: DMat4,
    /// Pixels to NDC: 2/W and −2/H.
    scale: [f64; 2],
    /// The eye point (perspective) or `None` (axonometric).
    eye: Option<DVec3>,
    /// The line of sight (axonometric view direction).
    forward: DVec3,
}

impl Eye {
    /// The eye of `view`, whose camera stands at `eye` looking along
    /// `forward`.
    #[must_use]
    pub fn new(view: &View, eye: DVec3, forward: DVec3) -> Self {
        let frame = Self {
            world_from_ndc: DMat4::IDENTITY,
            scale: [1.0; 2],
            eye: (!view.axonometric).then_some(eye),
            forward: forward.normalize_or(DVec3::NEG_Z),
        };
        frame.for_view(view)
    }

    /// This eye for `view` (the same camera, its projection changed: the
    /// quality harness's sub-pixel shifts).
    #[must_use]
    pub fn for_view(&self, view: &View) -> Self {
        let [w, h] = view.size.map(|s| f64::from(s.max(1)));
        Self {
            world_from_ndc: view.clip_from_world.inverse(),
            scale: [2.0 / w, -2.0 / h],
            ..*self
        }
    }

    /// The eye point, or `None` for an axonometric view.
    #[must_use]
    pub fn position(&self) -> Option<DVec3> {
        self.eye
    }

    /// The view rays: the ray through pixel position (x, y) runs along
    /// `origin + x·dx + y·dy` (unnormalised; for an axonometric view the
    /// line of sight, `dx` and `dy` zero). A pinhole's rays are affine in
    /// the pixel position: unprojected at one depth, the points of a
    /// pixel grid are.
    #[must_use]
    pub fn rays(&self) -> (DVec3, DVec3, DVec3) {
        let Some(eye) = self.eye else {
            return (self.forward, DVec3::ZERO, DVec3::ZERO);
        };
        let at = |x: f64, y: f64| {
            let ndc = DVec4::new(x * self.scale[0] - 1.0, 1.0 + y * self.scale[1], 0.5, 1.0);
            let h = self.world_from_ndc * ndc;
            h.truncate() / h.w
        };
        let o = at(0.0, 0.0);
        (o - eye, at(1.0, 0.0) - o, at(0.0, 1.0) - o)
    }

    /// The surface seen at pixel position (`x`, `y`) (the centre of pixel
    /// (i, j) is (i + ½, j + ½)) at depth `z` changing by `dz` per pixel,
    /// with unit normal `n` changing by `dn`: the point is the pixel
    /// unprojected, P = h.xyz/h.w for h = world_from_ndc·(X, Y, z, 1), so
    /// ∂P = (∂h.xyz − P·∂h.w)/h.w with ∂h/∂x = M·(2/W, 0, ∂z/∂x, 0).
    #[must_use]
    pub fn surface(&self, x: f64, y: f64, z: f32, dz: Vec2, n: Vec3, dn: [Vec3; 2]) -> Surface {
        let m = &self.world_from_ndc;
        let ndc = DVec4::new(
            x * self.scale[0] - 1.0,
            1.0 + y * self.scale[1],
            f64::from(z),
            1.0,
        );
        let h = *m * ndc;
        let p = h.truncate() / h.w;
        let dp = |dh: DVec4| (dh.truncate() - p * dh.w) / h.w;
        let dpx = dp(m.x_axis * self.scale[0] + m.z_axis * f64::from(dz.x));
        let dpy = dp(m.y_axis * self.scale[1] + m.z_axis * f64::from(dz.y));
        let (v, dvx, dvy) = match self.eye {
            Some(eye) => {
                let r = p - eye;
                let len = r.length().max(f64::MIN_POSITIVE);
                let v = r / len;
                let dv = |d: DVec3| (d - v * v.dot(d)) / len;
                (v, dv(dpx), dv(dpy))
            }
            None => (self.forward, DVec3::ZERO, DVec3::ZERO),
        };
        Surface {
            at: Point {
                p,
                n: n.as_dvec3(),
                v,
            },
            dx: Point {
                p: dpx,
                n: dn[0].as_dvec3(),
                v: dvx,
            },
            dy: Point {
                p: dpy,
                n: dn[1].as_dvec3(),
                v: dvy,
            },
        }
    }
}

/// `v` reflected about the unit normal `n`: v − 2(v·n)n.
#[must_use]
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    v - 2.0 * v.dot(n) * n
}
