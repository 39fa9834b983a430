//! From world to screen (thesis §3.3, A.1 PROJECTION and VIEW-REF. PNT).
//!
//! `view_from_world` is a right-handed look-at: the eye at the origin
//! looking down −z, +y up. `clip_from_view` is
//! - perspective, with reverse depth and no far plane:
//!   `clip = (f/aspect·x, f·y, near, −z)`, f = 1/tan(fov_y/2), so depth
//!   `z/w = near/distance` runs from 1 at the near plane towards 0 far away;
//! - axonometric (orthographic) of world height `height`, with depth
//!   `(far − distance)/(far − near)`, 1 at the near plane, 0 at the far one.
//!
//! Inside the view volume: −w ≤ x, y ≤ w and 0 ≤ z ≤ w. Near and far come
//! from the scene's bounding sphere: perspective near = 10⁻⁵ × the distance
//! to the sphere's far side, or 10⁻² × the gap to the nearest model's bounds
//! if that is smaller (so one model far away does not clip the rest;
//! reverse depth keeps f32 precision relative, so a small near costs
//! nothing);
//! axonometric near/far bracket the whole sphere, so the eye only sets the
//! direction.
//!
//! NDC to pixels: `x_pix = (x_ndc + 1)/2·W`, `y_pix = (1 − y_ndc)/2·H`;
//! pixel (x, y) covers [x, x+1) × [y, y+1) with its centre at (x+0.5, y+0.5),
//! row 0 at the top.

use glam::{DMat4, DVec3, DVec4, Vec2};

use crate::scene::{Camera, Projection};

/// The camera for one output size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World to clip space.
    pub clip_from_world: DMat4,
    /// Output size in pixels.
    pub size: [u32; 2],
    /// Near distance along the line of sight.
    pub near: f64,
    /// Far distance (axonometric only; infinite for perspective).
    pub far: f64,
    /// Whether the projection is axonometric.
    pub axonometric: bool,
}

/// Right-handed look-at: the eye to the origin, the line of sight to −z,
/// `up` (made perpendicular) to +y.
fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let f = (target - eye).normalize_or(DVec3::NEG_Z);
    let s = f.cross(up).normalize_or(DVec3::X);
    let u = s.cross(f);
    DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

impl View {
    /// The view of `camera` at `size`, with near (and far) fitted to the
    /// bounding sphere `(centre, radius)` of the scene, if any.
    #[must_use]
    pub fn new(camera: &Camera, size: [u32; 2], bounds: Option<(DVec3, f64)>) -> Self {
        Self::fitted(camera, size, bounds, None)
    }

    /// As [`View::new`], with the perspective near plane at most 10⁻² ×
    /// `nearest`, the distance from the eye at which the nearest geometry
    /// may lie.
    #[must_use]
    pub fn fitted(
        camera: &Camera,
        size: [u32; 2],
        bounds: Option<(DVec3, f64)>,
        nearest: Option<f64>,
    ) -> Self {
        let view_from_world = look_at(camera.eye, camera.target, camera.up);
        let aspect = f64::from(size[0].max(1)) / f64::from(size[1].max(1));
        let forward = (camera.target - camera.eye).normalize_or(DVec3::NEG_Z);
        let (centre_dist, radius) = bounds.map_or((1.0, 1.0), |(c, r)| {
            ((c - camera.eye).dot(forward), r.max(f64::MIN_POSITIVE))
        });
        match camera.projection {
            Projection::Perspective { fov_y_deg } => {
                let f = 1.0 / (fov_y_deg.to_radians() / 2.0).tan();
                let reach = (centre_dist + radius).max(f64::MIN_POSITIVE);
                let gap = nearest.map_or(f64::INFINITY, |d| d * 1e-2);
                let near = (reach * 1e-5).min(gap).max(1e-30);
                let clip_from_view = DMat4::from_cols(
                    DVec4::new(f / aspect, 0.0, 0.0, 0.0),
                    DVec4::new(0.0, f, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, 0.0, -1.0),
                    DVec4::new(0.0, 0.0, near, 0.0),
                );
                Self {
                    clip_from_world: clip_from_view * view_from_world,
                    size,
                    near,
                    far: f64::INFINITY,
                    axonometric: false,
                }
            }
            Projection::Axonometric { height } => {
                let margin = radius * 0.01 + f64::MIN_POSITIVE;
                let near = centre_dist - radius - margin;
                let far = centre_dist + radius + margin;
                let depth = 1.0 / (far - near);
                let clip_from_view = DMat4::from_cols(
                    DVec4::new(2.0 / (height * aspect), 0.0, 0.0, 0.0),
                    DVec4::new(0.0, 2.0 / height, 0.0, 0.0),
                    DVec4::new(0.0, 0.0, depth, 0.0),
                    DVec4::new(0.0, 0.0, far * depth, 1.0),
                );
                Self {
                    clip_from_world: clip_from_view * view_from_world,
                    size,
                    near,
                    far,
                    axonometric: true,
                }
            }
        }
    }

    /// Pixel position of a clip-space point with w > 0.
    #[must_use]
    pub fn to_pixel(&self, clip: DVec4) -> Vec2 {
        let (x, y) = (clip.x / clip.w, clip.y / clip.w);
        Vec2::new(
            ((x + 1.0) * 0.5 * f64::from(self.size[0])) as f32,
            ((1.0 - y) * 0.5 * f64::from(self.size[1])) as f32,
        )
    }

    /// The pixel position and depth (z/w) of a world point, if it is inside
    /// the view volume.
    #[must_use]
    pub fn project(&self, world: DVec3) -> Option<(Vec2, f32)> {
        let c = self.clip_from_world * world.extend(1.0);
        let inside = c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w && c.z >= 0.0 && c.z <= c.w;
        inside.then(|| (self.to_pixel(c), (c.z / c.w) as f32))
    }

    /// The world point at pixel position `pixel` and depth `depth` (z/w, as
    /// [`View::project`] gives it): the inverse of `project`. `None` for a
    /// depth outside (0, 1] (0 is infinitely far in perspective) or a
    /// position that is not finite.
    #[must_use]
    pub fn unproject(&self, pixel: Vec2, depth: f32) -> Option<DVec3> {
        let [w, h] = self.size.map(f64::from);
        let (px, py, z) = (f64::from(pixel.x), f64::from(pixel.y), f64::from(depth));
        let inside = z > 0.0 && z <= 1.0;
        if !(inside && px.is_finite() && py.is_finite()) {
            return None;
        }
        let ndc = DVec4::new(2.0 * px / w - 1.0, 1.0 - 2.0 * py / h, z, 1.0);
        let world = self.clip_from_world.inverse() * ndc;
        let p = world.truncate() / world.w;
        p.is_finite().then_some(p)
    }
}
