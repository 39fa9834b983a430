//! Solid textures against brute force: Perlin noise is deterministic per
//! seed, zero on the lattice and continuous across its cells; the mean of
//! |noise| is the constant the clamp fades to; the 3-D checker's box
//! filter is the average of the point checker over the box; and every
//! solid texture's frequency-clamped value, averaged over a region, is
//! the average of its unclamped values there.

use txtmp_core::glam::DVec3;
use txtmp_core::mapping::solid::{
    MEAN_ABS_NOISE, Noise, Solid, SolidKind, SolidTexture, checker, clamp_weight,
};

use crate::support::Rng;

#[test]
fn noise_is_deterministic_per_seed_and_zero_on_the_lattice() {
    let mut rng = Rng::new(3);
    let (a, b, other) = (Noise::new(7), Noise::new(7), Noise::new(8));
    let mut differs = 0;
    for _ in 0..1000 {
        let p = DVec3::new(
            rng.range(-300.0, 300.0),
            rng.range(-300.0, 300.0),
            rng.range(-300.0, 300.0),
        );
        assert_eq!(a.at(p).to_bits(), b.at(p).to_bits());
        differs += usize::from((a.at(p) - other.at(p)).abs() > 1e-6);
        assert!(a.at(p).abs() <= 1.1, "{p}: {}", a.at(p));
        assert_eq!(a.at(p.floor()), 0.0);
    }
    assert!(differs > 950, "another seed, another noise: {differs}");
}

#[test]
fn noise_is_continuous_across_lattice_cells() {
    // Lipschitz across cell faces: a step of ε changes it by at most a
    // few ε (its gradient is bounded), on either side of x = k.
    let n = Noise::new(11);
    let mut rng = Rng::new(5);
    let eps = 1e-7;
    for _ in 0..2000 {
        let k = (rng.range(-50.0, 50.0)).floor();
        let (y, z) = (rng.range(-9.0, 9.0), rng.range(-9.0, 9.0));
        for axis in 0..3 {
            let mut lo = DVec3::new(y, z, y + z);
            lo[axis] = k - eps / 2.0;
            let mut hi = lo;
            hi[axis] = k + eps / 2.0;
            let jump = (n.at(hi) - n.at(lo)).abs();
            assert!(jump < 10.0 * eps, "jump {jump} at {lo}");
        }
    }
}

#[test]
fn turbulence_mean_is_the_constant_it_fades_to() {
    let n = Noise::new(0);
    let mut rng = Rng::new(9);
    let count = 400_000;
    let sum: f64 = (0..count)
        .map(|_| {
            n.at(DVec3::new(
                rng.range(0.0, 256.0),
                rng.range(0.0, 256.0),
                rng.range(0.0, 256.0),
            ))
            .abs()
        })
        .sum();
    let mean = sum / f64::from(count);
    assert!(
        (mean - MEAN_ABS_NOISE).abs() < 0.003,
        "mean |noise| = {mean:.4}"
    );
}

#[test]
fn the_checker_box_filter_is_the_average_over_the_box() {
    let mut rng = Rng::new(2);
    for _ in 0..40 {
        let p = DVec3::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        );
        let (c, w) = (rng.range(1.0, 6.0), rng.range(0.05, 1.5));
        // Midpoint rule over a 48³ grid in the box.
        let k = 48;
        let mut sum = 0.0;
        for i in 0..k {
            for j in 0..k {
                for l in 0..k {
                    let o = DVec3::new(f64::from(i), f64::from(j), f64::from(l));
                    let q = p + ((o + 0.5) / f64::from(k) - 0.5) * w;
                    sum += checker(q, c, 0.0);
                }
            }
        }
        let brute = sum / f64::from(k * k * k);
        let got = checker(p, c, w);
        // The midpoint rule's error: a cell boundary per grid step.
        assert!(
            (got - brute).abs() < 0.03,
            "{p} c {c} w {w}: {got} vs {brute}"
        );
    }
}

#[test]
fn the_clamp_weight_passes_resolved_and_removes_unresolved_frequencies() {
    assert_eq!(clamp_weight(1.0, 0.1), 1.0);
    assert_eq!(clamp_weight(1.0, 0.25), 1.0);
    assert_eq!(clamp_weight(1.0, 0.5), 0.0);
    assert!((clamp_weight(2.0, 0.1875) - 0.5).abs() < 1e-12);
}

/// The mean byte value of `t` over `count` points of the cube of side
/// `side` about `centre`, each taken over a footprint `w`.
fn mean(t: &SolidTexture, centre: DVec3, side: f64, w: f64, count: u32, seed: u64) -> [f64; 3] {
    let mut rng = Rng::new(seed);
    let mut sum = [0.0; 3];
    let mut octaves = 0;
    for _ in 0..count {
        let o = DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) - 0.5;
        let c = t.color(centre + o * side, w, &mut octaves);
        for k in 0..3 {
            sum[k] += f64::from(c[k]);
        }
    }
    sum.map(|s| s / f64::from(count))
}

#[test]
fn a_clamped_solid_texture_keeps_the_mean_of_the_unclamped_one() {
    // Over a region of many periods, the average of the clamped texture
    // (each point over a footprint w) is the average of the point values:
    // fading a component to its mean does not move the mean. Stated
    // tolerance: 3 of 255 (the mean of a clamped value of the colour map
    // is not exactly the colour of the mean where v clips at 0 or 1).
    for (kind, f) in [
        (SolidKind::Noise, 8.0),
        (SolidKind::Marble, 6.0),
        (SolidKind::Wood, 10.0),
        (SolidKind::Checker, 8.0),
    ] {
        let t = SolidTexture::new(Solid {
            kind,
            frequency: f,
            seed: 4,
        });
        let centre = DVec3::new(0.2, -0.3, 0.1);
        let truth = mean(&t, centre, 4.0, 0.0, 200_000, 1);
        let mut octaves = 0;
        for w in [0.01, 0.05, 0.2, 1.0] {
            let clamped = mean(&t, centre, 4.0, w, 40_000, 2);
            for k in 0..3 {
                assert!(
                    (clamped[k] - truth[k]).abs() < 3.0,
                    "{kind:?} at w {w}: {clamped:?} vs {truth:?}"
                );
            }
            // Finer octaves are skipped, not evaluated, once faded.
            let before = octaves;
            let _ = t.color(centre, w, &mut octaves);
            if w >= 1.0 {
                assert!(
                    octaves - before <= 1,
                    "{kind:?}: {} octaves at w {w}",
                    octaves - before
                );
            }
        }
    }
}

#[test]
fn solid_names_parse_and_print_back() {
    for text in ["noise:4:7", "marble:2.5:0", "wood:16:3", "checker3d:5"] {
        let s = Solid::parse(text).unwrap().unwrap();
        assert_eq!(s.to_string(), text);
    }
    assert_eq!(Solid::parse("noise:4").unwrap().unwrap().seed, 0);
    for bad in [
        "noise:0",
        "marble:x",
        "wood:2:y",
        "checker3d:4:1",
        "noise:1e7",
        "noise:4:1:2",
    ] {
        let e = Solid::parse(bad).unwrap().unwrap_err();
        assert!(e.contains(bad), "{e}");
    }
    assert!(Solid::parse("brick.png").is_none());
}
