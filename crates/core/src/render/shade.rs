//! What happens at a covered pixel: the depth test, the texture layers
//! (sampled through the filter, blended by transparency; bump layers
//! tilting the normal), the light (Gouraud's or Phong's) — blends and
//! light in fixed point: weights and intensities are 8-bit fractions
//! (x/256), rounded once per step.
//!
//! The depth test runs at once; colours wait in a fixed batch of up to
//! [`BATCH`] pixels of one model, so that filters sample many footprints
//! per call (vector code), and are written in arrival order when the batch
//! fills, the model changes or the band ends ([`Shade::flush`]).

use glam::{Vec2, Vec3};

use super::bump::{height_change, perturb};
use super::light::lit;
use super::raster::{Fragment, Needs, PixelOp, SurfaceDerivatives};
use super::{Prepared, PreparedLayer, Source};
use crate::mapping::Lookups;
use crate::mapping::surface::{Eye, Surface};
use crate::sample::{Footprint, Sampler, div256_even};
use crate::scene::Shading;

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
    /// Their surface derivatives (written only when the scene's layers
    /// read the surface).
    deriv: [SurfaceDerivatives; BATCH],
    /// The surface at each, for the mappings of §4 (filled only for a
    /// model whose layers read it; kept here so that a batch does not
    /// clear it).
    surface: [Surface; BATCH],
}

impl Pending {
    pub(super) fn new() -> Self {
        Self {
            n: 0,
            model: 0,
            index: [0; BATCH],
            frag: [Fragment::default(); BATCH],
            deriv: [SurfaceDerivatives::default(); BATCH],
            surface: [Surface::default(); BATCH],
        }
    }

    /// Fills `surface[..n]` from the fragments of a band starting at row
    /// `y0` of a `w`-pixel-wide frame seen by `eye`.
    fn fill_surfaces(&mut self, n: usize, eye: &Eye, w: usize, y0: u32) {
        for (((s, &i), f), d) in self.surface[..n]
            .iter_mut()
            .zip(&self.index)
            .zip(&self.frag)
            .zip(&self.deriv)
        {
            let (x, y) = (i % w, y0 as usize + i / w);
            *s = eye.surface(x as f64 + 0.5, y as f64 + 0.5, f.z, d.dz, f.normal, d.dn);
        }
    }
}

/// A batch's working arrays, kept between batches so that none is
/// cleared whole: a batch sets what it reads, `db` and `periodic` only
/// for a model that has bumps of that kind (and reads them only then).
pub(super) struct Scratch {
    color: [[u8; 3]; BATCH],
    texel: [[u8; 3]; BATCH],
    fps: [Footprint; BATCH],
    /// Whether the layer being blended covers each pixel.
    covered: [bool; BATCH],
    /// The bump layers' change of height per pixel along x and y.
    db: [Vec2; BATCH],
    /// The thesis's bumps: a factor on the diffuse light.
    periodic: [f32; BATCH],
}

impl Scratch {
    pub(super) fn new() -> Self {
        Self {
            color: [[0; 3]; BATCH],
            texel: [[0; 3]; BATCH],
            fps: [Footprint::default(); BATCH],
            covered: [true; BATCH],
            db: [Vec2::ZERO; BATCH],
            periodic: [1.0; BATCH],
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
    pub scratch: Scratch,
    pub counts: Counts,
    /// The band's first row.
    pub y0: u32,
}

/// What a band did (see `RenderStats`): the shading counts its samples,
/// the magnified ones, its blends and the mappings' work; the band adds
/// the pixels shaded.
#[derive(Clone, Copy, Default)]
pub(super) struct Counts {
    pub shaded: u64,
    pub samples: u64,
    pub magnified: u64,
    pub blends: u64,
    /// Pixels whose normal was interpolated.
    pub normals: u64,
    /// Heights read by bump layers.
    pub bumps: u64,
    pub lookups: Lookups,
}

impl Counts {
    /// How many numbers a `Counts` holds.
    pub const LEN: usize = 10;

    /// Its numbers in a fixed order (for summing across bands).
    pub fn to_array(self) -> [u64; Self::LEN] {
        let l = self.lookups;
        [
            self.shaded,
            self.samples,
            self.magnified,
            self.blends,
            self.normals,
            self.bumps,
            l.template_hits,
            l.reflections,
            l.octaves,
            l.irradiance,
        ]
    }

    /// The inverse of [`Counts::to_array`].
    pub fn from_array(a: [u64; Self::LEN]) -> Self {
        let [
            shaded,
            samples,
            magnified,
            blends,
            normals,
            bumps,
            template_hits,
            reflections,
            octaves,
            irradiance,
        ] = a;
        Self {
            shaded,
            samples,
            magnified,
            blends,
            normals,
            bumps,
            lookups: Lookups {
                template_hits,
                reflections,
                octaves,
                irradiance,
            },
        }
    }
}

/// Blends `new` over `below`, keeping `keep`/256 of what lies below (ties
/// to even).
#[inline]
fn blend(below: [u8; 3], new: [u8; 3], keep: u32) -> [u8; 3] {
    let mut out = [0; 3];
    for c in 0..3 {
        out[c] = div256_even(u32::from(below[c]) * keep + u32::from(new[c]) * (256 - keep)) as u8;
    }
    out
}

/// The footprint of `layer` at texture coordinates `st` with derivatives
/// `d_dx`, `d_dy` (per unit texture), in that texture's texels.
#[inline]
fn footprint(layer: &PreparedLayer, w: u32, h: u32, st: Vec2, d_dx: Vec2, d_dy: Vec2) -> Footprint {
    let (sw, sh) = (layer.repeat[0] * w as f32, layer.repeat[1] * h as f32);
    let (t, dir) = if layer.flip_v {
        (1.0 - st.y, -1.0)
    } else {
        (st.y, 1.0)
    };
    Footprint {
        s: st.x * sw,
        t: t * sh,
        d_dx: [d_dx.x * sw, dir * d_dx.y * sh],
        d_dy: [d_dy.x * sw, dir * d_dy.y * sh],
    }
}

impl<S: Sampler> Shade<'_, '_, S> {
    /// Samples, blends, lights and writes the waiting pixels.
    pub(super) fn flush(&mut self) {
        let n = std::mem::take(&mut self.pending.n);
        if n == 0 {
            return;
        }
        let model = &self.p.models[self.pending.model as usize];
        let layers = &model.layers;
        if model.surface {
            let w = self.p.view.size[0] as usize;
            self.pending.fill_surfaces(n, &self.p.eye, w, self.y0);
        }
        let pending = &self.pending;
        let surfaces = &pending.surface[..n];
        let frags = &pending.frag[..n];
        let Scratch {
            color,
            texel,
            fps,
            covered,
            db,
            periodic,
        } = &mut self.scratch;
        color[..n].fill(model.material.color);
        covered[..n].fill(true);
        if model.bumps {
            db[..n].fill(Vec2::ZERO);
        }
        if model.periodic.is_some() {
            periodic[..n].fill(1.0);
        }
        for (index, layer) in layers.iter().enumerate() {
            // Whether a pixel of the batch misses this layer (a template
            // the line does not meet).
            let mut missed = false;
            // A bump layer reads the footprint's Jacobian whatever the
            // filter.
            let derivatives = S::NEEDS_DERIVATIVES || layer.bump.is_some();
            match &layer.source {
                Source::Texture { texture, map } => {
                    let tex = &self.p.textures[*texture];
                    let (w, h) = (tex.texture.width(), tex.texture.height());
                    match map {
                        None => {
                            for (fp, frag) in fps.iter_mut().zip(frags) {
                                *fp = footprint(layer, w, h, frag.uv, frag.d_dx, frag.d_dy);
                            }
                        }
                        Some(map) => {
                            let counts = &mut self.counts;
                            for ((fp, s), hit) in
                                fps.iter_mut().zip(surfaces).zip(covered.iter_mut())
                            {
                                let c = map.coords(s, derivatives, &mut counts.lookups);
                                *hit = c.is_some();
                                missed |= c.is_none();
                                let c = c.unwrap_or_default();
                                *fp = footprint(
                                    layer,
                                    w,
                                    h,
                                    c.st.as_vec2(),
                                    c.d_dx.as_vec2(),
                                    c.d_dy.as_vec2(),
                                );
                            }
                        }
                    }
                    self.counts.samples += n as u64;
                    if S::NEEDS_DERIVATIVES {
                        let magnified = fps[..n].iter().filter(|fp| !fp.is_minified()).count();
                        self.counts.magnified += magnified as u64;
                    }
                    tex.sample_batch(&self.sampler, layer.wrap, &fps[..n], &mut texel[..n]);
                }
                Source::Irradiance(irradiance) => {
                    for (t, s) in texel.iter_mut().zip(surfaces) {
                        *t = irradiance.color(s.at.n);
                    }
                    self.counts.lookups.irradiance += n as u64;
                }
                Source::Solid(solid) => {
                    if let Some(bump) = layer.bump {
                        // Heights differenced half a pixel either way.
                        let octaves = &mut self.counts.lookups.octaves;
                        let mut height = |s: &Surface, ex, ey| {
                            let at = Surface {
                                at: s.offset(ex, ey),
                                ..*s
                            };
                            let c = solid.color(&at, S::NEEDS_DERIVATIVES, octaves);
                            super::bump::height_of(c, bump.strength)
                        };
                        for (d, s) in db.iter_mut().zip(surfaces) {
                            *d += Vec2::new(
                                height(s, 0.5, 0.0) - height(s, -0.5, 0.0),
                                height(s, 0.0, 0.5) - height(s, 0.0, -0.5),
                            );
                        }
                        self.counts.bumps += 4 * n as u64;
                        continue;
                    }
                    for (t, s) in texel.iter_mut().zip(surfaces) {
                        *t = solid.color(s, S::NEEDS_DERIVATIVES, &mut self.counts.lookups.octaves);
                    }
                }
            }
            if let Some(bump) = layer.bump {
                let (strength, step) = (bump.strength, bump.step);
                for (((d, &g), fp), hit) in db
                    .iter_mut()
                    .zip(&texel[..n])
                    .zip(fps.iter())
                    .zip(covered.iter_mut())
                {
                    if std::mem::replace(hit, true) {
                        *d += height_change(g, fp, strength, step);
                    }
                }
                self.counts.bumps += n as u64;
                continue;
            }
            if let Some((bottom, pattern)) = &model.periodic
                && *bottom == index
            {
                for ((f, fp), hit) in periodic.iter_mut().zip(&fps[..n]).zip(covered.iter()) {
                    if *hit {
                        *f = pattern.factor(fp, S::NEEDS_DERIVATIVES);
                    }
                }
            }
            if layer.keep != 0 {
                self.counts.blends += n as u64;
            }
            if missed {
                for ((c, &t), hit) in color.iter_mut().zip(&texel[..n]).zip(covered.iter_mut()) {
                    if std::mem::replace(hit, true) {
                        *c = blend(*c, t, layer.keep);
                    } // else the layer misses here: what lies below shows
                }
            } else if layer.keep == 0 {
                color[..n].copy_from_slice(&texel[..n]);
            } else {
                for (c, &t) in color.iter_mut().zip(&texel[..n]) {
                    *c = blend(*c, t, layer.keep);
                }
            }
        }
        if self.p.needs != Needs::Plain {
            self.counts.normals += n as u64;
        }
        self.light(n);
    }

    /// Lights the `n` waiting pixels of colours `scratch.color` (their
    /// bump layers' height changes `scratch.db`, the thesis's bump factors
    /// `scratch.periodic`) and writes them.
    fn light(&mut self, n: usize) {
        let p = self.p;
        let pending = &self.pending;
        let Scratch {
            color,
            db,
            periodic,
            ..
        } = &self.scratch;
        let model = &p.models[pending.model as usize];
        let (lighting, material) = (&p.lighting, &model.material);
        let (bumps, pattern) = (model.bumps, model.periodic.is_some());
        let frags = &pending.frag[..n];
        let pixels = pending.index[..n].iter().zip(frags).zip(color);
        // The common cases in loops of their own.
        if !bumps && !pattern {
            match p.shading {
                Shading::None => {
                    for ((&i, _), &c) in pixels {
                        self.rows.color[i] = c;
                    }
                    return;
                }
                Shading::Gouraud if material.specular <= 0.0 => {
                    for ((&i, frag), &c) in pixels {
                        self.rows.color[i] = lit(c, Vec2::new(frag.shade.x, 0.0));
                    }
                    return;
                }
                _ => {}
            }
        }
        let w = p.view.size[0] as usize;
        let y0 = self.y0 as usize;
        // The direction to the eye from the pixel at band index i.
        let to_eye = |i: usize| {
            move || lighting.eye_from_pixel((i % w) as f32 + 0.5, (y0 + i / w) as f32 + 0.5)
        };
        for k in 0..n {
            let (i, frag) = (pending.index[k], &pending.frag[k]);
            // The normal as the bump layers leave it, if they change it.
            let bumped = || -> Option<Vec3> {
                if bumps {
                    perturb(&pending.surface[k], db[k])
                } else {
                    None
                }
            };
            let mut light = match p.shading {
                Shading::None if !pattern => {
                    self.rows.color[i] = color[k];
                    continue;
                }
                Shading::None => Vec2::X,
                Shading::Gouraud => {
                    let mut light = frag.shade;
                    if let Some(normal) = bumped() {
                        // The change the tilt makes to the light here (the
                        // eye's direction found once, if a highlight asks).
                        let mut eye = None;
                        let mut eye = || *eye.get_or_insert_with(to_eye(i));
                        let tilted = lighting.at(normal, &mut eye, material);
                        light += tilted - lighting.at(frag.normal, &mut eye, material);
                    }
                    light
                }
                Shading::Phong => {
                    let normal = bumped().unwrap_or(frag.normal);
                    lighting.at(normal, to_eye(i), material)
                }
            };
            if pattern {
                light.x *= periodic[k];
            }
            self.rows.color[i] = lit(color[k], light);
        }
    }
}

impl<S: Sampler> PixelOp for Shade<'_, '_, S> {
    const NEEDS_DERIVATIVES: bool = S::NEEDS_DERIVATIVES;

    fn set_row(&mut self, offset: usize) {
        self.rows.row = offset;
    }

    fn needs(&self) -> Needs {
        if self.depth_only {
            Needs::Plain
        } else {
            self.p.needs
        }
    }

    #[inline]
    fn pixel_on_surface(
        &mut self,
        x: usize,
        model: u32,
        frag: &Fragment,
        derivatives: &SurfaceDerivatives,
    ) -> bool {
        let shaded = self.pixel(x, model, frag);
        // The fragment just queued (if it was) takes its derivatives.
        if shaded && !self.depth_only {
            self.pending.deriv[self.pending.n - 1] = *derivatives;
        }
        shaded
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
