//! References to measure a frame against: the exact one for a planar
//! scene, and the dense supersampled one for any scene.
//!
//! Exact: one model, flat, with one layer whose (u, v) is an affine
//! function of position on the plane (a plane mesh, a flat Bézier patch).
//! Each pixel's corners are cast as rays onto the plane; their texel
//! coordinates bound the pixel's exact preimage (a projective map keeps
//! lines straight), and [`AreaTexture::integrate`] averages the texture
//! over it. A pixel counts as covered when its four corners land inside
//! the model's (u, v) rectangle.
//!
//! Dense: `n`×`n` frames, each shifted by a stratified, seeded sub-pixel
//! offset, drawn with the `point` filter (the base texture's texels, no
//! filtering) and averaged per pixel: a box pixel filter. A pixel counts
//! as covered when every sample hit the model.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::area::AreaTexture;
use crate::error::{Error, Location, Result};
use crate::render::{Control, Prepared, Renderer};
use crate::scene::{Filter, Shading};

/// A reference image: mean texel value per pixel (8-bit units) and which
/// pixels it covers.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Width and height in pixels.
    pub size: [u32; 2],
    /// Row-major from the top row, like the frame.
    pub rgb: Vec<[f64; 3]>,
    /// Whether the pixel is wholly covered by the model.
    pub covered: Vec<bool>,
}

impl Reference {
    /// Number of covered pixels.
    #[must_use]
    pub fn covered_count(&self) -> usize {
        self.covered.iter().filter(|&&c| c).count()
    }
}

fn not_exact(why: &str) -> Error {
    Error::unsupported(
        Location::field("quality.reference"),
        format!("no exact reference for this scene: {why}"),
    )
}

/// The plane of a flat model and its affine map from position to (u, v).
struct Plane {
    origin: DVec3,
    normal: DVec3,
    /// uv = uv0 + a·(p − origin)·e1* + …: rows of the map's 2×3 matrix.
    du: DVec3,
    dv: DVec3,
    uv0: DVec2,
    /// The model's (u, v) rectangle.
    lo: DVec2,
    hi: DVec2,
}

impl Plane {
    fn of(prepared: &Prepared) -> Result<Self> {
        let [model] = prepared.models.as_slice() else {
            return Err(not_exact("it must have exactly one model"));
        };
        if model.layers.len() != 1 {
            return Err(not_exact("the model must have exactly one layer"));
        }
        let verts = &model.mesh.vertices;
        let pos = |i: u32| verts[i as usize].position.as_dvec3();
        let uv = |i: u32| verts[i as usize].uv.as_dvec2();
        // The largest triangle fixes the plane and the map.
        let tri = model
            .mesh
            .triangles
            .iter()
            .max_by(|a, b| {
                let area = |t: &&[u32; 3]| (pos(t[1]) - pos(t[0])).cross(pos(t[2]) - pos(t[0]));
                area(a).length().total_cmp(&area(b).length())
            })
            .ok_or_else(|| not_exact("the model has no triangles"))?;
        let (p0, e1, e2) = (
            pos(tri[0]),
            pos(tri[1]) - pos(tri[0]),
            pos(tri[2]) - pos(tri[0]),
        );
        let normal = e1.cross(e2).normalize_or_zero();
        if normal == DVec3::ZERO {
            return Err(not_exact("the model's triangles have no area"));
        }
        // Dual basis: a = (p − p0)·f1, b = (p − p0)·f2 with p − p0 = a e1 + b e2.
        let g = DMat4::from_cols(e1.extend(0.0), e2.extend(0.0), normal.extend(0.0), DVec4::W)
            .inverse();
        let (f1, f2) = (g.row(0).truncate(), g.row(1).truncate());
        let (w1, w2) = (uv(tri[1]) - uv(tri[0]), uv(tri[2]) - uv(tri[0]));
        let du = f1 * w1.x + f2 * w2.x;
        let dv = f1 * w1.y + f2 * w2.y;
        let plane = Self {
            origin: p0,
            normal,
            du,
            dv,
            uv0: uv(tri[0]),
            lo: DVec2::splat(f64::INFINITY),
            hi: DVec2::splat(f64::NEG_INFINITY),
        };
        // Every vertex on the plane and on the map.
        let scale = verts
            .iter()
            .map(|v| (v.position.as_dvec3() - p0).length())
            .fold(0.0, f64::max)
            .max(1e-30);
        let (mut lo, mut hi) = (plane.lo, plane.hi);
        for v in verts {
            let p = v.position.as_dvec3();
            if (p - p0).dot(normal).abs() > 1e-5 * scale {
                return Err(not_exact("the model is not flat"));
            }
            if (plane.uv_at(p) - v.uv.as_dvec2()).abs().max_element() > 1e-4 {
                return Err(not_exact("(u, v) is not an affine function of position"));
            }
            lo = lo.min(v.uv.as_dvec2());
            hi = hi.max(v.uv.as_dvec2());
        }
        // The mesh must fill its (u, v) rectangle.
        let uv_area: f64 = model
            .mesh
            .triangles
            .iter()
            .map(|t| 0.5 * (uv(t[1]) - uv(t[0])).perp_dot(uv(t[2]) - uv(t[0])).abs())
            .sum();
        let rect = (hi - lo).x * (hi - lo).y;
        if (uv_area - rect).abs() > 1e-6 * rect.max(1e-30) {
            return Err(not_exact("the mesh does not fill its (u, v) rectangle"));
        }
        Ok(Self { lo, hi, ..plane })
    }

    fn uv_at(&self, p: DVec3) -> DVec2 {
        let d = p - self.origin;
        self.uv0 + DVec2::new(d.dot(self.du), d.dot(self.dv))
    }
}

/// The exact reference of a planar scene (see the module doc).
///
/// # Errors
/// The scene is not one flat model with one affine-mapped layer, or is
/// shaded (the reference is the texture's average, unlit).
pub fn exact(prepared: &Prepared) -> Result<Reference> {
    if prepared.shading != Shading::None {
        return Err(not_exact("shading must be none"));
    }
    let plane = Plane::of(prepared)?;
    if prepared.models[0].periodic.is_some() {
        return Err(not_exact("the thesis's bumps must be off"));
    }
    let layer = &prepared.models[0].layers[0];
    if layer.bump.is_some() {
        return Err(not_exact("the layer must colour the model, not bump it"));
    }
    let crate::render::Source::Texture {
        texture, map: None, ..
    } = layer.source
    else {
        return Err(not_exact("the layer's mapping must be uv"));
    };
    let tables = &prepared.textures[texture];
    let area = AreaTexture::new(&tables.texture);
    let (tw, th) = (
        f64::from(tables.texture.width()),
        f64::from(tables.texture.height()),
    );
    let [w, h] = prepared.view.size;
    let world_from_clip = prepared.view.clip_from_world.inverse();
    let (fw, fh) = (f64::from(w), f64::from(h));
    // Texel coordinates where the ray through pixel-space point (x, y)
    // meets the plane, if it does in front and inside the rectangle.
    let corner = |x: u32, y: u32| -> Option<DVec2> {
        let ndc = DVec2::new(2.0 * f64::from(x) / fw - 1.0, 1.0 - 2.0 * f64::from(y) / fh);
        let at = |z: f64| {
            let p = world_from_clip * DVec4::new(ndc.x, ndc.y, z, 1.0);
            p.truncate() / p.w
        };
        let (a, b) = (at(1.0), at(0.5));
        let d = b - a;
        let denom = d.dot(plane.normal);
        if denom.abs() < 1e-300 {
            return None;
        }
        let t = (plane.origin - a).dot(plane.normal) / denom;
        if !(t >= 0.0 && t.is_finite()) {
            return None;
        }
        let uv = plane.uv_at(a + d * t);
        let eps = 1e-6;
        if uv.x < plane.lo.x - eps
            || uv.y < plane.lo.y - eps
            || uv.x > plane.hi.x + eps
            || uv.y > plane.hi.y + eps
        {
            return None;
        }
        let v = if layer.flip_v { 1.0 - uv.y } else { uv.y };
        Some(DVec2::new(
            uv.x * f64::from(layer.repeat[0]) * tw,
            v * f64::from(layer.repeat[1]) * th,
        ))
    };
    // Corners of one row of pixels at a time.
    let mut above: Vec<Option<DVec2>> = (0..=w).map(|x| corner(x, 0)).collect();
    let mut below = vec![None; w as usize + 1];
    let mut reference = Reference {
        size: [w, h],
        rgb: vec![[0.0; 3]; w as usize * h as usize],
        covered: vec![false; w as usize * h as usize],
    };
    for y in 0..h {
        for (x, c) in below.iter_mut().enumerate() {
            *c = corner(x as u32, y + 1);
        }
        for x in 0..w as usize {
            let quad = [above[x], above[x + 1], below[x + 1], below[x]];
            let Some(quad) = quad.into_iter().collect::<Option<Vec<_>>>() else {
                continue;
            };
            let (sum, a) = area.integrate(layer.wrap, &quad);
            if a > 0.0 && a.is_finite() {
                let i = y as usize * w as usize + x;
                reference.rgb[i] = sum.map(|s| s / a);
                reference.covered[i] = true;
            }
        }
        std::mem::swap(&mut above, &mut below);
    }
    Ok(reference)
}

/// The dense reference of any scene: `n`×`n` stratified point samples per
/// pixel (see the module doc), seeded by `seed`.
///
/// # Errors
/// As [`Renderer::render`].
pub fn dense(renderer: &Renderer, prepared: &Prepared, n: u32, seed: u64) -> Result<Reference> {
    let mut p = prepared.clone();
    p.filter = Filter::Point;
    let base = p.view.clip_from_world;
    let [w, h] = p.view.size;
    let pixels = w as usize * h as usize;
    let mut sums = vec![[0u32; 3]; pixels];
    let mut hits = vec![0u32; pixels];
    let mut target = p.new_target()?;
    // splitmix64 of the seed: xorshift's first outputs from a small seed
    // are tiny, which would put samples on texel edges.
    let mut rng = {
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) | 1
    };
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    for j in 0..n {
        for i in 0..n {
            // Pixel centre (x + ½) samples the point x + (i + ξ)/n.
            let ox = (f64::from(i) + next()) / f64::from(n) - 0.5;
            let oy = (f64::from(j) + next()) / f64::from(n) - 0.5;
            let shift = DMat4::from_cols(
                DVec4::X,
                DVec4::Y,
                DVec4::Z,
                DVec4::new(-2.0 * ox / f64::from(w), 2.0 * oy / f64::from(h), 0.0, 1.0),
            );
            // NDC x' = x − 2·ox/W, y' = y + 2·oy/H (clip x' = x + dx·w).
            p.reproject(shift * base);
            renderer.render(&p, &mut target, &Control::default())?;
            for (k, (&d, rgb)) in target.depth.iter().zip(&target.color).enumerate() {
                if d > 0.0 {
                    hits[k] += 1;
                    for c in 0..3 {
                        sums[k][c] += u32::from(rgb[c]);
                    }
                }
            }
        }
    }
    let count = n * n;
    Ok(Reference {
        size: [w, h],
        rgb: sums
            .iter()
            .map(|s| s.map(|v| f64::from(v) / f64::from(count)))
            .collect(),
        covered: hits.iter().map(|&k| k == count).collect(),
    })
}
