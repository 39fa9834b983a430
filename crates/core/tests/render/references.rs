//! Reference images: every model kind, shaded and unshaded, perspective and
//! axonometric, z-buffer and depth sort, and the thesis figures 3.1–3.5.

use std::path::Path;

use txtmp_core::scene::Filter;
use txtmp_core::{Scene, Target};

use crate::support::{AXONOMETRIC, PERSPECTIVE, one_model, output_dir, render};

/// Compares `t` with `tests/images/render/NAME.png`, or rewrites it when
/// `TXTMP_BLESS` is set.
fn check(name: &str, t: &Target) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/images/render");
    let path = dir.join(format!("{name}.png"));
    let png = txtmp_core::render::write::png_bytes(t).unwrap();
    if std::env::var_os("TXTMP_BLESS").is_some() {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&path, &png).unwrap();
        return;
    }
    let want = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (TXTMP_BLESS=1 creates it)", path.display()))
        .to_rgb8();
    let same_size = (want.width(), want.height()) == (t.width(), t.height());
    let differ = if same_size {
        want.as_raw()
            .chunks(3)
            .zip(t.color())
            .filter(|(a, b)| *a != b.as_slice())
            .count()
    } else {
        t.color().len()
    };
    if differ > 0 {
        let out = output_dir().join(format!("{name}.png"));
        std::fs::write(&out, &png).unwrap();
        let mut note = String::new();
        if same_size {
            // The difference: differing pixels in red over a dimmed copy.
            let mut diff = image::RgbImage::new(t.width(), t.height());
            for (i, (w, c)) in want.as_raw().chunks(3).zip(t.color()).enumerate() {
                let p = if w == c.as_slice() {
                    c.map(|v| v / 4)
                } else {
                    [255, 0, 0]
                };
                diff.put_pixel(i as u32 % t.width(), i as u32 / t.width(), image::Rgb(p));
            }
            let diff_path = output_dir().join(format!("{name}.diff.png"));
            diff.save(&diff_path).unwrap();
            note = format!(", difference in {}", diff_path.display());
        }
        panic!(
            "{name}: {differ} pixels differ from {}; actual image in {}{note}",
            path.display(),
            out.display()
        );
    }
}

const KINDS: [(&str, &str); 6] = [
    (
        "superellipsoid",
        "kind = \"superellipsoid\"\nm = 0.5\nn = 1.5\nsegments = [40, 20]",
    ),
    (
        "superhyperboloid",
        "kind = \"superhyperboloid\"\nm = 0.8\nn = 1.0\nv_max = 1.0\nsegments = [40, 16]",
    ),
    (
        "supertoroid",
        "kind = \"supertoroid\"\nm = 0.7\nn = 0.5\nk = 2.2\na = [0.6, 0.6, 0.6]\nsegments = [48, 24]",
    ),
    (
        "bezier",
        "kind = \"bezier\"\nsegments = [12, 12]\ncontrol_points = [[[-1.5, -1.5, 0], [-0.5, -1.5, 1], [0.5, -1.5, -0.5], [1.5, -1.5, 0]], [[-1.5, -0.5, 0.5], [-0.5, -0.5, 1.5], [0.5, -0.5, 1], [1.5, -0.5, 0]], [[-1.5, 0.5, 0], [-0.5, 0.5, 0.5], [0.5, 0.5, 1.5], [1.5, 0.5, 0.5]], [[-1.5, 1.5, 0], [-0.5, 1.5, -0.5], [0.5, 1.5, 0.5], [1.5, 1.5, 0]]]",
    ),
    (
        "bspline",
        "kind = \"bspline\"\norder = [3, 3]\nsegments = [16, 16]\ncontrol_points = [[[-1.5, -1.5, 0], [-0.5, -1.5, 1], [0.5, -1.5, -0.5], [1.5, -1.5, 0]], [[-1.5, -0.5, 0.5], [-0.5, -0.5, 1.5], [0.5, -0.5, 1], [1.5, -0.5, 0]], [[-1.5, 0.5, 0], [-0.5, 0.5, 0.5], [0.5, 0.5, 1.5], [1.5, 0.5, 0.5]], [[-1.5, 1.5, 0], [-0.5, 1.5, -0.5], [0.5, 1.5, 0.5], [1.5, 1.5, 0]]]",
    ),
    (
        "mesh",
        "kind = \"mesh\"\npath = \"examples/models/tetrahedron.obj\"",
    ),
];

#[test]
fn every_kind_in_every_mode() {
    // Each kind meets each value of each option at least once.
    let variants = [
        (
            "persp_shaded_zbuffer",
            PERSPECTIVE,
            "shading = \"gouraud\"\nhidden = \"zbuffer\"",
        ),
        (
            "persp_flat_depthsort",
            PERSPECTIVE,
            "shading = \"none\"\nhidden = \"depth-sort\"",
        ),
        (
            "axo_shaded_depthsort",
            AXONOMETRIC,
            "shading = \"gouraud\"\nhidden = \"depth-sort\"",
        ),
        (
            "axo_flat_zbuffer",
            AXONOMETRIC,
            "shading = \"none\"\nhidden = \"zbuffer\"",
        ),
    ];
    for (kind, model) in KINDS {
        let open = matches!(kind, "bezier" | "bspline" | "superhyperboloid");
        for (variant, camera, opts) in variants {
            let opts = format!("{opts}\nculling = {}", !open);
            let layer = "\n[[model.layer]]\ntexture = \"checker:64:8\"";
            let s = one_model([128, 96], camera, &opts, &format!("{model}{layer}"));
            let (t, _) = render(&s, 2);
            check(&format!("{kind}_{variant}"), &t);
        }
    }
}

#[test]
fn thesis_figures() {
    let dir = Path::new(crate::support::WORKSPACE).join("examples/scenes");
    for name in [
        "fig3_1_bezier",
        "fig3_2_bspline",
        "fig3_3_superellipsoid",
        "fig3_4_superhyperboloid",
        "fig3_5_supertoroid",
    ] {
        let mut scene = Scene::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        scene.output.size = [192, 192];
        let (t, _) = render(&scene, 2);
        check(name, &t);
    }
    let mut scene = Scene::default_scene();
    scene.output.size = [240, 180];
    let (t, _) = render(&scene, 2);
    check("default_scene", &t);
}

/// The example scene of each mapping of §4, at half size.
#[test]
fn mapping_examples() {
    let dir = Path::new(crate::support::WORKSPACE).join("examples/scenes");
    for name in [
        "map_normal_plane",
        "map_normal_cylinder",
        "map_normal_sphere",
        "map_normal_box",
        "map_environment",
        "map_environment_cube",
        "map_solid",
        "map_charts",
    ] {
        let mut scene = Scene::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        scene.output.size = scene.output.size.map(|s| s / 2);
        let (t, stats) = render(&scene, 2);
        let mapped = stats.template_hits + stats.reflections + stats.noise_octaves;
        assert!(mapped > 0 || name == "map_charts", "{name}: {stats:?}");
        check(name, &t);
    }
}

/// The example scenes of light and bumps, at half size: Phong's
/// highlights, a bump layer, the thesis's periodic bumps.
#[test]
fn shading_examples() {
    let dir = Path::new(crate::support::WORKSPACE).join("examples/scenes");
    for name in ["highlights", "bump_bricks", "fig5_7_bumpy_supertoroid"] {
        let mut scene = Scene::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        scene.output.size = scene.output.size.map(|s| s / 2);
        let (t, stats) = render(&scene, 2);
        let per_pixel = stats.pixel_normals > 0 || scene.render.bumps.are_on();
        assert!(per_pixel, "{name}: {stats:?}");
        check(name, &t);
    }
}

/// The grazing checker plane (thesis fig. 5.5 in spirit) with `filter`,
/// averaging in `space`.
fn grazing_checker(filter: &str, space: &str) -> Target {
    let text = format!(
        "[output]\nsize = [192, 120]\nbackground = [40, 40, 60]\n[camera]\neye = [0.0, -1.0, 0.6]\ntarget = [0.0, 6.0, 0.0]\nfov_y_deg = 50\n[render]\nfilter = \"{filter}\"\nfilter_space = \"{space}\"\nshading = \"none\"\nculling = false\n[[model]]\nkind = \"mesh\"\nvertices = [[-20, -2, 0], [20, -2, 0], [20, 60, 0], [-20, 60, 0]]\nuvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\ntriangles = [[0, 1, 2], [0, 2, 3]]\n[[model.layer]]\ntexture = \"checker:256:8\"\nrepeat = [20, 31]\n"
    );
    render(&crate::support::scene(&text), 2).0
}

#[test]
fn grazing_checker_with_every_filter() {
    // Where filters differ most: a checker plane running to the horizon.
    for &filter in Filter::EACH_KIND {
        let t = grazing_checker(filter, "rgb");
        check(&format!("grazing_checker_{}", filter.replace(':', "")), &t);
    }
}

#[test]
fn grazing_checker_in_linear_light_and_uvw() {
    // Far away the checker averages to 188 in linear light (half the
    // light) and 120 in U*V*W* (half the lightness), against RGB's 128.
    for space in ["linear", "uvw"] {
        for filter in ["trilinear", "sat", "ewa"] {
            let t = grazing_checker(filter, space);
            check(&format!("grazing_checker_{filter}_{space}"), &t);
        }
    }
}
