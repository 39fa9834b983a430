//! Templates of the two-part mapping (thesis §4, fig. 4.2): a plane,
//! cylinder, sphere or box placed in the world, each with the (s, t)
//! parameterization DESIGN.md fixes — the matching superquadric's own
//! (u, v) in the template's frame (origin at its centre, z along its
//! axis), so that a sphere template about a sphere reproduces the sphere's
//! `uv` mapping:
//! - sphere: s = (atan2(y, x) + π)/2π, t = (asin(z/r) + π/2)/π;
//! - cylinder: the same s, t = (z + L/2)/L along its length L;
//! - plane (z = 0 in its frame): s = x/W + ½, t = y/H + ½;
//! - box: the face the point lies on, mapped as that face's plane.
//!
//! A point of the object is carried to the template along a line (its
//! normal, or the ray from the centroid); [`Template::hit`] gives the
//! template point on that line nearest to where it starts.

use glam::{DMat3, DVec2, DVec3};

use super::environment::{lat_long, longitude};

/// The template's kind, from the layer's mapping name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TemplateShape {
    /// `normal-plane`.
    Plane,
    /// `normal-cylinder`.
    Cylinder,
    /// `normal-sphere`.
    Sphere,
    /// `normal-box`.
    Box,
}

/// A template in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Template {
    /// Its kind.
    pub shape: TemplateShape,
    /// The centre of its frame.
    pub centre: DVec3,
    /// World from template frame: columns x, y, z (z the axis), unit and
    /// orthogonal.
    pub frame: DMat3,
    /// Full extents along the frame's x, y, z: a sphere's diameter is
    /// `size.x`, a cylinder's diameter `size.x` and length `size.z`, a
    /// plane's width and height `size.x`, `size.y`.
    pub size: DVec3,
}

/// Where a layer puts its template: each part optional, the rest from
/// the model's bounding box ([`Template::around`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Placement {
    /// The template's centre.
    pub centre: Option<DVec3>,
    /// Its axis (not zero).
    pub axis: Option<DVec3>,
    /// Its full extents along its frame's x, y, z (each > 0).
    pub size: Option<DVec3>,
}

impl Placement {
    /// Whether nothing is set.
    #[must_use]
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The template of `shape` this places about a model bounded by
    /// `(lo, hi)`.
    #[must_use]
    pub fn resolve(&self, shape: TemplateShape, lo: DVec3, hi: DVec3) -> Template {
        let fitted = Template::around(shape, lo, hi);
        let frame = self.axis.map_or(fitted.frame, frame_about);
        Template {
            shape,
            centre: self.centre.unwrap_or(fitted.centre),
            frame,
            size: self.size.unwrap_or(fitted.size),
        }
    }
}

/// The frame whose z is `axis`: x is world x made perpendicular (world y
/// if the axis is within 25° of x), y = z × x. Along world z it is the
/// identity, so that templates about z-up models share their (u, v).
fn frame_about(axis: DVec3) -> DMat3 {
    let z = axis.normalize_or(DVec3::Z);
    let reference = if z.x.abs() > 0.9 { DVec3::Y } else { DVec3::X };
    let x = (reference - reference.dot(z) * z).normalize();
    DMat3::from_cols(x, z.cross(x), z)
}

/// The smallest-|λ| root of a·λ² + b·λ + c = 0, if real.
fn nearest_root(a: f64, b: f64, c: f64) -> Option<f64> {
    if a.abs() < 1e-300 {
        return (b.abs() > 1e-300).then(|| -c / b);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    // The stable pair of roots.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r0, r1) = (q / a, if q == 0.0 { 0.0 } else { c / q });
    Some(if r0.abs() <= r1.abs() { r0 } else { r1 })
}

/// The smallest non-negative root of a·λ² + b·λ + c = 0, if any.
fn first_ahead(a: f64, b: f64, c: f64) -> Option<f64> {
    if a.abs() < 1e-300 {
        let l = -c / b;
        return (b.abs() > 1e-300 && l >= 0.0).then_some(l);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r0, r1) = (q / a, if q == 0.0 { 0.0 } else { c / q });
    let (lo, hi) = (r0.min(r1), r0.max(r1));
    if lo >= 0.0 {
        Some(lo)
    } else {
        (hi >= 0.0).then_some(hi)
    }
}

impl Template {
    /// A template of `shape` centred at `centre`, its axis along `axis`,
    /// of full extents `size` in its frame.
    #[must_use]
    pub fn new(shape: TemplateShape, centre: DVec3, axis: DVec3, size: DVec3) -> Self {
        Self {
            shape,
            centre,
            frame: frame_about(axis),
            size,
        }
    }

    /// The default template of `shape` for a model whose bounding box is
    /// `(lo, hi)`: centred on the box, its axis along the box's longest
    /// side (z on ties, then y) — a plane's along its shortest, so that it
    /// lies across the other two — its size the box's (a sphere's diameter
    /// and a cylinder's the largest side across the axis).
    #[must_use]
    pub fn around(shape: TemplateShape, lo: DVec3, hi: DVec3) -> Self {
        let ext = (hi - lo).max(DVec3::splat(f64::MIN_POSITIVE));
        let axis = if shape == TemplateShape::Plane {
            if ext.z <= ext.x && ext.z <= ext.y {
                DVec3::Z
            } else if ext.y <= ext.x {
                DVec3::Y
            } else {
                DVec3::X
            }
        } else if ext.z >= ext.x && ext.z >= ext.y {
            DVec3::Z
        } else if ext.y >= ext.x {
            DVec3::Y
        } else {
            DVec3::X
        };
        let t = Self::new(shape, (lo + hi) * 0.5, axis, DVec3::ONE);
        // The box's extents in the template's frame (its axes are world
        // axes, up to order and sign).
        let local = (t.frame.transpose() * ext).abs();
        let across = local.x.max(local.y);
        let size = match shape {
            TemplateShape::Sphere => DVec3::splat(local.max_element()),
            TemplateShape::Cylinder => DVec3::new(across, across, local.z),
            TemplateShape::Plane | TemplateShape::Box => local,
        };
        Self { size, ..t }
    }

    /// `p` in the template's frame.
    #[must_use]
    pub fn local(&self, p: DVec3) -> DVec3 {
        self.frame.transpose() * (p - self.centre)
    }

    /// Which face of a box template the point `q` (in the template's
    /// frame) lies on: 0, 1, 2 for the faces across x, y, z — the axis
    /// where it is furthest out relative to the box.
    #[must_use]
    pub fn face(&self, q: DVec3) -> usize {
        let rel = q.abs() / (self.size * 0.5).max(DVec3::splat(f64::MIN_POSITIVE));
        if rel.x >= rel.y && rel.x >= rel.z {
            0
        } else if rel.y >= rel.z {
            1
        } else {
            2
        }
    }

    /// Where the line from `origin` along `dir` (need not be unit) meets
    /// the template, the meeting nearest to `origin` (either way along
    /// the line); `None` if it misses.
    #[must_use]
    pub fn hit(&self, origin: DVec3, dir: DVec3) -> Option<DVec3> {
        self.meet(origin, dir, false)
    }

    /// Where the ray from `origin` along `dir` first meets the template
    /// ahead of `origin` (a reflected ray travels one way); `None` if it
    /// misses.
    #[must_use]
    pub fn hit_ahead(&self, origin: DVec3, dir: DVec3) -> Option<DVec3> {
        self.meet(origin, dir, true)
    }

    fn meet(&self, origin: DVec3, dir: DVec3, ahead: bool) -> Option<DVec3> {
        let root = |a: f64, b: f64, c: f64| {
            if ahead {
                first_ahead(a, b, c)
            } else {
                nearest_root(a, b, c)
            }
        };
        let (o, d) = (self.local(origin), self.frame.transpose() * dir);
        let h = self.size * 0.5;
        let lambda = match self.shape {
            TemplateShape::Sphere => root(d.dot(d), 2.0 * o.dot(d), o.dot(o) - h.x * h.x)?,
            TemplateShape::Cylinder => {
                let (o2, d2) = (o.truncate(), d.truncate());
                root(d2.dot(d2), 2.0 * o2.dot(d2), o2.dot(o2) - h.x * h.x)?
            }
            TemplateShape::Plane => {
                if d.z.abs() < 1e-300 {
                    return None;
                }
                let l = -o.z / d.z;
                if ahead && l < 0.0 {
                    return None;
                }
                l
            }
            TemplateShape::Box => {
                // Slabs: the faces the line crosses, nearest first.
                let mut best: Option<f64> = None;
                for k in 0..3 {
                    if d[k].abs() < 1e-300 {
                        continue;
                    }
                    for side in [-h[k], h[k]] {
                        let l = (side - o[k]) / d[k];
                        let q = o + l * d;
                        let on_face = (0..3).all(|j| j == k || q[j].abs() <= h[j] * (1.0 + 1e-12));
                        if on_face && !(ahead && l < 0.0) && best.is_none_or(|b| l.abs() < b.abs())
                        {
                            best = Some(l);
                        }
                    }
                }
                best?
            }
        };
        lambda.is_finite().then(|| origin + lambda * dir)
    }

    /// The template's (s, t) of `p`, a point on it (world).
    #[must_use]
    pub fn param(&self, p: DVec3) -> DVec2 {
        self.param_and_chart(p).0
    }

    /// [`Template::param`] with the chart `p` lies in: a box's face (see
    /// [`Template::face`]), 0 for the other shapes.
    #[must_use]
    pub fn param_and_chart(&self, p: DVec3) -> (DVec2, usize) {
        let q = self.local(p);
        let h = self.size * 0.5;
        let plane = |a: f64, ha: f64, b: f64, hb: f64| {
            DVec2::new(a / (2.0 * ha) + 0.5, b / (2.0 * hb) + 0.5)
        };
        match self.shape {
            // The sphere's (u, v) are the lat-long rule in its frame.
            TemplateShape::Sphere => (lat_long(q), 0),
            TemplateShape::Cylinder => (DVec2::new(longitude(q), q.z / (2.0 * h.z) + 0.5), 0),
            TemplateShape::Plane => (plane(q.x, h.x, q.y, h.y), 0),
            TemplateShape::Box => {
                let face = self.face(q);
                let st = match face {
                    0 => plane(q.y, h.y, q.z, h.z),
                    1 => plane(q.x, h.x, q.z, h.z),
                    _ => plane(q.x, h.x, q.y, h.y),
                };
                (st, face)
            }
        }
    }
}
