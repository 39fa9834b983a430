//! What happens at a covered pixel: the depth test, the texture layers
//! (sampled through the filter, blended by transparency), Gouraud
//! intensity — all in fixed point: blend weights and intensities are
//! 8-bit fractions (x/256), rounded once per step.

use super::{Prepared, PreparedLayer};
use crate::raster::{Fragment, PixelOp};
use crate::sample::{Footprint, Sampler};

/// The colour of a surface without texture layers.
const BASE: [u8; 3] = [255, 255, 255];

/// Intensities above this are clamped (4 = four times the texture colour).
const MAX_INTENSITY: f32 = 4.0;

/// The rows of one band: colour, depth and the offset of the current row.
pub(super) struct BandRows<'a> {
    pub color: &'a mut [[u8; 3]],
    pub depth: &'a mut [f32],
    pub coverage: &'a mut [u16],
    /// Index of the current row's first pixel within the band.
    pub row: usize,
}

/// Shading with sampler `S`.
pub(super) struct Shade<'a, 'b, S> {
    pub p: &'a Prepared,
    pub sampler: S,
    pub rows: &'a mut BandRows<'b>,
    /// z-buffer (true) or painter's order (false).
    pub depth_test: bool,
    /// Only write depth (the first pass of the wireframe).
    pub depth_only: bool,
}

/// Blends `new` over `below`, keeping `keep`/256 of what lies below.
#[inline]
fn blend(below: [u8; 3], new: [u8; 3], keep: u32) -> [u8; 3] {
    let mut out = [0; 3];
    for c in 0..3 {
        out[c] = ((u32::from(below[c]) * keep + u32::from(new[c]) * (256 - keep) + 128) >> 8) as u8;
    }
    out
}

/// The footprint of `layer` at a fragment, in that texture's texels.
#[inline]
fn footprint(layer: &PreparedLayer, w: u32, h: u32, frag: &Fragment) -> Footprint {
    let (sw, sh) = (layer.repeat[0] * w as f32, layer.repeat[1] * h as f32);
    let (t, dir) = if layer.flip_v {
        (1.0 - frag.uv.y, -1.0)
    } else {
        (frag.uv.y, 1.0)
    };
    Footprint {
        s: frag.uv.x * sw,
        t: t * sh,
        d_dx: [frag.d_dx.x * sw, dir * frag.d_dx.y * sh],
        d_dy: [frag.d_dy.x * sw, dir * frag.d_dy.y * sh],
    }
}

impl<S: Sampler> PixelOp for Shade<'_, '_, S> {
    const NEEDS_DERIVATIVES: bool = S::NEEDS_DERIVATIVES;

    fn set_row(&mut self, offset: usize) {
        self.rows.row = offset;
    }

    #[inline]
    fn pixel(&mut self, x: usize, model: u32, frag: &Fragment) -> bool {
        let i = self.rows.row + x;
        if self.depth_test && frag.z <= self.rows.depth[i] {
            return false;
        }
        self.rows.depth[i] = frag.z;
        if self.depth_only {
            return true;
        }
        let mut c = BASE;
        for layer in &self.p.models[model as usize].layers {
            let tex = &self.p.textures[layer.texture];
            let fp = footprint(layer, tex.texture.width(), tex.texture.height(), frag);
            let texel = self.sampler.sample(tex, layer.wrap, &fp);
            c = if layer.keep == 0 {
                texel
            } else {
                blend(c, texel, layer.keep)
            };
        }
        if self.p.shading == crate::scene::Shading::Gouraud {
            let k = (frag.shade.clamp(0.0, MAX_INTENSITY) * 256.0) as u32;
            c = c.map(|v| ((u32::from(v) * k + 128) >> 8).min(255) as u8);
        }
        self.rows.color[i] = c;
        true
    }
}

/// Counts hits per pixel.
pub(super) struct Coverage<'a, 'b> {
    pub rows: &'a mut BandRows<'b>,
}

impl PixelOp for Coverage<'_, '_> {
    const NEEDS_DERIVATIVES: bool = false;

    fn set_row(&mut self, offset: usize) {
        self.rows.row = offset;
    }

    #[inline]
    fn pixel(&mut self, x: usize, _model: u32, _frag: &Fragment) -> bool {
        let c = &mut self.rows.coverage[self.rows.row + x];
        *c = c.saturating_add(1);
        true
    }
}
