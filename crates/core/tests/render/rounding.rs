//! Rounding, not truncation, from the texel to the stored pixel: the frame
//! of a texture plus the frame of its negative (255 − v) is white, on
//! average over the covered pixels, under every filter and through the
//! layer blend. Filtering is linear, so only the fixed-point steps can
//! break the sum; a step that truncates takes about half a level off each
//! of the two frames' pixels, one that rounds ties up adds to both. (The
//! harness's bias column is frame − reference: it also holds how a filter
//! answers the content — aliasing, blur — which the negative turns round,
//! so this sum cancels it. The light is left out: white's fixed-point
//! product 255·k/256 is not evenly spread, so the identity is off by about
//! 0.02 levels even when every product rounds exactly; `light.rs` tests
//! its rounding against exact arithmetic instead.)

use std::sync::Arc;

use txtmp_core::Scene;
use txtmp_core::scene::{Filter, TextureSource};
use txtmp_core::texture::Texture;

use super::support::{one_model, render};

/// A case: its output size, camera and model (`[[model]]`'s body with its
/// layers), as `examples/quality/zoneplate_plane.toml` and
/// `checker_superellipsoid.toml` have them, at half size.
type Case = ([u32; 2], &'static str, String);

fn zoneplate() -> Case {
    (
        [256, 192],
        "eye = [0.0, -2.6, 1.3]\ntarget = [0.0, 0.4, 0.0]\nfov_y_deg = 40.0",
        "kind = \"bezier\"\ncontrol_points = [[[-2.0, -1.5, 0.0], [2.0, -1.5, 0.0]], \
         [[-2.0, 2.5, 0.0], [2.0, 2.5, 0.0]]]\nsegments = [4, 4]\n\
         [[model.layer]]\ntexture = \"zoneplate:512\"\n"
            .into(),
    )
}

fn superellipsoid(layers: &str) -> Case {
    (
        [192, 192],
        "eye = [4.0, -5.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y_deg = 30.0",
        format!("kind = \"superellipsoid\"\nm = 0.5\nn = 0.5\nsegments = [64, 32]\n{layers}"),
    )
}

fn negative(t: &Texture) -> Texture {
    let (w, h) = (t.width(), t.height());
    let rows: Vec<[u8; 3]> = (0..h)
        .flat_map(|j| (0..w).map(move |i| t.texel(i, h - 1 - j).map(|v| 255 - v)))
        .collect();
    Texture::from_top_rows(w, h, &rows).unwrap()
}

/// `s` with every layer's texture `t`.
fn with_texture(mut s: Scene, name: &str, t: &Texture) -> Scene {
    for layer in &mut s.models[0].layers {
        layer.texture = TextureSource::Memory {
            name: name.into(),
            texture: Arc::new(t.clone()),
        };
    }
    s
}

/// The mean of frame(texture) + frame(negative) − frame(white) over the
/// covered pixels' channels, and the covered pixel count.
fn sum_defect(case: &Case, filter: &str, texture: &Texture) -> (f64, usize) {
    let (size, camera, model) = case;
    let render_opts = format!("filter = \"{filter}\"\nshading = \"none\"");
    let base = one_model(*size, camera, &render_opts, model);
    let white = Texture::from_top_rows(1, 1, &[[255; 3]]).unwrap();
    let frame = |name: &str, t: &Texture| render(&with_texture(base.clone(), name, t), 2).0;
    let (a, b, w) = (
        frame("texture", texture),
        frame("negative", &negative(texture)),
        frame("white", &white),
    );
    assert_eq!(
        a.depth(),
        w.depth(),
        "the texture does not move the geometry"
    );
    let (mut sum, mut covered) = (0i64, 0usize);
    for (k, &d) in w.depth().iter().enumerate() {
        if d > 0.0 {
            covered += 1;
            for c in 0..3 {
                sum += i64::from(a.color()[k][c]) + i64::from(b.color()[k][c])
                    - i64::from(w.color()[k][c]);
            }
        }
    }
    (sum as f64 / (3 * covered) as f64, covered)
}

#[test]
fn a_texture_and_its_negative_sum_to_white_under_every_filter() {
    let mut filters: Vec<&str> = Filter::EACH_KIND.to_vec();
    filters.extend(["auto:0", "auto", "auto:1"]);
    // Two layers of one texture, the upper one repeated 1.5 times and 70 %
    // transparent: the layer blend's sums too. (At 50 % over a grey far
    // field every pixel ties, 127 + 128 halved, and a tie rule by value
    // cannot cancel that: ties to even sends 127.5 up in both frames.)
    let layer = "[[model.layer]]\ntexture = \"checker:512:32\"\n";
    let layered = format!("{layer}{layer}transparency = 0.7\nrepeat = [1.5, 1.5]\n");
    let cases = [
        ("zone plate", zoneplate(), Texture::zoneplate(512)),
        ("checker", superellipsoid(layer), Texture::checker(512, 32)),
        (
            "two layers",
            superellipsoid(&layered),
            Texture::zoneplate(512),
        ),
    ];
    let mut report = Vec::new();
    for (name, case, texture) in &cases {
        for filter in &filters {
            let (defect, covered) = sum_defect(case, filter, texture);
            assert!(covered > 10_000, "{filter}, {name}: {covered} pixels");
            report.push((defect, format!("{filter}, {name}, {covered} pixels")));
        }
    }
    let worst = report
        .iter()
        .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        .unwrap();
    eprintln!("worst sum defect {:+.4} levels ({})", worst.0, worst.1);
    for (defect, what) in &report {
        assert!(
            defect.abs() <= 0.02,
            "{what}: frame + negative − white averages {defect:+.4} levels"
        );
    }
}
