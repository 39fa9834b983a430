//! Filtering in linear light and U*V*W* (thesis §5.3): unrounded means
//! against the rounded filters, constants, and box averages of the decoded
//! texels written out.

use txtmp_core::color_space::{rgb_of_uvw_star, srgb_decode, srgb_encode, uvw_star};
use txtmp_core::sample::{
    Bilinear, Ewa, Footprint, Jitter, Point, Repeated, Sampler, Sat, SatAdaptive, Super, Tables,
    Trilinear,
};
use txtmp_core::sample::{Order, Samples};
use txtmp_core::scene::{Filter, FilterSpace, Wrap};
use txtmp_core::texture::Texture;

use crate::filters::{WRAPS, brute_mean_by, footprints, random_texture};
use crate::support::Rng;

const SPACES: [FilterSpace; 2] = [FilterSpace::Linear, FilterSpace::Uvw];

/// Runs `check` with every filter, its scene name and the filter kind its
/// tables are built for.
fn each_filter(
    check: &mut impl FnMut(
        &str,
        Filter,
        &dyn Fn(&Tables, Wrap, &Footprint) -> ([u8; 3], Option<[f32; 3]>),
    ),
) {
    fn both<S: Sampler>(
        s: &S,
    ) -> impl Fn(&Tables, Wrap, &Footprint) -> ([u8; 3], Option<[f32; 3]>) + '_ {
        move |t, w, fp| (t.sample(s, w, fp), t.mean(s, w, fp))
    }
    check("point", Filter::Point, &both(&Point));
    check("bilinear", Filter::Bilinear, &both(&Bilinear));
    check("trilinear", Filter::Trilinear, &both(&Trilinear));
    check("sat", Filter::SAT, &both(&Sat));
    check("sat-adaptive", Filter::SatAdaptive, &both(&SatAdaptive));
    check("ewa", Filter::Ewa, &both(&Ewa));
    for n in 2..=4 {
        check(
            &format!("ri{n}"),
            Filter::RepeatedIntegration(Order::new(n).unwrap()),
            &both(&Repeated::new(Order::new(n).unwrap())),
        );
    }
    check(
        "super:3",
        Filter::Super(Samples::new(3).unwrap()),
        &both(&Super::new(Samples::new(3).unwrap())),
    );
    check(
        "jitter:4",
        Filter::Jitter(Samples::new(4).unwrap()),
        &both(&Jitter::new(Samples::new(4).unwrap())),
    );
}

/// What rounding on the way may add to `mean`'s distance from `sample`.
fn rounding_steps(name: &str) -> f32 {
    match name {
        // Two levels rounded, then the blend; sub-samples rounded, then
        // their mean.
        "trilinear" | "super:3" | "jitter:4" => 1.0,
        _ => 0.5,
    }
}

#[test]
fn the_unrounded_mean_is_what_the_filter_rounds() {
    let mut rng = Rng::new(41);
    let fps = footprints(&mut rng);
    let texture = random_texture(&mut rng, 33, 20);
    each_filter(&mut |name, filter, f| {
        let tables = Tables::for_layers(texture.clone(), filter, FilterSpace::Rgb, &WRAPS);
        for wrap in WRAPS {
            for fp in &fps {
                let (c, m) = f(&tables, wrap, fp);
                let m = m.expect("tables in RGB have a mean");
                for k in 0..3 {
                    let d = (m[k] - f32::from(c[k])).abs();
                    assert!(
                        m[k].is_finite() && d <= rounding_steps(name) + 1e-3,
                        "{name} {wrap:?} {fp:?}: mean {m:?}, sample {c:?}"
                    );
                }
            }
        }
    });
}

#[test]
fn every_filter_keeps_constants_exactly_in_every_space() {
    let mut rng = Rng::new(43);
    let fps = footprints(&mut rng);
    let colours = [
        [0, 0, 0],
        [255, 255, 255],
        [1, 2, 3],
        [0, 0, 7],
        [200, 10, 90],
        [37, 200, 255],
    ];
    each_filter(&mut |name, filter, f| {
        for c in colours {
            let texture = Texture::from_top_rows(13, 7, &[c; 13 * 7]).unwrap();
            for space in SPACES {
                let tables = Tables::for_layers(texture.clone(), filter, space, &WRAPS);
                for wrap in WRAPS {
                    for fp in &fps {
                        assert_eq!(f(&tables, wrap, fp).0, c, "{name} {space} {wrap:?} {fp:?}");
                    }
                }
            }
        }
    });
}

/// The 8-bit code of a linear value.
fn code(l: f64) -> f64 {
    255.0 * srgb_encode(l.clamp(0.0, 1.0))
}

#[test]
fn sat_in_linear_light_is_the_box_mean_of_the_decoded_texels() {
    let mut rng = Rng::new(47);
    let texture = random_texture(&mut rng, 29, 19);
    let tables = Tables::for_layers(texture.clone(), Filter::SAT, FilterSpace::Linear, &WRAPS);
    let decoded = |c: [u8; 3]| c.map(|v| srgb_decode(f64::from(v) / 255.0));
    for wrap in WRAPS {
        for _ in 0..2000 {
            let (s, t) = (rng.range(-40.0, 70.0), rng.range(-30.0, 50.0));
            let (hx, hy) = (rng.range(0.6, 30.0), rng.range(0.6, 20.0));
            let fp = Footprint {
                s: s as f32,
                t: t as f32,
                d_dx: [2.0 * hx as f32, 0.0],
                d_dy: [0.0, 2.0 * hy as f32],
            };
            let bx = [fp.s, fp.t].map(f64::from);
            let want = brute_mean_by(
                &texture,
                wrap,
                [bx[0] - hx, bx[0] + hx, bx[1] - hy, bx[1] + hy],
                decoded,
            );
            let got = tables.sample(&Sat, wrap, &fp);
            for k in 0..3 {
                // Half a code of rounding, and the box edges in f32.
                let err = (f64::from(got[k]) - code(want[k])).abs();
                assert!(
                    err <= 0.6,
                    "{wrap:?} {fp:?}: {got:?} vs {:?}",
                    want.map(code)
                );
            }
        }
    }
}

#[test]
fn a_fine_black_and_white_checker_averages_to_half_the_light() {
    // 64×64 texels of 1-texel checks; a footprint of whole periods.
    let texture = Texture::checker(64, 64);
    let fp = Footprint {
        s: 32.0,
        t: 32.0,
        d_dx: [16.0, 0.0],
        d_dy: [0.0, 16.0],
    };
    let want = |space| match space {
        FilterSpace::Rgb => [128; 3],
        // Half of white's light, encoded: 187.5 → 188.
        FilterSpace::Linear => [code(0.5).round() as u8; 3],
        // Half of white's U*V*W* (black's is 0): half its lightness W*,
        // a darker grey than half its light.
        FilterSpace::Uvw => {
            let half = uvw_star([1.0; 3]).map(|v| 0.5 * v);
            rgb_of_uvw_star(half).map(|l| code(l).round() as u8)
        }
        other => panic!("no reference for {other:?}"),
    };
    for space in [FilterSpace::Rgb, FilterSpace::Linear, FilterSpace::Uvw] {
        for (name, filter) in [("sat", Filter::SAT), ("sat-adaptive", Filter::SatAdaptive)] {
            let tables = Tables::for_layers(texture.clone(), filter, space, &[Wrap::Repeat]);
            let got = if name == "sat" {
                tables.sample(&Sat, Wrap::Repeat, &fp)
            } else {
                tables.sample(&SatAdaptive, Wrap::Repeat, &fp)
            };
            assert_eq!(got, want(space), "{name} {space}");
        }
    }
}

#[test]
fn sat_in_uvw_averages_u_v_w_star() {
    // Two texels, a box over both: the mean of their U*V*W*, back to RGB.
    let mut rng = Rng::new(53);
    for _ in 0..300 {
        let a = [0; 3].map(|_: u8| (rng.next_f64() * 256.0) as u8);
        let b = [0; 3].map(|_: u8| (rng.next_f64() * 256.0) as u8);
        let texture = Texture::from_top_rows(2, 1, &[a, b]).unwrap();
        let tables = Tables::for_layers(texture, Filter::SAT, FilterSpace::Uvw, &[Wrap::Clamp]);
        let fp = Footprint {
            s: 1.0,
            t: 0.5,
            d_dx: [2.0, 0.0],
            d_dy: [0.0, 1.0],
        };
        let star = |c: [u8; 3]| uvw_star(c.map(|v| srgb_decode(f64::from(v) / 255.0)));
        let (pa, pb) = (star(a), star(b));
        let mid = [0, 1, 2].map(|k| 0.5 * (pa[k] + pb[k]));
        let want = rgb_of_uvw_star(mid).map(code);
        let got = tables.sample(&Sat, Wrap::Clamp, &fp);
        for k in 0..3 {
            let lo = a[k].min(b[k]);
            let hi = a[k].max(b[k]);
            // Clamped to the texture's range, else within rounding of the
            // average written out.
            let w = want[k].clamp(f64::from(lo), f64::from(hi));
            assert!(
                (f64::from(got[k]) - w).abs() <= 0.6,
                "{a:?} {b:?}: {got:?} vs {want:?}"
            );
        }
    }
}
