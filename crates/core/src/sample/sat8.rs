//! The `sat` filter eight footprints at a time with AVX2, taken when the
//! CPU has it (detected at run time). Plans are made lane by lane with the
//! operations of [`SumTable::plan`] and weighed with those of the scalar
//! path — narrow ones one at a time by `sat_pairs.rs`, wide ones two to a
//! vector as `weigh` in `sat_fast.rs` — so every colour equals the scalar
//! path's bit for bit. The next eight are planned (and their table
//! lines asked for) before these are weighed. Eight magnified lanes go to
//! the bilinear batch, and so do two or more of a group as one padded
//! group; other lanes without a plan (a lone magnified one, across a
//! seam, too large) go to the scalar path.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::lanes8::{abs, bits, clean, fields, lanes_f, lanes_i, minified, transpose8};
use super::sat_pairs::{CORNERS, NARROW_SPAN, weigh8};
use super::{Footprint, SumTable, bilinear_many};
use crate::scene::Wrap;
use crate::texture::Texture;

/// `floor_rough` of `sat_fast.rs` per lane: the truncation's indefinite
/// value stands for out-of-range and NaN lanes as there.
#[target_feature(enable = "avx2")]
#[inline]
fn floor_rough(x: __m256) -> __m256 {
    let f = _mm256_cvtepi32_ps(_mm256_cvttps_epi32(x));
    _mm256_sub_ps(
        f,
        _mm256_and_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(f, x), _mm256_set1_ps(1.0)),
    )
}

/// Half the bounding box's side along one axis from the two derivatives'
/// components on it, at least half a texel, as [`Footprint::half_box`].
#[target_feature(enable = "avx2")]
#[inline]
fn half(a: __m256, b: __m256) -> __m256 {
    let h = _mm256_mul_ps(
        _mm256_set1_ps(0.5),
        _mm256_add_ps(abs(clean(a)), abs(clean(b))),
    );
    _mm256_max_ps(h, _mm256_set1_ps(0.5))
}

/// Eight plans side by side; lane j is planned when bit j of `mask` is
/// set, and reads entry `at[4r + c][j]` (rows k0, k0 + 1, k1, k1 + 1 by
/// columns i0, i0 + 1, i1, i1 + 1) with weight `weight[3r' + c'][j]`
/// (wx[c'] · wy[r'] of `Plan`). A narrow lane reads the pair table at its
/// corners (`at[e]` for e in `CORNERS`) with weights `xy[j]`; when
/// every planned lane is narrow, the other entries of `at` and `weight`
/// are left as they were.
pub(super) struct Plans8 {
    pub(super) mask: i32,
    /// Bit j set when lane j is planned and narrow (the pair table's).
    pub(super) narrow: i32,
    /// Bit j set when lane j is minified.
    pub(super) minified: i32,
    pub(super) at: [[u32; 8]; 16],
    pub(super) weight: [[f32; 8]; 9],
    /// Lane j's weights as the pair table takes them (`sat_pairs::weights`).
    pub(super) xy: [[f32; 8]; 8],
    pub(super) area: [f32; 8],
}

impl Plans8 {
    pub(super) const NONE: Self = Self {
        mask: 0,
        narrow: 0,
        minified: 0,
        at: [[0; 8]; 16],
        weight: [[0.0; 8]; 9],
        xy: [[0.0; 8]; 8],
        area: [0.0; 8],
    };
}

/// The plans of eight footprints' bounding boxes into `p`, planned in the
/// lanes that are minified and take the one-pass path: there equal to
/// [`SumTable::plan`]. Needs a table of under 2³¹ entries.
#[target_feature(enable = "avx2")]
pub(super) fn plans8(table: &SumTable, wrap: Wrap, fps: &[Footprint; 8], p: &mut Plans8) {
    debug_assert!(table.sums.len() < 1 << 31);
    let [s, t, dx0, dx1, dy0, dy1] = fields(fps);
    let minified = minified([s, t, dx0, dx1, dy0, dy1]);
    let (hx, hy) = (half(dx0, dy0), half(dx1, dy1));
    let (mut x0, mut x1) = (_mm256_sub_ps(s, hx), _mm256_add_ps(s, hx));
    let (mut y0, mut y1) = (_mm256_sub_ps(t, hy), _mm256_add_ps(t, hy));
    if wrap == Wrap::Repeat {
        let (pw, ph) = (
            _mm256_set1_ps(table.width as f32),
            _mm256_set1_ps(table.height as f32),
        );
        let qx = _mm256_mul_ps(floor_rough(_mm256_div_ps(x0, pw)), pw);
        let qy = _mm256_mul_ps(floor_rough(_mm256_div_ps(y0, ph)), ph);
        (x0, x1) = (_mm256_sub_ps(x0, qx), _mm256_sub_ps(x1, qx));
        (y0, y1) = (_mm256_sub_ps(y0, qy), _mm256_sub_ps(y1, qy));
    }
    let ends = table.ends(wrap);
    let (wv, hv) = (
        _mm256_set1_ps(ends[0] as f32),
        _mm256_set1_ps(ends[1] as f32),
    );
    let zero = _mm256_setzero_ps();
    let inside = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GE_OQ>(x0, zero),
            _mm256_cmp_ps::<_CMP_GE_OQ>(y0, zero),
        ),
        _mm256_and_ps(
            _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_LE_OQ>(x1, wv),
                _mm256_cmp_ps::<_CMP_LE_OQ>(y1, hv),
            ),
            _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_GT_OQ>(x1, x0),
                _mm256_cmp_ps::<_CMP_GT_OQ>(y1, y0),
            ),
        ),
    );
    p.minified = _mm256_movemask_ps(minified);
    let mask = _mm256_movemask_ps(_mm256_and_ps(minified, inside));
    if mask == 0 {
        (p.mask, p.narrow) = (0, 0);
        return;
    }
    // Meaningful in the lanes inside only (truncations of [0, end]).
    let one = _mm256_set1_epi32(1);
    let i0 = _mm256_cvttps_epi32(x0);
    let i1 = _mm256_min_epi32(
        _mm256_cvttps_epi32(x1),
        _mm256_set1_epi32(ends[0] as i32 - 1),
    );
    let k0 = _mm256_cvttps_epi32(y0);
    let k1 = _mm256_min_epi32(
        _mm256_cvttps_epi32(y1),
        _mm256_set1_epi32(ends[1] as i32 - 1),
    );
    // span · 255 < 2³¹ ⟺ span ≤ 8 421 504.
    let span = _mm256_mullo_epi32(
        _mm256_sub_epi32(_mm256_add_epi32(i1, one), i0),
        _mm256_sub_epi32(_mm256_add_epi32(k1, one), k0),
    );
    let small = _mm256_cmpgt_epi32(_mm256_set1_epi32(8_421_505), span);
    let mask = mask & _mm256_movemask_ps(_mm256_castsi256_ps(small));
    let narrow = _mm256_cmpgt_epi32(_mm256_set1_epi32(NARROW_SPAN as i32 + 1), span);
    p.narrow = mask & _mm256_movemask_ps(_mm256_castsi256_ps(narrow));
    if mask == 0 {
        (p.mask, p.narrow) = (0, 0);
        return;
    }
    let (a0, a1) = (
        _mm256_sub_ps(x0, _mm256_cvtepi32_ps(i0)),
        _mm256_sub_ps(x1, _mm256_cvtepi32_ps(i1)),
    );
    let (b0, b1) = (
        _mm256_sub_ps(y0, _mm256_cvtepi32_ps(k0)),
        _mm256_sub_ps(y1, _mm256_cvtepi32_ps(k1)),
    );
    let stride = _mm256_set1_epi32(table.stride() as i32);
    let (r0, r1) = (k0, _mm256_add_epi32(k0, one));
    let (r2, r3) = (k1, _mm256_add_epi32(k1, one));
    let rows = [
        _mm256_mullo_epi32(r0, stride),
        _mm256_mullo_epi32(r1, stride),
        _mm256_mullo_epi32(r2, stride),
        _mm256_mullo_epi32(r3, stride),
    ];
    let cols = [i0, _mm256_add_epi32(i0, one), i1, _mm256_add_epi32(i1, one)];
    let sign = _mm256_set1_ps(-0.0);
    let one_f = _mm256_set1_ps(1.0);
    let wx = [_mm256_xor_ps(a0, sign), _mm256_sub_ps(one_f, a1), a1];
    let wy = [_mm256_xor_ps(b0, sign), _mm256_sub_ps(one_f, b1), b1];
    p.mask = mask;
    if mask & !p.narrow == 0 {
        // Narrow lanes only: the corners are all they read.
        for e in CORNERS {
            p.at[e] = lanes_i(_mm256_add_epi32(rows[e / 4], cols[e % 4]));
        }
    } else {
        for (e, at) in p.at.iter_mut().enumerate() {
            *at = lanes_i(_mm256_add_epi32(rows[e / 4], cols[e % 4]));
        }
        for (e, weight) in p.weight.iter_mut().enumerate() {
            *weight = lanes_f(_mm256_mul_ps(wx[e % 3], wy[e / 3]));
        }
    }
    if p.narrow != 0 {
        let z = _mm256_setzero_ps();
        p.xy = transpose8([z, wx[0], wx[1], wx[2], z, wy[0], wy[1], wy[2]]);
    }
    p.area = lanes_f(_mm256_mul_ps(_mm256_sub_ps(x1, x0), _mm256_sub_ps(y1, y0)));
}

/// Asks the cache for the entries the planned lanes will read.
#[target_feature(enable = "avx2")]
#[inline]
fn prefetch(table: &SumTable, p: &Plans8) {
    let sums = &table.sums;
    for j in 0..8 {
        if p.narrow >> j & 1 == 1 {
            for e in CORNERS {
                table.pairs.prefetch(p.at[e][j]);
            }
        } else if p.mask >> j & 1 == 1 {
            for at in &p.at {
                super::prefetch(sums.as_ptr().wrapping_add(at[j] as usize));
            }
        }
    }
}

/// Entry `e` of planned lanes a (low half) and b (high half) of `p`.
#[target_feature(enable = "avx2")]
#[inline]
fn entries(sums: &[[u32; 4]], p: &Plans8, e: usize, a: usize, b: usize) -> __m256i {
    let (ea, eb) = (p.at[e][a] as usize, p.at[e][b] as usize);
    debug_assert!(ea < sums.len() && eb < sums.len());
    // SAFETY: a planned lane's entries lie in the table (its box is inside
    // the texture or, for repeat, its padding, so columns ≤ width + pad and
    // rows ≤ height + pad); loadu has no alignment need.
    unsafe {
        let base = sums.as_ptr();
        _mm256_inserti128_si256::<1>(
            _mm256_castsi128_si256(_mm_loadu_si128(base.add(ea).cast::<__m128i>())),
            _mm_loadu_si128(base.add(eb).cast::<__m128i>()),
        )
    }
}

/// Row r's entries at columns 1..4 less the one at column 0, lanes a, b.
#[target_feature(enable = "avx2")]
#[inline]
fn row_less_first(sums: &[[u32; 4]], p: &Plans8, r: usize, a: usize, b: usize) -> [__m256i; 3] {
    let first = entries(sums, p, 4 * r, a, b);
    [
        _mm256_sub_epi32(entries(sums, p, 4 * r + 1, a, b), first),
        _mm256_sub_epi32(entries(sums, p, 4 * r + 2, a, b), first),
        _mm256_sub_epi32(entries(sums, p, 4 * r + 3, a, b), first),
    ]
}

/// Lane `pick`'s values of `v` (lanes a four times, then b four times).
#[target_feature(enable = "avx2")]
#[inline]
fn spread(v: &[f32; 8], pick: __m256i) -> __m256 {
    // SAFETY: `v` is eight f32, 32 bytes; loadu has no alignment need.
    _mm256_permutevar8x32_ps(unsafe { _mm256_loadu_ps(v.as_ptr()) }, pick)
}

/// The rounded colours of planned lanes a and b of `p` (a = b is fine):
/// `weigh` of `sat_fast.rs` and `mean_of`, per lane, two lanes a vector.
#[target_feature(enable = "avx2")]
#[inline]
fn colour_pair(sums: &[[u32; 4]], p: &Plans8, a: usize, b: usize) -> [[u8; 3]; 2] {
    let pick = _mm256_setr_epi32(
        a as i32, a as i32, a as i32, a as i32, b as i32, b as i32, b as i32, b as i32,
    );
    let bottom = row_less_first(sums, p, 0, a, b);
    let mut acc = _mm256_setzero_ps();
    for r in 0..3 {
        let this = row_less_first(sums, p, r + 1, a, b);
        for c in 0..3 {
            // Exact box sum [i0, cx) × [k0, cy), under 2³¹.
            let d = _mm256_cvtepi32_ps(_mm256_sub_epi32(this[c], bottom[c]));
            acc = _mm256_add_ps(acc, _mm256_mul_ps(spread(&p.weight[3 * r + c], pick), d));
        }
    }
    let m = _mm256_add_ps(
        _mm256_div_ps(acc, spread(&p.area, pick)),
        _mm256_set1_ps(0.5),
    );
    let m = _mm256_min_ps(_mm256_max_ps(m, _mm256_setzero_ps()), _mm256_set1_ps(255.0));
    let v = lanes_i(_mm256_cvttps_epi32(m));
    [
        [v[0] as u8, v[1] as u8, v[2] as u8],
        [v[4] as u8, v[5] as u8, v[6] as u8],
    ]
}

/// The rounded colour of narrow lane j of `p`: the pair table's weighing
/// and `mean_of` of `sat_fast.rs`.
#[target_feature(enable = "avx2")]
#[inline]
fn narrow_colour(table: &SumTable, p: &Plans8, j: usize) -> [u8; 3] {
    let at = CORNERS.map(|e| p.at[e][j]);
    // SAFETY: the CPU has AVX2 (this function's feature); a planned lane's
    // corners and the entries right of them lie in the table (see
    // `entries`).
    let acc = unsafe { weigh8(&table.pairs.entries, at, &p.xy[j]) };
    let m = _mm_add_ps(_mm_div_ps(acc, _mm_set1_ps(p.area[j])), _mm_set1_ps(0.5));
    // As `clamp` then `as u8`: NaN (max takes the second operand) to 0.
    let m = _mm_min_ps(_mm_max_ps(m, _mm_setzero_ps()), _mm_set1_ps(255.0));
    let v = _mm_cvttps_epi32(m);
    let bytes = _mm_packus_epi16(_mm_packs_epi32(v, v), v);
    let [r, g, b, _] = _mm_cvtsi128_si32(bytes).to_le_bytes();
    [r, g, b]
}

/// The bilinear colours of lanes `lanes` (a bit mask) of `f` into `o`:
/// one group of eight through the bilinear batch, unused slots filled
/// with a copy.
#[target_feature(enable = "avx2")]
#[inline(never)]
fn bilinear_lanes(tex: &Texture, wrap: Wrap, f: &[Footprint], lanes: i32, o: &mut [[u8; 3]]) {
    let mut group = [f[lanes.trailing_zeros() as usize]; 8];
    let mut at = [0usize; 8];
    let mut n = 0;
    for j in bits(lanes) {
        (at[n], group[n]) = (j, f[j]);
        n += 1;
    }
    let mut colours = [[0u8; 3]; 8];
    bilinear_many(tex, wrap, &group, &mut colours);
    for (&j, c) in at[..n].iter().zip(colours) {
        o[j] = c;
    }
}

/// Plans eight footprints and asks for their entries.
#[target_feature(enable = "avx2")]
#[inline]
fn plan_ahead(table: &SumTable, wrap: Wrap, fps: &[Footprint], p: &mut Plans8) {
    let f: &[Footprint; 8] = fps.try_into().unwrap_or_else(|_| unreachable!());
    plans8(table, wrap, f, p);
    prefetch(table, p);
}

/// `out[i]` = the `sat` colour of `fps[i]`: planned lanes here, eight
/// magnified ones by the bilinear batch, the others (and the last few) by
/// `scalar`. Needs a table of under 2³¹ entries.
#[target_feature(enable = "avx2")]
pub(super) fn sample_batch8(
    table: &SumTable,
    tex: &Texture,
    wrap: Wrap,
    fps: &[Footprint],
    out: &mut [[u8; 3]],
    scalar: impl Fn(&Footprint) -> [u8; 3],
) {
    let n = fps.len().min(out.len());
    let (fps, out) = (&fps[..n], &mut out[..n]);
    let sums = &table.sums[..];
    let chunks = n / 8;
    let mut slots = [Plans8::NONE, Plans8::NONE];
    if chunks > 0 {
        plan_ahead(table, wrap, &fps[..8], &mut slots[0]);
    }
    for k in 0..chunks {
        let [a, b] = &mut slots;
        let (p, next) = if k % 2 == 0 { (&*a, b) } else { (&*b, a) };
        if k + 1 < chunks {
            plan_ahead(table, wrap, &fps[8 * k + 8..8 * k + 16], next);
        }
        let (f, o) = (&fps[8 * k..8 * k + 8], &mut out[8 * k..8 * k + 8]);
        if p.minified == 0 {
            bilinear_many(tex, wrap, f, o);
            continue;
        }
        // Narrow lanes one by one, wide ones two to a vector (a lone one
        // twice over), the rest by the scalar path.
        for j in bits(p.narrow) {
            o[j] = narrow_colour(table, p, j);
        }
        let mut wide = bits(p.mask & !p.narrow);
        while let Some(ja) = wide.next() {
            let jb = wide.next().unwrap_or(ja);
            [o[ja], o[jb]] = colour_pair(sums, p, ja, jb);
        }
        let mut rest = !p.mask & 0xFF;
        let magnified = !p.minified & 0xFF;
        if magnified.count_ones() >= 2 {
            bilinear_lanes(tex, wrap, f, magnified, o);
            rest &= !magnified;
        }
        for j in bits(rest) {
            o[j] = scalar(&f[j]);
        }
    }
    for (o, fp) in out[8 * chunks..].iter_mut().zip(&fps[8 * chunks..]) {
        *o = scalar(fp);
    }
}

#[cfg(test)]
mod tests {
    use super::{Plans8, plans8};
    use crate::sample::{Footprint, SumTable, xorshift};
    use crate::scene::Wrap;
    use crate::texture::Texture;

    #[test]
    fn eight_lane_plans_equal_the_scalar_ones() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || xorshift(&mut x);
        let texels: Vec<[u8; 3]> = (0..601 * 457).map(|_| [7, 100, 250]).collect();
        let table = SumTable::new(&Texture::from_top_rows(601, 457, &texels).unwrap());
        let odd = [
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            0.0,
            -0.0,
            1.0,
            1e7,
            -3e9,
            0.5,
        ];
        let value = |r: u64, scale: f32| -> f32 {
            if r.is_multiple_of(13) {
                odd[(r >> 8) as usize % odd.len()]
            } else {
                ((r >> 16) % 100_000) as f32 / 100_000.0 * scale - scale * 0.25
            }
        };
        let (mut planned, mut none, mut narrow) = (0, 0, 0);
        for round in 0..4000 {
            let wrap = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror][round % 3];
            let fps: [Footprint; 8] = std::array::from_fn(|_| {
                let scale = [2.0, 10.0, 60.0, 150.0][(next() % 4) as usize];
                Footprint {
                    s: value(next(), 800.0),
                    t: value(next(), 600.0),
                    d_dx: [value(next(), scale), value(next(), scale)],
                    d_dy: [value(next(), scale), value(next(), scale)],
                }
            });
            // SAFETY: the CPU has AVX2 (checked above); the table is small.
            let mut p = Plans8::NONE;
            unsafe { plans8(&table, wrap, &fps, &mut p) };
            for (j, fp) in fps.iter().enumerate() {
                let scalar = table.plan(wrap, fp).filter(|_| fp.is_minified());
                let Some(b) = scalar else {
                    assert_eq!(
                        p.mask >> j & 1,
                        0,
                        "{fp:?} {wrap:?}: planned, not so in scalar"
                    );
                    none += 1;
                    continue;
                };
                assert_eq!(
                    p.mask >> j & 1,
                    1,
                    "{fp:?} {wrap:?}: not planned, {b:?} in scalar"
                );
                planned += 1;
                for r in 0..4 {
                    for c in 0..4 {
                        if b.narrow && (r % 2 == 1 || c % 2 == 1) {
                            continue;
                        }
                        assert_eq!(p.at[4 * r + c][j], b.rows[r] + b.cols[c], "{fp:?}");
                    }
                }
                if !b.narrow {
                    for r in 0..3 {
                        for c in 0..3 {
                            let w = b.wx[c] * b.wy[r];
                            assert_eq!(p.weight[3 * r + c][j].to_bits(), w.to_bits(), "{fp:?}");
                        }
                    }
                }
                assert_eq!(p.area[j].to_bits(), b.area.to_bits(), "{fp:?}");
                assert_eq!(p.narrow >> j & 1 == 1, b.narrow, "{fp:?}");
                if b.narrow {
                    narrow += 1;
                    let want = crate::sample::sat_pairs::weights(&b);
                    assert_eq!(p.xy[j].map(f32::to_bits), want.map(f32::to_bits), "{fp:?}");
                }
            }
        }
        assert!(
            planned > 5000 && none > 5000 && narrow > 1000 && planned - narrow > 1000,
            "{planned} planned ({narrow} narrow), {none} not"
        );
    }
}
