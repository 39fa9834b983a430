//! Bumps, both kinds. Blinn's: a bump layer's height field tilts the
//! normal — its gradient is a texture of its own ([`gradient_texture`]),
//! filtered at the pixel's footprint like any colour, so that minified
//! bumps average out instead of aliasing, and [`perturb`] tilts the normal
//! by it. The thesis's (§5.4, A.1 BUMP-HEIGHT and BUMP-WIDTH): the
//! intensity altered periodically ([`Periodic`]).

use glam::{DVec3, Vec2, Vec3};

use crate::error::Result;
use crate::mapping::solid::clamp_weight;
use crate::mapping::surface::Surface;
use crate::sample::{Footprint, Wrap, wrap_index};
use crate::scene::Bumps;
use crate::texture::Texture;

/// A texel's luminance in 1/(255 · 10⁴): Rec. 709 weights on the stored
/// values, exact in integers (a grey texel's is its value times 10⁴).
fn luma(c: [u8; 3]) -> i64 {
    2126 * i64::from(c[0]) + 7152 * i64::from(c[1]) + 722 * i64::from(c[2])
}

/// One luminance unit of [`luma`] as a height from 0 to 1.
const LUMA_UNIT: f32 = 1.0 / (255.0 * 10_000.0);

/// The height of colour `c` for heights of `strength` per unit luminance.
#[inline]
pub(crate) fn height_of(c: [u8; 3], strength: f32) -> f32 {
    luma(c) as f32 * LUMA_UNIT * strength
}

/// The code of a zero gradient component.
pub(crate) const ZERO_CODE: f32 = 128.0;

/// The gradient of `height`'s luminance (0 to 1), per texel along s and t
/// (up), as a texture of codes (red s, green t, 128 + 127·g/g_max; blue
/// 0) and the height per texel that one code step stands for. Central
/// differences, wrapped by `wrap` (one-sided at a clamped or mirrored
/// edge).
///
/// # Errors
/// None for a valid texture (the codes have its size).
pub(crate) fn gradient_texture(height: &Texture, wrap: Wrap) -> Result<(Texture, f32)> {
    let (w, h) = (height.width(), height.height());
    // 4 bytes a texel beside the two textures: the luminance, in i32
    // (at most 255 · 10⁴).
    let l: Vec<i32> = height
        .words()
        .iter()
        .map(|&c| luma(crate::texture::unpack(c)) as i32)
        .collect();
    let at = |i: u32, k: u32| f64::from(l[k as usize * w as usize + i as usize]);
    // The two neighbours of index i along a side of n texels, wrapped,
    // and how many texels apart they are (0: no gradient along it).
    let pair = |i: u32, n: u32| -> (u32, u32, f64) {
        let (mut lo, mut hi) = (i64::from(i) - 1, i64::from(i) + 1);
        if wrap != Wrap::Repeat {
            lo = lo.max(0);
            hi = hi.min(i64::from(n) - 1);
        }
        let dist = if n == 1 { 0 } else { hi - lo };
        (
            wrap_index(lo as i32, n, wrap),
            wrap_index(hi as i32, n, wrap),
            dist as f64,
        )
    };
    // The gradient at texel (i, k), luminance units per texel.
    let grad = |i: u32, k: u32| -> [f64; 2] {
        let ((il, ir, di), (kd, ku, dk)) = (pair(i, w), pair(k, h));
        let along = |a: f64, b: f64, d: f64| if d > 0.0 { (b - a) / d } else { 0.0 };
        [
            along(at(il, k), at(ir, k), di),
            along(at(i, kd), at(i, ku), dk),
        ]
    };
    // Two passes (the largest gradient, then the codes) rather than a
    // third copy of the texels.
    let mut max = 0f64;
    for k in 0..h {
        for i in 0..w {
            let [gs, gt] = grad(i, k);
            max = max.max(gs.abs()).max(gt.abs());
        }
    }
    let code = |g: f64| {
        if max > 0.0 {
            (f64::from(ZERO_CODE) + (127.0 * g / max).round()) as u8
        } else {
            ZERO_CODE as u8
        }
    };
    let top_first: Vec<[u8; 3]> = (0..h)
        .rev()
        .flat_map(|k| (0..w).map(move |i| (i, k)))
        .map(|(i, k)| {
            let [gs, gt] = grad(i, k);
            [code(gs), code(gt), 0]
        })
        .collect();
    let step = (max / 127.0) as f32 * LUMA_UNIT;
    Ok((Texture::from_top_rows(w, h, &top_first)?, step))
}

/// The height's change per pixel along x and y at a footprint `fp` (in
/// the gradient texture's texels), from the filtered gradient codes `g`,
/// for heights of `strength` per unit luminance and `step` per code.
#[inline]
pub(crate) fn height_change(g: [u8; 3], fp: &Footprint, strength: f32, step: f32) -> Vec2 {
    let k = strength * step;
    let gs = (f32::from(g[0]) - ZERO_CODE) * k;
    let gt = (f32::from(g[1]) - ZERO_CODE) * k;
    Vec2::new(
        gs * fp.d_dx[0] + gt * fp.d_dx[1],
        gs * fp.d_dy[0] + gt * fp.d_dy[1],
    )
}

/// The unit normal of surface `s` displaced along it by a height that
/// changes by `db` (x, y) per pixel: Mikkelsen's surface gradient,
/// n' ∝ |det|·n − sign(det)·(db.x·(σy × n) + db.y·(n × σx)) with σ the
/// point's screen derivatives and det = σx·(σy × n). For a plane this is
/// the height field's exact normal. `None` where nothing changes (a flat
/// height, or a surface seen edge-on), so that the normal stays bit for
/// bit what it was.
#[must_use]
pub(crate) fn perturb(s: &Surface, db: Vec2) -> Option<Vec3> {
    if db == Vec2::ZERO {
        return None;
    }
    let n = s.at.n;
    let (sx, sy) = (s.dx.p, s.dy.p);
    let r1 = sy.cross(n);
    let r2 = n.cross(sx);
    let det = sx.dot(r1);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let grad = (r1 * f64::from(db.x) + r2 * f64::from(db.y)) * det.signum();
    let tilted: DVec3 = n * det.abs() - grad;
    tilted.try_normalize().map(DVec3::as_vec3)
}

/// The thesis's periodic bumps: domes in cells of `width` texels, the
/// intensity scaled by 1 + amplitude·e, with e the domes' slope along the
/// cell's diagonal (an embossed look), normalised to [−1, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Periodic {
    /// Radians per texel: 2π / width.
    omega: f32,
    /// (height − 1)/(height + 3): 0 at 1, growing towards 1.
    amplitude: f32,
    /// The highest frequency of the pattern, cycles per texel (√2/width,
    /// along the diagonal).
    top: f64,
}

/// The largest value of sin a·(1 − cos b) + (1 − cos a)·sin b (at
/// a = b = 2π/3): 3√3/2.
const EMBOSS_MAX: f32 = 2.598_076;

impl Periodic {
    /// The pattern of `bumps`, or `None` when they are off.
    pub(crate) fn of(bumps: Bumps) -> Option<Self> {
        bumps.are_on().then(|| {
            let (h, w) = (bumps.height as f32, f64::from(bumps.width));
            Self {
                omega: (std::f64::consts::TAU / w) as f32,
                amplitude: (h - 1.0) / (h + 3.0),
                top: std::f64::consts::SQRT_2 / w,
            }
        })
    }

    /// The intensity factor at footprint `fp` (texels of the bottom
    /// texture); faded towards 1, the pattern's mean, as the footprint
    /// nears its period when `filtered` (as the solids are).
    #[inline]
    pub(crate) fn factor(&self, fp: &Footprint, filtered: bool) -> f32 {
        let weight = if filtered {
            clamp_weight(self.top, f64::from(fp.width())) as f32
        } else {
            1.0
        };
        if weight == 0.0 {
            return 1.0;
        }
        let (a, b) = (fp.s * self.omega, fp.t * self.omega);
        let (sa, ca) = a.sin_cos();
        let (sb, cb) = b.sin_cos();
        let e = (sa * (1.0 - cb) + (1.0 - ca) * sb) / EMBOSS_MAX;
        1.0 + self.amplitude * weight * e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_emboss_maximum_is_where_it_is_said() {
        let f = |a: f32, b: f32| a.sin() * (1.0 - b.cos()) + (1.0 - a.cos()) * b.sin();
        let mut max = 0f32;
        for i in 0..720 {
            for j in 0..720 {
                let (a, b) = (i as f32 / 720.0, j as f32 / 720.0);
                max = max.max(f(a * std::f32::consts::TAU, b * std::f32::consts::TAU));
            }
        }
        assert!((max - EMBOSS_MAX).abs() < 1e-4, "{max}");
        let third = std::f32::consts::TAU / 3.0;
        assert!((f(third, third) - EMBOSS_MAX).abs() < 1e-5);
    }

    #[test]
    fn a_ramp_has_one_gradient_everywhere() {
        // Luminance rising one code per texel along s, flat along t.
        let (w, h) = (64u32, 8u32);
        let rows: Vec<[u8; 3]> = (0..h)
            .flat_map(|_| (0..w).map(|i| [i as u8 * 2, i as u8 * 2, i as u8 * 2]))
            .collect();
        let t = Texture::from_top_rows(w, h, &rows).unwrap();
        let (g, step) = gradient_texture(&t, Wrap::Clamp).unwrap();
        for k in 0..h {
            for i in 0..w {
                assert_eq!(g.texel(i, k), [255, 128, 0], "({i}, {k})");
            }
        }
        // 127 codes stand for 2/255 a texel.
        assert!((step * 127.0 - 2.0 / 255.0).abs() < 1e-7, "{step}");
        // A flat texture: every code zero.
        let flat = Texture::from_top_rows(4, 4, &[[90, 20, 200]; 16]).unwrap();
        let (g, step) = gradient_texture(&flat, Wrap::Repeat).unwrap();
        assert!(
            g.words()
                .iter()
                .all(|&c| crate::texture::unpack(c) == [128, 128, 0])
        );
        assert_eq!(step, 0.0);
    }
}
