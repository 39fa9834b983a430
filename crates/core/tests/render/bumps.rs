//! Bumps against their definitions: a ramp of heights tilts a plane's
//! normal by atan(slope), read back through the light (n·l of the tilted
//! normal, computed here); a flat height changes no bit; the thesis's
//! periodic bumps have the period BUMP-WIDTH in texels (a DFT of a row)
//! and grow with BUMP-HEIGHT; minified bumps keep the variance of a 32²
//! supersampled reference instead of aliasing.

use std::sync::Arc;

use txtmp_core::glam::DVec3;
use txtmp_core::scene::{Layer, TextureSource};
use txtmp_core::texture::Texture;
use txtmp_core::{Renderer, Scene};

use super::support::{render, scene};

/// A grey texture of `w × h` texels whose value at column i, row r from
/// the top is `f(i, r)`.
fn grey(w: u32, h: u32, f: impl Fn(u32, u32) -> u8) -> TextureSource {
    let rows: Vec<[u8; 3]> = (0..w * h)
        .map(|k| {
            let g = f(k % w, k / w);
            [g, g, g]
        })
        .collect();
    TextureSource::Memory {
        name: format!("grey {w}×{h}"),
        texture: Arc::new(Texture::from_top_rows(w, h, &rows).unwrap()),
    }
}

/// The square [−1, 1]² in z = 0 with (u, v) = ((x + 1)/2, (y + 1)/2),
/// seen from above (axonometric, `size` pixels covering it exactly), lit
/// by `light` with `shading`, intensity 1 and no ambient.
fn square(size: u32, shading: &str, filter: &str, light: DVec3) -> Scene {
    let mut s = scene(&format!(
        "[output]\nsize = [{size}, {size}]\n\
         [camera]\nprojection = \"axonometric\"\nheight = 2\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\n\
         [light]\nintensity = 1\nambient = 0\n\
         [render]\nshading = \"{shading}\"\nfilter = \"{filter}\"\n\
         [[model]]\nkind = \"mesh\"\n\
         vertices = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]\n\
         uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\n\
         triangles = [[0, 1, 2], [0, 2, 3]]\n"
    ));
    s.light.direction = light;
    s
}

/// A bump layer of `texture` with heights of `strength` per unit
/// luminance, clamped at the edges.
fn bump_layer(texture: TextureSource, strength: f64) -> Layer {
    let mut l = Layer::new(texture);
    l.bump = Some(strength);
    l.wrap = txtmp_core::scene::Wrap::Clamp;
    l
}

#[test]
fn a_ramp_tilts_every_normal_by_the_analytic_angle() {
    // Luminance rises by 1/255 a texel over 256 texels across the
    // square's width of 2: with strength 1 the slope is
    // (1/255)/(2/256) = 256/510, the tilt atan(256/510) = 26.65°.
    let slope: f64 = 256.0 / 510.0;
    let tilt = slope.atan();
    let theta = 30f64.to_radians();
    let cases = [
        // Along s, towards −x; lit from the +x side of the zenith.
        (
            grey(256, 4, |i, _| i as u8),
            DVec3::new(-tilt.sin(), 0.0, tilt.cos()),
            DVec3::new(theta.sin(), 0.0, theta.cos()),
        ),
        // Along t (rows from the top run down t), towards −y.
        (
            grey(4, 256, |_, r| 255 - r as u8),
            DVec3::new(0.0, -tilt.sin(), tilt.cos()),
            DVec3::new(0.0, theta.sin(), theta.cos()),
        ),
    ];
    for (height, normal, light) in cases {
        for (shading, filter) in [("phong", "point"), ("phong", "ewa"), ("gouraud", "sat")] {
            let mut s = square(128, shading, filter, light);
            let (flat, _) = render(&s, 2);
            s.models[0].layers.push(bump_layer(height.clone(), 1.0));
            let (bumped, stats) = render(&s, 2);
            assert_eq!(stats.bump_lookups, stats.pixels_shaded);
            assert_eq!(stats.pixels_shaded, 128 * 128);
            // The light's fixed point: 255 × round(I·256)/256, rounded.
            let fixed = |i: f64| ((255.0 * (i * 256.0).round() + 128.0) / 256.0).floor();
            let want = fixed(normal.dot(light.normalize()));
            let was = fixed(light.normalize().z);
            let mut worst = 0f64;
            for (b, f) in bumped.color().iter().zip(flat.color()) {
                assert!((f64::from(f[0]) - was).abs() <= 1.0, "flat {f:?} vs {was}");
                worst = worst.max((f64::from(b[0]) - want).abs());
                // The tilt read back from the light: n·l = cos(θ + tilt).
                let read = (f64::from(b[0]) / 255.0).acos() - theta;
                assert!(
                    (read - tilt).abs() < 0.5f64.to_radians(),
                    "{shading} {filter}: tilt {:.2}° read back, {:.2}° analytic",
                    read.to_degrees(),
                    tilt.to_degrees()
                );
            }
            assert!(
                worst <= 1.0,
                "{shading} {filter}: {worst} levels from {want:.2}"
            );
        }
    }
}

#[test]
fn a_flat_height_changes_nothing() {
    let base = "[output]\nsize = [160, 120]\n[camera]\neye = [3, -4, 2.5]\ntarget = [0, 0, 0]\n\
        [[model]]\nkind = \"superellipsoid\"\nm = 0.5\nn = 0.5\nsegments = [48, 24]\nspecular = 0.4\n\
        [[model.layer]]\ntexture = \"checker:64:8\"\n";
    for shading in ["gouraud", "phong"] {
        for filter in ["point", "bilinear", "sat", "ewa"] {
            let mut s = scene(base);
            s.render.shading = txtmp_core::scene::Shading::from_name(shading).unwrap();
            s.render.filter = txtmp_core::scene::Filter::parse(filter).unwrap();
            let (plain, _) = render(&s, 2);
            let flat = grey(32, 32, |_, _| 77);
            let mut uv = bump_layer(flat.clone(), 0.3);
            uv.wrap = txtmp_core::scene::Wrap::Repeat;
            let mut mapped = bump_layer(flat, 0.3);
            mapped.set_mapping(txtmp_core::scene::Mapping::NormalSphere);
            let mut bumped = s.clone();
            bumped.models[0].layers.extend([uv, mapped]);
            let (same, stats) = render(&bumped, 2);
            assert_eq!(stats.bump_lookups, 2 * stats.pixels_shaded);
            assert!(
                plain.color() == same.color(),
                "{shading} {filter}: a flat bump layer changed the frame"
            );
            // A height that varies does change it.
            bumped.models[0].layers[1].texture = grey(32, 32, |i, r| ((i * 7 + r * 3) % 256) as u8);
            let (other, _) = render(&bumped, 2);
            assert!(plain.color() != other.color(), "{shading} {filter}");
        }
    }
}

/// The intensity along row `y` of a square of a flat grey texture under
/// the thesis's bumps `height`, `width`: 512 pixels, 2 a texel, lit from
/// straight above.
fn periodic_row(height: u32, width: u32, column: bool) -> Vec<f64> {
    let n = 512u32;
    let mut s = square(n, "gouraud", "bilinear", DVec3::Z);
    s.models[0]
        .layers
        .push(Layer::new(grey(256, 256, |_, _| 128)));
    s.render.bumps.height = height;
    s.render.bumps.width = width;
    let (t, _) = render(&s, 2);
    let c = t.color();
    (0..n as usize)
        .map(|k| {
            let i = if column {
                k * n as usize + 301
            } else {
                301 * n as usize + k
            };
            f64::from(c[i][0])
        })
        .collect()
}

/// The frequency (cycles per sample) whose DFT magnitude is largest,
/// the mean left out.
fn peak_frequency(x: &[f64]) -> f64 {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let power = |k: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in x.iter().enumerate() {
            let a = std::f64::consts::TAU * (k * j) as f64 / n as f64;
            re += (v - mean) * a.cos();
            im -= (v - mean) * a.sin();
        }
        re * re + im * im
    };
    let k = (1..n / 2)
        .max_by(|&a, &b| power(a).total_cmp(&power(b)))
        .unwrap_or(1);
    k as f64 / n as f64
}

fn spread(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn thesis_bumps_have_the_period_bump_width_and_grow_with_bump_height() {
    for width in [4, 8, 16, 32] {
        for column in [false, true] {
            let row = periodic_row(4, width, column);
            // Two pixels a texel: the period in texels is half that in
            // pixels.
            let period = 1.0 / peak_frequency(&row) / 2.0;
            assert!(
                (period - f64::from(width)).abs() < 1e-9,
                "BUMP-WIDTH {width}: period {period} texels"
            );
        }
    }
    let spreads: Vec<f64> = [1, 2, 3, 5, 9, 16]
        .iter()
        .map(|&h| spread(&periodic_row(h, 16, false)))
        .collect();
    assert_eq!(spreads[0], 0.0, "BUMP-HEIGHT 1 maps no bumps");
    assert!(
        spreads.windows(2).all(|w| w[1] > w[0] + 1.0),
        "the amplitude grows with BUMP-HEIGHT: {spreads:?}"
    );
    assert_eq!(
        spread(&periodic_row(8, 1, false)),
        0.0,
        "BUMP-WIDTH 1 neither"
    );
}

/// Heights drawn at random per texel (seeded).
fn noise(side: u32) -> TextureSource {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let values: Vec<u8> = (0..side * side)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 56) as u8
        })
        .collect();
    grey(side, side, |i, r| values[(r * side + i) as usize])
}

#[test]
fn minified_bumps_keep_the_variance_of_a_supersampled_reference() {
    // A wide floor of random bumps, 64² texels repeated 24 times each
    // way, seen at a grazing angle: towards the horizon each pixel covers
    // more and more texels.
    let mut s = scene(
        "[output]\nsize = [160, 120]\n\
         [camera]\neye = [0, -20, 1.2]\ntarget = [0, 0, 0]\nfov_y_deg = 30\n\
         [light]\ndirection = [0.4, -0.6, 1]\nintensity = 0.9\nambient = 0.1\n\
         [render]\nshading = \"phong\"\n\
         [[model]]\nkind = \"mesh\"\n\
         vertices = [[-30, -20, 0], [30, -20, 0], [30, 40, 0], [-30, 40, 0]]\n\
         uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\n\
         triangles = [[0, 1, 2], [0, 2, 3]]\n",
    );
    let mut layer = Layer::new(noise(64));
    layer.bump = Some(0.012);
    layer.repeat = txtmp_core::glam::DVec2::splat(24.0);
    s.models[0].layers.push(layer);
    let renderer = Renderer::new(2);
    let prepared = renderer.prepare(&s).unwrap();
    let reference = txtmp_core::quality::dense(&renderer, &prepared, 32, 7).unwrap();
    let variance = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64
    };
    let frames: Vec<_> = ["point", "trilinear", "sat", "ewa"]
        .iter()
        .map(|&f| {
            s.render.filter = txtmp_core::scene::Filter::parse(f).unwrap();
            (f, render(&s, 2).0)
        })
        .collect();
    // Bands of ten rows from the horizon (row 50) down to where a pixel
    // still covers a few texels.
    let mut far = 0;
    for band in (50..110).step_by(10) {
        let pixels: Vec<usize> = (band * 160..(band + 10) * 160)
            .filter(|&k| reference.covered[k])
            .collect();
        assert!(pixels.len() > 1000, "rows {band}: {} pixels", pixels.len());
        let want = variance(
            &pixels
                .iter()
                .map(|&k| reference.rgb[k][0])
                .collect::<Vec<_>>(),
        );
        let var: Vec<(&str, f64)> = frames
            .iter()
            .map(|(f, t)| {
                let v: Vec<f64> = pixels.iter().map(|&k| f64::from(t.color()[k][0])).collect();
                (*f, variance(&v))
            })
            .collect();
        let point = var[0].1;
        // Point sampling shows every texel's tilt however many a pixel
        // covers: aliasing.
        assert!(
            point > 2.0 * want + 30.0,
            "rows {band}: point {point:.2}, reference {want:.2}"
        );
        for &(filter, v) in &var[1..] {
            assert!(
                (v - want).abs() <= 0.5 * (point - want),
                "rows {band}: {filter}'s variance {v:.2}, the reference's {want:.2}, point's {point:.2}"
            );
            if want < 1.0 {
                assert!(
                    (v - want).abs() < 1.0,
                    "rows {band}: {filter} {v:.2} vs {want:.2}"
                );
            }
        }
        far += usize::from(want < 1.0);
    }
    assert!(
        far >= 2,
        "the view reaches footprints where the bumps average out"
    );
}

#[test]
fn the_thesis_bumps_of_one_model_leave_an_untextured_neighbour_alone() {
    // Two squares side by side in the same rows, lit per pixel: the left
    // textured (so the thesis's bumps dome it), the right untextured (no
    // bumps). The right one's pixels must be those it has alone — a
    // batch of it must not take the factors of the left's batch before.
    let square = |x0: i32, textured: bool| {
        let layer = if textured {
            "[[model.layer]]\ntexture = \"checker:64:4\"\n"
        } else {
            ""
        };
        format!(
            "[[model]]\nkind = \"mesh\"\n\
             vertices = [[{x0}, -1, 0], [{x1}, -1, 0], [{x1}, 1, 0], [{x0}, 1, 0]]\n\
             uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]\n\
             triangles = [[0, 1, 2], [0, 2, 3]]\n{layer}",
            x1 = x0 + 1
        )
    };
    let head = "[output]\nsize = [128, 64]\n\
         [camera]\nprojection = \"axonometric\"\nheight = 2\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\n\
         [light]\nintensity = 1\nambient = 0\ndirection = [1, 1, 2]\n\
         [render]\nshading = \"phong\"\nfilter = \"bilinear\"\nbump_height = 9\nbump_width = 8\n";
    let both = scene(&format!("{head}{}{}", square(-1, true), square(0, false)));
    let alone = scene(&format!("{head}{}", square(0, false)));
    let (a, _) = render(&both, 1);
    let (b, _) = render(&alone, 1);
    let (ca, cb) = (a.color(), b.color());
    let mut right = 0;
    for (i, (p, q)) in ca.iter().zip(cb).enumerate() {
        if i % 128 >= 66 && i % 128 < 126 {
            assert_eq!(p, q, "pixel {i}");
            right += 1;
        }
    }
    // And the left square is domed (the bumps are on).
    let left: Vec<u8> = (0..64).map(|y| ca[y * 128 + 32][0]).collect();
    assert!(left.iter().max() > left.iter().min(), "{left:?}");
    assert!(right > 3000, "{right}");
}
