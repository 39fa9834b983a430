//! The `sat` filter eight footprints at a time with AVX2, taken when the
//! CPU has it (detected at run time). Plans are made lane by lane with the
//! operations of [`SumTable::plan`] and weighed one at a time by
//! `weigh_at8` of `weigh.rs`, so every colour equals the scalar path's
//! bit for bit, and divided, rounded and packed eight at a time.
//! The next eight are planned (and their table lines asked for) before
//! these are weighed. Eight magnified lanes go to the bilinear batch, and
//! so do two or more of a group as one padded group; other lanes without
//! a plan (a lone magnified one, past an edge, too large) go to the scalar
//! path.

mod weigh;

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::Wrap;
use super::super::bilinear::bilinear_many;
use super::super::footprint::Footprint;
use super::super::simd::lanes::{abs, bits, clean, fields, lanes_f, lanes_i, minified};
use super::super::simd::rgb::{place, store_rgb};
use super::plan::ENTRY;
use super::table::SumTable;
use crate::texture::Texture;
pub(crate) use weigh::weigh_at8;

/// `floor_rough` of `plan.rs` per lane: the truncation's indefinite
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
/// set, and then holds `Plan::at` in bytes (32 × the entry offsets) in
/// `at[·][j]`, the weights of `plan::weights` in `w[·][j]` and the
/// area in `area[j]`; when its bit in `seams` is set, `Plan::seams` in
/// bits j (columns) and 8 + j (rows) of `seams` and `Plan::extra` in
/// bytes in `extra[·][j]`.
pub(crate) struct Plans8 {
    pub(crate) mask: i32,
    /// Bit j set when lane j is minified.
    pub(crate) minified: i32,
    pub(crate) seams: i32,
    pub(crate) at: [[u32; 8]; 4],
    pub(crate) extra: [[u32; 8]; 5],
    pub(crate) w: [[f32; 8]; 6],
    pub(crate) area: [f32; 8],
}

// Offsets in bytes are made by a shift of 5.
const _: () = assert!(ENTRY == 1 << 5);

impl Plans8 {
    /// `Plan::seams` of lane j.
    #[inline]
    pub(crate) fn lane_seams(&self, j: usize) -> u8 {
        (self.seams >> j & 1 | (self.seams >> (8 + j) & 1) << 1) as u8
    }

    pub(crate) const NONE: Self = Self {
        mask: 0,
        minified: 0,
        seams: 0,
        at: [[0; 8]; 4],
        extra: [[0; 8]; 5],
        w: [[0.0; 8]; 6],
        area: [0.0; 8],
    };
}

/// The plans of eight footprints' bounding boxes into `p`, planned in the
/// lanes that are minified and take the one-pass path: there equal to
/// [`SumTable::plan`]. Needs a table of under 2²⁷ entries.
#[target_feature(enable = "avx2")]
pub(crate) fn plans8(table: &SumTable, wrap: Wrap, fps: &[Footprint; 8], p: &mut Plans8) {
    debug_assert!(table.sums.len() < 1 << 27);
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
        (p.mask, p.seams) = (0, 0);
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
    p.mask = mask & _mm256_movemask_ps(_mm256_castsi256_ps(small));
    if p.mask == 0 {
        p.seams = 0;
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
    // Past the table: a period back (as `plan_inside`).
    let (tw, th) = (table.width as i32, table.height as i32);
    let sx = _mm256_cmpgt_epi32(i1, _mm256_set1_epi32(tw + table.pad[0] as i32 - 1));
    let sy = _mm256_cmpgt_epi32(k1, _mm256_set1_epi32(table.rows() as i32 - 1));
    let i1 = _mm256_sub_epi32(i1, _mm256_and_si256(sx, _mm256_set1_epi32(tw)));
    let k1 = _mm256_sub_epi32(k1, _mm256_and_si256(sy, _mm256_set1_epi32(th)));
    // Bytes a row of entries; a table under 2²⁷ entries keeps every byte
    // offset under 2³², so u32 (and lane) arithmetic does not wrap.
    let row_bytes = table.stride() * ENTRY as u32;
    let stride = _mm256_set1_epi32(row_bytes as i32);
    let (r0, r1) = (
        _mm256_mullo_epi32(k0, stride),
        _mm256_mullo_epi32(k1, stride),
    );
    let (c0, c1) = (_mm256_slli_epi32::<5>(i0), _mm256_slli_epi32::<5>(i1));
    p.at[0] = lanes_i(_mm256_add_epi32(r0, c0));
    p.at[1] = lanes_i(_mm256_add_epi32(r0, c1));
    p.at[2] = lanes_i(_mm256_add_epi32(r1, c0));
    p.at[3] = lanes_i(_mm256_add_epi32(r1, c1));
    p.seams = (_mm256_movemask_ps(_mm256_castsi256_ps(sx)) & p.mask)
        | (_mm256_movemask_ps(_mm256_castsi256_ps(sy)) & p.mask) << 8;
    if p.seams != 0 {
        let (cw, rh) = (
            _mm256_set1_epi32(tw * ENTRY as i32),
            // Past 2³¹ for large tables: the lanes take the u32's bits.
            _mm256_set1_epi32((table.height * row_bytes) as i32),
        );
        p.extra[0] = lanes_i(_mm256_add_epi32(r0, cw));
        p.extra[1] = lanes_i(_mm256_add_epi32(r1, cw));
        p.extra[2] = lanes_i(_mm256_add_epi32(rh, c0));
        p.extra[3] = lanes_i(_mm256_add_epi32(rh, c1));
        p.extra[4] = lanes_i(_mm256_add_epi32(rh, cw));
    }
    let sign = _mm256_set1_ps(-0.0);
    let one_f = _mm256_set1_ps(1.0);
    p.w[0] = lanes_f(_mm256_xor_ps(a0, sign));
    p.w[1] = lanes_f(_mm256_sub_ps(one_f, a1));
    p.w[2] = lanes_f(a1);
    p.w[3] = lanes_f(_mm256_xor_ps(b0, sign));
    p.w[4] = lanes_f(_mm256_sub_ps(one_f, b1));
    p.w[5] = lanes_f(b1);
    p.area = lanes_f(_mm256_mul_ps(_mm256_sub_ps(x1, x0), _mm256_sub_ps(y1, y0)));
}

/// Asks the cache for the entries the planned lanes will read.
#[target_feature(enable = "avx2")]
#[inline]
fn prefetch(table: &SumTable, p: &Plans8) {
    for j in bits(p.mask) {
        for at in &p.at {
            table.prefetch_corner(at[j] as usize);
        }
    }
}

/// The sums (r, g, b, 0) of planned lane j of `p` by `weigh_at8`, `SEAMS`
/// when the lane reads across seams.
#[target_feature(enable = "avx2")]
#[inline]
fn sums<const SEAMS: bool>(table: &SumTable, p: &Plans8, j: usize) -> __m128 {
    let at = [p.at[0][j], p.at[1][j], p.at[2][j], p.at[3][j]].map(|a| a as usize);
    let w = [
        p.w[0][j], p.w[1][j], p.w[2][j], p.w[3][j], p.w[4][j], p.w[5][j],
    ];
    let (seams, extra) = if SEAMS {
        let e = |k: usize| p.extra[k][j] as usize;
        (p.lane_seams(j), [e(0), e(1), e(2), e(3), e(4)])
    } else {
        (0, [0; 5])
    };
    // SAFETY: the CPU has AVX2 (this function's feature); a planned lane's
    // corners and extra entries, and the entries right of them, lie in the
    // table (its box is inside the texture or, for repeat, its padding and
    // a period more, read a period back).
    unsafe { weigh_at8::<SEAMS>(&table.sums, at, seams, extra, w) }
}

/// The rounded colours of eight lanes, `acc[j]` the sums (r, g, b, 0) of
/// lane j: `mean_of` of `plan.rs` (a quotient in f32, plus a half, clamped
/// and truncated) on each value.
#[target_feature(enable = "avx2")]
#[inline]
fn finish8(acc: [__m128; 8], area: &[f32; 8], o: &mut [[u8; 3]; 8]) {
    // Lanes j and j + 4 side by side, then the channels gathered:
    // r = [r0 r1 r2 r3 | r4 r5 r6 r7], likewise g and b.
    let pair = |j: usize| _mm256_set_m128(acc[j + 4], acc[j]);
    let (a0, a1, a2, a3) = (pair(0), pair(1), pair(2), pair(3));
    let (lo01, lo23) = (_mm256_unpacklo_ps(a0, a1), _mm256_unpacklo_ps(a2, a3));
    let (hi01, hi23) = (_mm256_unpackhi_ps(a0, a1), _mm256_unpackhi_ps(a2, a3));
    let r = _mm256_shuffle_ps::<0x44>(lo01, lo23);
    let g = _mm256_shuffle_ps::<0xEE>(lo01, lo23);
    let b = _mm256_shuffle_ps::<0x44>(hi01, hi23);
    // SAFETY: eight f32; loadu has no alignment need.
    let area = unsafe { _mm256_loadu_ps(area.as_ptr()) };
    let byte = |c: __m256| {
        let m = _mm256_add_ps(_mm256_div_ps(c, area), _mm256_set1_ps(0.5));
        // As `clamp` then `as u8`: NaN (max takes the second operand) to 0.
        let m = _mm256_min_ps(_mm256_max_ps(m, _mm256_setzero_ps()), _mm256_set1_ps(255.0));
        _mm256_cvttps_epi32(m)
    };
    let words = _mm256_or_si256(
        _mm256_or_si256(byte(r), place(byte(g), 1)),
        place(byte(b), 2),
    );
    store_rgb(words, o);
}

/// [`sums`] of a lane that reads across seams (rare: kept out of the
/// common loop).
#[target_feature(enable = "avx2")]
#[inline(never)]
fn sums_across(table: &SumTable, p: &Plans8, j: usize) -> __m128 {
    sums::<true>(table, p, j)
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
/// `scalar`. Needs a table of under 2²⁷ entries.
#[target_feature(enable = "avx2")]
pub(crate) fn sample_batch8(
    table: &SumTable,
    tex: &Texture,
    wrap: Wrap,
    fps: &[Footprint],
    out: &mut [[u8; 3]],
    scalar: impl Fn(&Footprint) -> [u8; 3],
) {
    let n = fps.len().min(out.len());
    let (fps, out) = (&fps[..n], &mut out[..n]);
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
        let across = (p.seams | p.seams >> 8) & 0xFF;
        debug_assert_eq!(across & !p.mask, 0, "seams of lanes not planned");
        // The planned lanes' colours eight at a time; those without a plan
        // (zero sums here) are written over below. (Whole groups without
        // seams, the common case, fill the sums without a loop's branches.)
        let acc = if p.mask & !across == 0xFF {
            std::array::from_fn(|j| sums::<false>(table, p, j))
        } else {
            let mut acc = [_mm_setzero_ps(); 8];
            for j in bits(p.mask & !across) {
                acc[j] = sums::<false>(table, p, j);
            }
            for j in bits(across) {
                acc[j] = sums_across(table, p, j);
            }
            acc
        };
        let o8: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        finish8(acc, &p.area, o8);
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
    use super::{Plans8, SumTable, Wrap, plans8, sample_batch8};
    use crate::sample::testing::{random_texture, unit_f32, xorshift};
    use crate::sample::{Footprint, Sat, Tables};
    use crate::scene::Filter;
    use crate::texture::Texture;

    /// Groups whose eight lanes are all planned, without seams (the common
    /// case of `finish8`, no lane written over after it): their colours
    /// are the scalar path's, for random texels, boxes and areas in every
    /// wrap.
    #[test]
    fn avx2_whole_planned_groups_equal_single_samples() {
        crate::sample::simd::require_avx2();
        let mut x = 0x51f1_5eed_u64;
        let tables = Tables::for_filter(random_texture(101, 83, &mut x), Filter::SAT);
        let table = tables.sat.as_ref().expect("a SAT filter's tables");
        let mut whole = 0;
        for round in 0..600 {
            let wrap = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror][round % 3];
            let fps: Vec<Footprint> = (0..64)
                .map(|_| {
                    let size = 1.2 + 9.0 * unit_f32(&mut x);
                    Footprint {
                        s: 15.0 + 70.0 * unit_f32(&mut x),
                        t: 15.0 + 50.0 * unit_f32(&mut x),
                        d_dx: [size, size * (unit_f32(&mut x) - 0.5)],
                        d_dy: [size * (unit_f32(&mut x) - 0.5), size],
                    }
                })
                .collect();
            let mut p = Plans8::NONE;
            for g in fps.chunks_exact(8) {
                // SAFETY: the CPU has AVX2 (checked above); the table is small.
                unsafe { plans8(table, wrap, g.try_into().unwrap(), &mut p) };
                whole += usize::from(p.mask == 0xFF && p.seams == 0);
            }
            let mut out = vec![[0u8; 3]; fps.len()];
            let scalar = |fp: &Footprint| tables.sample(&Sat, wrap, fp);
            // SAFETY: as above.
            unsafe { sample_batch8(table, &tables.texture, wrap, &fps, &mut out, scalar) };
            for (fp, got) in fps.iter().zip(&out) {
                assert_eq!(*got, tables.sample(&Sat, wrap, fp), "{wrap:?} {fp:?}");
            }
        }
        assert!(whole > 2000, "{whole} whole planned groups");
    }

    #[test]
    fn avx2_plans_equal_the_scalar_ones() {
        crate::sample::simd::require_avx2();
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
        let (mut planned, mut none, mut crossed) = (0, 0, 0);
        let mut p = Plans8::NONE;
        for round in 0..4000 {
            let wrap = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror][round % 3];
            let fps: [Footprint; 8] = std::array::from_fn(|_| {
                let scale = [2.0, 10.0, 60.0, 150.0, 500.0][(next() % 5) as usize];
                Footprint {
                    s: value(next(), 800.0),
                    t: value(next(), 600.0),
                    d_dx: [value(next(), scale), value(next(), scale)],
                    d_dy: [value(next(), scale), value(next(), scale)],
                }
            });
            // SAFETY: the CPU has AVX2 (checked above); the table is small.
            // One `p` for all rounds, as the batch reuses its two: nothing
            // of an earlier round may show through.
            unsafe { plans8(&table, wrap, &fps, &mut p) };
            let planned_lanes = p.mask | p.mask << 8;
            assert_eq!(p.seams & !planned_lanes, 0, "seams of lanes not planned");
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
                assert_eq!(p.at.map(|a| a[j] / 32), b.at, "{fp:?}");
                let seams = p.lane_seams(j);
                assert_eq!(seams, b.seams, "{fp:?}");
                if seams != 0 {
                    crossed += 1;
                    assert_eq!(p.extra.map(|a| a[j] / 32), b.extra, "{fp:?}");
                }
                let w = crate::sample::sat::plan::weights(&b);
                assert_eq!(p.w.map(|v| v[j].to_bits()), w.map(f32::to_bits), "{fp:?}");
                assert_eq!(p.area[j].to_bits(), b.area.to_bits(), "{fp:?}");
            }
        }
        assert!(
            planned > 5000 && none > 5000 && crossed > 200,
            "{planned} planned ({crossed} across seams), {none} not"
        );
    }
}
