//! The pixels waiting for one batch of sampling ([`Pending`]): their
//! fragments stored one array per field, so that a row's eight lanes pass the
//! depth test and join the queue with a few vector operations (AVX2:
//! compare, blend, and each field packed to the left by one permutation).

use glam::{Vec2, Vec3};

use super::raster::{Fragment, LANES, Lanes, SurfaceDerivatives};
use crate::mapping::surface::{Eye, Surface};

/// Pixels whose colour waits for one batch of sampling.
pub(super) const BATCH: usize = 256;

/// The fragments of the waiting pixels, all of one model.
pub(super) struct Pending {
    pub n: usize,
    pub model: u32,
    /// Pixel index within the band.
    pub index: [u32; BATCH],
    /// Depth, (u, v), ∂(u, v)/∂x and ∂(u, v)/∂y, Gouraud's diffuse and
    /// specular light.
    z: [f32; BATCH],
    u: [f32; BATCH],
    v: [f32; BATCH],
    d_dx: [[f32; BATCH]; 2],
    d_dy: [[f32; BATCH]; 2],
    shade: [[f32; BATCH]; 2],
    /// The unit normal (written only when the scene's pixels read it).
    pub normal: [Vec3; BATCH],
    /// Their surface derivatives (written only when the scene's layers
    /// read the surface).
    pub deriv: [SurfaceDerivatives; BATCH],
    /// The surface at each, for the mappings of §4 (filled only for a
    /// model whose layers read it; kept here so that a batch does not
    /// clear it).
    pub surface: [Surface; BATCH],
}

impl Pending {
    pub(super) fn new() -> Self {
        Self {
            n: 0,
            model: 0,
            index: [0; BATCH],
            z: [0.0; BATCH],
            u: [0.0; BATCH],
            v: [0.0; BATCH],
            d_dx: [[0.0; BATCH]; 2],
            d_dy: [[0.0; BATCH]; 2],
            shade: [[0.0; BATCH]; 2],
            normal: [Vec3::ZERO; BATCH],
            deriv: [SurfaceDerivatives::default(); BATCH],
            surface: [Surface::default(); BATCH],
        }
    }

    /// Queues the fragment of band pixel `i` (the queue has room).
    #[inline]
    pub(super) fn push(&mut self, i: usize, frag: &Fragment) {
        let k = self.n;
        self.index[k] = i as u32;
        self.z[k] = frag.z;
        self.u[k] = frag.uv.x;
        self.v[k] = frag.uv.y;
        [self.d_dx[0][k], self.d_dx[1][k]] = frag.d_dx.to_array();
        [self.d_dy[0][k], self.d_dy[1][k]] = frag.d_dy.to_array();
        [self.shade[0][k], self.shade[1][k]] = frag.shade.to_array();
        self.normal[k] = frag.normal;
        self.n += 1;
    }

    /// Waiting pixel `k`'s (u, v).
    #[inline]
    pub(super) fn uv(&self, k: usize) -> Vec2 {
        Vec2::new(self.u[k], self.v[k])
    }

    /// Its ∂(u, v)/∂x and ∂(u, v)/∂y.
    #[inline]
    pub(super) fn derivatives(&self, k: usize) -> (Vec2, Vec2) {
        (
            Vec2::new(self.d_dx[0][k], self.d_dx[1][k]),
            Vec2::new(self.d_dy[0][k], self.d_dy[1][k]),
        )
    }

    /// Gouraud's diffuse light of every slot.
    pub(super) fn diffuse(&self) -> &[f32; BATCH] {
        &self.shade[0]
    }

    /// Its Gouraud light: diffuse and specular intensity.
    #[inline]
    pub(super) fn shade(&self, k: usize) -> Vec2 {
        Vec2::new(self.shade[0][k], self.shade[1][k])
    }

    /// Fills `surface[..n]` from the fragments of a band starting at row
    /// `y0` of a `w`-pixel-wide frame seen by `eye`.
    pub(super) fn fill_surfaces(&mut self, n: usize, eye: &Eye, w: usize, y0: u32) {
        for k in 0..n {
            let i = self.index[k] as usize;
            let (x, y) = (i % w, y0 as usize + i / w);
            let d = &self.deriv[k];
            self.surface[k] = eye.surface(
                x as f64 + 0.5,
                y as f64 + 0.5,
                self.z[k],
                d.dz,
                self.normal[k],
                d.dn,
            );
        }
    }

    /// The depth test of lanes `0..n` of `lanes` against `depth` (or none
    /// when `test` is false): the depth of each that passes is written;
    /// returns which passed, a bit a lane. A lane passes unless its z ≤
    /// the depth there, as [`super::shade::Shade`] tests one at a time.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn depth_test8(
        depth: &mut [f32; LANES],
        lanes: &Lanes,
        n: usize,
        test: bool,
    ) -> u32 {
        #[allow(clippy::wildcard_imports)]
        use std::arch::x86_64::*;

        use crate::sample::simd::lanes::lane_index;
        // SAFETY: eight floats each; loadu/storeu have no alignment need.
        let (d, z) = unsafe {
            (
                _mm256_loadu_ps(depth.as_ptr()),
                _mm256_loadu_ps(lanes.z.as_ptr()),
            )
        };
        let valid = _mm256_castsi256_ps(_mm256_cmpgt_epi32(
            _mm256_set1_epi32(n as i32),
            lane_index(),
        ));
        let pass = if test {
            _mm256_and_ps(valid, _mm256_cmp_ps::<_CMP_NLE_UQ>(z, d))
        } else {
            valid
        };
        // SAFETY: as above.
        unsafe { _mm256_storeu_ps(depth.as_mut_ptr(), _mm256_blendv_ps(d, z, pass)) };
        _mm256_movemask_ps(pass) as u32
    }

    /// Queues the lanes of `lanes` whose bit is set in `pass`, band pixel
    /// `i` onwards, in order (the queue has room for eight more); their
    /// (u, v) derivatives only if `derivatives`.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn push8(&mut self, i: usize, pass: u32, lanes: &Lanes, derivatives: bool) {
        #[allow(clippy::wildcard_imports)]
        use std::arch::x86_64::*;

        use crate::sample::simd::lanes::lane_index;
        debug_assert!(self.n + LANES <= BATCH && pass < 256);
        let k = self.n;
        // Lane j of the packed vector takes lane perm[j].
        let packed = _mm256_set1_epi32(LEFT[pass as usize] as i32);
        let perm = _mm256_and_si256(
            _mm256_srlv_epi32(packed, _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28)),
            _mm256_set1_epi32(0xF),
        );
        let put = |to: &mut [f32; BATCH], from: &[f32; LANES]| {
            // SAFETY: eight floats from `from`, eight into `to` at k ≤
            // BATCH − 8; loadu/storeu have no alignment need.
            unsafe {
                let v = _mm256_permutevar8x32_ps(_mm256_loadu_ps(from.as_ptr()), perm);
                _mm256_storeu_ps(to.as_mut_ptr().add(k), v);
            }
        };
        put(&mut self.z, &lanes.z);
        put(&mut self.u, &lanes.u);
        put(&mut self.v, &lanes.v);
        put(&mut self.shade[0], &lanes.shade);
        put(&mut self.shade[1], &lanes.specular);
        if derivatives {
            put(&mut self.d_dx[0], &lanes.du[0]);
            put(&mut self.d_dx[1], &lanes.dv[0]);
            put(&mut self.d_dy[0], &lanes.du[1]);
            put(&mut self.d_dy[1], &lanes.dv[1]);
        }
        let index = _mm256_add_epi32(_mm256_set1_epi32(i as i32), lane_index());
        // SAFETY: as above, eight u32 at k ≤ BATCH − 8.
        unsafe {
            _mm256_storeu_si256(
                self.index.as_mut_ptr().add(k).cast::<__m256i>(),
                _mm256_permutevar8x32_epi32(index, perm),
            );
        }
        self.n += pass.count_ones() as usize;
    }
}

/// For each set of lanes (a bit a lane), their indices in order packed to
/// the left, four bits each (lane j of the result in bits 4j..4j + 4).
#[cfg(target_arch = "x86_64")]
static LEFT: [u32; 256] = {
    let mut table = [0u32; 256];
    let mut m = 0;
    while m < 256 {
        let (mut packed, mut at, mut j) = (0u32, 0, 0);
        while j < 8 {
            if m & (1 << j) != 0 {
                packed |= (j as u32) << (4 * at);
                at += 1;
            }
            j += 1;
        }
        table[m] = packed;
        m += 1;
    }
    table
};

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::sample::simd::require_avx2;

    fn lanes_with(z: [f32; LANES], base: f32) -> Lanes {
        let f = |k: f32| std::array::from_fn(|j| base + k + j as f32 / 8.0);
        Lanes {
            z,
            u: f(1.0),
            v: f(2.0),
            du: [f(3.0), f(4.0)],
            dv: [f(5.0), f(6.0)],
            shade: f(7.0),
            specular: f(8.0),
            ..Lanes::default()
        }
    }

    #[test]
    fn avx2_depth_test8_passes_what_one_at_a_time_does() {
        require_avx2();
        let depth = [0.5, 0.5, 0.5, 0.0, 1.0, f32::NAN, 0.25, 0.75];
        let z = [0.25, 0.5, 0.75, f32::NAN, 1.0, 0.5, -0.0, 0.8];
        let lanes = lanes_with(z, 0.0);
        for test in [true, false] {
            for n in 0..=LANES {
                let mut got = depth;
                // SAFETY: checked above.
                let pass = unsafe { Pending::depth_test8(&mut got, &lanes, n, test) };
                let mut want = depth;
                let mut want_pass = 0;
                for j in 0..n {
                    // As `Shade::pixel`: rejected when z ≤ the depth.
                    if !(test && z[j] <= want[j]) {
                        want[j] = z[j];
                        want_pass |= 1 << j;
                    }
                }
                assert_eq!(pass, want_pass, "n {n}, test {test}");
                assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "n {n}");
            }
        }
    }

    #[test]
    fn avx2_push8_queues_the_passing_lanes_in_order_as_push_does() {
        require_avx2();
        let (mut got, mut want) = (Pending::new(), Pending::new());
        let mut batch = 0;
        // Every mask of eight lanes, over and over: many whole batches.
        for round in 0..2048u32 {
            let pass = round % 256;
            if got.n + LANES > BATCH {
                assert_eq!(got.n, want.n);
                let n = got.n;
                assert_eq!(got.index[..n], want.index[..n], "batch {batch}");
                for k in 0..n {
                    assert_eq!(got.uv(k), want.uv(k));
                    assert_eq!(got.derivatives(k), want.derivatives(k));
                    assert_eq!(got.shade(k), want.shade(k));
                    assert_eq!(got.z[k], want.z[k]);
                }
                (got.n, want.n) = (0, 0);
                batch += 1;
            }
            let i = 3 + round as usize * 5;
            let lanes = lanes_with(std::array::from_fn(|j| j as f32), round as f32);
            // SAFETY: checked above.
            unsafe { got.push8(i, pass, &lanes, true) };
            for j in (0..LANES).filter(|j| pass & (1 << j) != 0) {
                want.push(i + j, &lanes.fragment(j));
            }
        }
        assert!(batch >= 16, "{batch}");
    }
}
