//! What the vector paths share: the one CPU-feature check ([`avx2`]),
//! prefetching, the count of magnified footprints, and (x86-64) the
//! eight-lane helpers of `lanes` and the colour words of `rgb`.

#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes;
#[cfg(target_arch = "x86_64")]
pub(crate) mod rgb;

/// Asks the cache for the line holding `p`: only a hint, which reads
/// nothing and cannot fault, so any address will do (none is
/// dereferenced). Nothing off x86-64.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: SSE is part of x86-64's baseline, and a prefetch reads
        // nothing: any address is sound.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Whether the CPU has AVX2: the one check before every vector path
/// (std caches the answer, so it is a load and a test).
#[inline(always)]
pub(crate) fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The group a vector batch path takes at once: eight with AVX2, else one
/// (see [`Kernel::lanes`](crate::sample::tables::Kernel::lanes)).
#[inline]
pub(crate) fn batch_lanes() -> usize {
    if avx2() { 8 } else { 1 }
}

/// How many of `fps` are not [`is_minified`](super::Footprint::is_minified)
/// (the frame's count of magnified samples), eight at a time with AVX2.
#[must_use]
pub(crate) fn count_magnified(fps: &[super::Footprint]) -> usize {
    let mut rest = fps;
    let mut count = 0;
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        let groups = fps.chunks_exact(8);
        rest = groups.remainder();
        for g in groups {
            let g: &[super::Footprint; 8] = g.try_into().unwrap_or_else(|_| unreachable!());
            // SAFETY: the CPU has AVX2 (checked just now).
            count += 8 - unsafe { lanes::count_minified(g) };
        }
    }
    count + rest.iter().filter(|fp| !fp.is_minified()).count()
}

/// For the unit tests that compare a vector path with its definition:
/// fails, saying why, on a CPU without AVX2, rather than letting the test
/// pass without comparing anything.
#[cfg(test)]
#[track_caller]
pub(crate) fn require_avx2() {
    assert!(
        avx2(),
        "this test compares an AVX2 path with its definition and needs a CPU with AVX2; \
         skip it there with `--skip avx2`"
    );
}

#[cfg(test)]
mod tests {
    use super::count_magnified;
    use crate::sample::Footprint;
    use crate::sample::testing::unit_f32;

    /// The count is the one-at-a-time count: whole groups and the rest,
    /// derivatives either side of one texel, NaN and infinite fields.
    #[test]
    fn avx2_count_magnified_counts_what_is_minified_refuses() {
        super::require_avx2();
        let mut x = 0x0123_4567_89ab_cdef_u64;
        let odd = [f32::NAN, f32::INFINITY, -f32::INFINITY, 1.0, -1.0, 0.0];
        let fps: Vec<Footprint> = (0..203)
            .map(|k| {
                let mut d = || unit_f32(&mut x) * 2.4 - 1.2;
                let mut fp = Footprint {
                    s: d() * 50.0,
                    t: d() * 50.0,
                    d_dx: [d(), d()],
                    d_dy: [d(), d()],
                };
                match k % 11 {
                    2 => fp.s = odd[k % odd.len()],
                    5 => fp.d_dx[1] = odd[k % odd.len()],
                    7 => fp.d_dy[0] = odd[(k + 3) % odd.len()],
                    9 => fp.t = odd[(k + 1) % odd.len()],
                    _ => {}
                }
                fp
            })
            .collect();
        let (mut magnified, mut minified) = (false, false);
        for len in [0, 1, 7, 8, 9, 16, 63, 64, 203] {
            let want = fps[..len].iter().filter(|fp| !fp.is_minified()).count();
            magnified |= want > 0;
            minified |= len > 0 && want < len;
            assert_eq!(count_magnified(&fps[..len]), want, "len {len}");
        }
        assert!(
            magnified && minified,
            "the set holds magnified and minified footprints"
        );
    }
}
