//! The quality harness's references and metrics against independent
//! truths: per-texel polygon clipping, block means, known errors.

use std::path::Path;

use glam::DVec2;
use txtmp_core::quality::{AreaTexture, Reference, compare, dense, exact};
use txtmp_core::render::Renderer;
use txtmp_core::scene::{Scene, Wrap};
use txtmp_core::texture::Texture;

use crate::support::{Rng, wrapped};

fn random_texture(rng: &mut Rng, w: u32, h: u32) -> Texture {
    let texels: Vec<[u8; 3]> = (0..w * h)
        .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
        .collect();
    Texture::from_top_rows(w, h, &texels).unwrap()
}

/// Clips `poly` to the half-plane n·p ≤ c.
fn clip(poly: &[DVec2], n: DVec2, c: f64) -> Vec<DVec2> {
    let mut out = Vec::new();
    for (k, &a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        let (da, db) = (c - n.dot(a), c - n.dot(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

fn shoelace(poly: &[DVec2]) -> f64 {
    let mut s = 0.0;
    for (k, a) in poly.iter().enumerate() {
        s += a.perp_dot(poly[(k + 1) % poly.len()]);
    }
    0.5 * s.abs()
}

/// The integral by clipping the polygon against every texel cell.
fn brute_force(tex: &Texture, wrap: Wrap, poly: &[DVec2]) -> ([f64; 3], f64) {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in poly {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let (mut acc, mut area) = ([0.0; 3], 0.0);
    for k in lo.y.floor() as i64..hi.y.ceil() as i64 {
        for i in lo.x.floor() as i64..hi.x.ceil() as i64 {
            let (x, y) = (i as f64, k as f64);
            let mut cell = clip(poly, DVec2::X, x + 1.0);
            cell = clip(&cell, -DVec2::X, -x);
            cell = clip(&cell, DVec2::Y, y + 1.0);
            cell = clip(&cell, -DVec2::Y, -y);
            if cell.len() < 3 {
                continue;
            }
            let a = shoelace(&cell);
            let v = tex.texel(
                wrapped(i, tex.width(), wrap),
                wrapped(k, tex.height(), wrap),
            );
            for c in 0..3 {
                acc[c] += a * f64::from(v[c]);
            }
            area += a;
        }
    }
    (acc, area)
}

/// A random convex quadrilateral: points on an ellipse at sorted angles,
/// around a centre that may lie several periods away.
fn random_quad(rng: &mut Rng, reach: f64) -> Vec<DVec2> {
    let c = DVec2::new(
        rng.range(-3.0 * reach, 3.0 * reach),
        rng.range(-3.0 * reach, 3.0 * reach),
    );
    let (rx, ry) = (rng.range(0.01, reach), rng.range(0.01, reach));
    let tilt = rng.range(0.0, std::f64::consts::TAU);
    let mut angles: Vec<f64> = (0..4)
        .map(|_| rng.range(0.0, std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    if rng.next_f64() < 0.5 {
        angles.reverse(); // either orientation
    }
    angles
        .iter()
        .map(|&a| {
            let p = DVec2::new(rx * a.cos(), ry * a.sin());
            c + DVec2::from_angle(tilt).rotate(p)
        })
        .collect()
}

#[test]
fn area_integral_equals_per_texel_clipping() {
    let mut rng = Rng::new(0x5eed_a4ea);
    for (w, h) in [(7, 5), (16, 16), (1, 3)] {
        let tex = random_texture(&mut rng, w, h);
        let area = AreaTexture::new(&tex);
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for k in 0..300 {
                let reach = [0.3, 3.0, 25.0][k % 3];
                let quad = random_quad(&mut rng, reach);
                let (got, got_area) = area.integrate(wrap, &quad);
                let (want, want_area) = brute_force(&tex, wrap, &quad);
                let scale = want_area * 255.0;
                assert!(
                    (got_area - shoelace(&quad)).abs() <= 1e-9 * want_area.max(1.0),
                    "{wrap:?} {quad:?}: area {got_area} vs {}",
                    shoelace(&quad)
                );
                assert!((want_area - shoelace(&quad)).abs() <= 1e-9 * want_area.max(1.0));
                for c in 0..3 {
                    assert!(
                        (got[c] - want[c]).abs() <= 1e-9 * scale.max(1.0),
                        "{w}×{h} {wrap:?} {quad:?} channel {c}: {} vs {}",
                        got[c],
                        want[c]
                    );
                }
            }
        }
    }
}

#[test]
fn area_integral_of_a_constant_is_the_constant() {
    let tex = Texture::from_top_rows(5, 4, &[[77, 0, 255]; 20]).unwrap();
    let area = AreaTexture::new(&tex);
    let mut rng = Rng::new(99);
    for _ in 0..200 {
        let quad = random_quad(&mut rng, 40.0);
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            let (sum, a) = area.integrate(wrap, &quad);
            let mean = sum.map(|s| s / a);
            for (m, want) in mean.iter().zip([77.0, 0.0, 255.0]) {
                assert!((m - want).abs() < 1e-9, "{mean:?}");
            }
        }
    }
}

/// A flat 2×2 Bézier patch over [−1, 1]², seen from straight above by an
/// axonometric camera: each of the 16×16 pixels covers 4×4 texels of the
/// 64×64 zone plate.
fn top_down(filter: &str, texture: &str) -> Scene {
    let text = format!(
        r#"
[output]
size = [16, 16]
[camera]
projection = "axonometric"
eye = [0.0, 0.0, 5.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 2.0
[render]
filter = "{filter}"
shading = "none"
[[model]]
kind = "bezier"
control_points = [[[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0]], [[-1.0, 1.0, 0.0], [1.0, 1.0, 0.0]]]
segments = [3, 5]
[[model.layer]]
texture = "{texture}"
"#
    );
    Scene::from_toml(&text, Path::new("top_down.toml"), Path::new(".")).unwrap()
}

/// The mean of the 4×4 texel block under pixel (x, y).
fn block_mean(tex: &Texture, x: u32, y: u32) -> [f64; 3] {
    let mut acc = [0.0; 3];
    for k in 60 - 4 * y..64 - 4 * y {
        for i in 4 * x..4 * x + 4 {
            let v = tex.texel(i, k);
            for c in 0..3 {
                acc[c] += f64::from(v[c]) / 16.0;
            }
        }
    }
    acc
}

fn assert_block_means(r: &Reference, tol: f64) {
    let tex = Texture::zoneplate(64);
    assert_eq!(r.covered_count(), 256, "every pixel is covered");
    for y in 0..16 {
        for x in 0..16 {
            let want = block_mean(&tex, x, y);
            let got = r.rgb[(y * 16 + x) as usize];
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() <= tol,
                    "pixel ({x}, {y}): {got:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn exact_reference_of_a_plane_seen_from_above_is_the_block_mean() {
    let renderer = Renderer::new(1);
    let p = renderer
        .prepare(&top_down("bilinear", "zoneplate:64"))
        .unwrap();
    assert_block_means(&exact(&p).unwrap(), 1e-3);
}

#[test]
fn dense_reference_of_pixel_sized_checks_is_each_check() {
    // checker:64:16 seen from above: each pixel is one 4×4-texel check,
    // so every sample of a pixel (jittered within its stratum) is that
    // check's colour; a sample spread over the wrong area would mix in
    // the neighbours' opposite colour.
    let renderer = Renderer::new(2);
    let scene = top_down("ewa", "checker:64:16");
    let r = dense(&renderer, &renderer.prepare(&scene).unwrap(), 4, 7).unwrap();
    assert_eq!(r.covered_count(), 256, "every pixel is covered");
    for y in 0..16usize {
        for x in 0..16usize {
            let want = if (x + y) % 2 == 0 { 255.0 } else { 0.0 };
            assert_eq!(r.rgb[y * 16 + x], [want; 3], "pixel ({x}, {y})");
        }
    }
}

#[test]
fn dense_and_exact_references_agree() {
    // Two independent references of the zone plate seen from above; the
    // dense one's residue is its sampling noise and the rasterizer's
    // 1/256-pixel vertex snap (1/64 texel here).
    let renderer = Renderer::new(2);
    let p = renderer.prepare(&top_down("ewa", "zoneplate:64")).unwrap();
    let (e, d) = (exact(&p).unwrap(), dense(&renderer, &p, 16, 3).unwrap());
    let frame: Vec<[u8; 3]> = d.rgb.iter().map(|c| c.map(|v| v.round() as u8)).collect();
    let err = compare(&frame, &e, &mut Vec::new());
    assert_eq!(err.pixels, 256);
    assert!(err.rmse < 2.0, "{err:?}");
}

#[test]
fn exact_reference_refuses_curved_and_shaded_scenes() {
    let renderer = Renderer::new(1);
    let p = renderer.prepare(&Scene::default_scene()).unwrap();
    let e = exact(&p).unwrap_err().to_string();
    assert!(e.contains("shading"), "{e}");
    let mut scene = Scene::default_scene();
    scene.render.shading = txtmp_core::scene::Shading::None;
    let e = exact(&renderer.prepare(&scene).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not flat"), "{e}");
    // Flat and unlit, but bumped either way.
    let mut bumped = top_down("ewa", "zoneplate:64");
    assert!(exact(&renderer.prepare(&bumped).unwrap()).is_ok());
    bumped.render.bumps.height = 4;
    bumped.render.bumps.width = 4;
    let e = exact(&renderer.prepare(&bumped).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bumps"), "{e}");
    let mut bumped = top_down("ewa", "zoneplate:64");
    bumped.models[0].layers[0].bump = Some(0.1);
    let e = exact(&renderer.prepare(&bumped).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bump it"), "{e}");
}

#[test]
fn metrics_of_known_errors() {
    let reference = Reference {
        size: [2, 2],
        rgb: vec![[12.0; 3], [12.0; 3], [12.0; 3], [100.0; 3]],
        covered: vec![true, true, true, false],
    };
    let frame = [[10, 10, 10], [14, 14, 14], [12, 12, 9], [0, 0, 0]];
    let e = compare(&frame, &reference, &mut Vec::new());
    assert_eq!(e.pixels, 3);
    // Squared errors 4·6 + 9 over 9 values.
    let rmse = (33.0f64 / 9.0).sqrt();
    assert!((e.rmse - rmse).abs() < 1e-12);
    assert!((e.psnr - 20.0 * (255.0 / rmse).log10()).abs() < 1e-12);
    assert_eq!(e.p99, 3.0);
    // Signed errors −2·3 + 2·3 − 3 over 9 values.
    assert!((e.bias + 1.0 / 3.0).abs() < 1e-12, "{}", e.bias);
    let perfect = compare(
        &[[12; 3], [12; 3], [12; 3], [1; 3]],
        &reference,
        &mut Vec::new(),
    );
    assert_eq!(perfect.rmse, 0.0);
    assert!(perfect.psnr.is_infinite());
}

#[test]
fn zone_plate_rings_reach_nyquist_at_the_edges() {
    use txtmp_core::scene::TextureSource;
    let n = 256;
    let tex = Texture::zoneplate(n);
    let v = |i: u32, k: u32| f64::from(tex.texel(i, k)[0]);
    // Bright at the centre, grey (r, g, b equal) everywhere.
    assert!(v(n / 2, n / 2) >= 254.0);
    assert!((0..n).all(|i| tex.texel(i, 7)[0] == tex.texel(i, 7)[2]));
    // Symmetric about the centre lines.
    for (i, k) in [(3, 9), (100, 17), (31, 200)] {
        assert_eq!(v(i, k), v(n - 1 - i, k));
        assert_eq!(v(i, k), v(i, n - 1 - k));
    }
    // Local frequency r/SIZE cycles per texel: ½ at the middle of an edge,
    // so neighbours there are in anti-phase (their sum is mid-grey twice);
    // at the centre, in phase.
    let pair = |i: u32, k: u32| v(i, k) + v(i + 1, k);
    let edge: f64 = (n / 2 - 8..n / 2 + 8)
        .map(|k| (pair(0, k) - 255.0).abs())
        .sum::<f64>()
        / 16.0;
    assert!(edge < 8.0, "edge: neighbours sum {edge} away from 255");
    assert!(pair(n / 2, n / 2) > 505.0);
    for bad in ["zoneplate:1", "zoneplate:x", "zoneplate:9000"] {
        let e = TextureSource::parse(bad, Path::new(".")).unwrap_err();
        assert!(e.contains("zoneplate:SIZE"), "{e}");
    }
}

#[test]
fn frontier_is_what_a_sweep_by_time_keeps() {
    use txtmp_core::quality::{frontier, slowdown};
    let mut rng = Rng::new(4242);
    for _ in 0..200 {
        // A coarse grid, so that ties in time and error happen.
        let n = 1 + (rng.next_f64() * 12.0) as usize;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|_| {
                (
                    (rng.next_f64() * 6.0).floor(),
                    (rng.next_f64() * 6.0).floor(),
                )
            })
            .collect();
        // Sweep: by time then error; a point stays if its error is below
        // every earlier one's, or it repeats the last point kept.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| {
            points[a]
                .0
                .total_cmp(&points[b].0)
                .then(points[a].1.total_cmp(&points[b].1))
        });
        let mut kept: Vec<usize> = Vec::new();
        let mut best = f64::INFINITY;
        for i in order {
            if points[i].1 < best || kept.last().is_some_and(|&k| points[k] == points[i]) {
                best = best.min(points[i].1);
                kept.push(i);
            }
        }
        let mut got = frontier(&points);
        got.sort_unstable();
        kept.sort_unstable();
        assert_eq!(got, kept, "{points:?}");
    }
    let pts = [(1.0, 10.0), (2.0, 5.0), (8.0, 1.0)];
    assert_eq!(slowdown(2.2, 5.0, &pts), 1.1);
    assert_eq!(slowdown(3.0, 6.0, &pts), 1.5);
    assert_eq!(slowdown(9.0, 0.5, &pts), 0.0);
}
