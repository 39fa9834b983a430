//! Repeated integration (`ri2`–`ri4`) against brute force: kernel sums
//! written out as explicit convolutions of boxes, exact bit for bit.

use txtmp_core::sample::Order;
use txtmp_core::sample::{Footprint, MAX_WIDTH, Repeated, RepeatedTable, Tables, pad};
use txtmp_core::scene::{Filter, FilterSpace, Wrap};
use txtmp_core::texture::Texture;

use crate::filters::{WRAPS, random_texture};
use crate::support::{Rng, wrapped};

/// The n-fold convolution of a box `w` long, by direct convolution.
fn bspline(n: u32, w: u32) -> Vec<u64> {
    let mut k = vec![1u64];
    for _ in 0..n {
        let mut next = vec![0u64; k.len() + w as usize - 1];
        for (a, &v) in k.iter().enumerate() {
            for b in 0..w as usize {
                next[a + b] += v;
            }
        }
        k = next;
    }
    k
}

/// Σ f · Bx · By from texel (i, k), written out.
fn brute(t: &Texture, wrap: Wrap, n: u32, i: i64, k: i64, wx: u32, wy: u32) -> [u64; 3] {
    let (bx, by) = (bspline(n, wx), bspline(n, wy));
    let mut s = [0u64; 3];
    for (b, &vy) in by.iter().enumerate() {
        for (a, &vx) in bx.iter().enumerate() {
            let c = t.texel(
                wrapped(i + a as i64, t.width(), wrap),
                wrapped(k + b as i64, t.height(), wrap),
            );
            for ch in 0..3 {
                s[ch] += u64::from(c[ch]) * vx * vy;
            }
        }
    }
    s
}

fn table(t: &Texture, n: u8, wrap: Wrap) -> RepeatedTable {
    let tabs = Tables::for_layers(
        t.clone(),
        Filter::RepeatedIntegration(Order::new(n).unwrap()),
        FilterSpace::Rgb,
        &[wrap],
    );
    tabs.repeated()[0].clone()
}

#[test]
fn kernel_sums_equal_written_out_convolutions_in_every_order_and_wrap() {
    let mut rng = Rng::new(61);
    for (w, h) in [(1, 1), (5, 3), (37, 23)] {
        let t = random_texture(&mut rng, w, h);
        for n in 2..=4u8 {
            let p = i64::from(pad(u32::from(n)));
            for wrap in WRAPS {
                let table = table(&t, n, wrap);
                assert_eq!((table.order(), table.wrap()), (u32::from(n), wrap));
                for _ in 0..300 {
                    let wx = 1 + (rng.next_f64() * f64::from(MAX_WIDTH)) as u32 % MAX_WIDTH;
                    let wy = 1 + (rng.next_f64() * f64::from(MAX_WIDTH)) as u32 % MAX_WIDTH;
                    let span = |size: u32, w: u32| {
                        let hi = i64::from(size) + p - i64::from(n) * i64::from(w + 1);
                        (1 - p, hi)
                    };
                    let ((x0, x1), (y0, y1)) = (span(w, wx), span(h, wy));
                    let i = x0 + (rng.next_f64() * (x1 - x0 + 1) as f64) as i64;
                    let k = y0 + (rng.next_f64() * (y1 - y0 + 1) as f64) as i64;
                    let got = table.kernel_sum(0, i, k, wx, wy);
                    let want = brute(&t, wrap, u32::from(n), i, k, wx, wy);
                    assert_eq!(
                        got.map(u64::from),
                        want,
                        "{w}×{h} ri{n} {wrap:?} at ({i}, {k}) widths {wx}, {wy}"
                    );
                }
            }
        }
    }
}

/// The largest sum a table must hold, 255 · 8⁸ (a whisker under 2³²), at
/// the far corner of a texture whose entries overflow u32 many times over.
#[test]
fn the_widest_kernel_on_white_is_exact_at_the_far_corner() {
    let side = 1024;
    let t = Texture::from_top_rows(side, side, &vec![[255; 3]; (side * side) as usize]).unwrap();
    let table = table(&t, 4, Wrap::Repeat);
    let far = i64::from(side) + i64::from(pad(4)) - 4 * i64::from(MAX_WIDTH + 1);
    let want = 255 * u64::from(MAX_WIDTH).pow(8);
    for (i, k) in [(far, far), (1 - i64::from(pad(4)), far), (500, 700)] {
        let got = table.kernel_sum(0, i, k, MAX_WIDTH, MAX_WIDTH);
        assert_eq!(got.map(u64::from), [want; 3], "at ({i}, {k})");
    }
}

/// On the base level (footprints under 4√n texels) the filter is, by its
/// definition, the bilinear blend of the four kernel sums around the
/// exact position, normalised: checked against brute-force sums.
#[test]
fn the_filter_blends_exact_kernel_sums_on_the_base_level() {
    let mut rng = Rng::new(67);
    let t = random_texture(&mut rng, 40, 33);
    for n in 2..=4u8 {
        let nn = u32::from(n);
        for wrap in WRAPS {
            let tabs = Tables::for_layers(
                t.clone(),
                Filter::RepeatedIntegration(Order::new(n).unwrap()),
                FilterSpace::Rgb,
                &[wrap],
            );
            for _ in 0..300 {
                let side = rng.range(1.2, 4.0 * f64::from(nn).sqrt() - 0.1) as f32;
                let fp = Footprint {
                    s: rng.range(-30.0, 70.0) as f32,
                    t: rng.range(-30.0, 70.0) as f32,
                    d_dx: [side, 0.0],
                    d_dy: [0.0, side * rng.range(0.3, 1.0) as f32],
                };
                let got = tabs.sample(&Repeated::new(Order::new(n).unwrap()), wrap, &fp);
                // The definition, in f64.
                let [hx, hy] = fp.half_box().map(|h| 2.0 * f64::from(h.max(0.5)));
                let root = f64::from(nn).sqrt();
                let width = |b: f64| ((b / root) as f32).round().clamp(1.0, 8.0) as u32;
                let (wx, wy) = (width(hx), width(hy));
                let start = |u: f32, w: u32| f64::from(u) - 0.5 - f64::from(nn * (w - 1)) / 2.0;
                let (x, y) = (start(fp.s, wx), start(fp.t, wy));
                let (x0, y0) = (x.floor(), y.floor());
                let (a, b) = (x - x0, y - y0);
                let s =
                    |dx: i64, dy: i64| brute(&t, wrap, nn, x0 as i64 + dx, y0 as i64 + dy, wx, wy);
                let norm = f64::from(wx.pow(nn)) * f64::from(wy.pow(nn));
                for c in 0..3 {
                    let lo = s(0, 0)[c] as f64 * (1.0 - a) + s(1, 0)[c] as f64 * a;
                    let hi = s(0, 1)[c] as f64 * (1.0 - a) + s(1, 1)[c] as f64 * a;
                    let want = (lo * (1.0 - b) + hi * b) / norm;
                    assert!(
                        (f64::from(got[c]) - want).abs() <= 0.5 + 2e-3,
                        "ri{n} {wrap:?} {fp:?}: {got:?} vs {want}"
                    );
                }
            }
        }
    }
}
