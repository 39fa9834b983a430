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

/// `out[index[k]] = lit(color[k], (diffuse[k], 0))` for k < `n`, in
/// order (a pixel twice in the batch ends with its later colour): Gouraud
/// without a highlight, the common frame, eight at a time with AVX2.
pub(crate) fn lit_diffuse(
    n: usize,
    index: &[u32],
    diffuse: &[f32],
    color: &[[u8; 3]],
    out: &mut [[u8; 3]],
) {
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if crate::sample::simd::avx2() {
        // SAFETY: the CPU has AVX2 (checked just now).
        done = unsafe { lit_diffuse_avx2(n, index, diffuse, color, out) };
    }
    for k in done..n {
        out[index[k] as usize] = lit(color[k], Vec2::new(diffuse[k], 0.0));
    }
}

/// The whole groups of eight of [`lit_diffuse`]; returns how many pixels
/// it wrote. A group of consecutive pixels is stored at once, any other
/// lane by lane in order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lit_diffuse_avx2(
    n: usize,
    index: &[u32],
    diffuse: &[f32],
    color: &[[u8; 3]],
    out: &mut [[u8; 3]],
) -> usize {
    #[allow(clippy::wildcard_imports)]
    use std::arch::x86_64::*;

    use crate::sample::simd::lanes::{lane_index, lanes_i, load_f, load_i};
    use crate::sample::simd::rgb::{channel, div256_even8, load_rgb, place, store_rgb};
    use crate::texture::unpack;

    let iota = lane_index();
    let mut k = 0;
    while k + 8 <= n {
        let words = load_rgb(color, k);
        let x: &[f32; 8] = diffuse[k..k + 8]
            .try_into()
            .unwrap_or_else(|_| unreachable!());
        // lit's clamp, + ½ and truncation; max maps NaN to 0, as `as u32`.
        let x = _mm256_min_ps(
            _mm256_max_ps(load_f(x), _mm256_setzero_ps()),
            _mm256_set1_ps(MAX_INTENSITY),
        );
        let step = _mm256_cvttps_epi32(_mm256_add_ps(
            _mm256_mul_ps(x, _mm256_set1_ps(256.0)),
            _mm256_set1_ps(0.5),
        ));
        let mut lit = _mm256_setzero_si256();
        for c in 0..3 {
            let v = div256_even8(_mm256_mullo_epi32(channel(words, c), step));
            lit = _mm256_or_si256(lit, place(_mm256_min_epi32(v, _mm256_set1_epi32(255)), c));
        }
        let at: &[u32; 8] = index[k..k + 8]
            .try_into()
            .unwrap_or_else(|_| unreachable!());
        let at_v = load_i(&at.map(u32::cast_signed));
        let first = at[0] as usize;
        let run = _mm256_add_epi32(_mm256_set1_epi32(at[0].cast_signed()), iota);
        let consecutive = _mm256_movemask_epi8(_mm256_cmpeq_epi32(at_v, run)) == -1;
        match out.get_mut(first..first + 8) {
            Some(row) if consecutive => {
                let row: &mut [[u8; 3]; 8] = row.try_into().unwrap_or_else(|_| unreachable!());
                store_rgb(lit, row);
            }
            _ => {
                for (&i, w) in at.iter().zip(lanes_i(lit)) {
                    out[i as usize] = unpack(w);
                }
            }
        }
        k += 8;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::{lit, lit_diffuse};
    use crate::sample::testing::xorshift;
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

    /// The batch equals `lit` pixel by pixel: whole groups and the rest,
    /// runs of consecutive pixels and scattered ones, a pixel twice (the
    /// later colour stays), intensities below 0, above 4, NaN, infinite.
    #[test]
    fn avx2_lit_diffuse_writes_what_lit_gives_one_at_a_time() {
        crate::sample::simd::require_avx2();
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || xorshift(&mut x);
        let odd = [f32::NAN, f32::INFINITY, -f32::INFINITY, -0.5, 7.0, 4.0, 0.0];
        for n in [0, 5, 8, 13, 56, 64] {
            for scattered in [false, true] {
                let index: Vec<u32> = (0..64u32)
                    .map(|k| {
                        if scattered && k % 5 == 3 {
                            (next() % 300) as u32
                        } else {
                            100 + k
                        }
                    })
                    .collect();
                let diffuse: Vec<f32> = (0..64)
                    .map(|k| {
                        if k % 7 == 2 {
                            odd[k % odd.len()]
                        } else {
                            (next() % 5000) as f32 / 1000.0 - 0.3
                        }
                    })
                    .collect();
                let color: Vec<[u8; 3]> =
                    (0..64).map(|_| [0; 3].map(|_: u8| next() as u8)).collect();
                let (mut got, mut want) = (vec![[1u8; 3]; 300], vec![[1u8; 3]; 300]);
                lit_diffuse(n, &index, &diffuse, &color, &mut got);
                for k in 0..n {
                    want[index[k] as usize] = lit(color[k], Vec2::new(diffuse[k], 0.0));
                }
                assert_eq!(got, want, "n {n}, scattered {scattered}");
            }
        }
    }
}
