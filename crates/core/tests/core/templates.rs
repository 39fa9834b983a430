//! The two-part mapping's templates against independent truths: a sphere
//! template about a sphere reproduces its (u, v); every template's line
//! intersection meets its implicit surface at the nearest crossing a
//! brute-force scan finds; every parameterization inverts its analytic
//! form.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use txtmp_core::glam::{DVec2, DVec3};
use txtmp_core::mapping::{Template, TemplateShape};
use txtmp_core::mesh::{Shape, Superquadric};

use crate::support::Rng;

#[test]
fn a_sphere_template_about_a_sphere_reproduces_its_uv() {
    for radius in [1.0, 0.5] {
        let q = Superquadric {
            shape: Shape::Superellipsoid,
            m: 1.0,
            n: 1.0,
            a: [radius; 3],
            segments: [48, 24],
        };
        let mesh = q.to_mesh().unwrap();
        // About the sphere itself (from its bounds), and a larger one
        // reached along the normals.
        let (lo, hi) = mesh.bounds().unwrap();
        let own = Template::around(TemplateShape::Sphere, lo.as_dvec3(), hi.as_dvec3());
        let big = Template::new(
            TemplateShape::Sphere,
            DVec3::ZERO,
            DVec3::Z,
            DVec3::splat(4.0),
        );
        // Exact on the sphere itself; through a larger one, as close as
        // the averaged vertex normals are to radial (away from the poles,
        // where a vertex's faces are lopsided).
        for (template, tolerance, rows) in [(own, 1e-5, 0.01..0.99), (big, 2e-3, 0.1..0.9)] {
            let mut checked = 0;
            for v in &mesh.vertices {
                let (u, w) = (f64::from(v.uv.x), f64::from(v.uv.y));
                if !rows.contains(&w) || !(0.001..0.999).contains(&u) {
                    continue; // poles and the seam: s is not defined there
                }
                let p = v.position.as_dvec3();
                let hit = template
                    .hit(p, v.normal.as_dvec3())
                    .expect("the normal meets the sphere");
                let st = template.param(hit);
                assert!(
                    (st - DVec2::new(u, w)).abs().max_element() < tolerance,
                    "radius {radius}: ({u}, {w}) mapped to {st}"
                );
                checked += 1;
            }
            assert!(checked > 700, "{checked}");
        }
    }
}

/// The implicit form of each template in its frame (negative inside).
fn implicit(t: &Template, p: DVec3) -> f64 {
    let q = t.frame.transpose() * (p - t.centre);
    let h = t.size * 0.5;
    match t.shape {
        TemplateShape::Sphere => q.length() / h.x - 1.0,
        TemplateShape::Cylinder => q.truncate().length() / h.x - 1.0,
        TemplateShape::Plane => q.z,
        TemplateShape::Box => (q.abs() / h).max_element() - 1.0,
    }
}

#[test]
fn line_hits_are_the_nearest_crossing_of_the_implicit_surface() {
    let mut rng = Rng::new(23);
    let shapes = [
        TemplateShape::Sphere,
        TemplateShape::Cylinder,
        TemplateShape::Plane,
        TemplateShape::Box,
    ];
    let mut hits = 0;
    for case in 0..400 {
        let shape = shapes[case % 4];
        let mut r = |s: f64| rng.range(-s, s);
        let axis = DVec3::new(r(1.0), r(1.0), r(1.0));
        let size = DVec3::new(
            0.5 + r(0.4).abs() * 4.0,
            0.5 + r(0.4).abs() * 4.0,
            0.5 + r(0.4).abs() * 4.0,
        );
        let size = if shape == TemplateShape::Sphere {
            DVec3::splat(size.x)
        } else {
            size
        };
        let t = Template::new(shape, DVec3::new(r(1.0), r(1.0), r(1.0)), axis, size);
        let origin = DVec3::new(r(2.0), r(2.0), r(2.0));
        let dir = DVec3::new(r(1.0), r(1.0), r(1.0)).normalize();
        // Brute force: the sign change of the implicit form nearest to
        // λ = 0 on a fine scan of the line.
        let f = |l: f64| implicit(&t, origin + l * dir);
        let step = 1e-4;
        let mut nearest: Option<f64> = None;
        for k in 0..=200_000 {
            for l in [k as f64 * step, -(k as f64) * step] {
                if (f(l) < 0.0) != (f(l + step) < 0.0) {
                    nearest.get_or_insert(l + step / 2.0);
                }
            }
            if nearest.is_some() {
                break;
            }
        }
        match (t.hit(origin, dir), nearest) {
            (Some(p), Some(l)) => {
                hits += 1;
                let lambda = (p - origin).dot(dir);
                assert!(
                    (lambda - l).abs() < 2e-4,
                    "case {case} {shape:?}: λ {lambda} vs scan {l}"
                );
                assert!(
                    implicit(&t, p).abs() < 1e-9,
                    "case {case}: off the surface by {}",
                    implicit(&t, p)
                );
            }
            (None, None) => {}
            // Beyond the scan's reach of ±20.
            (Some(p), None) if (p - origin).length() > 19.9 => {}
            (got, want) => panic!("case {case} {shape:?}: hit {got:?}, scan {want:?}"),
        }
    }
    assert!(hits > 120, "{hits} of 400 lines meet their template");
}

#[test]
fn each_parameterization_inverts_its_analytic_form() {
    let mut rng = Rng::new(31);
    for _ in 0..500 {
        let axis = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let centre = DVec3::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        );
        let size = DVec3::new(
            rng.range(0.5, 3.0),
            rng.range(0.5, 3.0),
            rng.range(0.5, 3.0),
        );
        let (s, t) = (rng.range(0.01, 0.99), rng.range(0.01, 0.99));
        let (omega, eta) = (TAU * s - PI, PI * t - FRAC_PI_2);
        let world = |tpl: &Template, q: DVec3| tpl.centre + tpl.frame * q;
        let sphere = Template::new(TemplateShape::Sphere, centre, axis, DVec3::splat(size.x));
        let r = size.x / 2.0;
        let p = world(
            &sphere,
            r * DVec3::new(eta.cos() * omega.cos(), eta.cos() * omega.sin(), eta.sin()),
        );
        assert!((sphere.param(p) - DVec2::new(s, t)).abs().max_element() < 1e-9);
        let cyl = Template::new(
            TemplateShape::Cylinder,
            centre,
            axis,
            DVec3::new(size.x, size.x, size.z),
        );
        let p = world(
            &cyl,
            DVec3::new(r * omega.cos(), r * omega.sin(), (t - 0.5) * size.z),
        );
        assert!((cyl.param(p) - DVec2::new(s, t)).abs().max_element() < 1e-9);
        let plane = Template::new(TemplateShape::Plane, centre, axis, size);
        let p = world(
            &plane,
            DVec3::new((s - 0.5) * size.x, (t - 0.5) * size.y, 0.0),
        );
        assert!((plane.param(p) - DVec2::new(s, t)).abs().max_element() < 1e-9);
        // The box's top face (+z) is its plane; its +x face maps (y, z).
        let bx = Template::new(TemplateShape::Box, centre, axis, size);
        let top = world(
            &bx,
            DVec3::new(
                (s - 0.5) * size.x * 0.98,
                (t - 0.5) * size.y * 0.98,
                size.z / 2.0,
            ),
        );
        let want = DVec2::new((s - 0.5) * 0.98 + 0.5, (t - 0.5) * 0.98 + 0.5);
        assert!((bx.param(top) - want).abs().max_element() < 1e-9);
        let side = world(
            &bx,
            DVec3::new(
                size.x / 2.0,
                (s - 0.5) * size.y * 0.98,
                (t - 0.5) * size.z * 0.98,
            ),
        );
        assert!((bx.param(side) - want).abs().max_element() < 1e-9);
    }
}

#[test]
fn the_default_template_fits_the_bounding_box() {
    let (lo, hi) = (DVec3::new(-1.0, -2.0, -3.0), DVec3::new(1.0, 2.0, 3.0));
    let t = Template::around(TemplateShape::Box, lo, hi);
    assert_eq!((t.centre, t.size), (DVec3::ZERO, DVec3::new(2.0, 4.0, 6.0)));
    assert_eq!(t.frame.z_axis, DVec3::Z);
    assert_eq!(t.frame.x_axis, DVec3::X, "about z the frame is the world's");
    // Longest along x: the axis is x, the frame right-handed.
    let t = Template::around(
        TemplateShape::Cylinder,
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(8.0, 2.0, 1.0),
    );
    assert_eq!(t.frame.z_axis, DVec3::X);
    assert!((t.frame.x_axis.cross(t.frame.y_axis) - t.frame.z_axis).length() < 1e-12);
    assert_eq!(t.size, DVec3::new(2.0, 2.0, 8.0));
    assert_eq!(t.centre, DVec3::new(4.0, 1.0, 0.5));
    let s = Template::around(TemplateShape::Sphere, lo, hi);
    assert_eq!(s.size, DVec3::splat(6.0));
    // A plane lies across the two longest sides: its axis is the shortest.
    let p = Template::around(
        TemplateShape::Plane,
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
    );
    assert_eq!(p.frame.z_axis, DVec3::Z);
    assert_eq!((p.size.x, p.size.y), (2.0, 2.0));
    let p = Template::around(TemplateShape::Plane, lo, hi);
    assert_eq!(p.frame.z_axis, DVec3::X);
}

#[test]
fn a_layer_places_its_template_and_chooses_its_ray() {
    use std::path::Path;
    use txtmp_core::Scene;
    use txtmp_core::scene::{Placement, Ray};
    let text = |layer: &str| {
        format!(
            "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"checker:8:2\"\n{layer}\n"
        )
    };
    let read = |layer: &str| Scene::from_toml(&text(layer), Path::new("t.toml"), Path::new("."));
    let s = read("mapping = \"normal-cylinder\"\ntemplate = { axis = [0, 1, 0], size = [1, 1, 4] }\nray = \"reflection\"").unwrap();
    let layer = &s.models[0].layers[0];
    assert_eq!(layer.ray, Ray::Reflection);
    assert_eq!(
        layer.template,
        Placement {
            centre: None,
            axis: Some(DVec3::Y),
            size: Some(DVec3::new(1.0, 1.0, 4.0))
        }
    );
    // Unset parts come from the model's bounds.
    let t = layer.template.resolve(
        TemplateShape::Cylinder,
        DVec3::splat(-1.0),
        DVec3::splat(1.0),
    );
    assert_eq!(
        (t.centre, t.size, t.frame.z_axis),
        (DVec3::ZERO, DVec3::new(1.0, 1.0, 4.0), DVec3::Y)
    );
    for (layer, place, words) in [
        (
            "template = { size = [1, 1, 1] }",
            "t.toml:8:12: model[0].layer[0].template",
            "normal-sphere",
        ),
        (
            "mapping = \"uv\"\nray = \"centroid\"",
            "t.toml:9:7: model[0].layer[0].ray",
            "template mappings",
        ),
        (
            "mapping = \"normal-box\"\ntemplate = { axis = [0, 0, 0] }",
            "model[0].layer[0].template.axis",
            "not be zero",
        ),
        (
            "mapping = \"normal-box\"\ntemplate = { size = [1, 0, 1] }",
            "model[0].layer[0].template.size",
            "positive",
        ),
        (
            "mapping = \"normal-box\"\ntemplate = { centre = [1e300, 0, 0] }",
            "template.centre",
            "1e15",
        ),
        (
            "mapping = \"normal-box\"\ntemplate = { radius = 2 }",
            "template.radius",
            "unknown key",
        ),
    ] {
        let err = read(layer).unwrap_err().to_string();
        assert!(err.contains(place) && err.contains(words), "{layer}: {err}");
    }
}
