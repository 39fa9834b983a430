//! What happens at a covered pixel: the depth test, the texture layers
//! (sampled through the filter, blended by transparency), Gouraud
//! intensity — all in fixed point: blend weights and intensities are
//! 8-bit fractions (x/256), rounded once per step.
//!
//! The depth test runs at once; colours wait in a fixed batch of up to
//! [`BATCH`] pixels of one model, so that filters sample many footprints
//! per call (vector code), and are written in arrival order when the batch
//! fills, the model changes or the band ends ([`Shade::flush`]).

use super::raster::{Fragment, PixelOp};
use super::{Prepared, PreparedLayer};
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

/// Pixels whose colour waits for one batch of sampling.
pub(super) const BATCH: usize = 64;

/// The fragments of the waiting pixels, all of one model.
pub(super) struct Pending {
    n: usize,
    model: u32,
    /// Pixel index within the band.
    index: [usize; BATCH],
    frag: [Fragment; BATCH],
}

impl Pending {
    pub(super) fn new() -> Self {
        Self {
            n: 0,
            model: 0,
            index: [0; BATCH],
            frag: [Fragment::default(); BATCH],
        }
    }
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
    pub pending: Pending,
    pub counts: Counts,
}

/// What a band did (see `RenderStats`): the shading counts its samples,
/// the magnified ones and its blends; the band adds the pixels shaded.
#[derive(Clone, Copy, Default)]
pub(super) struct Counts {
    pub shaded: u64,
    pub samples: u64,
    pub magnified: u64,
    pub blends: u64,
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

impl<S: Sampler> Shade<'_, '_, S> {
    /// Samples, blends, shades and writes the waiting pixels.
    pub(super) fn flush(&mut self) {
        let n = std::mem::take(&mut self.pending.n);
        if n == 0 {
            return;
        }
        let pending = &self.pending;
        let frags = &pending.frag[..n];
        let mut color = [BASE; BATCH];
        let mut texel = [[0u8; 3]; BATCH];
        let mut fps = [Footprint::default(); BATCH];
        for layer in &self.p.models[pending.model as usize].layers {
            let tex = &self.p.textures[layer.texture];
            let (w, h) = (tex.texture.width(), tex.texture.height());
            for (fp, frag) in fps.iter_mut().zip(frags) {
                *fp = footprint(layer, w, h, frag);
            }
            self.counts.samples += n as u64;
            if S::NEEDS_DERIVATIVES {
                let magnified = fps[..n].iter().filter(|fp| !fp.is_minified()).count();
                self.counts.magnified += magnified as u64;
            }
            if layer.keep != 0 {
                self.counts.blends += n as u64;
            }
            tex.sample_batch(&self.sampler, layer.wrap, &fps[..n], &mut texel[..n]);
            for (c, &t) in color.iter_mut().zip(&texel[..n]) {
                *c = if layer.keep == 0 {
                    t
                } else {
                    blend(*c, t, layer.keep)
                };
            }
        }
        let gouraud = self.p.shading == crate::scene::Shading::Gouraud;
        for ((&i, frag), mut c) in pending.index[..n].iter().zip(frags).zip(color) {
            if gouraud {
                let k = (frag.shade.clamp(0.0, MAX_INTENSITY) * 256.0) as u32;
                c = c.map(|v| ((u32::from(v) * k + 128) >> 8).min(255) as u8);
            }
            self.rows.color[i] = c;
        }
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
        if self.pending.n == BATCH || (self.pending.n > 0 && self.pending.model != model) {
            self.flush();
        }
        let q = &mut self.pending;
        q.model = model;
        q.index[q.n] = i;
        q.frag[q.n] = *frag;
        q.n += 1;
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
