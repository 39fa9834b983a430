//! Environments against independent truths: the lat-long rule inverts;
//! the irradiance of order-2 harmonics is the brute-force cosine-weighted
//! sum over the environment's texels — exactly for radiance linear in the
//! direction (whose harmonics stop at order 1), closely for a sky; and the
//! rows padded past a pole are those beyond it.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use txtmp_core::color_space::{srgb_decode, srgb_encode};
use txtmp_core::glam::{DVec2, DVec3};
use txtmp_core::mapping::environment::{
    Irradiance, direction, lat_long, pad_poles, padded_t, pole_rows, sky,
};
use txtmp_core::texture::Texture;

use crate::support::Rng;

#[test]
fn lat_long_and_direction_invert_each_other() {
    let mut rng = Rng::new(4);
    for _ in 0..1000 {
        let st = DVec2::new(rng.range(0.001, 0.999), rng.range(0.001, 0.999));
        let d = direction(st);
        assert!((d.length() - 1.0).abs() < 1e-12);
        assert!((lat_long(d * 3.0) - st).abs().max_element() < 1e-12);
    }
    // World z up: t = 1 straight up, ½ on the horizon.
    assert!((lat_long(DVec3::Z).y - 1.0).abs() < 1e-12);
    assert!((lat_long(DVec3::X).y - 0.5).abs() < 1e-12);
}

/// A `w`×`h` lat-long image of linear radiance `f` (sRGB-encoded bytes).
fn environment(w: u32, h: u32, f: impl Fn(DVec3) -> [f64; 3]) -> Texture {
    let mut rows = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let st = DVec2::new(
                (f64::from(i) + 0.5) / f64::from(w),
                1.0 - (f64::from(j) + 0.5) / f64::from(h),
            );
            rows.push(f(direction(st)).map(|l| (srgb_encode(l) * 255.0).round() as u8));
        }
    }
    Texture::from_top_rows(w, h, &rows).unwrap()
}

/// E(n)/π by brute force: Σ L(ω)·max(0, n·ω)·dω/π over the texels.
fn brute(env: &Texture, n: DVec3) -> [f64; 3] {
    let (w, h) = (env.width(), env.height());
    let cell = (TAU / f64::from(w)) * (PI / f64::from(h));
    let mut sum = [0.0; 3];
    for k in 0..h {
        let t = (f64::from(k) + 0.5) / f64::from(h);
        let weight = cell * (t * PI - FRAC_PI_2).cos();
        for i in 0..w {
            let d = direction(DVec2::new((f64::from(i) + 0.5) / f64::from(w), t));
            let c = n.dot(d).max(0.0) * weight / PI;
            let texel = env.texel(i, k);
            for ch in 0..3 {
                sum[ch] += srgb_decode(f64::from(texel[ch]) / 255.0) * c;
            }
        }
    }
    sum
}

fn normals() -> Vec<DVec3> {
    let mut rng = Rng::new(8);
    (0..40)
        .map(|_| direction(DVec2::new(rng.next_f64(), rng.next_f64())))
        .chain([DVec3::Z, -DVec3::Z, DVec3::X])
        .collect()
}

#[test]
fn irradiance_of_a_constant_environment_is_its_radiance() {
    let env = environment(64, 32, |_| [0.5, 0.2, 0.05]);
    let irr = Irradiance::of(&env);
    let l = env.texel(0, 0).map(|v| srgb_decode(f64::from(v) / 255.0));
    for n in normals() {
        let e = irr.at(n);
        for c in 0..3 {
            assert!((e[c] - l[c]).abs() < 2e-3 * l[c], "{n}: {e:?} vs {l:?}");
        }
        assert_eq!(irr.color(n), env.texel(0, 0), "{n}");
    }
}

#[test]
fn irradiance_is_exact_for_radiance_linear_in_direction() {
    // L(ω) = a + b·ω: harmonics of order ≤ 1 only, which order 2 holds
    // exactly; what is left is the texels' rounding and the cosine lobe's
    // own order-4 and higher terms, which a linear L does not excite.
    let env = environment(128, 64, |d| {
        [0.4 + 0.3 * d.z, 0.3 + 0.2 * d.x, 0.35 - 0.25 * d.y]
    });
    let irr = Irradiance::of(&env);
    for n in normals() {
        let (got, want) = (irr.at(n), brute(&env, n));
        for c in 0..3 {
            assert!((got[c] - want[c]).abs() < 5e-4, "{n}: {got:?} vs {want:?}");
        }
    }
}

#[test]
fn irradiance_of_a_sky_is_close_to_the_brute_force_sum() {
    // A sky with a sun and a checked ground has energy above order 2; the
    // Lambert lobe damps it (Ramamoorthi–Hanrahan: within a few percent).
    let env = sky(48).unwrap();
    let irr = Irradiance::of(&env);
    let mut worst: f64 = 0.0;
    for n in normals() {
        let (got, want) = (irr.at(n), brute(&env, n));
        for c in 0..3 {
            worst = worst.max((got[c] - want[c]).abs() / want[c].max(0.05));
        }
    }
    assert!(worst < 0.06, "worst relative error {worst:.4}");
}

#[test]
fn rows_past_a_pole_are_those_beyond_it() {
    let (w, h) = (8, 6);
    let rows: Vec<[u8; 3]> = (0..w * h).map(|k| [k as u8, 0, 0]).collect();
    let env = Texture::from_top_rows(w, h, &rows).unwrap();
    let padded = pad_poles(&env).unwrap();
    let p = pole_rows(h);
    assert_eq!((p, padded.width(), padded.height()), (1, w, h + 2));
    for i in 0..w {
        // Inside, the same; one row past the top (north pole) is the top
        // row half way round; one past the bottom, the bottom row so.
        for k in 0..h {
            assert_eq!(padded.texel(i, k + p), env.texel(i, k));
        }
        assert_eq!(padded.texel(i, h + p), env.texel((i + w / 2) % w, h - 1));
        assert_eq!(padded.texel(i, 0), env.texel((i + w / 2) % w, 0));
    }
    // t moves into the padded image: its poles at the original rows' ends.
    let (t0, k) = padded_t(0.0, h);
    let (t1, _) = padded_t(1.0, h);
    let total = f64::from(h + 2 * p);
    assert!((t0 - f64::from(p) / total).abs() < 1e-12);
    assert!((t1 - f64::from(h + p) / total).abs() < 1e-12);
    assert!((k - f64::from(h) / total).abs() < 1e-12);
}

#[test]
fn cube_faces_and_directions_invert_and_meet_at_their_edges() {
    use txtmp_core::mapping::cube::{
        cube_from_world, direction as face_direction, face_of, world_from_cube,
    };
    let mut rng = Rng::new(12);
    for _ in 0..2000 {
        let d = direction(DVec2::new(rng.next_f64(), rng.next_f64()));
        assert!((world_from_cube(cube_from_world(d)) - d).length() < 1e-12);
        let c = cube_from_world(d);
        let (f, st) = face_of(c);
        assert!(st.min_element() >= 0.0 && st.max_element() <= 1.0);
        let back = face_direction(f, st).normalize();
        assert!(
            (back - c.normalize()).length() < 1e-12,
            "{c} → {f} {st} → {back}"
        );
    }
    // World z up is the cube's +y face (index 2), world +y its −z (5).
    assert_eq!(face_of(cube_from_world(DVec3::Z)).0, 2);
    assert_eq!(face_of(cube_from_world(DVec3::Y)).0, 5);
    // Along every face's edges, a step past the edge lands on the
    // neighbour face at its own edge, the same direction both ways.
    for f in 0..6 {
        for k in 0..=20 {
            let a = f64::from(k) / 20.0;
            for st in [
                DVec2::new(0.0, a),
                DVec2::new(1.0, a),
                DVec2::new(a, 0.0),
                DVec2::new(a, 1.0),
            ] {
                let past = st + (st - DVec2::splat(0.5)) * 1e-9;
                let d = face_direction(f, past);
                let (g, q) = face_of(d);
                let on_edge = q.min_element() < 1e-6 || q.max_element() > 1.0 - 1e-6;
                assert!(on_edge, "face {f} at {st}: {g} {q}");
                assert!((face_direction(g, q).normalize() - d.normalize()).length() < 1e-6);
            }
        }
    }
}

#[test]
fn a_cross_splits_into_its_faces_and_the_atlas_borders_continue_them() {
    use txtmp_core::mapping::cube::{Cube, border};
    let n = 8u32;
    // Each face's texels: (face·40, 4i, 4j), j from the top.
    let face = |f: u32| {
        let rows: Vec<[u8; 3]> = (0..n * n)
            .map(|k| [(f * 40) as u8, (4 * (k % n)) as u8, (4 * (k / n)) as u8])
            .collect();
        Texture::from_top_rows(n, n, &rows).unwrap()
    };
    let faces: Vec<Texture> = (0..6).map(face).collect();
    // The horizontal cross: +y over +z; −x, +z, +x, −z in the middle row.
    let cells = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];
    let mut rows = vec![[0u8; 3]; (4 * n * 3 * n) as usize];
    for (f, &(c, r)) in cells.iter().enumerate() {
        for j in 0..n {
            for i in 0..n {
                rows[((r * n + j) * 4 * n + c * n + i) as usize] = faces[f].texel(i, n - 1 - j);
            }
        }
    }
    let cross = Texture::from_top_rows(4 * n, 3 * n, &rows).unwrap();
    let cube = Cube::from_cross(&cross).unwrap();
    assert_eq!(cube.faces, faces);
    let atlas = cube.atlas().unwrap();
    let b = border(n);
    assert_eq!(
        (atlas.width(), atlas.height()),
        (3 * (n + 2 * b), 2 * (n + 2 * b))
    );
    // Every atlas texel, face or border, is the cube's texel in its
    // direction (checked here by the face's own texel inside).
    let cell = n + 2 * b;
    for f in 0..6u32 {
        let (cx, cy) = (f % 3 * cell, f / 3 * cell);
        for j in 0..n {
            for i in 0..n {
                let top = cy + b + j;
                assert_eq!(
                    atlas.texel(cx + b + i, atlas.height() - 1 - top),
                    faces[f as usize].texel(i, n - 1 - j)
                );
            }
        }
    }
    assert!(Cube::from_cross(&faces[0]).is_err(), "a square is no cross");
}

#[test]
fn a_cube_map_is_for_environments_and_needs_all_six_faces() {
    use std::path::Path;
    use txtmp_core::{Renderer, Scene};
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cube_faces");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = |mapping: &str| {
        format!(
            "[output]\nsize = [16, 16]\n[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"cube:cube_faces\"\nmapping = \"{mapping}\"\n"
        )
    };
    let e = Scene::from_toml(&text("uv"), Path::new("t.toml"), &dir.join("..")).unwrap_err();
    assert!(e.to_string().contains("cube map"), "{e}");
    let scene =
        Scene::from_toml(&text("environment"), Path::new("t.toml"), &dir.join("..")).unwrap();
    // Five faces of six: the sixth, nz, is named.
    for name in ["px", "nx", "py", "ny", "pz"] {
        let path = dir.join(format!("{name}.png"));
        image::save_buffer(&path, &[9u8; 48], 4, 4, image::ColorType::Rgb8).unwrap();
    }
    let e = Renderer::new(1).prepare(&scene).unwrap_err().to_string();
    assert!(
        e.contains("no face nz") && e.contains("model[0].layer[0].texture"),
        "{e}"
    );
    // With the sixth, it prepares and draws.
    image::save_buffer(dir.join("nz.png"), &[9u8; 48], 4, 4, image::ColorType::Rgb8).unwrap();
    let p = Renderer::new(1).prepare(&scene).unwrap();
    let mut t = p.new_target().unwrap();
    Renderer::new(1)
        .render(&p, &mut t, &txtmp_core::Control::default())
        .unwrap();
    assert!(t.color().contains(&[9, 9, 9]));
}
