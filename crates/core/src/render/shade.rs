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
use super::light::{lit, lit_diffuse};
use super::pending::{BATCH, Pending};
use super::raster::{Fragment, LANES, Lanes, Needs, PixelOp, SurfaceDerivatives};
use super::target::fill_rgb;
use super::{Prepared, PreparedLayer, Source};
use crate::mapping::Lookups;
use crate::mapping::surface::Surface;
use crate::sample::simd::count_magnified;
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

/// The position in texels of `layer`'s `w × h` texture at texture
/// coordinates `st`, and the texels per unit texture along s and t.
#[inline]
fn position(layer: &PreparedLayer, w: u32, h: u32, st: Vec2) -> ([f32; 2], [f32; 2]) {
    let (sw, sh) = (layer.repeat[0] * w as f32, layer.repeat[1] * h as f32);
    let (t, dir) = if layer.flip_v {
        (1.0 - st.y, -1.0)
    } else {
        (st.y, 1.0)
    };
    ([st.x * sw, t * sh], [sw, dir * sh])
}

/// The footprint of `layer` at texture coordinates `st` with derivatives
/// `d_dx`, `d_dy` (per unit texture), in that texture's texels.
#[inline]
fn footprint(layer: &PreparedLayer, w: u32, h: u32, st: Vec2, d_dx: Vec2, d_dy: Vec2) -> Footprint {
    let ([s, t], [ds, dt]) = position(layer, w, h, st);
    Footprint {
        s,
        t,
        d_dx: [d_dx.x * ds, d_dx.y * dt],
        d_dy: [d_dy.x * ds, d_dy.y * dt],
    }
}

impl<S: Sampler> Shade<'_, '_, S> {
    /// Flushes the queue unless it has room for `count` more pixels of
    /// `model` (a batch is of one model), and makes it that model's.
    #[inline]
    fn make_room(&mut self, model: u32, count: usize) {
        let q = &self.pending;
        if q.n + count > BATCH || (q.n > 0 && q.model != model) {
            self.flush();
        }
        self.pending.model = model;
    }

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
        let Scratch {
            color,
            texel,
            fps,
            covered,
            db,
            periodic,
        } = &mut self.scratch;
        fill_rgb(&mut color[..n], model.material.color);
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
                        // Where nothing reads the derivatives, only the
                        // position is set (what the footprints hold past it
                        // is stale and unread).
                        None if !derivatives => {
                            for (k, fp) in fps[..n].iter_mut().enumerate() {
                                [fp.s, fp.t] = position(layer, w, h, pending.uv(k)).0;
                            }
                        }
                        None => {
                            for (k, fp) in fps[..n].iter_mut().enumerate() {
                                let (d_dx, d_dy) = pending.derivatives(k);
                                *fp = footprint(layer, w, h, pending.uv(k), d_dx, d_dy);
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
                        self.counts.magnified += count_magnified(&fps[..n]) as u64;
                    }
                    // Padded with copies of the last footprint to whole
                    // vector groups (their colours unused): cheaper than
                    // a remainder one at a time.
                    let m = tex.padded_len(&self.sampler, n).min(BATCH);
                    let last = fps[n - 1];
                    fps[n..m].fill(last);
                    tex.sample_batch(&self.sampler, layer.wrap, &fps[..m], &mut texel[..m]);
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
        // The common cases in loops of their own.
        if !bumps && !pattern {
            match p.shading {
                Shading::None => {
                    for (&i, &c) in pending.index[..n].iter().zip(&color[..n]) {
                        self.rows.color[i as usize] = c;
                    }
                    return;
                }
                Shading::Gouraud if material.specular <= 0.0 => {
                    let (index, diffuse) = (&pending.index, pending.diffuse());
                    lit_diffuse(n, index, diffuse, color, self.rows.color);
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
            // The interpolated normal, before any bump tilts it.
            let (i, smooth) = (pending.index[k] as usize, pending.normal[k]);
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
                    let mut light = pending.shade(k);
                    if let Some(normal) = bumped() {
                        // The change the tilt makes to the light here (the
                        // eye's direction found once, if a highlight asks).
                        let mut eye = None;
                        let mut eye = || *eye.get_or_insert_with(to_eye(i));
                        let tilted = lighting.at(normal, &mut eye, material);
                        light += tilted - lighting.at(smooth, &mut eye, material);
                    }
                    light
                }
                Shading::Phong => {
                    let normal = bumped().unwrap_or(smooth);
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
        self.make_room(model, 1);
        self.pending.push(i, frag);
        true
    }

    #[inline]
    fn pixels(&mut self, x: usize, n: usize, model: u32, lanes: &Lanes) -> u64 {
        let i = self.rows.row + x;
        #[cfg(target_arch = "x86_64")]
        if crate::sample::simd::avx2()
            && let Some(depth) = self.rows.depth.get_mut(i..i + LANES)
        {
            let depth: &mut [f32; LANES] = depth.try_into().expect("eight");
            // SAFETY: the CPU has AVX2.
            let pass = unsafe { Pending::depth_test8(depth, lanes, n, self.depth_test) };
            if self.depth_only || pass == 0 {
                return u64::from(pass.count_ones());
            }
            self.make_room(model, LANES);
            // SAFETY: the CPU has AVX2; the queue has room for eight.
            unsafe { self.pending.push8(i, pass, lanes, S::NEEDS_DERIVATIVES) };
            return u64::from(pass.count_ones());
        }
        super::raster::pixels_one_at_a_time(self, x, n, model, lanes)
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
