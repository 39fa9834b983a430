//! The EWA filter eight footprints at a time with AVX2, taken when the CPU
//! has it (detected at run time): the set-up (axes, eccentricity cap,
//! level, ellipse, box) in eight lanes with the operations of `setup` in
//! `walk.rs`, in the same order, so every lane's ellipse is the scalar
//! one bit for bit; then each lane's walk (`avx2.rs`), and the eight
//! means divided and rounded together as the scalar path does it.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::bilinear::{bilinear, bilinear_many};
use super::super::footprint::Footprint;
use super::super::mip::pyramid::MipPyramid;
use super::super::round::round_byte;
use super::super::simd::lanes::{
    clean, fields, floor_clamped8, lanes_f, lanes_i, load_f, load_i, minified, sq,
};
use super::super::tables::Tables;
use super::super::{INDEX_LIMIT, Wrap};
use super::avx2::walk8;
use super::walk::{MAX_ANISOTROPY, Walk, mean};
use crate::texture::Texture;

/// Most levels the lane lookup holds (two vectors); an 8192² pyramid has
/// 14.
const MAX_LEVELS: usize = 16;

/// Per level: the factors from base texels to its texels, and the
/// longest axis kept there, as vectors of levels 0–7 and 8–15.
struct Levels {
    count: i32,
    sx: [__m256; 2],
    sy: [__m256; 2],
    limit: [__m256; 2],
}

impl Levels {
    /// The lookup of `mips`, or `None` if it has too many levels.
    #[target_feature(enable = "avx2")]
    fn new(mips: &MipPyramid, base: &Texture) -> Option<Self> {
        let count = mips.len();
        if count > MAX_LEVELS {
            return None;
        }
        // Level sides, levels 0–7 and 8–15; the factors and limits from
        // them in vectors, as `scaled_level` and `limit_of` make them (the
        // same divisions and conversions, lane by lane). Per batch, so
        // without a division per level.
        let (mut w, mut h) = ([[1i32; 8]; 2], [[1i32; 8]; 2]);
        for l in 0..count {
            let tex = mips.level(base, l);
            (w[l / 8][l % 8], h[l / 8][l % 8]) = (tex.width() as i32, tex.height() as i32);
        }
        let (bw, bh) = (
            _mm256_set1_ps(base.width() as f32),
            _mm256_set1_ps(base.height() as f32),
        );
        let side = |v: &[i32; 8]| _mm256_cvtepi32_ps(load_i(v));
        let sx = [0, 1].map(|k| _mm256_div_ps(side(&w[k]), bw));
        let sy = [0, 1].map(|k| _mm256_div_ps(side(&h[k]), bh));
        let limit = [0, 1].map(|k| {
            let longer = _mm256_max_epi32(load_i(&w[k]), load_i(&h[k]));
            _mm256_mul_ps(_mm256_set1_ps(2.0), _mm256_cvtepi32_ps(longer))
        });
        Some(Self {
            count: count as i32,
            sx,
            sy,
            limit,
        })
    }
}

/// `table[level]` per lane, levels under [`MAX_LEVELS`].
#[target_feature(enable = "avx2")]
#[inline]
fn pick(table: &[__m256; 2], level: __m256i) -> __m256 {
    let high = _mm256_castsi256_ps(_mm256_cmpgt_epi32(level, _mm256_set1_epi32(7)));
    _mm256_blendv_ps(
        _mm256_permutevar8x32_ps(table[0], level),
        _mm256_permutevar8x32_ps(table[1], level),
        high,
    )
}

/// `yes` where `m` is set, else `no`.
#[target_feature(enable = "avx2")]
#[inline]
fn select(m: __m256, yes: __m256, no: __m256) -> __m256 {
    _mm256_blendv_ps(no, yes, m)
}

/// v · k where `m` is set, else v.
#[target_feature(enable = "avx2")]
#[inline]
fn scale_where(m: __m256, v: __m256, k: __m256) -> __m256 {
    select(m, _mm256_mul_ps(v, k), v)
}

/// [`super::floor_index`] per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn floor_index(x: __m256) -> __m256i {
    floor_clamped8(x, INDEX_LIMIT)
}

/// Eight footprints' levels and ellipses; lane j is set up when bit j of
/// `mask` is set (minified), and then equals `setup` of `walk.rs`.
struct Setups {
    mask: i32,
    level: [u32; 8],
    a: [f32; 8],
    b: [f32; 8],
    c: [f32; 8],
    s: [f32; 8],
    t: [f32; 8],
    box_: [[u32; 8]; 4],
}

impl Setups {
    fn walk(&self, j: usize) -> Walk {
        let [i0, i1, k0, k1] = self.box_.map(|v| v[j] as i32);
        Walk {
            a: self.a[j],
            b: self.b[j],
            c: self.c[j],
            s: self.s[j],
            t: self.t[j],
            cols: (i0, i1),
            rows: (k0, k1),
        }
    }
}

#[target_feature(enable = "avx2")]
fn setup8(levels: &Levels, fps: &[Footprint; 8]) -> Setups {
    let f = fields(fps);
    let mask = _mm256_movemask_ps(minified(f));
    let [s, t, dx0, dx1, dy0, dy1] = f;
    let (dx0, dx1, dy0, dy1) = (clean(dx0), clean(dx1), clean(dy0), clean(dy1));
    // Longer axis first.
    let (lx, ly) = (_mm256_sqrt_ps(sq(dx0, dx1)), _mm256_sqrt_ps(sq(dy0, dy1)));
    let swap = _mm256_cmp_ps::<_CMP_LT_OQ>(lx, ly);
    let (dx0, dy0) = (select(swap, dy0, dx0), select(swap, dx0, dy0));
    let (dx1, dy1) = (select(swap, dy1, dx1), select(swap, dx1, dy1));
    let (major, minor) = (select(swap, ly, lx), select(swap, lx, ly));
    // The eccentricity cap.
    let most = _mm256_set1_ps(MAX_ANISOTROPY);
    let cap = _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_mul_ps(minor, most), major);
    let want = _mm256_div_ps(major, most);
    let some = _mm256_cmp_ps::<_CMP_GT_OQ>(minor, _mm256_setzero_ps());
    let neg_dx1 = _mm256_xor_ps(dx1, _mm256_set1_ps(-0.0));
    let (ny0, ny1) = (
        select(
            some,
            _mm256_div_ps(_mm256_mul_ps(dy0, want), minor),
            _mm256_div_ps(neg_dx1, most),
        ),
        select(
            some,
            _mm256_div_ps(_mm256_mul_ps(dy1, want), minor),
            _mm256_div_ps(dx0, most),
        ),
    );
    let (dy0, dy1) = (select(cap, ny0, dy0), select(cap, ny1, dy1));
    let minor = select(cap, want, minor);
    // The level from the exponent, as `level_of`.
    let octave = _mm256_sub_epi32(
        _mm256_srli_epi32::<23>(_mm256_castps_si256(_mm256_max_ps(
            minor,
            _mm256_set1_ps(1.0),
        ))),
        _mm256_set1_epi32(127),
    );
    let level = _mm256_min_epi32(octave, _mm256_set1_epi32(levels.count - 1));
    let (sx, sy) = (pick(&levels.sx, level), pick(&levels.sy, level));
    let (dx0, dx1) = (_mm256_mul_ps(dx0, sx), _mm256_mul_ps(dx1, sy));
    let (dy0, dy1) = (_mm256_mul_ps(dy0, sx), _mm256_mul_ps(dy1, sy));
    // The size limit at the coarsest levels.
    let limit = pick(&levels.limit, level);
    let long2 = _mm256_max_ps(sq(dx0, dx1), sq(dy0, dy1));
    let shrink = _mm256_cmp_ps::<_CMP_GT_OQ>(long2, _mm256_mul_ps(limit, limit));
    let k = _mm256_div_ps(limit, _mm256_sqrt_ps(long2));
    let (dx0, dx1) = (scale_where(shrink, dx0, k), scale_where(shrink, dx1, k));
    let (dy0, dy1) = (scale_where(shrink, dy0, k), scale_where(shrink, dy1, k));
    let half = _mm256_set1_ps(0.5);
    let s = _mm256_sub_ps(_mm256_mul_ps(s, sx), half);
    let t = _mm256_sub_ps(_mm256_mul_ps(t, sy), half);
    // The ellipse, as `ellipse` of `walk.rs`.
    let one = _mm256_set1_ps(1.0);
    let a = _mm256_add_ps(sq(dx1, dy1), one);
    let b = _mm256_mul_ps(
        _mm256_set1_ps(-2.0),
        _mm256_add_ps(_mm256_mul_ps(dx0, dx1), _mm256_mul_ps(dy0, dy1)),
    );
    let c = _mm256_add_ps(sq(dx0, dy0), one);
    let f = _mm256_sub_ps(
        _mm256_mul_ps(a, c),
        _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(0.25), b), b),
    );
    let inv_f = _mm256_div_ps(one, f);
    let (a, b, c) = (
        _mm256_mul_ps(a, inv_f),
        _mm256_mul_ps(b, inv_f),
        _mm256_mul_ps(c, inv_f),
    );
    let det = _mm256_sub_ps(
        _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(4.0), a), c),
        _mm256_mul_ps(b, b),
    );
    let two = _mm256_set1_ps(2.0);
    let du = _mm256_mul_ps(two, _mm256_sqrt_ps(_mm256_div_ps(c, det)));
    let dv = _mm256_mul_ps(two, _mm256_sqrt_ps(_mm256_div_ps(a, det)));
    let one_i = _mm256_set1_epi32(1);
    Setups {
        mask,
        level: lanes_i(level),
        a: lanes_f(a),
        b: lanes_f(b),
        c: lanes_f(c),
        s: lanes_f(s),
        t: lanes_f(t),
        box_: [
            lanes_i(_mm256_add_epi32(floor_index(_mm256_sub_ps(s, du)), one_i)),
            lanes_i(floor_index(_mm256_add_ps(s, du))),
            lanes_i(_mm256_add_epi32(floor_index(_mm256_sub_ps(t, dv)), one_i)),
            lanes_i(floor_index(_mm256_add_ps(t, dv))),
        ],
    }
}

/// The lanes whose weight is positive, and there each channel's sum over
/// the weight rounded to a byte as [`mean`] and [`round_byte`] do it (f32
/// quotient; halves away from zero).
#[target_feature(enable = "avx2")]
#[inline]
fn divide8(sums: &[[f32; 8]; 4]) -> (i32, [[u8; 3]; 8]) {
    let total = load_f(&sums[3]);
    let weighed = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(total, _mm256_setzero_ps()));
    let mut bytes = [[0u8; 3]; 8];
    for (c, sum) in sums[..3].iter().enumerate() {
        let q = _mm256_div_ps(load_f(sum), total);
        // Clamped first (NaN in unweighed lanes goes to −1, unused).
        let q = _mm256_min_ps(
            _mm256_max_ps(q, _mm256_set1_ps(-1.0)),
            _mm256_set1_ps(256.0),
        );
        let i = _mm256_cvttps_epi32(q);
        let up = _mm256_cmp_ps::<_CMP_GE_OQ>(
            _mm256_sub_ps(q, _mm256_cvtepi32_ps(i)),
            _mm256_set1_ps(0.5),
        );
        let i = _mm256_sub_epi32(i, _mm256_castps_si256(up));
        let i = _mm256_min_epi32(
            _mm256_max_epi32(i, _mm256_setzero_si256()),
            _mm256_set1_epi32(255),
        );
        for (b, v) in bytes.iter_mut().zip(lanes_i(i)) {
            b[c] = v as u8;
        }
    }
    (weighed, bytes)
}

/// `out[i]` = the EWA colour of `fps[i]`, equal to the scalar path's,
/// which `scalar` is (for lanes this path does not serve).
#[target_feature(enable = "avx2")]
pub(crate) fn sample_batch8(
    tables: &Tables,
    wrap: Wrap,
    fps: &[Footprint],
    out: &mut [[u8; 3]],
    scalar: impl Fn(&Footprint) -> [u8; 3],
) {
    let base = &tables.texture;
    let Some(mips) = tables.mips.as_ref() else {
        bilinear_many(base, wrap, fps, out);
        return;
    };
    let Some(levels) = Levels::new(mips, base) else {
        for (o, fp) in out.iter_mut().zip(fps) {
            *o = scalar(fp);
        }
        return;
    };
    let mut f8 = fps.chunks_exact(8);
    let mut o8 = out.chunks_exact_mut(8);
    for (f, o) in (&mut f8).zip(&mut o8) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let set = setup8(&levels, f);
        // Lanes' sums (r, g, b, weight); 0 weight where not walked.
        let mut sums = [[0f32; 8]; 4];
        for j in (0..8).filter(|j| set.mask & (1 << j) != 0) {
            let tex = mips.level(base, set.level[j] as usize);
            let (rgb, total) = walk8(&set.walk(j), tex, wrap);
            (sums[0][j], sums[1][j], sums[2][j], sums[3][j]) = (rgb[0], rgb[1], rgb[2], total);
        }
        let (weighed, bytes) = divide8(&sums);
        for (j, (o, fp)) in o.iter_mut().zip(f).enumerate() {
            *o = if weighed & (1 << j) != 0 {
                bytes[j]
            } else if set.mask & (1 << j) == 0 {
                bilinear(base, wrap, fp.s, fp.t)
            } else {
                // Nothing weighed: bilinear at the ellipse's centre.
                let tex = mips.level(base, set.level[j] as usize);
                mean(tex, &set.walk(j), ([0.0; 3], 0.0)).rounded(wrap, round_byte)
            };
        }
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(f8.remainder()) {
        *o = scalar(fp);
    }
}

#[cfg(test)]
mod tests {
    use super::{Levels, divide8, setup8};
    use crate::sample::Footprint;
    use crate::sample::ewa::walk::setup;
    use crate::sample::mip::pyramid::MipPyramid;
    use crate::sample::round::round_byte;
    use crate::sample::testing::unit_f32;
    use crate::texture::Texture;

    /// Each lane's level and ellipse equal the scalar set-up's bit for bit:
    /// footprints from a tenth of a texel to far past the texture, up to
    /// 1000 : 1, parallel and zero axes, and non-finite or huge
    /// derivatives; the minified mask is `is_minified`.
    #[test]
    fn avx2_setups_equal_the_scalar_setup() {
        crate::sample::simd::require_avx2();
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = || unit_f32(&mut x);
        let odd = [
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            1e7,
            -3e9,
            0.0,
            1e-30,
        ];
        for (w, h) in [(90, 70), (1, 1), (300, 2), (8, 1000)] {
            let base = Texture::from_top_rows(w, h, &vec![[7, 8, 9]; (w * h) as usize]).unwrap();
            let mips = MipPyramid::new(&base);
            // SAFETY: the CPU has AVX2 (checked above).
            let levels = unsafe { Levels::new(&mips, &base) }.unwrap();
            let mut set_up = 0;
            for round in 0..4000 {
                let (size, ratio, angle) = (
                    0.1 * 10f32.powf(5.0 * unit()),
                    1.0 + 1000.0 * unit().powi(3),
                    std::f32::consts::TAU * unit(),
                );
                let (c, s) = (angle.cos(), angle.sin());
                let mut fp = Footprint {
                    s: 400.0 * unit() - 150.0,
                    t: 400.0 * unit() - 150.0,
                    d_dx: [size * c, size * s],
                    d_dy: [-size / ratio * s, size / ratio * c],
                };
                match round % 9 {
                    0 => fp.d_dy = fp.d_dx.map(|v| v * 0.3),
                    1 => fp.d_dy = [0.0; 2],
                    2 => fp.d_dx[round / 9 % 2] = odd[round / 18 % odd.len()],
                    3 => fp.d_dy[round / 9 % 2] = odd[round / 18 % odd.len()],
                    4 => std::mem::swap(&mut fp.d_dx, &mut fp.d_dy),
                    _ => {}
                }
                let fps = [fp; 8].map(|mut f| {
                    f.s += unit() * 3.0;
                    f
                });
                // SAFETY: the CPU has AVX2 (checked above).
                let got = unsafe { setup8(&levels, &fps) };
                for (j, fp) in fps.iter().enumerate() {
                    assert_eq!(got.mask & (1 << j) != 0, fp.is_minified(), "{fp:?}");
                    if !fp.is_minified() {
                        continue;
                    }
                    set_up += 1;
                    let (level, want) = setup(&mips, &base, fp);
                    let e = got.walk(j);
                    let bits = [e.a, e.b, e.c, e.s, e.t].map(f32::to_bits);
                    let want_bits = [want.a, want.b, want.c, want.s, want.t].map(f32::to_bits);
                    assert_eq!(got.level[j] as usize, level, "{fp:?}");
                    assert_eq!(bits, want_bits, "{fp:?}");
                    assert_eq!((e.cols, e.rows), (want.cols, want.rows), "{fp:?}");
                }
            }
            assert!(set_up > 20_000, "{set_up} lanes set up");
        }
    }

    /// The lane division and rounding equal `mean`'s f32 quotient rounded
    /// by `round_byte`: exact halves, values past the ends, and lanes of
    /// zero, negative or NaN weight (not weighed).
    #[test]
    fn avx2_rounding_equals_round_byte() {
        crate::sample::simd::require_avx2();
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut unit = || unit_f32(&mut x);
        for round in 0..20_000 {
            let lanes: [(f32, f32); 8] = std::array::from_fn(|j| {
                let total = match (round + j) % 11 {
                    0 => 0.0,
                    1 => -1.0,
                    2 => f32::NAN,
                    3 | 4 => 2f32.powi((unit() * 20.0) as i32 - 10),
                    _ => unit() * 50.0,
                };
                // Quotients on halves, on quarters, anywhere, and past 255.
                let q = match (round / 11 + j) % 4 {
                    0 => (unit() * 300.0).floor() + 0.5,
                    1 => (unit() * 1100.0).floor() * 0.25 - 10.0,
                    2 => unit() * 256.0,
                    _ => unit() * 1e6,
                };
                (total, q)
            });
            let sums = [1.0, 0.5, 0.25, 0.0]
                .map(|k: f32| lanes.map(|(total, q)| if k == 0.0 { total } else { q * total * k }));
            // SAFETY: the CPU has AVX2 (checked above).
            let (weighed, bytes) = unsafe { divide8(&sums) };
            for j in 0..8 {
                let total = sums[3][j];
                assert_eq!(weighed & (1 << j) != 0, total > 0.0, "{total}");
                if total > 0.0 {
                    let want = [0, 1, 2].map(|c| round_byte(f64::from(sums[c][j] / total)));
                    assert_eq!(bytes[j], want, "{:?}", sums.map(|v| v[j]));
                }
            }
        }
    }
}
