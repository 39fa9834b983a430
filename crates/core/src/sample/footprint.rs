//! Where a pixel looks in a texture ([`Footprint`]), and the one rule for
//! degenerate derivatives that every filter shares.

/// Largest footprint side considered, in texels; larger derivatives are
/// clamped to it (a footprint this wide averages any texture to its mean).
pub const MAX_FOOTPRINT: f32 = 1.0e6;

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
