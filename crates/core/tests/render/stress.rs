//! Hard cases: the eye inside or on a surface, geometry behind it, huge and
//! tiny scales, tiny and huge images, millions of triangles.

use txtmp_core::glam::DVec3;
use txtmp_core::scene::Projection;
use txtmp_core::{Control, RenderStats, Renderer};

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

/// The distance along the line of sight to the first point beyond `near`
/// where `f` changes sign on the ray from `eye` along the unit `d`
/// (`forward` the unit line of sight), by marching in steps of `step` up to
/// `reach` and bisecting; `None` if the ray meets nothing.
fn ray_cast(
    f: &dyn Fn(DVec3) -> f64,
    eye: DVec3,
    d: DVec3,
    forward: DVec3,
    near: f64,
) -> Option<f64> {
    let (step, reach) = (1e-3, 20.0);
    let mut t0 = near / d.dot(forward);
    let mut f0 = f(eye + t0 * d);
    while t0 < reach {
        let t1 = t0 + step;
        let f1 = f(eye + t1 * d);
        if f0 == 0.0 || (f0 < 0.0) != (f1 < 0.0) {
            let (mut lo, mut hi) = (t0, t1);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if (f(eye + mid * d) < 0.0) == (f0 < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi) * d.dot(forward));
        }
        (t0, f0) = (t1, f1);
    }
    None
}

/// Renders a one-model scene and compares every pixel with a ray cast of
/// the model's implicit form `f` through the pixel's centre: where both
/// see the surface, the distance along the line of sight from the depth
/// buffer (near / depth) is the cast one within `tolerance` (relative;
/// the mesh's facets stand in for the curve); the two disagree about
/// whether there is a surface on at most `edges` of the pixels (the
/// silhouettes). Returns the pixels the cast sees, and the frame's stats.
fn against_ray_cast(
    what: &str,
    size: [u32; 2],
    camera: &str,
    model: &str,
    f: &dyn Fn(DVec3) -> f64,
    tolerance: f64,
    edges: f64,
) -> (usize, RenderStats) {
    let scene = one_model(
        size,
        camera,
        "culling = false",
        &format!("{model}{CHECKER}"),
    );
    let renderer = Renderer::new(2);
    let prepared = renderer.prepare(&scene).unwrap();
    let mut t = prepared.new_target().unwrap();
    let stats = renderer
        .render(&prepared, &mut t, &Control::default())
        .unwrap();
    assert_finite(&t, what);
    let near = prepared.view().near;
    let cam = &scene.camera;
    let Projection::Perspective { fov_y_deg } = cam.projection else {
        panic!("{what}: a perspective camera");
    };
    let forward = (cam.target - cam.eye).normalize();
    let right = forward.cross(cam.up).normalize();
    let up = right.cross(forward);
    let half = (fov_y_deg.to_radians() / 2.0).tan();
    let [w, h] = size.map(f64::from);
    let (mut seen, mut disagree, mut worst) = (0, 0, 0.0f64);
    for y in 0..size[1] {
        for x in 0..size[0] {
            let ndc_x = 2.0 * (f64::from(x) + 0.5) / w - 1.0;
            let ndc_y = 1.0 - 2.0 * (f64::from(y) + 0.5) / h;
            let d = (forward + right * (ndc_x * half * w / h) + up * (ndc_y * half)).normalize();
            let cast = ray_cast(f, cam.eye, d, forward, near);
            let depth = f64::from(t.depth()[(y * size[0] + x) as usize]);
            match (cast, depth > 0.0) {
                (Some(z), true) => {
                    seen += 1;
                    worst = worst.max((near / depth - z).abs() / z);
                }
                (None, false) => {}
                _ => disagree += 1,
            }
        }
    }
    let pixels = (size[0] * size[1]) as usize;
    assert!(
        (disagree as f64) <= edges * pixels as f64,
        "{what}: {disagree} of {pixels} pixels disagree with the ray cast about coverage"
    );
    assert!(
        worst <= tolerance,
        "{what}: distance off the ray cast by {worst:.4} (relative), over {tolerance}"
    );
    (seen, stats)
}

#[test]
fn the_eye_inside_or_on_a_surface() {
    // Inside the tube of a supertoroid, looking along it: walled in on
    // every side, so every pixel sees the tube. The torus
    // (√(x² + y²) − k)² + z² = 1, k = 2.5.
    let torus = |k: f64| move |p: DVec3| (p.truncate().length() - k).powi(2) + p.z * p.z - 1.0;
    let (seen, s) = against_ray_cast(
        "inside torus",
        [128, 96],
        "eye = [2.5, 0, 0]\ntarget = [2.5, 1, 0]",
        "kind = \"supertoroid\"\nk = 2.5\nsegments = [64, 32]",
        &torus(2.5),
        0.02,
        0.0,
    );
    assert!(s.outside > 0 && s.pixels_shaded == 128 * 96, "{s:?}");
    assert_eq!(seen, 128 * 96);
    // Exactly on the unit sphere, looking at its centre: every ray meets
    // the far side, at 2·cos θ from the eye.
    let (seen, _) = against_ray_cast(
        "on sphere",
        [128, 96],
        "eye = [1, 0, 0]\ntarget = [0, 0, 0]",
        "kind = \"superellipsoid\"\nsegments = [64, 32]",
        &|p: DVec3| p.length_squared() - 1.0,
        0.005,
        0.0,
    );
    assert_eq!(seen, 128 * 96);
    // In the hole of a torus (k = 3), with half of it behind the eye.
    let (_, s) = case(
        "behind",
        [128, 96],
        "eye = [0, 0, 0]\ntarget = [1, 0, 0]",
        "",
        "kind = \"supertoroid\"\nk = 3\nsegments = [64, 32]",
    );
    assert!(s.outside > 0, "{s:?}");
    let (seen, _) = against_ray_cast(
        "behind",
        [128, 96],
        "eye = [0, 0, 0]\ntarget = [1, 0, 0]",
        "kind = \"supertoroid\"\nk = 3\nsegments = [64, 32]",
        &torus(3.0),
        0.03,
        0.002,
    );
    assert!(seen > 128 * 96 / 10, "the tube covers {seen} pixels");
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
            .color()
            .iter()
            .zip(small.color())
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
    assert_ne!(t.color()[0], [20, 30, 40]);
    let (t, s) = case(
        "4096",
        [4096, 4096],
        "eye = [0, -4, 0]\ntarget = [0, 0, 0]",
        "",
        model,
    );
    assert_eq!(t.color().len(), 4096 * 4096);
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

/// Whether the ray from `eye` along the unit `d`, from distance `from`
/// on, meets one of `mesh`'s triangles (Möller–Trumbore in f64, every
/// triangle tried: brute force, independent of the rasterizer).
fn ray_hits(mesh: &txtmp_core::Mesh, eye: DVec3, d: DVec3, from: f64) -> bool {
    (0..mesh.triangle_count()).any(|k| {
        let [a, b, c] = mesh.triangle_positions(k).map(|p| p.as_dvec3());
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-300 {
            return false;
        }
        let s = (eye - a) / det;
        let u = s.dot(p);
        let q = s.cross(e1);
        let v = d.dot(q);
        let t = e2.dot(q);
        (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && t > from
    })
}

/// The stress matrix: superellipsoid exponents log-spaced over 0.01–10,
/// sizes (`a` and a scale step) over 1e-6–1e6, the eye in front, far
/// away, turned away, inside and on the surface, frames of 1×1 to 4097×3.
/// Every frame is finite and the same on 1 and 2 threads, and on a sample
/// of pixels its coverage matches a ray cast of the implicit surface
/// wherever five rays across the pixel agree (elsewhere the pixel is on a
/// silhouette, where facets and curve may differ).
#[test]
fn stress_matrix() {
    let log = |k: i32| 10f64.powf(-2.0 + 0.75 * f64::from(k));
    let mut exponents: Vec<(f64, f64)> = (0..5).map(|k| (log(k), log(k))).collect();
    exponents.extend([(0.01, 10.0), (10.0, 0.01), (0.1, 3.16), (1.0, 0.1)]);
    // (a, scale): the world size is their product.
    let sizes = [
        (1.0, 1.0),
        (1e-6, 1.0),
        (1e6, 1.0),
        (1.0, 1e-6),
        (1.0, 1e6),
        (1e3, 1e-3),
    ];
    let frames = [[1u32, 1], [4097, 3], [61, 47]];
    let (mut frames_checked, mut pixels_checked, mut mismatches) = (0, 0usize, 0usize);
    for &(m, n) in &exponents {
        for &(a, scale) in &sizes {
            let size = a * scale;
            let eyes = [
                ("front", DVec3::new(3.0, -4.0, 2.5), DVec3::ZERO),
                ("far", DVec3::new(3.0, -4.0, 2.5) * 2e3, DVec3::ZERO),
                (
                    "turned away",
                    DVec3::new(0.0, -4.0, 0.0),
                    DVec3::new(0.0, -8.0, 0.0),
                ),
                ("inside", DVec3::ZERO, DVec3::X),
                ("on", DVec3::X, DVec3::ZERO),
            ];
            for (where_, eye, target) in eyes {
                let (eye, target) = (eye * size, target * size);
                for frame in frames {
                    let what =
                        format!("m {m}, n {n}, a {a}, scale {scale}, eye {where_}, {frame:?}");
                    let camera = format!(
                        "eye = [{:e}, {:e}, {:e}]\ntarget = [{:e}, {:e}, {:e}]\nup = [0, 0, 1]",
                        eye.x, eye.y, eye.z, target.x, target.y, target.z
                    );
                    let model = format!(
                        "kind = \"superellipsoid\"\nm = {m}\nn = {n}\na = [{a:e}, {a:e}, {a:e}]\n\
                         segments = [32, 16]\ntransform = [{{ scale = {scale:e} }}]"
                    );
                    let scene = one_model(frame, &camera, "culling = false", &model);
                    let (t1, _) = render(&scene, 1);
                    let (t2, _) = render(&scene, 2);
                    assert_finite(&t1, &what);
                    assert!(t1.color() == t2.color(), "{what}: 1 and 2 threads differ");
                    assert!(
                        t1.depth()
                            .iter()
                            .zip(t2.depth())
                            .all(|(x, y)| x.to_bits() == y.to_bits()),
                        "{what}: depths differ between 1 and 2 threads"
                    );
                    frames_checked += 1;
                    if where_ == "on" {
                        continue; // the eye on the surface: no robust cast.
                    }
                    let near = Renderer::new(1).prepare(&scene).unwrap().view().near;
                    let mesh = scene.models[0].model.world_mesh().unwrap();
                    let forward = (target - eye).normalize();
                    let right = forward.cross(DVec3::Z).normalize();
                    let up = right.cross(forward);
                    let half = (45f64.to_radians() / 2.0).tan();
                    let [w, h] = frame.map(f64::from);
                    let stride = |side: u32| (side as usize / 16).max(1);
                    for y in (0..frame[1]).step_by(stride(frame[1])) {
                        for x in (0..frame[0]).step_by(stride(frame[0])) {
                            let cast = |dx: f64, dy: f64| {
                                let ndc_x = 2.0 * (f64::from(x) + 0.5 + dx) / w - 1.0;
                                let ndc_y = 1.0 - 2.0 * (f64::from(y) + 0.5 + dy) / h;
                                let d = (forward
                                    + right * (ndc_x * half * w / h)
                                    + up * (ndc_y * half))
                                    .normalize();
                                ray_hits(&mesh, eye, d, near / d.dot(forward))
                            };
                            let hits = [
                                (0.0, 0.0),
                                (-0.45, -0.45),
                                (0.45, -0.45),
                                (-0.45, 0.45),
                                (0.45, 0.45),
                            ]
                            .map(|(dx, dy)| cast(dx, dy));
                            if hits.iter().any(|&h| h != hits[0]) {
                                continue;
                            }
                            pixels_checked += 1;
                            let covered = t1.depth()[(y * frame[0] + x) as usize] > 0.0;
                            if covered != hits[0] {
                                mismatches += 1;
                                eprintln!(
                                    "{what}: pixel ({x}, {y}) covered {covered}, ray cast {}",
                                    hits[0]
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "stress matrix: {frames_checked} frames, {pixels_checked} pixels cast, {mismatches} disagree"
    );
    assert!(pixels_checked > 50_000, "{pixels_checked}");
    assert_eq!(mismatches, 0);
}

/// One tiny model ten million units away no longer moves the near plane
/// past the others (it used to clip every model: a black frame).
#[test]
fn a_distant_model_does_not_blank_the_frame() {
    let camera = "eye = [3, -4, 2]\ntarget = [0, 0, 0]";
    let sphere = "kind = \"superellipsoid\"\nsegments = [48, 24]\n[[model.layer]]\ntexture = \"checker:64:8\"";
    let near_only = one_model([96, 96], camera, "", sphere);
    let with_far = crate::support::scene(&format!(
        "[output]\nsize = [96, 96]\nbackground = [20, 30, 40]\n[camera]\n{camera}\n[[model]]\n{sphere}\n\
         [[model]]\nkind = \"superellipsoid\"\na = [0.001, 0.001, 0.001]\ntransform = [{{ translate = [-3e7, 4e7, -2e7] }}]\n"
    ));
    let (a, sa) = render(&near_only, 2);
    let (b, sb) = render(&with_far, 2);
    assert_finite(&b, "with a distant model");
    assert!(sa.pixels_shaded > 1000, "{sa:?}");
    let differ = a
        .color()
        .iter()
        .zip(b.color())
        .filter(|(x, y)| x != y)
        .count();
    assert!(differ <= 1, "{differ} pixels differ; {sa:?} vs {sb:?}");
    let view = Renderer::new(1).prepare(&with_far).unwrap().view().near;
    assert!(view < 0.05, "near plane at {view}");
}

/// A fuzzer's find: a Bézier patch whose control points lie near the f32
/// limit (−6.3·10³⁷) beside ordinary ones. Its clipped corners overflowed
/// and wrote NaN depths; now such polygons are dropped, and every buffer
/// stays finite in every mode.
#[test]
fn control_points_near_the_f32_limit_leave_the_frame_finite() {
    let big = "-6.321912601129199e37";
    let model = format!(
        "kind = \"bezier\"\nsegments = [5, 21]\ncontrol_points = [[[53.0, 53.0, 45.0], [62.0, -449.765625, -449.765625], [213.6875, 0.0, {big}]], \
         [[{big}, {big}, {big}], [{big}, {big}, {big}], [{big}, {big}, 53.0]], \
         [[-44.0, 445.703125, 0.0], [53.0, 53.0, 45.0], [62.0, -449.765625, -449.765625]]]\n\
         [[model.layer]]\ntexture = \"checker:16:4\""
    );
    let camera = "fov_y_deg = 62.0\neye = [62.0, 0.0, 62.0]\ntarget = [53.0, 53.0, 53.0]\nup = [0.0, 53.0, 53.0]";
    for opts in [
        "mode = \"wireframe\"\nhidden = \"depth-sort\"\ninterpolation = \"affine\"\nshading = \"gouraud\"",
        "hidden = \"zbuffer\"\nfilter = \"ewa\"",
    ] {
        let s = one_model([16, 16], camera, opts, &model);
        let (t1, _) = render(&s, 1);
        let (t2, _) = render(&s, 2);
        assert_finite(&t1, opts);
        assert_eq!(t1.color(), t2.color(), "{opts}");
    }
}
