//! Texture filters against independent truths: brute-force box sums and
//! area integrals, constant textures, independent pyramid levels.

use txtmp_core::sample::{
    Auto, Bilinear, Ewa, Footprint, Jitter, Point, Repeated, Sat, SumTable, Super, Tables,
    Trilinear,
};
use txtmp_core::sample::{Level, Order, Samples};
use txtmp_core::scene::{Filter, FilterSpace, Wrap};
use txtmp_core::texture::Texture;

use crate::support::Rng;

pub(crate) const WRAPS: [Wrap; 3] = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror];

pub(crate) fn random_texture(rng: &mut Rng, w: u32, h: u32) -> Texture {
    let texels: Vec<[u8; 3]> = (0..w * h)
        .map(|_| [0; 3].map(|_: u8| (rng.next_f64() * 256.0) as u8))
        .collect();
    Texture::from_top_rows(w, h, &texels).unwrap()
}

/// Sum of texels [x0, x1) × [y0, y1) by direct addition.
fn brute_box(t: &Texture, x0: u32, y0: u32, x1: u32, y1: u32) -> [u64; 3] {
    let mut s = [0u64; 3];
    for k in y0..y1 {
        for i in x0..x1 {
            let c = t.texel(i, k);
            for ch in 0..3 {
                s[ch] += u64::from(c[ch]);
            }
        }
    }
    s
}

#[test]
fn box_sums_are_exact_for_every_box_of_small_textures() {
    let mut rng = Rng::new(17);
    for (w, h) in [(1, 1), (1, 7), (9, 1), (23, 17), (70, 66)] {
        let t = random_texture(&mut rng, w, h);
        let table = SumTable::new(&t);
        // Independent prefix sums in u64, row by row.
        let stride = w as usize + 1;
        let mut p = vec![[0u64; 3]; stride * (h as usize + 1)];
        for k in 0..h as usize {
            for i in 0..w as usize {
                let c = t.texel(i as u32, k as u32);
                for ch in 0..3 {
                    p[(k + 1) * stride + i + 1][ch] =
                        u64::from(c[ch]) + p[k * stride + i + 1][ch] + p[(k + 1) * stride + i][ch]
                            - p[k * stride + i][ch];
                }
            }
        }
        for y0 in 0..=h {
            for y1 in y0..=h {
                for x0 in 0..=w {
                    for x1 in x0..=w {
                        let at = |i: u32, k: u32| p[k as usize * stride + i as usize];
                        let want = [0, 1, 2]
                            .map(|c| at(x1, y1)[c] + at(x0, y0)[c] - at(x0, y1)[c] - at(x1, y0)[c]);
                        assert_eq!(
                            table.box_sum(x0, y0, x1, y1),
                            want,
                            "{w}×{h} box ({x0},{y0})-({x1},{y1})"
                        );
                    }
                }
            }
        }
        assert_eq!(table.box_sum(0, 0, w, h), brute_box(&t, 0, 0, w, h));
    }
}

/// Boxes at the far corner of every power-of-two size and a few others.
fn far_corner_boxes(n: u32) -> Vec<(u32, u32)> {
    let mut sizes: Vec<u32> = (0..=13).map(|b| 1 << b).filter(|&s| s <= n).collect();
    sizes.extend([3, 1000, n - 1, n]);
    let mut out = Vec::new();
    for &a in &sizes {
        for &b in &sizes {
            out.push((a, b));
        }
    }
    out
}

#[test]
fn box_sums_are_exact_up_to_8192_squared() {
    let n = 8192;
    // All 255: the sum of any box is 255 × its area, far past 2³².
    let white = Texture::from_top_rows(n, n, &vec![[255; 3]; (n * n) as usize]).unwrap();
    let tables = Tables::for_filter(white, Filter::SAT);
    let table = tables.sat().unwrap();
    for (a, b) in far_corner_boxes(n) {
        let want = 255 * u64::from(a) * u64::from(b);
        assert_eq!(table.box_sum(n - a, n - b, n, n), [want; 3], "{a}×{b}");
    }
    // Boxes at the far corner that end past the padding (repeat): the
    // batch reads them a period back, at offsets past 2³¹ bytes.
    let fps: Vec<Footprint> = (0..16)
        .map(|j| {
            let side = 500.0 + 13.0 * j as f32;
            Footprint {
                s: 8100.0 + 6.0 * j as f32,
                t: 8190.0 - 5.0 * j as f32,
                d_dx: [side, 0.0],
                d_dy: [0.0, side],
            }
        })
        .collect();
    let mut out = vec![[0u8; 3]; fps.len()];
    tables.sample_batch(&Sat, Wrap::Repeat, &fps, &mut out);
    for (fp, c) in fps.iter().zip(&out) {
        assert_eq!(*c, [255; 3], "batch {fp:?}");
        assert_eq!(tables.sample(&Sat, Wrap::Repeat, fp), [255; 3], "{fp:?}");
    }
    drop(tables);
    let mut rng = Rng::new(5);
    let t = random_texture(&mut rng, n, n);
    let table = SumTable::new(&t);
    for (a, b) in far_corner_boxes(n)
        .into_iter()
        .filter(|&(a, b)| a.max(b) <= 4096 || a == b)
    {
        assert_eq!(
            table.box_sum(n - a, n - b, n, n),
            brute_box(&t, n - a, n - b, n, n),
            "{a}×{b}"
        );
    }
    // Off the corner too.
    assert_eq!(
        table.box_sum(1, 2, n - 3, n - 4),
        brute_box(&t, 1, 2, n - 3, n - 4)
    );
}

/// The texel at integer cell (i, k) of the wrapped, infinite texture.
fn wrapped(t: &Texture, wrap: Wrap, i: i64, k: i64) -> [u8; 3] {
    let map = |x: i64, n: u32| crate::support::wrapped(x, n, wrap);
    t.texel(map(i, t.width()), map(k, t.height()))
}

/// The mean over a real rectangle by summing every cell's overlap.
fn brute_mean(t: &Texture, wrap: Wrap, x0: f64, x1: f64, y0: f64, y1: f64) -> [f64; 3] {
    brute_mean_by(t, wrap, [x0, x1, y0, y1], |c| c.map(f64::from))
}

/// The mean of `value` of the texels over the rectangle
/// [x0, x1] × [y0, y1], by summing every cell's overlap.
pub(crate) fn brute_mean_by(
    t: &Texture,
    wrap: Wrap,
    [x0, x1, y0, y1]: [f64; 4],
    value: impl Fn([u8; 3]) -> [f64; 3],
) -> [f64; 3] {
    let mut s = [0.0; 3];
    for k in y0.floor() as i64..y1.ceil() as i64 {
        let oy = (y1.min(k as f64 + 1.0) - y0.max(k as f64)).max(0.0);
        for i in x0.floor() as i64..x1.ceil() as i64 {
            let ox = (x1.min(i as f64 + 1.0) - x0.max(i as f64)).max(0.0);
            let c = value(wrapped(t, wrap, i, k));
            for ch in 0..3 {
                s[ch] += ox * oy * c[ch];
            }
        }
    }
    let area = (x1 - x0) * (y1 - y0);
    s.map(|v| v / area)
}

#[test]
fn sat_means_are_area_integrals_across_seams_in_every_wrap_mode() {
    let mut rng = Rng::new(23);
    let t = random_texture(&mut rng, 23, 17);
    let table = SumTable::new(&t);
    for wrap in WRAPS {
        for _ in 0..3000 {
            let (cx, cy) = (rng.range(-60.0, 80.0), rng.range(-50.0, 70.0));
            let (hx, hy) = (rng.range(0.05, 40.0), rng.range(0.05, 30.0));
            let (x0, x1, y0, y1) = (cx - hx, cx + hx, cy - hy, cy + hy);
            let got = table.mean(&t, wrap, x0, x1, y0, y1);
            let want = brute_mean(&t, wrap, x0, x1, y0, y1);
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-7,
                    "{wrap:?} [{x0}, {x1}]×[{y0}, {y1}]: {got:?} vs {want:?}"
                );
            }
        }
    }
}

fn tables(t: Texture) -> [Tables; 5] {
    let ri = |n| {
        Tables::for_layers(
            t.clone(),
            Filter::RepeatedIntegration(Order::new(n).unwrap()),
            FilterSpace::Rgb,
            &WRAPS,
        )
    };
    [
        Tables::for_filter(t.clone(), Filter::Trilinear),
        Tables::for_filter(t.clone(), Filter::SAT),
        ri(2),
        ri(3),
        ri(4),
    ]
}

pub(crate) fn footprints(rng: &mut Rng) -> Vec<Footprint> {
    let mut out: Vec<Footprint> = (0..400)
        .map(|_| {
            let size = 2f64.powf(rng.range(-3.0, 10.0)) as f32;
            let angle = rng.range(0.0, 6.3) as f32;
            let aniso = rng.range(1.0, 16.0) as f32;
            Footprint {
                s: rng.range(-100.0, 100.0) as f32,
                t: rng.range(-100.0, 100.0) as f32,
                d_dx: [size * angle.cos(), size * angle.sin()],
                d_dy: [-size * angle.sin() / aniso, size * angle.cos() / aniso],
            }
        })
        .collect();
    // Degenerate ones: zero, a line, huge, non-finite.
    for d in [
        [0.0, 0.0],
        [5.0, 0.0],
        [1e30, 1e30],
        [f32::NAN, 1.0],
        [f32::INFINITY, f32::NEG_INFINITY],
    ] {
        for (s, t) in [(3.5, 2.5), (1e9, -1e9), (f32::NAN, 0.0)] {
            out.push(Footprint {
                s,
                t,
                d_dx: d,
                d_dy: [0.0, 0.0],
            });
            out.push(Footprint {
                s,
                t,
                d_dx: d,
                d_dy: d,
            });
        }
    }
    out
}

/// A filter as a function, to loop over filters of different types.
type FilterFn<'a> = &'a dyn Fn(&Tables, Wrap, &Footprint) -> [u8; 3];

fn each_filter(f: &mut dyn FnMut(&str, FilterFn<'_>)) {
    f("point", &|t, w, fp| t.sample(&Point, w, fp));
    f("bilinear", &|t, w, fp| t.sample(&Bilinear, w, fp));
    f("trilinear", &|t, w, fp| t.sample(&Trilinear, w, fp));
    f("sat", &|t, w, fp| t.sample(&Sat, w, fp));
    f("sat-adaptive", &|t, w, fp| {
        t.sample(&txtmp_core::sample::SatAdaptive, w, fp)
    });
    f("ewa", &|t, w, fp| t.sample(&Ewa, w, fp));
    f("ri2-4", &|t, w, fp| {
        t.sample(&Repeated::new(Order::new(2).unwrap()), w, fp)
    });
    f("super:3", &|t, w, fp| {
        t.sample(&Super::new(Samples::new(3).unwrap()), w, fp)
    });
    f("jitter:4", &|t, w, fp| {
        t.sample(&Jitter::new(Samples::new(4).unwrap()), w, fp)
    });
    for level in [1, 3, 4] {
        f(&format!("auto level {level}"), &|t, w, fp| {
            t.sample(&Auto::new(Level::new(level).unwrap()), w, fp)
        });
    }
}

#[test]
fn every_filter_keeps_a_constant_texture_and_stays_in_range() {
    let mut rng = Rng::new(31);
    let fps = footprints(&mut rng);
    let constant = Texture::from_top_rows(17, 9, &vec![[37, 200, 255]; 17 * 9]).unwrap();
    let random = random_texture(&mut rng, 33, 20);
    let (lo, hi) = (0..20).flat_map(|k| (0..33).map(move |i| (i, k))).fold(
        ([255u8; 3], [0u8; 3]),
        |(lo, hi), (i, k)| {
            let c = random.texel(i, k);
            (
                [0, 1, 2].map(|ch| lo[ch].min(c[ch])),
                [0, 1, 2].map(|ch| hi[ch].max(c[ch])),
            )
        },
    );
    for tabs in [tables(constant), tables(random)] {
        each_filter(&mut |name, filter| {
            for t in &tabs {
                for wrap in WRAPS {
                    for fp in &fps {
                        let c = filter(t, wrap, fp);
                        if t.texture().width() == 17 {
                            assert_eq!(c, [37, 200, 255], "{name} {wrap:?} {fp:?}");
                        } else {
                            for ch in 0..3 {
                                assert!(c[ch] >= lo[ch] && c[ch] <= hi[ch], "{name} {fp:?}: {c:?}");
                            }
                        }
                    }
                }
            }
        });
    }
}

#[test]
fn magnified_pixels_reconstruct_bilinearly() {
    let mut rng = Rng::new(37);
    let tabs = tables(random_texture(&mut rng, 40, 30));
    for _ in 0..500 {
        let d = rng.range(0.0, 0.7) as f32;
        let fp = Footprint {
            s: rng.range(-50.0, 90.0) as f32,
            t: rng.range(-50.0, 90.0) as f32,
            d_dx: [d, 0.0],
            d_dy: [0.0, d],
        };
        for t in &tabs {
            for wrap in WRAPS {
                let b = t.sample(&Bilinear, wrap, &fp);
                assert_eq!(t.sample(&Trilinear, wrap, &fp), b);
                assert_eq!(t.sample(&Sat, wrap, &fp), b);
                assert_eq!(t.sample(&txtmp_core::sample::SatAdaptive, wrap, &fp), b);
                assert_eq!(t.sample(&Ewa, wrap, &fp), b);
                assert_eq!(
                    t.sample(&Repeated::new(Order::new(2).unwrap()), wrap, &fp),
                    b
                );
                assert_eq!(
                    t.sample(&Super::new(Samples::new(4).unwrap()), wrap, &fp),
                    b
                );
                assert_eq!(
                    t.sample(&Jitter::new(Samples::new(4).unwrap()), wrap, &fp),
                    b
                );
            }
        }
    }
}

/// Boxes that end past the table's padding (read a period back, with the
/// sums at the texture's far column and row added) and boxes wider than
/// the texture keep a white texture white, one by one and in batches.
#[test]
fn sat_keeps_white_white_past_the_tables_padding() {
    let white = Texture::from_top_rows(200, 150, &vec![[255; 3]; 200 * 150]).unwrap();
    let tabs = Tables::for_filter(white, Filter::SAT);
    let mut fps = vec![];
    for side in (60..460).step_by(9) {
        for aspect in [0.9, 1.0, 1.1] {
            for (s, t) in [(100.0, 75.0), (60.3, 50.7), (150.5, 110.2)] {
                let side = side as f32;
                fps.push(Footprint {
                    s,
                    t,
                    d_dx: [side, 0.0],
                    d_dy: [0.0, side * aspect],
                });
            }
        }
    }
    for wrap in WRAPS {
        let mut out = vec![[0u8; 3]; fps.len()];
        tabs.sample_batch(&Sat, wrap, &fps, &mut out);
        for (fp, c) in fps.iter().zip(&out) {
            assert_eq!(*c, [255; 3], "batch {wrap:?} {fp:?}");
            assert_eq!(tabs.sample(&Sat, wrap, fp), [255; 3], "{wrap:?} {fp:?}");
        }
    }
}

#[test]
fn the_sat_filter_is_the_rounded_mean_of_the_footprints_box() {
    let mut rng = Rng::new(41);
    let tex = random_texture(&mut rng, 31, 29);
    let t = Tables::for_filter(tex.clone(), Filter::SAT);
    for wrap in WRAPS {
        for _ in 0..2000 {
            let (a, b) = (rng.range(1.5, 60.0) as f32, rng.range(0.0, 20.0) as f32);
            let fp = Footprint {
                s: rng.range(-40.0, 70.0) as f32,
                t: rng.range(-40.0, 70.0) as f32,
                d_dx: [a, b * 0.3],
                d_dy: [-b, a * 0.2],
            };
            let (hx, hy) = (
                0.5 * (a.abs() + b.abs()),
                0.5 * (b.abs() * 0.3 + a.abs() * 0.2),
            );
            let (hx, hy) = (f64::from(hx.max(0.5)), f64::from(hy.max(0.5)));
            let (s, tt) = (f64::from(fp.s), f64::from(fp.t));
            let want = brute_mean(&tex, wrap, s - hx, s + hx, tt - hy, tt + hy);
            let got = t.sample(&Sat, wrap, &fp);
            for c in 0..3 {
                assert!(
                    (f64::from(got[c]) - want[c]).abs() <= 0.5 + 1e-6,
                    "{wrap:?} {fp:?}: {got:?} vs {want:?}"
                );
            }
        }
    }
}

/// Boxes inside the texture take the one-pass f32 path: it must agree
/// with the brute-force mean to within rounding plus 10⁻³ of a level.
#[test]
fn the_sat_filter_inside_the_texture_is_the_rounded_mean_too() {
    let mut rng = Rng::new(47);
    let tex = random_texture(&mut rng, 300, 220);
    let t = Tables::for_filter(tex.clone(), Filter::SAT);
    for _ in 0..3000 {
        let (a, b) = (rng.range(1.01, 90.0) as f32, rng.range(0.0, 40.0) as f32);
        let fp = Footprint {
            s: rng.range(60.0, 240.0) as f32,
            t: rng.range(50.0, 170.0) as f32,
            d_dx: [a, b],
            d_dy: [-b * 0.1, a * 0.5],
        };
        let [hx, hy] = fp.half_box().map(|h| f64::from(h.max(0.5)));
        let (s, tt) = (f64::from(fp.s), f64::from(fp.t));
        let want = brute_mean(&tex, Wrap::Repeat, s - hx, s + hx, tt - hy, tt + hy);
        let got = t.sample(&Sat, Wrap::Repeat, &fp);
        for c in 0..3 {
            assert!(
                (f64::from(got[c]) - want[c]).abs() <= 0.5 + 1e-3,
                "{fp:?}: {got:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn trilinear_at_whole_levels_is_bilinear_on_an_independent_pyramid() {
    let mut rng = Rng::new(43);
    let base = random_texture(&mut rng, 64, 32);
    let t = Tables::for_filter(base.clone(), Filter::Trilinear);
    let mips = t.mips().unwrap();
    assert_eq!(mips.len(), 7, "64×32 down to 1×1");
    // Level 2 by hand: the rounded mean of 4×4 blocks is not it (rounding
    // twice), but the mean of 2×2 means is, ties up at odd i + k (k
    // counted from the bottom row).
    let mut level = base.clone();
    for _ in 0..2 {
        let (w, h) = (level.width() / 2, level.height() / 2);
        let mut rows = Vec::new();
        for j in 0..h {
            let k = h - 1 - j;
            for i in 0..w {
                let c = [0, 1, 2].map(|ch| {
                    let s: u32 = [(0, 0), (1, 0), (0, 1), (1, 1)]
                        .iter()
                        .map(|&(a, b)| u32::from(level.texel(2 * i + a, 2 * k + b)[ch]))
                        .sum();
                    let (q, r) = (s / 4, s % 4);
                    (q + u32::from(r > 2 || (r == 2 && (i + k) % 2 == 1))) as u8
                });
                rows.push(c);
            }
        }
        level = Texture::from_top_rows(w, h, &rows).unwrap();
    }
    assert_eq!(mips.level(&base, 2), &level);
    let bilinear_on_level = Tables::for_filter(level, Filter::Bilinear);
    for _ in 0..500 {
        let (s, tt) = (rng.range(-30.0, 90.0) as f32, rng.range(-30.0, 60.0) as f32);
        let fp = Footprint {
            s,
            t: tt,
            d_dx: [4.0, 0.0],
            d_dy: [0.0, 4.0],
        };
        let on_level = Footprint {
            s: s / 4.0,
            t: tt / 4.0,
            ..fp
        };
        // A thin footprint 4√2 texels long: the derivatives' root mean
        // square is 4 as well, so level 2 alone (the longer length alone
        // would blend levels 2 and 3 half and half).
        let thin = Footprint {
            d_dx: [4.0, 4.0],
            d_dy: [0.0, 0.0],
            ..fp
        };
        for wrap in WRAPS {
            let want = bilinear_on_level.sample(&Bilinear, wrap, &on_level);
            assert_eq!(t.sample(&Trilinear, wrap, &fp), want);
            assert_eq!(t.sample(&Trilinear, wrap, &thin), want, "{thin:?}");
        }
    }
}

/// Level `from` one level down by interval overlaps computed here: new
/// texel i of a side of `n` (⌊m/2⌋, at least 1) from m covers
/// [i·m/n, (i + 1)·m/n) of the side below, and takes each texel below by
/// its overlap with that interval — in units of 1/n, so exactly: the
/// overlap of [i·m, (i + 1)·m) with [j·n, (j + 1)·n), over m. The mean is
/// rounded to nearest, ties up at odd i + k (k from the bottom row).
fn box_down(from: &Texture) -> Texture {
    let (m, l) = (from.width(), from.height());
    let (w, h) = ((m / 2).max(1), (l / 2).max(1));
    let weights = |i: u32, n: u32, m: u32| -> Vec<(u32, u64)> {
        let (a, b) = (u64::from(i) * u64::from(m), u64::from(i + 1) * u64::from(m));
        (0..m)
            .filter_map(|j| {
                let (c, d) = (u64::from(j) * u64::from(n), u64::from(j + 1) * u64::from(n));
                let o = b.min(d).saturating_sub(a.max(c));
                (o > 0).then_some((j, o))
            })
            .collect()
    };
    let mut rows = Vec::new();
    for r in 0..h {
        let k = h - 1 - r;
        for i in 0..w {
            let mut c = [0u64; 3];
            for (b, wy) in weights(k, h, l) {
                for (a, wx) in weights(i, w, m) {
                    let t = from.texel(a, b);
                    for ch in 0..3 {
                        c[ch] += u64::from(t[ch]) * wx * wy;
                    }
                }
            }
            let d = u64::from(m) * u64::from(l);
            rows.push(c.map(|v| {
                let (q, r) = (v / d, v % d);
                (q + u64::from(2 * r > d || (2 * r == d && (i + k) % 2 == 1))) as u8
            }));
        }
    }
    Texture::from_top_rows(w, h, &rows).unwrap()
}

#[test]
fn a_pyramid_of_ties_keeps_its_mean() {
    // 0/255 checks of 8 texels: from level 4 on every new texel is a tie
    // (127.5); rounding them all one way (up, or to even: 127.5 → 128)
    // brightens the far field of every checker scene by half a level.
    let rows: Vec<[u8; 3]> = (0..64u32 * 64)
        .map(|n| {
            [if (n % 64 / 8 + n / 64 / 8) % 2 == 0 {
                255
            } else {
                0
            }; 3]
        })
        .collect();
    let base = Texture::from_top_rows(64, 64, &rows).unwrap();
    let t = Tables::for_filter(base.clone(), Filter::Trilinear);
    let mips = t.mips().unwrap();
    for l in 4..mips.len() - 1 {
        let level = mips.level(&base, l);
        let texels: Vec<u8> = level
            .words()
            .iter()
            .map(|&w| txtmp_core::texture::unpack(w)[0])
            .collect();
        let sum: u32 = texels.iter().map(|&v| u32::from(v)).sum();
        assert_eq!(
            f64::from(sum) / texels.len() as f64,
            127.5,
            "level {l}: {texels:?}"
        );
        assert!(texels.iter().all(|&v| v == 127 || v == 128), "level {l}");
    }
}

#[test]
fn odd_sided_levels_cover_the_level_below_exactly() {
    // A photograph's odd size (thesis-era scans rarely had powers of two).
    let mut rng = Rng::new(451);
    let base = random_texture(&mut rng, 451, 300);
    let t = Tables::for_filter(base.clone(), Filter::Trilinear);
    let mips = t.mips().unwrap();
    assert_eq!(mips.len(), 9, "451×300 down to 1×1");
    let mut below = base.clone();
    let mean = |t: &Texture| {
        let n = f64::from(t.width() * t.height());
        t.words()
            .iter()
            .map(|&w| f64::from(txtmp_core::texture::unpack(w)[0]))
            .sum::<f64>()
            / n
    };
    for l in 1..mips.len() {
        let level = mips.level(&base, l);
        let want = box_down(&below);
        assert_eq!(
            (level.width(), level.height()),
            (want.width(), want.height())
        );
        assert!(
            level == &want,
            "level {l} differs from the box of the level below"
        );
        below = level.clone();
    }
    // Every level keeps the mean of a ramp across the base (flooring odd
    // sides dropped the last, brightest, column of each: a level darker
    // at each step).
    let ramp: Vec<[u8; 3]> = (0..451 * 300)
        .map(|k| [((k % 451) * 255 / 450) as u8; 3])
        .collect();
    let ramp = Texture::from_top_rows(451, 300, &ramp).unwrap();
    let t = Tables::for_filter(ramp.clone(), Filter::Trilinear);
    let mips = t.mips().unwrap();
    for l in 1..mips.len() {
        let d = mean(mips.level(&ramp, l)) - mean(&ramp);
        assert!(d.abs() < 0.5, "level {l}: mean {d:+.3} from the base's");
    }
}

/// A smooth texture: low-frequency waves, so that a pyramid level and the
/// base agree on any footprint's mean.
fn smooth_texture(w: u32, h: u32) -> Texture {
    let texels: Vec<[u8; 3]> = (0..h)
        .flat_map(|j| {
            (0..w).map(move |i| {
                let (x, y) = (i as f64 / w as f64, j as f64 / h as f64);
                let tau = std::f64::consts::TAU;
                let v = |a: f64, b: f64, p: f64| {
                    (127.5 + 120.0 * (tau * (a * x + b * y) + p).sin()) as u8
                };
                [v(1.0, 0.0, 0.0), v(0.0, 1.0, 1.0), v(1.0, 1.0, 2.0)]
            })
        })
        .collect();
    Texture::from_top_rows(w, h, &texels).unwrap()
}

/// EWA written out: Gaussian weights e^(−2r²) − e^(−2) over the base
/// texels inside the ellipse of (dx, dy) widened by one texel.
fn brute_ewa(tex: &Texture, wrap: Wrap, fp: &Footprint) -> [f64; 3] {
    let (dx, dy) = (fp.d_dx.map(f64::from), fp.d_dy.map(f64::from));
    let a = dx[1] * dx[1] + dy[1] * dy[1] + 1.0;
    let b = -2.0 * (dx[0] * dx[1] + dy[0] * dy[1]);
    let c = dx[0] * dx[0] + dy[0] * dy[0] + 1.0;
    let f = a * c - b * b / 4.0;
    let (s, t) = (f64::from(fp.s) - 0.5, f64::from(fp.t) - 0.5);
    let reach = 2.0 + dx[0].abs().max(dx[1].abs()) + dy[0].abs().max(dy[1].abs());
    let (mut sum, mut total) = ([0.0; 3], 0.0);
    for k in (t - reach).floor() as i64..=(t + reach).ceil() as i64 {
        for i in (s - reach).floor() as i64..=(s + reach).ceil() as i64 {
            let (u, v) = (i as f64 - s, k as f64 - t);
            let r2 = (a * u * u + b * u * v + c * v * v) / f;
            if r2 < 1.0 {
                let w = (-2.0 * r2).exp() - (-2.0f64).exp();
                let texel = wrapped(tex, wrap, i, k);
                for ch in 0..3 {
                    sum[ch] += w * f64::from(texel[ch]);
                }
                total += w;
            }
        }
    }
    sum.map(|v| v / total)
}

/// A footprint with major axis `major` along `angle` and minor `minor`.
fn elliptic(rng: &mut Rng, major: f32, minor: f32) -> Footprint {
    let angle = rng.range(0.0, std::f64::consts::TAU) as f32;
    let (c, s) = (angle.cos(), angle.sin());
    Footprint {
        s: rng.range(-20.0, 80.0) as f32,
        t: rng.range(-20.0, 80.0) as f32,
        d_dx: [major * c, major * s],
        d_dy: [-minor * s, minor * c],
    }
}

#[test]
fn ewa_matches_the_weighted_sum_written_out() {
    let mut rng = Rng::new(47);
    let random = random_texture(&mut rng, 37, 41);
    let t = Tables::for_filter(random.clone(), Filter::Ewa);
    let mut worst = 0.0f64;
    // Minor axis under a texel: EWA works on the base level itself.
    for wrap in WRAPS {
        for _ in 0..1500 {
            // Within the anisotropy cap, so nothing is widened.
            let major = rng.range(1.2, 15.0) as f32;
            let minor = rng.range(f64::from(major) / 15.9, 0.99) as f32;
            let fp = elliptic(&mut rng, major, minor);
            let got = t.sample(&Ewa, wrap, &fp);
            let want = brute_ewa(&random, wrap, &fp);
            for c in 0..3 {
                let e = (f64::from(got[c]) - want[c]).abs();
                worst = worst.max(e);
                // The weight table has 128 steps in r².
                assert!(e <= 2.0, "{wrap:?} {fp:?}: {got:?} vs {want:?}");
            }
        }
    }
    // Wide footprints filter a pyramid level: on a smooth texture they
    // agree with the weighted sum over the base.
    // (The pyramid adds a reconstruction texel of the level, 2^l base
    // texels wide; waves of one cycle across 256 texels hardly notice.)
    let smooth = smooth_texture(256, 256);
    let t = Tables::for_filter(smooth.clone(), Filter::Ewa);
    for _ in 0..300 {
        let major = rng.range(4.0, 24.0) as f32;
        let minor = major / rng.range(1.0, 4.0) as f32;
        let fp = elliptic(&mut rng, major, minor);
        let got = t.sample(&Ewa, Wrap::Repeat, &fp);
        let want = brute_ewa(&smooth, Wrap::Repeat, &fp);
        for c in 0..3 {
            assert!(
                (f64::from(got[c]) - want[c]).abs() <= 8.0,
                "{fp:?}: {got:?} vs {want:?}"
            );
        }
    }
    println!("worst EWA error on the base level: {worst:.3}");
}

#[test]
fn supersampling_averages_its_grid_and_converges_to_the_footprint_mean() {
    let mut rng = Rng::new(53);
    let tex = random_texture(&mut rng, 29, 31);
    let t = Tables::for_filter(tex, Filter::Bilinear);
    let smooth = Tables::for_filter(smooth_texture(64, 64), Filter::Bilinear);
    let grid_mean =
        |t: &Tables, fp: &Footprint, n: u32, jitter: &dyn Fn(u32, u32) -> (f32, f32)| {
            let mut acc = [0u32; 3];
            for j in 0..n {
                for i in 0..n {
                    let (a, b) = jitter(i, j);
                    let (fx, fy) = (
                        (i as f32 + a) / n as f32 - 0.5,
                        (j as f32 + b) / n as f32 - 0.5,
                    );
                    let p = Footprint {
                        s: fp.s + fx * fp.d_dx[0] + fy * fp.d_dy[0],
                        t: fp.t + fx * fp.d_dx[1] + fy * fp.d_dy[1],
                        ..*fp
                    };
                    let c = t.sample(&Bilinear, Wrap::Repeat, &p);
                    for ch in 0..3 {
                        acc[ch] += u32::from(c[ch]);
                    }
                }
            }
            // Rounded half to even (n² is a power of two or odd here, so
            // f64 holds every tie exactly).
            acc.map(|v| (f64::from(v) / f64::from(n * n)).round_ties_even() as u32)
        };
    for _ in 0..300 {
        let (major, minor) = (rng.range(1.5, 40.0) as f32, rng.range(0.2, 10.0) as f32);
        let fp = elliptic(&mut rng, major, minor);
        // super:N is exactly the rounded mean of its N×N grid.
        for n in [2u8, 5] {
            let want = grid_mean(&t, &fp, u32::from(n), &|_, _| (0.5, 0.5));
            assert_eq!(
                t.sample(&Super::new(Samples::new(n).unwrap()), Wrap::Repeat, &fp)
                    .map(u32::from),
                want
            );
        }
        // Both converge to the mean over the footprint (64² samples) of a
        // texture they can resolve.
        let reference = grid_mean(&smooth, &fp, 64, &|_, _| (0.5, 0.5));
        for got in [
            smooth.sample(&Super::new(Samples::new(16).unwrap()), Wrap::Repeat, &fp),
            smooth.sample(&Jitter::new(Samples::new(16).unwrap()), Wrap::Repeat, &fp),
        ] {
            for c in 0..3 {
                assert!(
                    u32::from(got[c]).abs_diff(reference[c]) <= 3,
                    "{fp:?}: {got:?} vs {reference:?}"
                );
            }
        }
        // Jitter is deterministic.
        assert_eq!(
            t.sample(&Jitter::new(Samples::new(3).unwrap()), Wrap::Repeat, &fp),
            t.sample(&Jitter::new(Samples::new(3).unwrap()), Wrap::Repeat, &fp)
        );
    }
}

#[test]
fn wrap_pairs_are_the_wrapped_index_and_its_neighbour() {
    use txtmp_core::sample::{wrap_index, wrap_pair};
    for n in [1u32, 2, 3, 7, 8, 64] {
        for wrap in WRAPS {
            for i in -300..300 {
                let want = (wrap_index(i, n, wrap), wrap_index(i + 1, n, wrap));
                assert_eq!(wrap_pair(i, n, wrap), want, "{wrap:?} n={n} i={i}");
            }
        }
    }
}

/// Area of the convex polygon `p` inside the unit cell at (i, k): the
/// polygon clipped by the cell's four sides (Sutherland–Hodgman), then the
/// shoelace formula.
fn overlap(p: &[[f64; 2]], i: f64, k: f64) -> f64 {
    let mut poly: Vec<[f64; 2]> = p.to_vec();
    let sides: [(usize, f64, f64); 4] = [
        (0, i, 1.0),
        (0, i + 1.0, -1.0),
        (1, k, 1.0),
        (1, k + 1.0, -1.0),
    ];
    for (axis, at, dir) in sides {
        let inside = |q: &[f64; 2]| (q[axis] - at) * dir >= 0.0;
        let mut out = Vec::new();
        for j in 0..poly.len() {
            let (a, b) = (poly[j], poly[(j + 1) % poly.len()]);
            if inside(&a) {
                out.push(a);
            }
            if inside(&a) != inside(&b) {
                let t = (at - a[axis]) / (b[axis] - a[axis]);
                out.push([a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]);
            }
        }
        poly = out;
        if poly.is_empty() {
            return 0.0;
        }
    }
    0.5 * (0..poly.len())
        .map(|j| {
            let (a, b) = (poly[j], poly[(j + 1) % poly.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
}

/// The exact mean of the wrapped texture over the footprint parallelogram.
fn parallelogram_mean(tex: &Texture, wrap: Wrap, fp: &Footprint) -> [f64; 3] {
    let (s, t) = (f64::from(fp.s), f64::from(fp.t));
    let (dx, dy) = (fp.d_dx.map(f64::from), fp.d_dy.map(f64::from));
    let c = |a: f64, b: f64| [s + a * dx[0] + b * dy[0], t + a * dx[1] + b * dy[1]];
    let p = [c(-0.5, -0.5), c(0.5, -0.5), c(0.5, 0.5), c(-0.5, 0.5)];
    let (x0, x1) = (
        p.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min),
        p.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max),
    );
    let (y0, y1) = (
        p.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min),
        p.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max),
    );
    let (mut sum, mut area) = ([0.0; 3], 0.0);
    for k in y0.floor() as i64..y1.ceil() as i64 {
        for i in x0.floor() as i64..x1.ceil() as i64 {
            let a = overlap(&p, i as f64, k as f64);
            if a > 0.0 {
                let texel = wrapped(tex, wrap, i, k);
                for ch in 0..3 {
                    sum[ch] += a * f64::from(texel[ch]);
                }
                area += a;
            }
        }
    }
    sum.map(|v| v / area)
}

#[test]
fn adaptive_sat_approximates_the_parallelogram_better_than_its_box() {
    use txtmp_core::sample::SatAdaptive;
    // sat-adaptive's documented bound on the share of the area it
    // misplaces (`sample/adaptive.rs`).
    const TOLERANCE: f64 = 1.0 / 64.0;
    let mut rng = Rng::new(59);
    let tex = random_texture(&mut rng, 27, 23);
    let t = Tables::for_filter(tex.clone(), Filter::SatAdaptive);
    let (mut err_adaptive, mut err_box, mut n) = (0.0, 0.0, 0);
    for wrap in WRAPS {
        for _ in 0..400 {
            // Skewed, rotated parallelograms at least two texels across:
            // adding a multiple of one side to the other keeps the area.
            let (major, minor) = (rng.range(2.0, 40.0) as f32, rng.range(2.0, 12.0) as f32);
            let mut fp = elliptic(&mut rng, major, minor);
            let skew = rng.range(-0.5, 0.5) as f32;
            fp.d_dy = [
                fp.d_dy[0] + skew * fp.d_dx[0],
                fp.d_dy[1] + skew * fp.d_dx[1],
            ];
            let truth = parallelogram_mean(&tex, wrap, &fp);
            let got = t.sample(&SatAdaptive, wrap, &fp);
            let boxed = t.sample(&Sat, wrap, &fp);
            for c in 0..3 {
                let e = (f64::from(got[c]) - truth[c]).abs();
                // A share TOLERANCE of the area misplaced, at full contrast,
                // moves the mean by at most 2·TOLERANCE·255; plus rounding.
                assert!(
                    e <= 2.0 * TOLERANCE * 255.0 + 0.5,
                    "{wrap:?} {fp:?}: {got:?} vs {truth:?}"
                );
                err_adaptive += e;
                err_box += (f64::from(boxed[c]) - truth[c]).abs();
                n += 1;
            }
        }
    }
    let (ea, eb) = (err_adaptive / f64::from(n), err_box / f64::from(n));
    assert!(
        ea * 2.0 < eb,
        "mean error: adaptive {ea:.2}, bounding box {eb:.2}"
    );
    println!("mean absolute error against the exact parallelogram: adaptive {ea:.2}, box {eb:.2}");
}

/// The batch entry point (vector code where the CPU has it) gives what
/// one-at-a-time sampling gives, bit for bit, inside, across seams and for
/// degenerate positions, for batch lengths that are not multiples of 8.
#[test]
fn batches_equal_single_samples() {
    let mut rng = Rng::new(71);
    let tex = random_texture(&mut rng, 64, 48);
    let tabs = Tables::for_filter(tex, Filter::Bilinear);
    let mut fps: Vec<Footprint> = (0..5000)
        .map(|_| {
            let wide = rng.next_f64() < 0.1;
            let (lo, hi) = if wide { (-100.0, 200.0) } else { (0.0, 64.0) };
            Footprint {
                s: rng.range(lo, hi) as f32,
                t: rng.range(lo * 0.75, hi * 0.75) as f32,
                d_dx: [0.5, 0.0],
                d_dy: [0.0, 0.5],
            }
        })
        .collect();
    let odd = [
        f32::NAN,
        f32::INFINITY,
        -1e30,
        0.5,
        63.5,
        64.0,
        4.2e6,
        -4.2e6,
        -1.0e7,
    ];
    for (k, v) in odd.iter().enumerate() {
        fps[k * 11].s = *v;
        fps[k * 13 + 1].t = *v;
    }
    // Every quarter texel over five periods, both axes, for the seams.
    fps.extend((0..1280).map(|k| Footprint {
        s: -128.0 + k as f32 * 0.25,
        t: 100.0 - k as f32 * 0.2,
        d_dx: [0.5, 0.0],
        d_dy: [0.0, 0.5],
    }));
    for wrap in WRAPS {
        for len in [fps.len(), 7, 8, 9, 23, 77, 130] {
            let mut out = vec![[0u8; 3]; len];
            tabs.sample_batch(&Bilinear, wrap, &fps[..len], &mut out);
            for (fp, got) in fps[..len].iter().zip(&out) {
                assert_eq!(*got, tabs.sample(&Bilinear, wrap, fp), "{wrap:?} {fp:?}");
            }
            tabs.sample_batch(&Point, wrap, &fps[..len], &mut out);
            for (fp, got) in fps[..len].iter().zip(&out) {
                assert_eq!(*got, tabs.sample(&Point, wrap, fp), "point {wrap:?} {fp:?}");
            }
        }
    }
}

/// The batch paths of the SAT (plan a group, prefetch, evaluate), of
/// trilinear (runs of one level pair through the bilinear batch) and of
/// EWA (set up eight at a time) give their one-at-a-time results,
/// magnified, minified and across seams.
#[test]
fn table_filter_batches_equal_single_samples() {
    let mut rng = Rng::new(73);
    let tex = random_texture(&mut rng, 90, 70);
    let sat = Tables::for_filter(tex, Filter::SAT);
    let fps: Vec<Footprint> = (0..3000)
        .map(|_| {
            let size = 2f64.powf(rng.range(-2.0, 7.0)) as f32;
            Footprint {
                s: rng.range(-50.0, 150.0) as f32,
                t: rng.range(-50.0, 120.0) as f32,
                d_dx: [size, size * rng.range(-0.5, 0.5) as f32],
                d_dy: [
                    size * rng.range(-0.5, 0.5) as f32,
                    size * rng.range(0.1, 1.0) as f32,
                ],
            }
        })
        .collect();
    let tri = Tables::for_filter(sat.texture().clone(), Filter::Trilinear);
    let mut sorted = fps.clone();
    sorted.sort_by(|a, b| a.width().total_cmp(&b.width()));
    let mut out = vec![[0u8; 3]; fps.len()];
    for wrap in WRAPS {
        tri.sample_batch(&Trilinear, wrap, &fps, &mut out);
        for (fp, got) in fps.iter().zip(&out) {
            assert_eq!(
                *got,
                tri.sample(&Trilinear, wrap, fp),
                "trilinear {wrap:?} {fp:?}"
            );
        }
        // Sorted by size, whole runs of eight are magnified (or not); odd
        // lengths leave a remainder after the runs of eight.
        for set in [&fps, &sorted] {
            for len in [set.len(), 13, 7] {
                sat.sample_batch(&Sat, wrap, &set[..len], &mut out[..len]);
                for (fp, got) in set[..len].iter().zip(&out) {
                    assert_eq!(*got, sat.sample(&Sat, wrap, fp), "sat {wrap:?} {fp:?}");
                }
                tri.sample_batch(&Ewa, wrap, &set[..len], &mut out[..len]);
                for (fp, got) in set[..len].iter().zip(&out) {
                    assert_eq!(*got, tri.sample(&Ewa, wrap, fp), "ewa {wrap:?} {fp:?}");
                }
            }
        }
    }
}

#[test]
fn auto_batches_route_each_footprint_to_its_filter() {
    // Mixed batches (magnified, aligned, rotated, long) split by choice
    // and put back in order: the same as one footprint at a time.
    let mut rng = Rng::new(79);
    let tex = random_texture(&mut rng, 64, 48);
    let mixed = footprints(&mut rng);
    // Sorted by width, whole chunks choose one filter (a path of its own).
    let mut sorted = mixed.clone();
    sorted.sort_by(|a, b| a.width().total_cmp(&b.width()));
    let mut out = vec![[0u8; 3]; mixed.len()];
    for (level, fps) in (0..=4).flat_map(|l| [(l, &mixed), (l, &sorted)]) {
        let tables = Tables::for_filter(tex.clone(), Filter::Auto(Level::new(level).unwrap()));
        let auto = Auto::new(Level::new(level).unwrap());
        for wrap in WRAPS {
            // Odd lengths: batches are cut in 64s inside.
            for len in [fps.len(), 63, 65, 1] {
                tables.sample_batch(&auto, wrap, &fps[..len], &mut out[..len]);
                for (fp, got) in fps[..len].iter().zip(&out) {
                    assert_eq!(
                        *got,
                        tables.sample(&auto, wrap, fp),
                        "level {level} {wrap:?} {fp:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn only_the_magnification_filters_read_no_footprint() {
    use txtmp_core::scene::Filter;
    for name in Filter::EACH_KIND
        .iter()
        .chain(&["auto:0", "auto:0.5", "super:4"])
    {
        let f = Filter::parse(name).unwrap();
        let magnifying = matches!(f, Filter::Point | Filter::Bilinear | Filter::Auto(_))
            && !matches!(*name, "auto:0.5");
        assert_eq!(f.reads_footprint(), !magnifying, "{name}");
    }
}
