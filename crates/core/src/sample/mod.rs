//! Texture filters (thesis §5) behind one interface: a [`Sampler`] takes the
//! pixel's [`Footprint`] and the texture with its prefiltered tables
//! ([`Tables`]) and returns a colour. [`Tables::sample`] filters in the
//! tables' colour space (RGB, or linear light and U\*V\*W\* through
//! [`Wide`]).
//!
//! Footprints are in texel units of the layer (s·W, t·H after repeat and
//! flip); texel centres are at half-integers. Colour arithmetic is fixed
//! point where it can be: bilinear weights are 8-bit fractions (x/256),
//! products are summed in u32 and rounded once, so a constant texture comes
//! back exactly. Table filters sum integers exactly and divide once.
//!
//! Degenerate footprints: non-finite derivatives count as zero (the pixel
//! is treated as magnified) and derivatives are clamped to
//! [`MAX_FOOTPRINT`] texels, so every filter returns a finite colour within
//! the texture's range for any input. At magnification (a footprint under
//! one texel) every filter reconstructs bilinearly.

mod adaptive;
mod auto;
mod bilinear;
#[cfg(target_arch = "x86_64")]
mod bilinear8;
mod ewa;
#[cfg(target_arch = "x86_64")]
mod ewa8;
#[cfg(target_arch = "x86_64")]
mod ewa_batch8;
mod filter;
mod kernel;
#[cfg(target_arch = "x86_64")]
mod lanes8;
mod mip;
mod pieces;
mod point;
mod repeated;
mod sat;
#[cfg(target_arch = "x86_64")]
mod sat8;
mod sat_fast;
mod supersample;
mod wide;

pub use adaptive::{MAX_STRIPS, SatAdaptive, TOLERANCE};
pub use auto::{ANISOTROPIC, Auto, FITS, STRONG, WIDE};
pub use bilinear::Bilinear;
pub(crate) use bilinear::{bilinear, bilinear_many, bilinear_mean};
pub use ewa::{Ewa, MAX_ANISOTROPY, WEIGHTS};
pub use filter::{Filter, FilterSpace, Level, MAX_SUPERSAMPLES, Order, Samples, Wrap};
pub(crate) use filter::{Needs, WithSampler};
pub(crate) use kernel::Kernel;
pub use mip::{MipPyramid, Trilinear};
pub use point::Point;
pub use repeated::{MAX_WIDTH, Repeated, RepeatedTable, pad};
pub use sat::{PAD, Sat, SumTable};
pub use supersample::{Jitter, Super};
pub use wide::Wide;

use crate::texture::Texture;

/// Largest footprint side considered, in texels; larger derivatives are
/// clamped to it (a footprint this wide averages any texture to its mean).
pub const MAX_FOOTPRINT: f32 = 1.0e6;

/// A texture and the prefiltered tables its filters need; `prepare`
/// builds only the tables the scene's filter reads.
#[derive(Clone, Debug)]
pub struct Tables {
    /// The texels.
    pub texture: Texture,
    /// Williams's pyramid, for `trilinear` and `ewa`.
    pub mips: Option<MipPyramid>,
    /// Crow's summed-area table, for `sat` and `sat-adaptive`.
    pub sat: Option<SumTable>,
    /// Heckbert's n-fold integrated tables for `ri2`–`ri4`, one per wrap
    /// mode asked for.
    pub repeated: Vec<RepeatedTable>,
    /// For filtering in a space other than RGB: the working values' tables
    /// (the fields above then hold the texture alone).
    pub wide: Option<Box<Wide>>,
}

impl Tables {
    /// The texture with the tables `filter` needs, for layers that wrap
    /// by repeat, filtering in RGB.
    #[must_use]
    pub fn for_filter(texture: Texture, filter: Filter) -> Self {
        Self::for_layers(texture, filter, FilterSpace::Rgb, &[Wrap::Repeat])
    }

    /// The texture with the tables `filter` needs in `space` for layers
    /// wrapping by each of `wraps` (only repeated integration depends on
    /// the mode).
    #[must_use]
    pub fn for_layers(
        texture: Texture,
        filter: Filter,
        space: FilterSpace,
        wraps: &[Wrap],
    ) -> Self {
        let needs = filter.needs();
        let mut tables = if space == FilterSpace::Rgb {
            let mips = needs.mips.then(|| MipPyramid::new(&texture));
            Self::with_mips(texture, needs, mips)
        } else {
            let wide = Wide::new(&texture, needs, space);
            let mut tables = Self::with_mips(texture, Needs::default(), None);
            tables.wide = Some(Box::new(wide));
            tables
        };
        for &w in wraps {
            tables.add_wrap(filter, w);
        }
        tables
    }

    /// `texture` with `mips` and the summed-area table if the filter
    /// `needs` it.
    fn with_mips(texture: Texture, needs: Needs, mips: Option<MipPyramid>) -> Self {
        let sat = needs.sat.then(|| SumTable::new(&texture));
        Self {
            texture,
            mips,
            sat,
            repeated: Vec::new(),
            wide: None,
        }
    }

    /// The space the tables filter in.
    #[must_use]
    pub fn space(&self) -> FilterSpace {
        self.wide.as_ref().map_or(FilterSpace::Rgb, |w| w.space)
    }

    /// Adds what `filter` needs for a layer wrapping by `wrap`, if missing:
    /// the repeated-integration table padded for that mode.
    pub fn add_wrap(&mut self, filter: Filter, wrap: Wrap) {
        if let Some(wide) = &mut self.wide {
            wide.high.add_wrap(filter, wrap);
            wide.low.add_wrap(filter, wrap);
            return;
        }
        let Some(order) = filter.needs().repeated else {
            return;
        };
        if self.repeated.iter().any(|t| t.wrap() == wrap) {
            return;
        }
        let mips = self
            .mips
            .get_or_insert_with(|| MipPyramid::new(&self.texture));
        let table = RepeatedTable::new(&self.texture, mips, order, wrap);
        self.repeated.push(table);
    }

    /// `sampler`'s colour over `fp`, filtered in the tables' space (see
    /// [`Tables::sample_batch`]).
    pub fn sample<S: Sampler>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        match &self.wide {
            None => Kernel::sample(sampler, self, wrap, fp),
            Some(wide) => wide.sample(sampler, wrap, fp),
        }
    }

    /// `sampler`'s value over `fp` before its final rounding, per channel
    /// in 8-bit units (0 to 255), for tables that filter in RGB; `None`
    /// for tables in another space, whose values are working values (see
    /// [`Wide`]).
    #[must_use]
    pub fn mean<S: Sampler>(&self, sampler: &S, wrap: Wrap, fp: &Footprint) -> Option<[f32; 3]> {
        self.wide
            .is_none()
            .then(|| Kernel::mean(sampler, self, wrap, fp))
    }

    /// `out[i]` = `sampler`'s colour over `fps[i]`, filtered in the
    /// tables' space.
    pub fn sample_batch<S: Sampler>(
        &self,
        sampler: &S,
        wrap: Wrap,
        fps: &[Footprint],
        out: &mut [[u8; 3]],
    ) {
        match &self.wide {
            None => Kernel::sample_batch(sampler, self, wrap, fps, out),
            Some(wide) => {
                for (o, fp) in out.iter_mut().zip(fps) {
                    *o = wide.sample(sampler, wrap, fp);
                }
            }
        }
    }
}

/// A derivative with non-finite components as 0 and each component
/// clamped to ±[`MAX_FOOTPRINT`].
#[inline]
pub(crate) fn clean(d: [f32; 2]) -> [f32; 2] {
    d.map(|v| {
        if v.is_finite() {
            v.clamp(-MAX_FOOTPRINT, MAX_FOOTPRINT)
        } else {
            0.0
        }
    })
}

impl Footprint {
    /// The longer of the two screen-axis derivative lengths, in texels,
    /// with non-finite values taken as 0 and the result clamped to
    /// [`MAX_FOOTPRINT`].
    #[must_use]
    pub fn width(&self) -> f32 {
        let len = |d: [f32; 2]| {
            let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if l.is_finite() {
                l.min(MAX_FOOTPRINT)
            } else {
                0.0
            }
        };
        len(self.d_dx).max(len(self.d_dy))
    }

    /// Whether the footprint is wider than a texel at a finite position:
    /// the case filters filter; otherwise they reconstruct bilinearly.
    #[must_use]
    pub fn is_minified(&self) -> bool {
        // `width() > 1` without the square roots: a derivative counts when
        // its squared length is finite and over 1 (NaN fails both).
        let wide = |d: [f32; 2]| {
            let l2 = d[0] * d[0] + d[1] * d[1];
            l2 > 1.0 && l2.is_finite()
        };
        (wide(self.d_dx) || wide(self.d_dy)) && self.s.is_finite() && self.t.is_finite()
    }

    /// Half-extents of the footprint's axis-aligned bounding box, in texels
    /// (the parallelogram spanned by the derivatives), clamped as
    /// [`Footprint::width`].
    #[must_use]
    pub fn half_box(&self) -> [f32; 2] {
        let (dx, dy) = (clean(self.d_dx), clean(self.d_dy));
        [
            0.5 * (dx[0].abs() + dy[0].abs()),
            0.5 * (dx[1].abs() + dy[1].abs()),
        ]
    }
}

/// Where a pixel looks in a texture: the position of its centre and the
/// derivatives of (s, t) along the screen axes, all in texels. (`repr(C)`:
/// vector code reads s and t of several footprints at fixed offsets.)
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Footprint {
    /// Texel-space position of the pixel centre.
    pub s: f32,
    /// Texel-space position of the pixel centre (bottom-up).
    pub t: f32,
    /// ∂(s, t)/∂x, texels per pixel.
    pub d_dx: [f32; 2],
    /// ∂(s, t)/∂y, texels per pixel.
    pub d_dy: [f32; 2],
}

/// A texture filter: one of this module's sampler types ([`Point`],
/// [`Bilinear`], [`Sat`], …), handed to [`Tables::sample`] or
/// [`Tables::sample_batch`], which filter in the tables' colour space.
/// Sealed: its methods are the crate's own.
pub trait Sampler: Kernel {}

impl<T: Kernel> Sampler for T {}

/// A filter's result before its final rounding: the mean it computed, or
/// a position where it reconstructs bilinearly instead (magnified
/// footprints, missing tables, empty kernels).
pub(crate) enum Unrounded<'a> {
    Mean([f64; 3]),
    Bilinear(&'a Texture, f32, f32),
}

impl Unrounded<'_> {
    /// The value unrounded, as [`Kernel::mean`] returns it.
    pub(crate) fn mean(self, wrap: Wrap) -> [f32; 3] {
        match self {
            Self::Mean(m) => m.map(|v| v as f32),
            Self::Bilinear(tex, s, t) => bilinear_mean(tex, wrap, s, t),
        }
    }

    /// The value rounded by `round` (a mean) or bilinearly.
    pub(crate) fn rounded(self, wrap: Wrap, round: impl Fn(f64) -> u8) -> [u8; 3] {
        match self {
            Self::Mean(m) => m.map(round),
            Self::Bilinear(tex, s, t) => bilinear(tex, wrap, s, t),
        }
    }
}

/// `v.round().clamp(0.0, 255.0) as u8` (halves away from zero, NaN to 0)
/// without the libm call `round` is on x86-64's baseline: the truncation
/// and the exact remainder.
#[inline]
pub(crate) fn round_byte(v: f64) -> u8 {
    // Clamped first so that the integer part is small and exact (NaN
    // stays NaN, and truncates to 0).
    let v = v.clamp(-1.0, 256.0);
    let i = v as i32;
    let up = v - f64::from(i) >= 0.5;
    (i + i32::from(up)).clamp(0, 255) as u8
}

/// Maps a texel index into `0..n` by the wrap mode.
#[inline]
#[must_use]
pub fn wrap_index(i: i32, n: u32, wrap: Wrap) -> u32 {
    // Inside the texture every mode is the identity: no division.
    if (i as u32) < n {
        return i as u32;
    }
    let n = n as i32;
    let k = match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as u32
}

/// The wrapped indices of texel `i` and its right (or upper) neighbour
/// `i + 1`, with at most one division.
#[inline]
#[must_use]
pub fn wrap_pair(i: i32, n: u32, wrap: Wrap) -> (u32, u32) {
    if (i as u32) < n.saturating_sub(1) {
        return (i as u32, i as u32 + 1);
    }
    match wrap {
        Wrap::Repeat => {
            let a = if n.is_power_of_two() {
                (i as u32) & (n - 1)
            } else {
                i.rem_euclid(n as i32) as u32
            };
            (a, if a + 1 == n { 0 } else { a + 1 })
        }
        Wrap::Clamp | Wrap::Mirror => (
            wrap_index(i, n, wrap),
            wrap_index(i.saturating_add(1), n, wrap),
        ),
    }
}

/// A texel coordinate as an index, saturating for huge or non-finite
/// values (NaN goes to 0), so that wrapping is always defined.
#[inline]
pub(crate) fn floor_index(x: f32) -> i32 {
    floor_clamped(x, INDEX_LIMIT)
}

/// Largest |index| [`floor_index`] gives: far from i32 overflow in the +1
/// of bilinear and the 2n of mirror.
pub(crate) const INDEX_LIMIT: f32 = (1 << 28) as f32;

/// floor(x) clamped to ±`limit` (under 2³¹), NaN going to 0.
#[inline]
pub(crate) fn floor_clamped(x: f32, limit: f32) -> i32 {
    // `as` truncates, saturates and maps NaN to 0; one step down for
    // negative non-integers makes it floor, without a libm call (x86-64's
    // baseline has no rounding instruction).
    let x = x.clamp(-limit, limit);
    let i = x as i32;
    i - i32::from((i as f32) > x)
}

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

/// xorshift64 for the unit tests' random inputs.
#[cfg(test)]
pub(crate) fn xorshift(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// A `w` × `h` texture of [`xorshift`] bytes, row after row, for the unit
/// tests.
#[cfg(test)]
pub(crate) fn random_texture(w: u32, h: u32, state: &mut u64) -> Texture {
    let texels: Vec<[u8; 3]> = (0..w * h)
        .map(|_| [0; 3].map(|_: u8| xorshift(state) as u8))
        .collect();
    Texture::from_top_rows(w, h, &texels).expect("a texture of w × h texels")
}

/// A number in [0, 1] from [`xorshift`] (rounding to f32 can give 1), for
/// the unit tests.
#[cfg(test)]
pub(crate) fn unit_f32(state: &mut u64) -> f32 {
    (xorshift(state) >> 11) as f32 / (1u64 << 53) as f32
}

#[cfg(test)]
mod tests {
    use super::{round_byte, xorshift};

    /// The definition it replaces, libm's `round` and a clamp.
    fn by_libm(v: f64) -> u8 {
        v.round().clamp(0.0, 255.0) as u8
    }

    #[test]
    fn round_byte_is_round_and_clamp() {
        let halfway = 0.5f64;
        let mut cases = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            -0.0,
            halfway.next_down(),
            255.5f64.next_down(),
            254.5f64.next_up(),
        ];
        cases.extend((-40..=1100).map(|k| f64::from(k) * 0.25));
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        cases.extend(
            (0..100_000)
                .map(|_| (xorshift(&mut x) >> 11) as f64 / (1u64 << 53) as f64 * 300.0 - 20.0),
        );
        // f32 values, as the filters' means are.
        cases.extend(
            (0..100_000)
                .map(|_| f64::from((xorshift(&mut x) >> 40) as f32 / (1u32 << 24) as f32 * 256.0)),
        );
        for v in cases {
            assert_eq!(round_byte(v), by_libm(v), "{v:e}");
        }
    }
}
