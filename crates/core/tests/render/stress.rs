//! Hard cases: the eye inside or on a surface, geometry behind it, huge and
//! tiny scales, tiny and huge images, millions of triangles.

use crate::support::{assert_finite, one_model, render};

const CHECKER: &str = "\n[[model.layer]]\ntexture = \"checker:64:8\"";

fn case(
    what: &str,
    size: [u32; 2],
    camera: &str,
    render_opts: &str,
    model: &str,
) -> (txtmp_core::Target, txtmp_core::RenderStats) {
    let s = one_model(size, camera, render_opts, &format!("{model}{CHECKER}"));
    let (t, stats) = render(&s, 2);
    assert_finite(&t, what);
    (t, stats)
}

#[test]
fn the_eye_inside_or_on_a_surface() {
    // Inside the tube of a supertoroid, looking along it.
    let (_, s) = case(
        "inside torus",
        [128, 96],
        "eye = [2.5, 0, 0]\ntarget = [2.5, 1, 0]",
        "culling = false",
        "kind = \"supertoroid\"\nk = 2.5\nsegments = [64, 32]",
    );
    // Walled in on every side: every pixel is shaded.
    assert!(s.outside > 0 && s.pixels_shaded == 128 * 96, "{s:?}");
    // Exactly on a sphere, looking at its centre.
    let (_, s) = case(
        "on sphere",
        [128, 96],
        "eye = [1, 0, 0]\ntarget = [0, 0, 0]",
        "culling = false",
        "kind = \"superellipsoid\"\nsegments = [64, 32]",
    );
    assert!(s.pixels_shaded > 0, "{s:?}");
    // Half the scene behind the eye.
    let (_, s) = case(
        "behind",
        [128, 96],
        "eye = [0, 0, 0]\ntarget = [1, 0, 0]",
        "",
        "kind = \"supertoroid\"\nk = 3\nsegments = [64, 32]",
    );
    assert!(s.outside > 0 && s.pixels_shaded > 0, "{s:?}");
}

#[test]
fn huge_and_tiny_scales() {
    for scale in ["1e6", "1e-6"] {
        let s: f64 = scale.parse().unwrap();
        let camera = format!(
            "eye = [{}, {}, {}]\ntarget = [0, 0, 0]",
            3.0 * s,
            -4.0 * s,
            2.0 * s
        );
        let model = format!(
            "kind = \"supertoroid\"\nk = 2\nsegments = [48, 24]\ntransform = [{{ scale = {scale} }}]"
        );
        let (t, st) = case(scale, [96, 96], &camera, "", &model);
        assert!(st.pixels_shaded > 1000, "{scale}: {st:?}");
        let (small, _) = case(
            "reference",
            [96, 96],
            "eye = [3, -4, 2]\ntarget = [0, 0, 0]",
            "",
            "kind = \"supertoroid\"\nk = 2\nsegments = [48, 24]",
        );
        // The same picture at any scale, up to rounding at a few edges.
        let differ = t
            .color
            .iter()
            .zip(&small.color)
            .filter(|(a, b)| a != b)
            .count();
        assert!(differ < 96 * 96 / 50, "{scale}: {differ} pixels differ");
    }
}

#[test]
fn one_pixel_and_4096_squared() {
    let model = "kind = \"superellipsoid\"\nsegments = [32, 16]";
    let (t, s) = case(
        "1x1",
        [1, 1],
        "eye = [0, -4, 0]\ntarget = [0, 0, 0]",
        "",
        model,
    );
    assert_eq!(s.pixels_shaded, 1);
    assert_ne!(t.color[0], [20, 30, 40]);
    let (t, s) = case(
        "4096",
        [4096, 4096],
        "eye = [0, -4, 0]\ntarget = [0, 0, 0]",
        "",
        model,
    );
    assert_eq!(t.color.len(), 4096 * 4096);
    // The sphere's disc: π(r·px)², r = 1 at distance 4 in a 45° view.
    let r_px = 2048.0 / (22.5f64.to_radians().tan() * (15.0f64).sqrt());
    let disc = std::f64::consts::PI * r_px * r_px;
    let shaded = s.pixels_shaded as f64;
    assert!((shaded - disc).abs() / disc < 0.01, "{shaded} vs {disc}");
}

#[test]
fn one_and_two_million_triangles() {
    for segments in ["[1024, 490]", "[1024, 1024]"] {
        let model = format!("kind = \"superellipsoid\"\nm = 0.7\nsegments = {segments}");
        let (_, s) = case(
            segments,
            [256, 256],
            "eye = [3, -4, 2]\ntarget = [0, 0, 0]",
            "",
            &model,
        );
        assert!(s.triangles_in >= 1_000_000, "{s:?}");
        assert!(s.pixels_shaded > 10_000);
    }
}
