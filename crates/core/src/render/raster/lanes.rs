//! Eight pixels of a row interpolated at once ([`Lanes`]): barycentrics
//! from the exact edge values, then depth, 1/Q, (u, v), Gouraud's light
//! and, if asked, the (u, v) derivatives. One definition lane by lane and
//! the same operations in AVX2 vectors, in the same order, so the same
//! bits (no fused multiply-add).

use glam::{Vec2, Vec3};

use super::{Fragment, Setup, dot};

/// Pixels interpolated at a time.
pub(crate) const LANES: usize = 8;

/// [`LANES`] pixels' interpolated values, lane by lane. One is made per
/// band and its pixel operation, whose needs do not change, so what the
/// operation does not ask for (the derivatives) stays zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Lanes {
    /// Barycentrics.
    pub l: [[f32; LANES]; 3],
    pub z: [f32; LANES],
    /// 1/Q.
    pub inv: [f32; LANES],
    pub u: [f32; LANES],
    pub v: [f32; LANES],
    /// ∂u/∂x, ∂u/∂y.
    pub du: [[f32; LANES]; 2],
    pub dv: [[f32; LANES]; 2],
    pub shade: [f32; LANES],
    pub specular: [f32; LANES],
}

impl Lanes {
    /// Lane `j`'s fragment (its normal zero).
    #[inline]
    pub(crate) fn fragment(&self, j: usize) -> Fragment {
        Fragment {
            z: self.z[j],
            uv: Vec2::new(self.u[j], self.v[j]),
            d_dx: Vec2::new(self.du[0][j], self.dv[0][j]),
            d_dy: Vec2::new(self.du[1][j], self.dv[1][j]),
            shade: Vec2::new(self.shade[j], self.specular[j]),
            normal: Vec3::ZERO,
        }
    }
}

/// Lane offsets along the row.
const J: [f64; LANES] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];

impl Setup {
    /// Interpolates [`LANES`] pixels from the one whose edge functions are
    /// `ev`, each step `step` on (with the footprint's derivatives if
    /// asked: with u = N/Q for planes N, Q affine on screen, ∂u/∂x = (N_x·Q
    /// − N·Q_x)/Q², the exact Jacobian of the screen-to-texture map at the
    /// pixel centre, thesis §5.4).
    #[inline(always)]
    pub(super) fn lanes(&self, ev: &[i64; 3], step: &[i64; 3], derivatives: bool, out: &mut Lanes) {
        for k in 0..3 {
            debug_assert!(ev[k].unsigned_abs() < 1 << 51 && step[k].unsigned_abs() < 1 << 40);
        }
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2() {
            // SAFETY: the CPU has AVX2.
            unsafe { self.lanes_avx2(ev, step, derivatives, out) };
            return;
        }
        self.lanes_scalar(ev, step, derivatives, out);
    }

    /// [`Setup::lanes`] one lane at a time: the definition.
    pub(super) fn lanes_scalar(
        &self,
        ev: &[i64; 3],
        step: &[i64; 3],
        derivatives: bool,
        out: &mut Lanes,
    ) {
        // In f64, which holds every edge value exactly (the guard band
        // keeps them below 2^51), so that each rounds to f32 as from i64 —
        // in vector lanes, which i64 → f32 has none of.
        for k in 0..3 {
            let (e, s) = (ev[k] as f64, step[k] as f64);
            for (l, j) in out.l[k].iter_mut().zip(J) {
                *l = (e + s * j) as f32 * self.inv_area;
            }
        }
        let l = &out.l;
        let at = |a: &[f32; 3], j: usize| a[0] * l[0][j] + a[1] * l[1][j] + a[2] * l[2][j];
        let mut qq = [0.0f32; LANES];
        let mut nu = [0.0f32; LANES];
        let mut nv = [0.0f32; LANES];
        for j in 0..LANES {
            out.z[j] = at(&self.z, j);
            qq[j] = at(&self.q, j);
            out.inv[j] = 1.0 / qq[j];
            nu[j] = at(&self.uq, j);
            nv[j] = at(&self.vq, j);
            out.u[j] = nu[j] * out.inv[j];
            out.v[j] = nv[j] * out.inv[j];
            out.shade[j] = at(&self.sq, j) * out.inv[j];
        }
        match &self.spq {
            Some(spq) => {
                for j in 0..LANES {
                    out.specular[j] = at(spq, j) * out.inv[j];
                }
            }
            None => out.specular = [0.0; LANES],
        }
        if derivatives {
            // N_x, Q_x are the triangle's own.
            for (d, dl) in [&self.dl_dx, &self.dl_dy].into_iter().enumerate() {
                let (qx, ux, vx) = (dot(&self.q, dl), dot(&self.uq, dl), dot(&self.vq, dl));
                for j in 0..LANES {
                    let inv2 = 1.0 / (qq[j] * qq[j]);
                    out.du[d][j] = (ux * qq[j] - nu[j] * qx) * inv2;
                    out.dv[d][j] = (vx * qq[j] - nv[j] * qx) * inv2;
                }
            }
        }
    }

    /// [`Setup::lanes_scalar`] in AVX2 vectors.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn lanes_avx2(
        &self,
        ev: &[i64; 3],
        step: &[i64; 3],
        derivatives: bool,
        out: &mut Lanes,
    ) {
        #[allow(clippy::wildcard_imports)]
        use std::arch::x86_64::*;
        let store = |to: &mut [f32; LANES], v: __m256| {
            // SAFETY: eight floats; storeu has no alignment need.
            unsafe { _mm256_storeu_ps(to.as_mut_ptr(), v) }
        };
        let (j_lo, j_hi) = (
            _mm256_setr_pd(J[0], J[1], J[2], J[3]),
            _mm256_setr_pd(J[4], J[5], J[6], J[7]),
        );
        let inv_area = _mm256_set1_ps(self.inv_area);
        let l: [__m256; 3] = std::array::from_fn(|k| {
            let (e, s) = (_mm256_set1_pd(ev[k] as f64), _mm256_set1_pd(step[k] as f64));
            let lo = _mm256_cvtpd_ps(_mm256_add_pd(e, _mm256_mul_pd(s, j_lo)));
            let hi = _mm256_cvtpd_ps(_mm256_add_pd(e, _mm256_mul_pd(s, j_hi)));
            _mm256_mul_ps(_mm256_set_m128(hi, lo), inv_area)
        });
        for (to, &v) in out.l.iter_mut().zip(&l) {
            store(to, v);
        }
        let at = |a: &[f32; 3]| {
            let p = |k: usize| _mm256_mul_ps(_mm256_set1_ps(a[k]), l[k]);
            _mm256_add_ps(_mm256_add_ps(p(0), p(1)), p(2))
        };
        let qq = at(&self.q);
        let inv = _mm256_div_ps(_mm256_set1_ps(1.0), qq);
        let (nu, nv) = (at(&self.uq), at(&self.vq));
        store(&mut out.z, at(&self.z));
        store(&mut out.inv, inv);
        store(&mut out.u, _mm256_mul_ps(nu, inv));
        store(&mut out.v, _mm256_mul_ps(nv, inv));
        store(&mut out.shade, _mm256_mul_ps(at(&self.sq), inv));
        match &self.spq {
            Some(spq) => store(&mut out.specular, _mm256_mul_ps(at(spq), inv)),
            None => out.specular = [0.0; LANES],
        }
        if derivatives {
            let inv2 = _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_mul_ps(qq, qq));
            for (d, dl) in [&self.dl_dx, &self.dl_dy].into_iter().enumerate() {
                let (qx, ux, vx) = (dot(&self.q, dl), dot(&self.uq, dl), dot(&self.vq, dl));
                let qx = _mm256_set1_ps(qx);
                let deriv = |x: f32, n: __m256| {
                    let a = _mm256_mul_ps(_mm256_set1_ps(x), qq);
                    _mm256_mul_ps(_mm256_sub_ps(a, _mm256_mul_ps(n, qx)), inv2)
                };
                store(&mut out.du[d], deriv(ux, nu));
                store(&mut out.dv[d], deriv(vx, nv));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{RasterTri, ScreenVert};
    use super::*;
    use crate::sample::testing::xorshift;

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_lanes_equal_the_scalar_definition() {
        crate::sample::simd::require_avx2();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || (xorshift(&mut seed) >> 11) as f64 / (1u64 << 53) as f64;
        let mut compared = 0;
        for n in 0..2000 {
            let v = [0, 1, 2].map(|_| ScreenVert {
                x: (next() * 512.0 * 256.0) as i32 - 64 * 256,
                y: (next() * 512.0 * 256.0) as i32 - 64 * 256,
                z: next() as f32,
                iw: 0.05 + 4.0 * next() as f32,
                uv: Vec2::new(next() as f32 * 8.0 - 4.0, next() as f32 * 3.0),
                shade: Vec2::new(next() as f32, if n % 2 == 0 { 0.0 } else { next() as f32 }),
                normal: Vec3::ONE,
            });
            let Some(t) = RasterTri::new(v, 0, 384) else {
                continue;
            };
            let setup = Setup::new(&t, 384, n % 3 != 0);
            let step = setup.e.map(|e| e.a * super::super::ONE);
            for y in [t.rows[0], (t.rows[0] + t.rows[1]) / 2] {
                let Some((_, _, ev)) = setup.walk(i64::from(y)).next() else {
                    continue;
                };
                for derivatives in [false, true] {
                    let (mut want, mut got) = (Lanes::default(), Lanes::default());
                    setup.lanes_scalar(&ev, &step, derivatives, &mut want);
                    // SAFETY: checked above.
                    unsafe { setup.lanes_avx2(&ev, &step, derivatives, &mut got) };
                    // Bit for bit (NaN nowhere: 1/Q is finite here).
                    assert_eq!(format!("{got:?}"), format!("{want:?}"), "triangle {n}");
                    compared += 1;
                }
            }
        }
        assert!(compared > 3000, "{compared}");
    }
}
