//! Where pixels land: the projection pinned by hand, exact texel lookup,
//! and watertight scan conversion.

use glam::{DVec3, Vec2};
use txtmp_core::view::View;
use txtmp_core::{Renderer, Target};

use crate::support::{one_model, render, scene};

#[test]
fn a_vertex_projected_by_hand_lands_on_its_pixel() {
    let s = one_model(
        [200, 100],
        "eye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov_y_deg = 90",
        "",
        "kind = \"superellipsoid\"",
    );
    // f = 1/tan(45°) = 1, aspect 2: (1, 0.5, 0) is 5 in front of the eye,
    // x_ndc = 1/2·1/5 = 0.1, y_ndc = 0.5/5 = 0.1 → pixel (110, 45).
    let v = View::new(&s.camera, [200, 100], Some((DVec3::ZERO, 1.0)));
    let (px, depth) = v.project(DVec3::new(1.0, 0.5, 0.0)).unwrap();
    assert!((px - Vec2::new(110.0, 45.0)).length() < 1e-4, "{px:?}");
    // Reverse depth: near / distance.
    assert!((f64::from(depth) - v.near / 5.0).abs() < 1e-9);
    // Behind the eye: not in the view.
    assert!(v.project(DVec3::new(0.0, 0.0, 6.0)).is_none());

    let a = one_model(
        [200, 100],
        "projection = \"axonometric\"\nheight = 4\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 1, 0]",
        "",
        "kind = \"superellipsoid\"",
    );
    // x_ndc = 1/(4·2/2) = 0.25 → 125; y_ndc = 0.5/2 = 0.25 → 37.5.
    let v = View::new(&a.camera, [200, 100], Some((DVec3::ZERO, 1.0)));
    let (px, _) = v.project(DVec3::new(1.0, 0.5, 0.0)).unwrap();
    assert!((px - Vec2::new(125.0, 37.5)).length() < 1e-4, "{px:?}");
}

/// `unproject` undoes `project`: random points in front of perspective and
/// axonometric cameras come back from their pixel and depth to within 10⁻⁶
/// of their distance (measured: at most 1.1·10⁻⁷, the f32 rounding of
/// pixel and depth); depths outside (0, 1] give nothing.
#[test]
fn unproject_is_the_inverse_of_project() {
    let cameras = [
        "eye = [3, -4, 2.5]\ntarget = [0, 0, 0]\nfov_y_deg = 40",
        "eye = [0.5, 0.2, 9]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov_y_deg = 100",
        "projection = \"axonometric\"\nheight = 3\neye = [3, -4, 2.5]\ntarget = [0, 0, 0]",
    ];
    let mut x = 0x2545_f491_4f6c_dd1d_u64;
    let mut unit = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    for camera in cameras {
        let s = one_model([320, 200], camera, "", "kind = \"superellipsoid\"");
        let v = View::new(&s.camera, [320, 200], Some((DVec3::ZERO, 1.5)));
        let mut checked = 0;
        for _ in 0..2000 {
            let p = DVec3::new(unit(), unit(), unit()) * 3.0 - 1.5;
            let Some((px, depth)) = v.project(p) else {
                continue;
            };
            let back = v.unproject(px, depth).expect("a point in the view");
            let err = (back - p).length() / (p - s.camera.eye).length();
            assert!(
                err < 1e-6,
                "{camera}: {p} → {px:?}, {depth} → {back} ({err:e})"
            );
            checked += 1;
        }
        assert!(checked > 500, "{camera}: only {checked} points in view");
        for bad in [0.0, -0.5, 1.5, f32::NAN] {
            assert!(
                v.unproject(Vec2::new(10.0, 10.0), bad).is_none(),
                "depth {bad}"
            );
        }
    }
}

/// The unit square [0, 1]² at z = 0 with (u, v) = (x, y), seen from above
/// so that pixel (x, y) of an n×n image covers texel (x, y), unshaded.
fn square(n: u32, texture: &str, filter: &str) -> txtmp_core::Scene {
    square_with(
        n,
        &format!("filter = \"{filter}\"\nshading = \"none\""),
        "",
        &format!("[[model.layer]]\ntexture = \"{texture}\""),
    )
}

#[test]
fn a_checker_square_reproduces_its_texels_exactly() {
    for (n, checks) in [(64, 8), (64, 64), (48, 5), (7, 7)] {
        let (t, stats) = render(&square(n, &format!("checker:{n}:{checks}"), "point"), 2);
        assert_eq!(stats.pixels_shaded, u64::from(n * n), "every pixel once");
        for y in 0..n {
            for x in 0..n {
                let cell = |k: u32| k * checks / n;
                let want = if (cell(x) + cell(y)) % 2 == 0 {
                    [255; 3]
                } else {
                    [0; 3]
                };
                assert_eq!(
                    t.color()[(y * n + x) as usize],
                    want,
                    "{n}/{checks} pixel ({x}, {y})"
                );
            }
        }
    }
    // Bilinear at texel centres is the texel itself.
    let (t, _) = render(&square(32, "checker:32:4", "bilinear"), 1);
    let (p, _) = render(&square(32, "checker:32:4", "point"), 1);
    assert_eq!(t.color(), p.color());
}

fn coverage(scene: &txtmp_core::Scene) -> Target {
    let r = Renderer::new(2);
    let p = r.prepare(scene).unwrap();
    let mut t = p.new_target().unwrap();
    r.coverage(&p, &mut t).unwrap();
    t
}

#[test]
fn closed_meshes_are_covered_watertight_at_many_orientations() {
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let shapes = [
        (
            "superellipsoid",
            "m = 1.0\nn = 1.0\nsegments = [24, 12]",
            true,
        ),
        (
            "superellipsoid",
            "m = 0.3\nn = 1.7\nsegments = [17, 9]",
            true,
        ),
        (
            "supertoroid",
            "m = 0.6\nn = 1.2\nk = 2.2\nsegments = [30, 14]",
            false,
        ),
        (
            "superellipsoid",
            "m = 3.0\nn = 2.5\nsegments = [20, 11]",
            false,
        ),
    ];
    let mut checked = 0;
    for (kind, params, convex) in shapes {
        for _ in 0..12 {
            let axis = [next() - 0.5, next() - 0.5, next() - 0.5];
            let angle = next() * 360.0;
            let shift = [next() - 0.5, next() - 0.5, next() - 0.5];
            let model = format!(
                "kind = \"{kind}\"\n{params}\ntransform = [{{ rotate = {{ axis = [{}, {}, {}], angle_deg = {angle} }} }}, {{ translate = [{}, {}, {}] }}]",
                axis[0], axis[1], axis[2], shift[0], shift[1], shift[2]
            );
            for culling in [false, true] {
                let s = one_model(
                    [97, 89],
                    "eye = [0.3, -4.5, 0.7]\ntarget = [0, 0, 0]\nfov_y_deg = 45",
                    &format!("culling = {culling}"),
                    &model,
                );
                let t = coverage(&s);
                let covered = t.coverage().iter().filter(|&&c| c > 0).count();
                assert!(covered > 500, "{kind}: only {covered} pixels covered");
                for (i, &c) in t.coverage().iter().enumerate() {
                    let (x, y) = (i % 97, i / 97);
                    if culling && convex {
                        assert!(
                            c <= 1,
                            "{kind} {params}: pixel ({x}, {y}) hit {c} times with culling"
                        );
                    } else if !culling {
                        // Every ray into a closed surface comes out again.
                        assert!(
                            c % 2 == 0,
                            "{kind} {params}: pixel ({x}, {y}) hit {c} times: a crack or a double hit"
                        );
                    }
                }
                // With culling a convex body is hit once where it was hit twice.
                if culling && convex {
                    let without = one_model(
                        [97, 89],
                        "eye = [0.3, -4.5, 0.7]\ntarget = [0, 0, 0]\nfov_y_deg = 45",
                        "culling = false",
                        &model,
                    );
                    let u = coverage(&without);
                    for (a, b) in t.coverage().iter().zip(u.coverage()) {
                        assert_eq!(u32::from(*a) * 2, u32::from(*b));
                    }
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 96);
}

/// The square of `square`, with `[render]` and `[light]` keys and layers
/// (point sampling unless `render_opts` says otherwise).
fn square_with(n: u32, render_opts: &str, light: &str, layers: &str) -> txtmp_core::Scene {
    scene(&format!(
        r#"
[output]
size = [{n}, {n}]
[camera]
projection = "axonometric"
height = 1.0
eye = [0.5, 0.5, 5.0]
target = [0.5, 0.5, 0.0]
up = [0.0, 1.0, 0.0]
[light]
{light}
[render]
{render_opts}
[[model]]
kind = "mesh"
vertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
triangles = [[0, 1, 2], [0, 2, 3]]
{layers}
"#
    ))
}

#[test]
fn gouraud_intensity_is_ambient_plus_diffuse() {
    // Light along the normal: intensity = ambient + diffuse = 0.6 on white,
    // in 8-bit fixed point: round(0.6·256) = 154, (255·154 + 128) >> 8 =
    // 153 = 0.6·255 (truncating the intensity gave 152).
    let s = square_with(
        16,
        "shading = \"gouraud\"",
        "direction = [0, 0, 1]\nintensity = 0.5\nambient = 0.1",
        "",
    );
    let (t, _) = render(&s, 1);
    assert!(
        t.color().iter().all(|&c| c == [153; 3]),
        "{:?}",
        t.color()[0]
    );
    // Light at 60° to the normal: 0.1 + 0.5·cos 60° = 0.35 → round(89.6) =
    // 90 → 89 (0.35·255 = 89.25).
    let s = square_with(
        16,
        "shading = \"gouraud\"",
        "direction = [0, 0.8660254037844386, 0.5]\nintensity = 0.5\nambient = 0.1",
        "",
    );
    let (t, _) = render(&s, 1);
    assert!(
        t.color().iter().all(|&c| c[0].abs_diff(89) <= 1),
        "{:?}",
        t.color()[0]
    );
    // Shading off: the texture colour itself.
    let s = square_with(
        16,
        "filter = \"point\"\nshading = \"none\"",
        "ambient = 0.1",
        "",
    );
    let (t, _) = render(&s, 1);
    assert!(t.color().iter().all(|&c| c == [255; 3]));
}

#[test]
fn layers_blend_by_transparency() {
    // White below, a texel checker above at transparency 0.25: black
    // texels become (255·64 + 128) >> 8 = 64, white stay 255.
    let layers = "[[model.layer]]\ntexture = \"checker:32:1\"\n[[model.layer]]\ntexture = \"checker:32:32\"\ntransparency = 0.25";
    let (t, _) = render(
        &square_with(32, "filter = \"point\"\nshading = \"none\"", "", layers),
        1,
    );
    for y in 0..32usize {
        for x in 0..32usize {
            let want = if (x + y) % 2 == 0 { 255 } else { 64 };
            assert_eq!(t.color()[y * 32 + x], [want; 3], "({x}, {y})");
        }
    }
}

#[test]
fn perspective_correct_texels_match_ray_casting_and_affine_does_not() {
    let tilted = |interp: &str| {
        one_model(
            [96, 96],
            "eye = [0.5, -0.9, 0.5]\ntarget = [0.5, 0.5, 0]\nfov_y_deg = 70",
            &format!(
                "interpolation = \"{interp}\"\nfilter = \"point\"\nshading = \"none\"\nculling = false"
            ),
            "kind = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]\nuvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\ntriangles = [[0, 1, 2], [0, 2, 3]]\n[[model.layer]]\ntexture = \"checker:64:8\"",
        )
    };
    // The truth: cast the ray through each pixel centre onto z = 0.
    let s = tilted("perspective");
    let view = View::new(&s.camera, [96, 96], Some((DVec3::new(0.5, 0.5, 0.0), 0.75)));
    let inv = view.clip_from_world.inverse();
    let mut expected = vec![None; 96 * 96];
    for y in 0..96 {
        for x in 0..96 {
            let nx = (x as f64 + 0.5) / 48.0 - 1.0;
            let ny = 1.0 - (y as f64 + 0.5) / 48.0;
            let a = inv * glam::DVec4::new(nx, ny, 1.0, 1.0);
            let b = inv * glam::DVec4::new(nx, ny, 0.5, 1.0);
            let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
            let t = a.z / (a.z - b.z);
            let hit = a + (b - a) * t;
            if t > 0.0 && (0.0..1.0).contains(&hit.x) && (0.0..1.0).contains(&hit.y) {
                let (i, k) = ((hit.x * 64.0) as u32, (hit.y * 64.0) as u32);
                let white = (i / 8 + (63 - k) / 8) % 2 == 0;
                expected[y * 96 + x] = Some(if white { [255u8; 3] } else { [0; 3] });
            }
        }
    }
    let wrong = |t: &Target| {
        expected
            .iter()
            .zip(t.color())
            .filter(|(e, c)| e.is_some_and(|e| e != **c))
            .count()
    };
    let inside = expected.iter().filter(|e| e.is_some()).count();
    let (p, _) = render(&s, 1);
    let (a, _) = render(&tilted("affine"), 1);
    let (wp, wa) = (wrong(&p), wrong(&a));
    // Perspective-correct: wrong only on a texel boundary, now and then.
    assert!(
        wp * 200 < inside,
        "perspective: {wp} of {inside} pixels wrong"
    );
    assert!(
        wa > 10 * wp.max(1) && wa * 20 > inside,
        "affine: {wa} of {inside} wrong"
    );
}

#[test]
fn an_image_texture_appears_upright() {
    // A 2×2 PNG: red, green on the top row; blue, white below.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("upright");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("quad.png");
    let img = image::RgbImage::from_raw(2, 2, vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255])
        .unwrap();
    img.save(&path).unwrap();
    let tex = txtmp_core::texture::Texture::load(&path).unwrap();
    // Rows are stored from the bottom (t = 0): texel (0, 0) is bottom-left.
    assert_eq!(tex.texel(0, 0), [0, 0, 255]);
    assert_eq!(tex.texel(1, 1), [0, 255, 0]);
    // On the square seen from above, the picture is upright: its top-left
    // texel fills the image's top-left quarter.
    let (t, _) = render(&square(8, path.to_str().unwrap(), "point"), 1);
    let at = |x: usize, y: usize| t.color()[y * 8 + x];
    assert_eq!(
        (at(1, 1), at(6, 1), at(1, 6), at(6, 6)),
        ([255, 0, 0], [0, 255, 0], [0, 0, 255], [255; 3])
    );
    // A layer with flip_v turns it over.
    let flipped = scene(&format!(
        "[output]\nsize = [8, 8]\n[camera]\nprojection = \"axonometric\"\nheight = 1.0\neye = [0.5, 0.5, 5.0]\ntarget = [0.5, 0.5, 0.0]\nup = [0.0, 1.0, 0.0]\n[render]\nfilter = \"point\"\nshading = \"none\"\n[[model]]\nkind = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]\nuvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\ntriangles = [[0, 1, 2], [0, 2, 3]]\n[[model.layer]]\ntexture = \"{}\"\nflip_v = true\n",
        path.display()
    ));
    let (f, _) = render(&flipped, 1);
    assert_eq!(f.color()[8 + 1], [0, 0, 255]);
    // A file that is no image: a clear error naming it, at prepare.
    let junk = dir.join("junk.png");
    std::fs::write(&junk, b"not a png at all").unwrap();
    let err = Renderer::new(1)
        .prepare(&square(8, junk.to_str().unwrap(), "point"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("junk.png") && err.contains("cannot decode"),
        "{err}"
    );
}

#[test]
fn txi_and_exr_textures_load_and_render_like_the_png() {
    use txtmp_core::colormap::{Indexed8, write_indexed};
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("texture_formats");
    std::fs::create_dir_all(&dir).unwrap();
    // Top row first: red, green; then blue, a mid grey.
    let top_first = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [90, 140, 200]];
    let png = dir.join("quad.png");
    image::RgbImage::from_raw(2, 2, top_first.iter().flatten().copied().collect())
        .unwrap()
        .save(&png)
        .unwrap();
    // The .txi: a CLUT whose entries 7..11 are the four colours.
    let mut clut = [[0u8; 3]; 256];
    clut[7..11].copy_from_slice(&top_first);
    let txi = dir.join("quad.txi");
    write_indexed(&txi, &Indexed8::new(2, 2, clut, vec![7, 8, 9, 10]).unwrap()).unwrap();
    // The .exr: linear light, the sRGB decoding of each byte.
    let exr = dir.join("quad.exr");
    let decode = |c: u8| txtmp_core::color_space::srgb_decode(f64::from(c) / 255.0) as f32;
    exr::prelude::write_rgb_file(&exr, 2, 2, |x, y| {
        let c = top_first[y * 2 + x];
        (decode(c[0]), decode(c[1]), decode(c[2]))
    })
    .unwrap();
    let load = |p: &std::path::Path| txtmp_core::texture::Texture::load(p).unwrap();
    let reference = load(&png);
    assert_eq!(reference.texel(0, 1), [255, 0, 0]);
    assert_eq!(load(&txi), reference, "txi");
    assert_eq!(load(&exr), reference, "exr");
    // And through prepare: the same frame from each file.
    let (want, _) = render(&square(8, png.to_str().unwrap(), "point"), 1);
    for p in [&txi, &exr] {
        let (got, _) = render(&square(8, p.to_str().unwrap(), "point"), 1);
        assert_eq!(got.color(), want.color(), "{}", p.display());
    }
    // A corrupt file of either kind: an error naming it, not a panic.
    for (name, bytes) in [
        ("bad.txi", &b"TXMP8\x1a\n\0short"[..]),
        ("bad.exr", b"v/1\x01junk"),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let err = txtmp_core::texture::Texture::load(&p)
            .unwrap_err()
            .to_string();
        assert!(err.contains(name), "{err}");
    }
}

#[test]
fn an_in_memory_texture_renders_as_its_file_does() {
    use std::sync::Arc;
    use txtmp_core::scene::TextureSource;
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("memory_texture");
    std::fs::create_dir_all(&dir).unwrap();
    // A 5×3 texture of distinct colours, saved as PNG and held in memory.
    let top_first: Vec<[u8; 3]> = (0..15u8).map(|k| [k * 17, 255 - k * 9, k * 5]).collect();
    let png = dir.join("five_by_three.png");
    image::RgbImage::from_raw(5, 3, top_first.iter().flatten().copied().collect())
        .unwrap()
        .save(&png)
        .unwrap();
    let texture = txtmp_core::texture::Texture::from_top_rows(5, 3, &top_first).unwrap();
    let mut memory = square(16, png.to_str().unwrap(), "bilinear");
    let (want, _) = render(&memory, 1);
    memory.models[0].layers[0].texture = TextureSource::Memory {
        name: "canvas".into(),
        texture: Arc::new(texture),
    };
    let (got, _) = render(&memory, 2);
    assert_eq!(got.color(), want.color());
    // A scene holding it cannot be written: it has no file to name.
    let err = memory
        .to_toml(std::path::Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("canvas") && err.contains("only in memory"),
        "{err}"
    );
}
