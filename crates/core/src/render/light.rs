//! Light at a point: ambient plus one directional light, diffuse
//! (Lambert) and specular (Blinn–Phong: (n·h)^glossiness, h the unit
//! vector half way between the light and the eye), for a model's
//! material. [`Lighting::at`] serves Gouraud's vertices and Phong's pixels
//! alike, so the two agree wherever their normals do.

use glam::{DVec3, Vec2, Vec3};

use crate::mapping::surface::Eye;
use crate::scene::{Light, Material};

/// A model's material as the frame uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PreparedMaterial {
    /// The colour under the layers.
    pub color: [u8; 3],
    /// Weight of the highlight (0: none).
    pub specular: f32,
    /// Its exponent.
    pub glossiness: f32,
}

impl PreparedMaterial {
    pub(crate) fn of(m: &Material) -> Self {
        Self {
            color: m.color,
            specular: m.specular as f32,
            glossiness: m.glossiness as f32,
        }
    }
}

/// The scene's light and where the eye is, ready for the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lighting {
    /// Unit direction towards the light.
    pub to_light: Vec3,
    /// Diffuse (and specular) intensity of the light.
    pub diffuse: f32,
    /// Ambient intensity.
    pub ambient: f32,
    /// The eye point (perspective) or `None` (axonometric).
    eye: Option<Vec3>,
    /// The view ray through pixel position (x, y), unnormalised, is
    /// `ray[0] + x·ray[1] + y·ray[2]` (constant for an axonometric view).
    ray: [Vec3; 3],
}

impl Lighting {
    /// `light` as seen through `eye`.
    pub(crate) fn new(light: &Light, eye: &Eye) -> Self {
        let (origin, dx, dy) = eye.rays();
        Self {
            to_light: light.direction.normalize_or(DVec3::Z).as_vec3(),
            diffuse: light.intensity as f32,
            ambient: light.ambient as f32,
            eye: eye.position().map(DVec3::as_vec3),
            ray: [origin, dx, dy].map(DVec3::as_vec3),
        }
    }

    /// This light for `eye` (the same camera, another projection: the
    /// quality harness's sub-pixel shifts).
    pub(crate) fn for_eye(&self, eye: &Eye) -> Self {
        let (origin, dx, dy) = eye.rays();
        Self {
            ray: [origin, dx, dy].map(DVec3::as_vec3),
            ..*self
        }
    }

    /// The unit direction from world point `p` towards the eye (a vertex).
    #[inline]
    pub(crate) fn eye_from_vertex(&self, p: Vec3) -> Vec3 {
        match self.eye {
            Some(e) => (e - p).normalize_or_zero(),
            None => -self.ray[0].normalize_or_zero(),
        }
    }

    /// The unit direction towards the eye from the surface seen at pixel
    /// position (`x`, `y`) (a pixel's centre is at i + ½).
    #[inline]
    pub(crate) fn eye_from_pixel(&self, x: f32, y: f32) -> Vec3 {
        let [o, dx, dy] = self.ray;
        -(o + dx * x + dy * y).normalize_or_zero()
    }

    /// The light at a point with unit normal `n` seen from unit direction
    /// `to_eye` (asked for only if the material has a highlight):
    /// (diffuse intensity, which scales the surface's colour; specular
    /// intensity, which adds white). Facing away from the light, ambient
    /// alone.
    #[inline]
    pub(crate) fn at(
        &self,
        n: Vec3,
        to_eye: impl FnOnce() -> Vec3,
        material: &PreparedMaterial,
    ) -> Vec2 {
        let nl = n.dot(self.to_light);
        if nl <= 0.0 {
            return Vec2::new(self.ambient, 0.0);
        }
        let diffuse = self.ambient + self.diffuse * nl;
        if material.specular <= 0.0 {
            return Vec2::new(diffuse, 0.0);
        }
        let h = (self.to_light + to_eye()).normalize_or_zero();
        let nh = n.dot(h).max(0.0);
        Vec2::new(
            diffuse,
            material.specular * self.diffuse * nh.powf(material.glossiness),
        )
    }
}

/// Intensities above this are clamped (4 = four times the texture colour).
const MAX_INTENSITY: f32 = 4.0;

/// `color` lit by `light` (diffuse, specular) in fixed point: the colour
/// times the diffuse intensity in 1/256 steps, plus the highlight's white.
#[inline]
pub(crate) fn lit(color: [u8; 3], light: Vec2) -> [u8; 3] {
    let k = (light.x.clamp(0.0, MAX_INTENSITY) * 256.0) as u32;
    let s = (light.y.clamp(0.0, MAX_INTENSITY) * (255.0 * 256.0)) as u32;
    color.map(|v| ((u32::from(v) * k + s + 128) >> 8).min(255) as u8)
}

/// [`lit`] without a highlight.
#[inline]
pub(crate) fn lit_diffuse(color: [u8; 3], diffuse: f32) -> [u8; 3] {
    let k = (diffuse.clamp(0.0, MAX_INTENSITY) * 256.0) as u32;
    color.map(|v| ((u32::from(v) * k + 128) >> 8).min(255) as u8)
}
