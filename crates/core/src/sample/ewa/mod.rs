//! Elliptical weighted average (Greene & Heckbert, thesis §5.2) over the
//! mip pyramid.
//!
//! The footprint's derivatives define an ellipse (taken as its axes, as
//! PBRT does); a unit texel is added to both (the reconstruction filter),
//! eccentricity is capped at [`MAX_ANISOTROPY`] by lengthening the
//! shorter axis, and the level is chosen so that the minor axis spans
//! about one texel there — so a sample costs about `2·MAX_ANISOTROPY`
//! texels at most. Texels inside the ellipse are weighted by a Gaussian
//! `e^(−α r²) − e^(−α)` (α = 2) from a lookup table of [`WEIGHTS`]
//! entries indexed by r² (made of two factor tables, see [`Factors`]).
//! The walk takes eight columns of a row at a step, each lane summing on
//! its own, the lanes added pairwise at the end (`avx2.rs` does the same
//! with AVX2 where the CPU has it, to the same bits). Batches are set up
//! eight footprints at a time in `batch.rs`, again to the same bits.

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod batch;
pub(crate) mod walk;

use super::Wrap;
use super::footprint::Footprint;
use super::round::{Unrounded, round_byte};
use super::tables::{Kernel, Needs, Tables};
use crate::texture::Texture;
use walk::{Walk, mean, setup, walk_lanes};

/// The EWA filter.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ewa;

impl Kernel for Ewa {
    const NEEDS_DERIVATIVES: bool = true;

    fn needs(&self) -> Needs {
        Needs::MIPS
    }

    fn sample(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [u8; 3] {
        ewa(tables, wrap, fp).rounded(wrap, round_byte)
    }

    fn mean(&self, tables: &Tables, wrap: Wrap, fp: &Footprint) -> [f32; 3] {
        ewa(tables, wrap, fp).mean(wrap)
    }

    fn sample_batch(&self, tables: &Tables, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2() {
            // SAFETY: the CPU has AVX2 (checked just now).
            unsafe {
                batch::sample_batch8(tables, wrap, fps, out, |fp| self.sample(tables, wrap, fp))
            };
            return;
        }
        for (o, fp) in out.iter_mut().zip(fps) {
            *o = self.sample(tables, wrap, fp);
        }
    }
}

/// The weighted mean over the footprint's ellipse.
fn ewa<'a>(tables: &'a Tables, wrap: Wrap, fp: &Footprint) -> Unrounded<'a> {
    let base = &tables.texture;
    let Some(mips) = tables.mips.as_ref().filter(|_| fp.is_minified()) else {
        return Unrounded::Bilinear(base, fp.s, fp.t);
    };
    let (level, e) = setup(mips, base, fp);
    let tex = mips.level(base, level);
    mean(tex, &e, walk(&e, tex, wrap))
}

/// Σ w·texel and Σ w over the texels of the box inside the ellipse.
fn walk(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    #[cfg(target_arch = "x86_64")]
    if crate::sample::simd::avx2() {
        // SAFETY: the CPU has AVX2 (checked just now).
        return unsafe { avx2::walk8(e, tex, wrap) };
    }
    walk_lanes(e, tex, wrap)
}

#[cfg(test)]
mod tests {
    use super::{Ewa, Footprint, Kernel, Tables, Wrap};

    /// Footprints far wider than the texture (which once cost a 10⁵-texel
    /// square walk at the coarsest level) average to the mean, at once.
    #[test]
    fn huge_footprints_give_the_mean() {
        let t = crate::texture::Texture::checker(16, 4);
        let tables = Tables::for_filter(t, crate::sample::Filter::Ewa);
        for d in [[1e6f32, 1e6], [1e6, 0.0], [3e5, 2e5]] {
            for dy in [[0.0f32, 0.0], d, [-d[1], d[0]]] {
                let fp = Footprint {
                    s: 3.0,
                    t: 4.0,
                    d_dx: d,
                    d_dy: dy,
                };
                // The mean, 127.5, as the pyramid's 1×1 level rounds it
                // (a tie at texel (0, 0) goes down).
                assert_eq!(Ewa.sample(&tables, Wrap::Repeat, &fp), [127; 3], "{fp:?}");
            }
        }
    }
}
