//! A layer's mapping at a pixel: the texture coordinates (s, t) of the
//! surface point ([`Map::coords_at`]), and their screen derivatives by
//! central differences of the same mapping half a pixel either way along
//! the surface's first-order change ([`Map::coords`]) — so every filter
//! gets a footprint, whatever the mapping.
//!
//! Templates and extrusions live in the model's own (object) space, so a
//! texture stays on a model as it moves: a world line (point and
//! direction) is carried there by `object_from_world` before it meets the
//! template. Environments are indexed by world direction.

use glam::{DAffine3, DVec2, DVec3};

use super::cube;
use super::environment::{self, lat_long};
use super::solid::SolidTexture;
use super::surface::{Point, Surface, reflect};
use super::{Lookups, Ray, Template, TemplateShape};

/// A mapping that gives (s, t) for a texture to be filtered.
#[derive(Clone, Debug, PartialEq)]
pub enum Map {
    /// A `normal-*` mapping: the line through the point meets the
    /// template; the hit's template parameters are (s, t).
    Template {
        /// The template, in object space.
        template: Template,
        /// Which line.
        ray: Ray,
        /// The object's centre (its bounding box's), for [`Ray::Centroid`].
        centroid: DVec3,
        /// Object from world (`None`: the same).
        object: Option<DAffine3>,
    },
    /// An environment: the reflected view ray's (s, t) in a lat-long
    /// image (t moved to the image padded past its poles,
    /// [`environment::padded_t`]) or a cube's atlas, the footprint widened
    /// by a lobe of `roughness` radians.
    Environment {
        /// The lobe's width, 0 for a mirror.
        roughness: f64,
        /// How the environment is laid out.
        layout: Layout,
    },
    /// The extruded template (`solid` with an image): the object point's
    /// (x, y) in the template's frame over its size, shifted to [0, 1] —
    /// the image swept along the template's axis.
    Extruded {
        /// The template (a plane across its axis), in object space.
        template: Template,
        /// Object from world (`None`: the same).
        object: Option<DAffine3>,
    },
}

/// How an environment's texture is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Lat-long, padded past the poles; `rows` before padding.
    LatLong {
        /// The image's rows.
        rows: u32,
    },
    /// A cube's atlas ([`super::cube::Cube::atlas`]) of faces of `size`.
    Cube {
        /// The faces' side in texels.
        size: u32,
    },
}

impl Layout {
    /// Moves a direction's coordinates `c` (lat-long, or a cube face's in
    /// `face`) into this layout's texture, their footprint first widened
    /// by a lobe of `roughness` radians.
    fn place(&self, c: &mut Coords, face: usize, roughness: f64) {
        use std::f64::consts::{FRAC_PI_2, PI, TAU};
        match *self {
            Self::LatLong { rows } => {
                if roughness > 0.0 {
                    // s spans 2π of longitude, shrinking by cos φ with
                    // latitude φ; t spans π.
                    let lat = c.st.y * PI - FRAC_PI_2;
                    let ws = roughness / (TAU * lat.cos().max(1e-3));
                    widen(c, ws, roughness / PI);
                }
                let (t, k) = environment::padded_t(c.st.y, rows);
                c.st.y = t;
                c.d_dx.y *= k;
                c.d_dy.y *= k;
            }
            Self::Cube { size } => {
                if roughness > 0.0 {
                    // A face spans 2 in the tangent plane, where an angle δ
                    // at face coordinates (a, b) moves about δ·(1 + a² + b²).
                    let ab = c.st * 2.0 - 1.0;
                    let w = roughness * (1.0 + ab.length_squared()) / 2.0;
                    widen(c, w, w);
                }
                let (st, k) = cube::atlas_st(face, c.st, size);
                c.st = st;
                c.d_dx *= k;
                c.d_dy *= k;
            }
        }
    }
}

/// Texture coordinates at a pixel, with their derivatives per pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coords {
    /// (s, t).
    pub st: DVec2,
    /// ∂(s, t)/∂x.
    pub d_dx: DVec2,
    /// ∂(s, t)/∂y.
    pub d_dy: DVec2,
}

fn point_to(object: Option<&DAffine3>, p: DVec3) -> DVec3 {
    object.map_or(p, |a| a.transform_point3(p))
}

fn vector_to(object: Option<&DAffine3>, d: DVec3) -> DVec3 {
    object.map_or(d, |a| a.transform_vector3(d))
}

impl Map {
    /// Whether s is an angle (it wraps from 1 to 0 on the way round).
    fn periodic(&self) -> bool {
        match self {
            Self::Template { template, .. } => matches!(
                template.shape,
                TemplateShape::Sphere | TemplateShape::Cylinder
            ),
            Self::Environment { layout, .. } => matches!(layout, Layout::LatLong { .. }),
            Self::Extruded { .. } => false,
        }
    }

    /// (s, t) at surface point `q` with the chart it lies in (a box
    /// template's face; 0 otherwise); `None` where the line misses the
    /// template.
    #[must_use]
    pub fn coords_at(&self, q: &Point, counts: &mut Lookups) -> Option<(DVec2, usize)> {
        match self {
            Self::Template {
                template,
                ray,
                centroid,
                object,
            } => {
                let o = point_to(object.as_ref(), q.p);
                counts.template_hits += 1;
                let hit = match ray {
                    Ray::Normal => template.hit(o, vector_to(object.as_ref(), q.n)),
                    Ray::Centroid => template.hit(o, o - *centroid),
                    Ray::Reflection => {
                        counts.reflections += 1;
                        template.hit_ahead(o, vector_to(object.as_ref(), reflect(q.v, q.n)))
                    }
                }?;
                Some(template.param_and_chart(hit))
            }
            Self::Environment { layout, .. } => {
                counts.reflections += 1;
                let r = reflect(q.v, q.n);
                Some(match layout {
                    Layout::LatLong { .. } => (lat_long(r), 0),
                    Layout::Cube { .. } => {
                        let (face, st) = cube::face_of(cube::cube_from_world(r));
                        (st, face)
                    }
                })
            }
            Self::Extruded { template, object } => {
                Some(template.param_and_chart(point_to(object.as_ref(), q.p)))
            }
        }
    }

    /// (s, t) at the pixel and its derivatives: central differences over
    /// ±½ pixel, one-sided where one side leaves the chart or misses, zero
    /// where both do; a periodic s is unwrapped across its seam.
    #[must_use]
    pub fn coords(&self, s: &Surface, derivatives: bool, counts: &mut Lookups) -> Option<Coords> {
        let (st, chart) = self.coords_at(&s.at, counts)?;
        let mut out = Coords {
            st,
            ..Coords::default()
        };
        if derivatives {
            (out.d_dx, out.d_dy) = self.differences(s, st, chart, counts);
        }
        if let Self::Environment { roughness, layout } = self {
            layout.place(&mut out, chart, if derivatives { *roughness } else { 0.0 });
        }
        Some(out)
    }

    /// ∂(s, t)/∂x and ∂(s, t)/∂y at `s`, whose (s, t) is `st` in `chart`.
    fn differences(
        &self,
        s: &Surface,
        st: DVec2,
        chart: usize,
        counts: &mut Lookups,
    ) -> (DVec2, DVec2) {
        let periodic = self.periodic();
        let unwrap = |mut d: DVec2| {
            if periodic {
                d.x -= d.x.round();
            }
            d
        };
        let mut side = |ex: f64, ey: f64| {
            self.coords_at(&s.offset(ex, ey), counts)
                .filter(|&(_, c)| c == chart)
                .map(|(v, _)| v)
        };
        let mut diff =
            |ex: f64, ey: f64| match (side(ex * 0.5, ey * 0.5), side(-ex * 0.5, -ey * 0.5)) {
                (Some(a), Some(b)) => unwrap(a - b),
                (Some(a), None) => unwrap(a - st) * 2.0,
                (None, Some(b)) => unwrap(st - b) * 2.0,
                (None, None) => DVec2::ZERO,
            };
        (diff(1.0, 0.0), diff(0.0, 1.0))
    }
}

/// Widens a footprint by a lobe of widths `ws`, `wt` along s and t: the
/// footprint's covariance J·Jᵀ plus the lobe's, diag(ws², wt²),
/// refactored as J' = its Cholesky factor — what an elliptical filter
/// reads is J'·J'ᵀ, the sum.
fn widen(c: &mut Coords, ws: f64, wt: f64) {
    let (a, b) = (c.d_dx, c.d_dy);
    // Covariance of (s, t): columns a, b of J.
    let css = a.x * a.x + b.x * b.x + ws * ws;
    let cst = a.x * a.y + b.x * b.y;
    let ctt = a.y * a.y + b.y * b.y + wt * wt;
    let l11 = css.sqrt();
    let l21 = cst / l11;
    let l22 = (ctt - l21 * l21).max(0.0).sqrt();
    c.d_dx = DVec2::new(l11, l21);
    c.d_dy = DVec2::new(0.0, l22);
}

/// A procedural solid texture placed on a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Procedural {
    /// The texture.
    pub texture: SolidTexture,
    /// Where its unit lies: the template's frame, scaled so that its
    /// longest side is 1.
    pub template: Template,
    /// Object from world (`None`: the same).
    pub object: Option<DAffine3>,
}

impl Procedural {
    /// The point `p` (world) in the texture's units.
    fn unit(&self, p: DVec3) -> DVec3 {
        self.template.local(point_to(self.object.as_ref(), p)) / self.scale()
    }

    fn scale(&self) -> f64 {
        self.template.size.max_element().max(f64::MIN_POSITIVE)
    }

    /// The texture's colour over the pixel's footprint on the surface
    /// (its width the longer of the point's steps per pixel in x and y),
    /// or at its centre alone unless `filtered` (a filter that reads no
    /// footprint, such as `point`), adding the noise octaves evaluated to
    /// `octaves`.
    #[must_use]
    pub fn color(&self, s: &Surface, filtered: bool, octaves: &mut u64) -> [u8; 3] {
        let p = self.unit(s.at.p);
        if !filtered {
            return self.texture.color(p, 0.0, octaves);
        }
        // The template's frame is orthonormal: lengths are the object's.
        let step = |d: DVec3| vector_to(self.object.as_ref(), d).length() / self.scale();
        let w = step(s.dx.p).max(step(s.dy.p));
        let w = if w.is_finite() { w } else { 0.0 };
        self.texture.color(p, w, octaves)
    }
}
