//! Light at a point: ambient plus directional lights, each diffuse
//! (Lambert) and specular (Blinn–Phong: (n·h)^glossiness, h the unit
//! vector half way between the light and the eye), for a model's
//! material. [`Lighting::at`] serves Gouraud's vertices and Phong's pixels
//! alike, so the two agree wherever their normals do.

use glam::{DVec3, Vec2, Vec3};

use crate::mapping::surface::Eye;
use crate::sample::div256_even;
use crate::scene::{Light, MAX_EXTRA_LIGHTS, Material};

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

/// The scene's lights and where the eye is, ready for the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lighting {
    /// Unit directions towards the lights and their intensities; the
    /// first `count` are the scene's.
    lights: [(Vec3, f32); 1 + MAX_EXTRA_LIGHTS],
    count: usize,
    /// Ambient intensity.
    ambient: f32,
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
        let mut lights = [(Vec3::Z, 0.0); 1 + MAX_EXTRA_LIGHTS];
        let all = std::iter::once((light.direction, light.intensity))
            .chain(light.extra.iter().map(|e| (e.direction, e.intensity)))
            .take(lights.len());
        let mut count = 0;
        for (slot, (d, i)) in lights.iter_mut().zip(all) {
            *slot = (d.normalize_or(DVec3::Z).as_vec3(), i as f32);
            count += 1;
        }
        Self {
            lights,
            count,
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
    /// intensity, which adds white), summed over the lights; from a light
    /// the point faces away from, nothing.
    #[inline]
    pub(crate) fn at(
        &self,
        n: Vec3,
        to_eye: impl FnOnce() -> Vec3,
        material: &PreparedMaterial,
    ) -> Vec2 {
        let (l, intensity) = self.lights[0];
        let nl = n.dot(l);
        // One light without a highlight: the thesis's formula as written.
        if self.count == 1 && (nl <= 0.0 || material.specular <= 0.0) {
            return Vec2::new(self.ambient + intensity * nl.max(0.0), 0.0);
        }
        let mut to_eye = Some(to_eye);
        let mut eye = Vec3::ZERO;
        let mut light = Vec2::new(self.ambient, 0.0);
        for &(l, intensity) in &self.lights[..self.count] {
            let nl = n.dot(l);
            if nl <= 0.0 {
                continue;
            }
            light.x += intensity * nl;
            if material.specular > 0.0 {
                if let Some(f) = to_eye.take() {
                    eye = f();
                }
                let h = (l + eye).normalize_or_zero();
                light.y +=
                    material.specular * intensity * n.dot(h).max(0.0).powf(material.glossiness);
            }
        }
        light
    }
}

/// Intensities above this are clamped (4 = four times the texture colour).
const MAX_INTENSITY: f32 = 4.0;

/// `color` lit by `light` (diffuse, specular) in fixed point: the colour
/// times the diffuse intensity in 1/256 steps, plus the highlight's white,
/// each step rounded to nearest, ties to even (truncating the intensity
/// made every lit frame about a third of a level darker; ties up, a grey
/// of 128 at odd steps a quarter of a level brighter).
#[inline]
pub(crate) fn lit(color: [u8; 3], light: Vec2) -> [u8; 3] {
    // + ½ then truncation: round() is a libm call on baseline x86-64.
    let k = (light.x.clamp(0.0, MAX_INTENSITY) * 256.0 + 0.5) as u32;
    let s = (light.y.clamp(0.0, MAX_INTENSITY) * (255.0 * 256.0) + 0.5) as u32;
    color.map(|v| div256_even(u32::from(v) * k + s).min(255) as u8)
}

#[cfg(test)]
mod tests {
    use super::lit;
    use glam::Vec2;

    /// Every byte at every diffuse step up to 4 (exact in f32), with and
    /// without a highlight, against exact arithmetic rounded half to even.
    #[test]
    fn lit_rounds_the_exact_product_ties_to_even() {
        for k in 0..=1024u32 {
            for s in [0u32, 1, 128, 300, 12_345] {
                let light = Vec2::new(k as f32 / 256.0, s as f32 / (255.0 * 256.0));
                for v in 0..=255u8 {
                    let exact = (f64::from(v) * f64::from(k) + f64::from(s)) / 256.0;
                    let want = exact.round_ties_even().min(255.0) as u8;
                    assert_eq!(lit([v; 3], light), [want; 3], "v {v}, k {k}, s {s}");
                }
            }
        }
    }
}
