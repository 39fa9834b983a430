//! Filtering through the mappings of §4: on a grazing plane with a fine
//! checker, `ewa` and `sat` must reduce the error against a 32²
//! supersampled reference (`quality::dense`) by at least the margin they
//! reach on `uv` — on the same picture, drawn by `uv`: a fine grid whose
//! vertex (u, v) are the mapping's (s, t), computed here. The per-pixel
//! mapping gets its footprint from differences of the mapping; the twin
//! gets the exact derivatives of its interpolated (u, v). (The twin's
//! (u, v) are piecewise linear, so its picture differs slightly: the
//! margins must agree to 1 %.)

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use txtmp_core::glam::{DVec2, DVec3};
use txtmp_core::quality::{compare, dense};
use txtmp_core::{Control, Renderer};

use super::support::scene;

const SIZE: [u32; 2] = [192, 144];
const EYE: DVec3 = DVec3::new(0.0, -2.0, 0.6);
/// The plane: x in [−40, 40], y in [−2, 78], z = 0.
const X: [f64; 2] = [-40.0, 40.0];
const Y: [f64; 2] = [-2.0, 78.0];
/// Grid cells of the twin across and along the view; along it they
/// shrink towards the eye (y = Y₀ + (Y₁ − Y₀)·(j/J)²), where a cell
/// covers the most pixels.
const CELLS: [usize; 2] = [64, 192];

fn camera() -> String {
    "eye = [0.0, -2.0, 0.6]\ntarget = [0.0, 8.0, 0.0]\nfov_y_deg = 50.0".into()
}

/// The plane as a grid of `CELLS`, with `uv` at each vertex if given.
fn plane(uv: Option<&dyn Fn(DVec3) -> DVec2>) -> String {
    let [ci, cj] = CELLS;
    let n = ci + 1;
    let mut vertices = Vec::new();
    let mut uvs = Vec::new();
    for j in 0..=cj {
        for i in 0..n {
            let f = j as f64 / cj as f64;
            let p = DVec3::new(
                X[0] + (X[1] - X[0]) * i as f64 / ci as f64,
                Y[0] + (Y[1] - Y[0]) * f * f,
                0.0,
            );
            vertices.push(format!("[{}, {}, 0]", p.x, p.y));
            if let Some(f) = uv {
                let st = f(p);
                uvs.push(format!("[{}, {}]", st.x, st.y));
            }
        }
    }
    let mut triangles = Vec::new();
    for j in 0..cj {
        for i in 0..ci {
            let a = j * n + i;
            triangles.push(format!("[{a}, {}, {}]", a + 1, a + n + 1));
            triangles.push(format!("[{a}, {}, {}]", a + n + 1, a + n));
        }
    }
    let uvs = if uvs.is_empty() {
        String::new()
    } else {
        format!("uvs = [{}]\n", uvs.join(", "))
    };
    format!(
        "kind = \"mesh\"\nvertices = [{}]\ntriangles = [{}]\n{uvs}",
        vertices.join(", "),
        triangles.join(", ")
    )
}

/// RMSE of point, sat and ewa against the 32² reference of the scene of
/// `model` with `layer`.
fn errors(renderer: &Renderer, model: &str, layer: &str) -> [f64; 3] {
    let text = |filter: &str| {
        format!(
            "[output]\nsize = [{}, {}]\nbackground = [0, 0, 0]\n[camera]\n{}\n[render]\nfilter = \"{filter}\"\nshading = \"none\"\n[[model]]\n{model}\n[[model.layer]]\ntexture = \"checker:256:8\"\n{layer}\n",
            SIZE[0],
            SIZE[1],
            camera()
        )
    };
    let reference = dense(
        renderer,
        &renderer.prepare(&scene(&text("point"))).unwrap(),
        32,
        5,
    )
    .unwrap();
    ["point", "sat", "ewa"].map(|f| {
        let p = renderer.prepare(&scene(&text(f))).unwrap();
        let mut t = p.new_target().unwrap();
        renderer.render(&p, &mut t, &Control::default()).unwrap();
        compare(t.color(), &reference, &mut Vec::new()).rmse
    })
}

fn sphere_st(q: DVec3) -> DVec2 {
    DVec2::new(
        (q.y.atan2(q.x) + PI) / TAU,
        ((q.z / q.length()).asin() + FRAC_PI_2) / PI,
    )
}

#[test]
fn every_mapping_filters_as_well_as_its_uv_twin() {
    let renderer = Renderer::new(0);
    // Each mapping with its (s, t) at a point of the plane (normal +z).
    type St = Box<dyn Fn(DVec3) -> DVec2>;
    let cases: Vec<(&str, &str, St)> = vec![
        (
            "normal-sphere",
            // Centred behind the camera, so that its seam (azimuth π) is
            // out of view and the twin's (u, v) are continuous.
            "mapping = \"normal-sphere\"\ntemplate = { centre = [0, -30, -100], axis = [0, 0, 1], size = [300, 300, 300] }\nrepeat = [40, 20]",
            Box::new(|p: DVec3| {
                let c = DVec3::new(0.0, -30.0, -100.0);
                let d = p - c;
                let z = (22_500.0 - d.x * d.x - d.y * d.y).sqrt();
                sphere_st(DVec3::new(d.x, d.y, z)) * DVec2::new(40.0, 20.0)
            }),
        ),
        (
            "normal-cylinder",
            "mapping = \"normal-cylinder\"\ntemplate = { centre = [0, 38, -40], axis = [1, 0, 0], size = [100, 100, 80] }\nrepeat = [40, 40]",
            Box::new(|p: DVec3| {
                // Frame about x: its x is world y, its y world z.
                let (qx, qz) = (p.y - 38.0, p.x);
                let qy = (2500.0 - qx * qx).sqrt();
                DVec2::new((qy.atan2(qx) + PI) / TAU, qz / 80.0 + 0.5) * 40.0
            }),
        ),
        (
            "normal-plane",
            // Tilted: the vertical normals meet it at (x, y, −0.3·(y − y₀)),
            // in its frame (x, y′) with y′ the distance along its tilt.
            "mapping = \"normal-plane\"\ntemplate = { centre = [0, 38, 0], axis = [0, -0.6, 0.8], size = [80, 60, 1] }\nrepeat = [40, 40]",
            Box::new(|p: DVec3| {
                // Frame about (0, −0.6, 0.8): x is world x; y = z × x.
                let z = DVec3::new(0.0, -0.6, 0.8);
                let y = z.cross(DVec3::X);
                // The vertical line through p meets the plane z·(q − c) = 0.
                let c = DVec3::new(0.0, 38.0, 0.0);
                let l = -z.dot(p - c) / z.z;
                let q = p + DVec3::Z * l - c;
                DVec2::new(q.x / 80.0 + 0.5, q.dot(y) / 60.0 + 0.5) * 40.0
            }),
        ),
        (
            "normal-box",
            // The nearer face is the top, z = 0.5: the plane across z.
            "mapping = \"normal-box\"\ntemplate = { centre = [0, 38, -0.5], axis = [0, 0, 1], size = [90, 90, 2] }\nrepeat = [40, 40]",
            Box::new(|p: DVec3| DVec2::new(p.x / 90.0 + 0.5, (p.y - 38.0) / 90.0 + 0.5) * 40.0),
        ),
        (
            "solid (extruded)",
            "mapping = \"solid\"\ntemplate = { centre = [0, 38, 0], axis = [0, 0, 1], size = [80, 80, 1] }\nrepeat = [40, 40]",
            Box::new(|p: DVec3| DVec2::new(p.x / 80.0 + 0.5, (p.y - 38.0) / 80.0 + 0.5) * 40.0),
        ),
        (
            "environment",
            "mapping = \"environment\"\nrepeat = [16, 8]",
            Box::new(|p: DVec3| {
                let v = (p - EYE).normalize();
                sphere_st(DVec3::new(v.x, v.y, -v.z)) * DVec2::new(16.0, 8.0)
            }),
        ),
    ];
    for (name, layer, st) in &cases {
        let mapped = errors(&renderer, &plane(None), layer);
        let twin = errors(&renderer, &plane(Some(st.as_ref())), "");
        eprintln!("{name}: mapped point/sat/ewa {mapped:.3?}, uv twin {twin:.3?}");
        // The twins' pictures are the same to within the twin's
        // piecewise-linear (u, v).
        assert!(
            (mapped[0] - twin[0]).abs() < 0.1 * twin[0],
            "{name}: {mapped:?} {twin:?}"
        );
        for (k, filter) in [(1, "sat"), (2, "ewa")] {
            let (by_map, by_uv) = (mapped[0] / mapped[k], twin[0] / twin[k]);
            assert!(
                by_map >= 0.99 * by_uv,
                "{name}: {filter} reduces the error {by_map:.2}× through the mapping, {by_uv:.2}× on uv"
            );
        }
    }
}
