//! Light against its formulas, computed here in f64: Phong's pixels
//! against the Blinn–Phong value at the true sphere's normal (a ray cast),
//! Gouraud's and Phong's agreement at the mesh's vertices (placed by the
//! superellipsoid's own equation), a model's colour, and what each
//! shading computes per pixel.

use txtmp_core::glam::DVec3;

use super::support::{Camera, one_model, render};

/// The light of the tests: direction towards it, intensity, ambient.
const LIGHT: ([f64; 3], f64, f64) = ([1.0, -1.0, 2.0], 0.8, 0.1);

/// A second light (direction, intensity), from the left and behind.
const SECOND: ([f64; 3], f64) = ([-2.0, 0.5, 0.3], 0.5);

/// The surface of the tests: colour, specular weight, glossiness.
const MATERIAL: ([u8; 3], f64, f64) = ([200, 160, 120], 0.5, 24.0);

/// The test's lights: the first, and the second if `two`.
fn lights(two: bool) -> Vec<([f64; 3], f64)> {
    let mut l = vec![(LIGHT.0, LIGHT.1)];
    if two {
        l.push(SECOND);
    }
    l
}

/// The Blinn–Phong value of a channel of colour `c` at unit normal `n`
/// seen from unit direction `to_eye` under `lights`:
/// c·(ambient + Σ I·max(0, n·l)) + 255·Σ ks·I·(n·h)^g over the lights with
/// n·l > 0, clamped to 255.
fn blinn_phong(c: u8, n: DVec3, to_eye: DVec3, lights: &[([f64; 3], f64)]) -> f64 {
    let (_, ks, g) = MATERIAL;
    let (mut diffuse, mut specular) = (LIGHT.2, 0.0);
    for &(dir, intensity) in lights {
        let l = DVec3::from_array(dir).normalize();
        let nl = n.dot(l);
        if nl > 0.0 {
            let h = (l + to_eye).normalize();
            diffuse += intensity * nl;
            specular += ks * intensity * n.dot(h).max(0.0).powf(g);
        }
    }
    (f64::from(c) * diffuse + 255.0 * specular).min(255.0)
}

/// A unit sphere of `segments`, with the test's light (and the second
/// if `two`) and material, seen by `cam` with `shading`.
fn sphere(cam: &Camera, shading: &str, segments: [u32; 2], two: bool) -> txtmp_core::Scene {
    let ([x, y, z], i, a) = (LIGHT.0, LIGHT.1, LIGHT.2);
    let ([r, g, b], ks, gl) = MATERIAL;
    let mut s = one_model(
        cam.size,
        &cam.toml(),
        &format!("shading = \"{shading}\""),
        &format!(
            "kind = \"superellipsoid\"\nm = 1\nn = 1\nsegments = [{}, {}]\n\
             color = [{r}, {g}, {b}]\nspecular = {ks}\nglossiness = {gl}",
            segments[0], segments[1]
        ),
    );
    s.light.direction = DVec3::new(x, y, z);
    s.light.intensity = i;
    s.light.ambient = a;
    if two {
        let ([x, y, z], intensity) = SECOND;
        s.light.extra.push(txtmp_core::scene::Directional {
            direction: DVec3::new(x, y, z),
            intensity,
        });
    }
    s
}

/// Where the ray from `o` along unit `d` meets the unit sphere first.
fn hit_sphere(o: DVec3, d: DVec3) -> Option<DVec3> {
    let b = o.dot(d);
    let disc = b * b - (o.length_squared() - 1.0);
    (disc >= 0.0).then(|| o + d * (-b - disc.sqrt()))
}

/// A pinhole camera of `size`² pixels that sees the sphere and its
/// highlight.
fn looking_at_the_sphere(size: u32) -> Camera {
    Camera::new(
        DVec3::new(1.0, -3.5, 1.5),
        DVec3::ZERO,
        Some(40.0),
        0.0,
        [size, size],
    )
}

#[test]
fn phong_is_blinn_phong_at_the_true_normal() {
    let pinhole = looking_at_the_sphere(200);
    // Parallel rays: the eye's direction is the same at every pixel.
    let parallel = Camera::new(pinhole.eye, DVec3::ZERO, None, 2.6, [200, 200]);
    for (cam, two) in [(&pinhole, false), (&pinhole, true), (&parallel, true)] {
        let lights = lights(two);
        let (t, stats) = render(&sphere(cam, "phong", [256, 128], two), 2);
        assert_eq!(stats.pixel_normals, stats.pixels_shaded);
        assert_eq!(stats.vertices_lit, 0, "Phong lights no vertex");
        let (mut checked, mut worst, mut sum, mut signed) = (0, 0f64, 0f64, 0f64);
        let mut highlight = 0;
        for y in 0..cam.size[1] {
            for x in 0..cam.size[0] {
                let (o, d) = cam.ray(x, y);
                let Some(p) = hit_sphere(o, d) else { continue };
                // Away from the silhouette, where the polygon and the
                // sphere part.
                if p.dot(-d) < 0.3 {
                    continue;
                }
                let got = t.color()[(y * cam.size[0] + x) as usize];
                for (&g, &c) in got.iter().zip(&MATERIAL.0) {
                    let want = blinn_phong(c, p, -d, &lights);
                    let err = (f64::from(g) - want).abs();
                    worst = worst.max(err);
                    sum += err;
                    signed += f64::from(g) - want;
                }
                highlight += usize::from(blinn_phong(0, p, -d, &lights) > 60.0);
                checked += 1;
            }
        }
        let mean = sum / (3.0 * checked as f64);
        let bias = signed / (3.0 * checked as f64);
        eprintln!(
            "phong, {} lights, {}: {checked} pixels, worst {worst:.3}, mean {mean:.4}, bias {bias:+.4}, highlight {highlight}",
            lights.len(),
            if cam.tan_half.is_some() {
                "perspective"
            } else {
                "axonometric"
            }
        );
        assert!(checked > 12_000, "{checked} pixels");
        assert!(
            highlight > 50,
            "the view shows the highlight: {highlight} pixels"
        );
        assert!(
            worst <= 1.5 && mean <= 0.4 && bias.abs() <= 0.05,
            "{} lights, {checked} pixels: worst {worst:.2} levels, mean {mean:.3}, bias {bias:+.3}",
            lights.len()
        );
    }
}

/// The vertices of a unit sphere of `segments` (DESIGN.md's
/// superellipsoid: ω = −π + 2πu around, η = −π/2 + πv south to north).
fn sphere_vertices(segments: [u32; 2]) -> Vec<DVec3> {
    use std::f64::consts::PI;
    let [nu, nv] = segments;
    let mut v = Vec::new();
    for j in 1..nv {
        for i in 0..nu {
            let w = -PI + 2.0 * PI * f64::from(i) / f64::from(nu);
            let e = -PI / 2.0 + PI * f64::from(j) / f64::from(nv);
            v.push(DVec3::new(e.cos() * w.cos(), e.cos() * w.sin(), e.sin()));
        }
    }
    v
}

/// Where world point `p` projects on `cam`'s screen, in pixels (the
/// centre of pixel (i, j) is (i + ½, j + ½)).
fn project(cam: &Camera, p: DVec3) -> (f64, f64) {
    let r = p - cam.eye;
    let z = r.dot(cam.forward);
    let t = cam.tan_half.expect("a pinhole");
    let [w, h] = cam.size.map(f64::from);
    let nx = r.dot(cam.right) / (z * t * w / h);
    let ny = r.dot(cam.up) / (z * t);
    ((nx + 1.0) / 2.0 * w, (1.0 - ny) / 2.0 * h)
}

#[test]
fn gouraud_and_phong_agree_at_vertices_and_part_between() {
    let cam = looking_at_the_sphere(400);
    // Coarse, so that the two differ inside the triangles.
    let segments = [32, 16];
    let (g, gs) = render(&sphere(&cam, "gouraud", segments, true), 2);
    let (p, ps) = render(&sphere(&cam, "phong", segments, true), 2);
    assert_eq!(gs.pixel_normals, 0, "Gouraud interpolates no normal");
    assert_eq!(ps.pixel_normals, ps.pixels_shaded);
    let at = |t: &txtmp_core::Target, x: usize, y: usize| t.color()[y * cam.size[0] as usize + x];
    let (mut near, mut largest) = (0, 0);
    for v in sphere_vertices(segments) {
        // Facing the eye, and projected within 0.2 pixel of a pixel centre.
        if v.dot((cam.eye - v).normalize()) < 0.3 {
            continue;
        }
        let (sx, sy) = project(&cam, v);
        let (x, y) = (sx.floor(), sy.floor());
        if (sx - x - 0.5).hypot(sy - y - 0.5) > 0.2 {
            continue;
        }
        let (x, y) = (x as usize, y as usize);
        let (a, b) = (at(&g, x, y), at(&p, x, y));
        for c in 0..3 {
            let d = (i32::from(a[c]) - i32::from(b[c])).abs();
            largest = largest.max(d);
            assert!(
                d <= 1,
                "vertex {v:?} at pixel ({x}, {y}): Gouraud {a:?}, Phong {b:?}"
            );
        }
        near += 1;
    }
    assert!(near >= 8, "{near} vertices on pixel centres");
    eprintln!("vertices: {near} on pixel centres, largest difference {largest}");
    // Between the vertices the highlight is Phong's alone.
    let worst = g
        .color()
        .iter()
        .zip(p.color())
        .map(|(a, b)| {
            (0..3)
                .map(|c| (i32::from(a[c]) - i32::from(b[c])).abs())
                .max()
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    eprintln!("between: Gouraud and Phong differ by up to {worst}");
    assert!(worst > 15, "Gouraud and Phong differ by at most {worst}");
}

#[test]
fn a_models_colour_shows_where_no_layer_covers_it() {
    let cam = Camera::new(
        DVec3::new(0.5, -4.0, 1.0),
        DVec3::ZERO,
        Some(35.0),
        0.0,
        [64, 64],
    );
    let mut s = sphere(&cam, "none", [32, 16], false);
    let (t, _) = render(&s, 1);
    let centre = t.color()[32 * 64 + 32];
    assert_eq!(centre, MATERIAL.0, "unlit, the colour itself");
    // An opaque layer hides it; a transparent one blends over it.
    s.models[0].layers.push(txtmp_core::scene::Layer::new(
        txtmp_core::scene::TextureSource::Checker {
            size: 16,
            checks: 1,
        },
    ));
    s.models[0].layers[0].transparency = 0.5;
    let (t, _) = render(&s, 1);
    let c = t.color()[32 * 64 + 32];
    // The one-check checker is white at its first texel... whichever it
    // is here, the blend is half way between it and the colour.
    assert!(
        c == [228, 208, 188] || c == [100, 80, 60],
        "{c:?}: half way between {:?} and white or black",
        MATERIAL.0
    );
}

#[test]
fn a_scene_built_with_too_many_lights_is_refused_not_half_lit() {
    let cam = looking_at_the_sphere(32);
    let mut s = sphere(&cam, "phong", [16, 8], false);
    let light = txtmp_core::scene::Directional {
        direction: DVec3::X,
        intensity: 0.1,
    };
    s.light.extra = vec![light; txtmp_core::scene::MAX_EXTRA_LIGHTS];
    assert!(txtmp_core::Renderer::new(1).prepare(&s).is_ok());
    s.light.extra.push(light);
    let e = txtmp_core::Renderer::new(1)
        .prepare(&s)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("light.extra") && e.contains("the most is 7"),
        "{e}"
    );
}
