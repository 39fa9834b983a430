//! Frames: [`Renderer::prepare`] turns a [`Scene`] into a [`Prepared`]
//! (world-space meshes, textures, the view), then [`Renderer::render`]
//! draws it into a [`Target`].
//!
//! `prepare` does everything a frame does not need to redo and skips what
//! the scene does not use: textures are built once each, lighting is not
//! computed with shading off. `render` allocates nothing once the target
//! has seen the scene: its working memory lives in the target and keeps
//! its capacity. It runs in four phases on the renderer's threads —
//! vertices, then triangles (cull, clip, project) in fixed chunks, then a
//! serial binning into 32-row bands, then the bands — and every result is
//! independent of the thread count, so frames are bit-identical for any.
//!
//! Its files are the stages in order: `clip` (homogeneous clipping),
//! `raster` (triangle setup and scan conversion), `shade` (what a pixel
//! does), `frame` (the four phases), `pool` (the threads), `target` (the
//! frame and its scratch) and `write` (PNG and EXR files of a target).

pub mod budget;
mod bump;
mod clip;
mod frame;
mod layers;
mod light;
mod pending;
mod pool;
mod raster;
mod shade;
mod target;
pub mod write;

pub use target::{Target, check_size};

pub(crate) use layers::{PreparedLayer, Source};

use std::sync::atomic::{AtomicBool, AtomicUsize};

use glam::{DAffine3, DVec3};

use crate::error::{Error, Location, Result};
use crate::mapping::surface::Eye;
use crate::mesh::Mesh;
use crate::sample::Tables;
use crate::scene::{Filter, Hidden, Mode, Scene, Shading};
use crate::view::View;
use pool::Pool;
use raster::Needs;

/// Rows per band: the unit of parallel work and of progress.
pub const BAND_ROWS: u32 = 32;

/// What a frame did, for tests and `--verbose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct RenderStats {
    /// Triangles of all models.
    pub triangles_in: u64,
    /// Skipped wholly outside the view volume (before any setup).
    pub outside: u64,
    /// Culled as back faces.
    pub culled: u64,
    /// Front faces (or any face, without culling) that cover no pixel
    /// centre: zero area on screen or too small.
    pub empty: u64,
    /// That crossed a clipping plane and were clipped.
    pub clipped: u64,
    /// Triangles handed to scan conversion (after clipping).
    pub drawn: u64,
    /// Pixels shaded (passed the depth test).
    pub pixels_shaded: u64,
    /// Vertices whose Gouraud intensity was computed (0 with shading off).
    pub vertices_lit: u64,
    /// Texture samples taken (a pixel takes one per layer).
    pub samples: u64,
    /// Of those, footprints under a texel, which every filter serves by
    /// bilinear reconstruction, reading no table (counted for filters
    /// that read derivatives; 0 otherwise).
    pub samples_magnified: u64,
    /// Layer colours blended over the one below (0 when every pixel's
    /// layers are one opaque layer).
    pub blends: u64,
    /// Lines met with a mapping template, the footprint's differences
    /// included (0 without `normal-*` layers).
    pub template_hits: u64,
    /// Reflected view rays looked up: environment layers and templates
    /// reached by `ray = "reflection"`, differences included.
    pub reflections: u64,
    /// Noise octaves evaluated by procedural solid textures.
    pub noise_octaves: u64,
    /// Irradiance evaluations of diffuse environment layers.
    pub irradiance: u64,
    /// Pixels whose normal was interpolated: for Phong's light, bump
    /// layers or the mappings of §4 (0 for Gouraud or no shading with
    /// `uv` colour layers alone).
    pub pixel_normals: u64,
    /// Heights read by bump layers (a texture's gradient once a pixel, a
    /// solid texture's height four times).
    pub bump_lookups: u64,
    /// Whether the frame was cancelled (bands not drawn keep the background).
    pub cancelled: bool,
}

/// What `prepare` built: textures and the tables their filter reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct PrepareStats {
    /// Distinct textures loaded or generated (one per source, however
    /// many layers name it).
    pub textures: u64,
    /// Summed-area tables.
    pub sat_tables: u64,
    /// Mip pyramids.
    pub mip_pyramids: u64,
    /// Repeated-integration tables (one per texture and wrap mode).
    pub repeated_tables: u64,
}

/// Progress and cancellation of a frame, shared with another thread.
#[derive(Debug, Default)]
pub struct Control {
    /// Set to stop the frame early.
    pub cancel: AtomicBool,
    /// Bands finished so far.
    pub bands_done: AtomicUsize,
}

/// A model ready to draw: its world-space mesh, layers and material.
#[derive(Clone, Debug)]
pub(crate) struct PreparedModel {
    pub mesh: Mesh,
    pub layers: Vec<PreparedLayer>,
    /// Whether a layer reads the surface at each pixel (any mapping but
    /// `uv`, any bump layer).
    pub surface: bool,
    /// Whether it has a bump layer.
    pub bumps: bool,
    /// The thesis's bumps, if on and the model has a colour layer with a
    /// texture: that bottom layer's index and the pattern.
    pub periodic: Option<(usize, bump::Periodic)>,
    pub material: light::PreparedMaterial,
}

/// A scene ready to render at one size.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub(crate) view: View,
    /// What recovers the surface at a pixel, for the mappings of §4.
    pub(crate) eye: Eye,
    /// What the frame's fragments need: the normal for per-pixel light,
    /// the surface for mappings and bumps.
    pub(crate) needs: Needs,
    /// The light, and the eye as lighting sees it.
    pub(crate) lighting: light::Lighting,
    pub(crate) models: Vec<PreparedModel>,
    pub(crate) textures: Vec<Tables>,
    pub(crate) background: [u8; 3],
    pub(crate) filter: Filter,
    pub(crate) shading: Shading,
    pub(crate) culling: bool,
    pub(crate) hidden: Hidden,
    pub(crate) mode: Mode,
    pub(crate) perspective: bool,
    /// First vertex of each model in the frame's vertex list, plus the end.
    pub(crate) vertex_start: Vec<usize>,
    /// First triangle of each model, plus the end.
    pub(crate) triangle_start: Vec<usize>,
}

impl Prepared {
    /// The view (camera matrices and size).
    #[must_use]
    pub fn view(&self) -> &View {
        &self.view
    }

    /// A target of the prepared size.
    ///
    /// # Errors
    /// Never for a prepared scene (its size was checked).
    pub fn new_target(&self) -> Result<Target> {
        Target::new(self.view.size[0], self.view.size[1])
    }

    /// This scene seen through `clip_from_world` instead (the same camera,
    /// its projection moved: the quality harness's sub-pixel shifts).
    pub(crate) fn reproject(&mut self, clip_from_world: glam::DMat4) {
        self.view.clip_from_world = clip_from_world;
        self.eye = self.eye.for_view(&self.view);
        self.lighting = self.lighting.for_eye(&self.eye);
    }

    /// Number of bands a frame is drawn in.
    #[must_use]
    pub fn bands(&self) -> usize {
        self.view.size[1].div_ceil(BAND_ROWS) as usize
    }

    /// Textures built for the scene, with the tables their filter needs.
    #[must_use]
    pub fn textures(&self) -> &[Tables] {
        &self.textures
    }

    /// What was built, counted from the textures' tables (for another
    /// filter space, the working values' tables: high and low bytes each).
    #[must_use]
    pub fn stats(&self) -> PrepareStats {
        let mut s = PrepareStats {
            textures: self.textures.len() as u64,
            ..PrepareStats::default()
        };
        let mut count = |t: &Tables| {
            s.sat_tables += u64::from(t.sat.is_some());
            s.mip_pyramids += u64::from(t.mips.is_some());
            s.repeated_tables += t.repeated.len() as u64;
        };
        for t in &self.textures {
            count(t);
            if let Some(wide) = &t.wide {
                count(&wide.high);
                count(&wide.low);
            }
        }
        s
    }
}

/// Renders prepared scenes on a fixed set of threads.
pub struct Renderer {
    pool: Pool,
}

impl Renderer {
    /// A renderer using `threads` threads (0 means all cores), at most
    /// [`MAX_THREADS`](crate::limits::MAX_THREADS) (more are clamped; the
    /// CLI refuses them).
    #[must_use]
    pub fn new(threads: usize) -> Self {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, usize::from)
        } else {
            threads
        }
        .min(crate::limits::MAX_THREADS);
        Self {
            pool: Pool::new(threads),
        }
    }

    /// Threads in use.
    #[must_use]
    pub fn threads(&self) -> usize {
        self.pool.threads()
    }

    /// Prepares `scene`: meshes in world space, each texture once, the view.
    ///
    /// # Errors
    /// A size out of range, a texture that cannot be loaded, a scene over
    /// the memory limit.
    pub fn prepare(&self, scene: &Scene) -> Result<Prepared> {
        let [w, h] = scene.output.size;
        check_size(w, h).map_err(|e| e.relocated(Location::field("output.size"), |m| m))?;
        if scene.light.extra.len() > crate::scene::MAX_EXTRA_LIGHTS {
            // The reader refuses such a file; a scene built in code is
            // refused here rather than lit by its first lights alone.
            return Err(Error::input(
                Location::field("light.extra"),
                format!(
                    "{} lights beside the first; the most is {}",
                    scene.light.extra.len(),
                    crate::scene::MAX_EXTRA_LIGHTS
                ),
            ));
        }
        let (distinct, texture_of) = budget::distinct_textures(scene);
        budget::check(scene, &distinct)?;
        let opts = &scene.render;
        // Each texture's tables, and for an environment its layout and
        // (for diffuse layers) its irradiance, for a bump texture its
        // gradient's code step.
        let (textures, built): (Vec<_>, Vec<_>) = distinct
            .iter()
            .map(|d| {
                let at = |e| at_layer(e, &d.field);
                let mut built = layers::Built::default();
                let texture = if d.environment {
                    let (t, env) = layers::environment_texture(d.source, d.diffuse).map_err(at)?;
                    built.environment = Some(env);
                    t
                } else if d.bump {
                    let height = d.source.texture().map_err(at)?;
                    let (gradient, step) =
                        bump::gradient_texture(&height, d.wraps[0]).map_err(at)?;
                    built.bump_step = step;
                    gradient
                } else {
                    d.source.texture().map_err(at)?
                };
                let space = d.space(opts.filter_space);
                let tables = Tables::for_layers(texture, d.filter(opts.filter), space, &d.wraps);
                Ok((tables, built))
            })
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        let mut models = Vec::with_capacity(scene.models.len());
        for (k, m) in scene.models.iter().enumerate() {
            let (mesh, bounds) = m.model.world_mesh_and_object_bounds().map_err(|e| {
                let field = format!("model[{k}].{}", e.field);
                e.at(Location::field(field))
            })?;
            let (lo, hi) = bounds.unwrap_or_default();
            let place = layers::Placing {
                lo: lo.as_dvec3(),
                hi: hi.as_dvec3(),
                object: (!m.model.transform.is_empty())
                    .then(|| DAffine3::from_mat4(m.model.world_from_object().inverse())),
            };
            let layers: Vec<PreparedLayer> = m
                .layers
                .iter()
                .zip(&texture_of[k])
                .map(|(layer, &t)| layers::prepare_layer(layer, t, &built, &place))
                .collect();
            let surface = layers.iter().any(PreparedLayer::needs_surface);
            let bumps = layers.iter().any(|l| l.bump.is_some());
            // The thesis's bumps follow the bottom colour layer's texels.
            let periodic = layers
                .iter()
                .position(|l| l.bump.is_none() && matches!(l.source, Source::Texture { .. }))
                .and_then(|bottom| Some((bottom, bump::Periodic::of(opts.bumps)?)));
            models.push(PreparedModel {
                mesh,
                layers,
                surface,
                bumps,
                periodic,
                material: light::PreparedMaterial::of(&m.material),
            });
        }
        let bounds = bounding_sphere(&models);
        let nearest = nearest_gap(&models, scene.camera.eye);
        let view = View::fitted(&scene.camera, [w, h], bounds, nearest);
        let mut vertex_start = vec![0];
        let mut triangle_start = vec![0];
        for m in &models {
            vertex_start.push(vertex_start.last().copied().unwrap_or(0) + m.mesh.vertices.len());
            triangle_start
                .push(triangle_start.last().copied().unwrap_or(0) + m.mesh.triangles.len());
        }
        let camera = &scene.camera;
        let eye = Eye::new(&view, camera.eye, camera.target - camera.eye);
        let textured = opts.mode == Mode::Textured;
        let needs = if models.iter().any(|m| m.bumps) {
            Needs::SurfaceAndFootprint
        } else if models.iter().any(|m| m.surface) {
            Needs::Surface
        } else if opts.shading == Shading::Phong && textured {
            Needs::Normal
        } else {
            Needs::Plain
        };
        Ok(Prepared {
            lighting: light::Lighting::new(&scene.light, &eye),
            eye,
            needs,
            view,
            models,
            textures,
            background: scene.output.background,
            filter: opts.filter,
            shading: opts.shading,
            culling: opts.culling,
            hidden: opts.hidden,
            mode: opts.mode,
            perspective: opts.interpolation == crate::scene::Interpolation::Perspective,
            vertex_start,
            triangle_start,
        })
    }

    /// Draws `prepared` into `target` (which must have its size).
    ///
    /// # Errors
    /// A target of another size.
    pub fn render(
        &self,
        prepared: &Prepared,
        target: &mut Target,
        control: &Control,
    ) -> Result<RenderStats> {
        frame::render(&self.pool, prepared, target, control, frame::Pass::Shade)
    }

    /// Counts, for every pixel, how many triangles cover it (no depth test,
    /// no shading) into `target.coverage`; for testing watertightness.
    ///
    /// # Errors
    /// A target of another size.
    pub fn coverage(&self, prepared: &Prepared, target: &mut Target) -> Result<RenderStats> {
        frame::render(
            &self.pool,
            prepared,
            target,
            &Control::default(),
            frame::Pass::Coverage,
        )
    }
}

/// A texture's error at the layer that names it (`model[k].layer[l].texture`),
/// the file it was read from kept in the message.
fn at_layer(e: Error, field: &str) -> Error {
    let at = Location::field(field);
    if let Error::Io { path, source, .. } = e {
        return Error::input(at, format!("cannot read {}: {source}", path.display()));
    }
    // The loader's own field `texture` is the layer's: said once.
    let mut place = e.location().cloned().unwrap_or_default();
    if place.field.as_deref() == Some("texture") {
        place.field = None;
    }
    e.relocated(at, |m| format!("{place}: {m}"))
}

/// How near the eye the nearest model may come: the distance to the nearest
/// model's bounding box, or for a box around the eye 10⁻³ of its half
/// diagonal (so that the near plane, 10⁻² of this, is 10⁻⁵ of the model's
/// size, as for a scene of that model alone).
fn nearest_gap(models: &[PreparedModel], eye: DVec3) -> Option<f64> {
    models
        .iter()
        .filter_map(|m| m.mesh.bounds())
        .map(|(lo, hi)| {
            let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
            let outside = (lo - eye).max(eye - hi).max(DVec3::ZERO).length();
            if outside > 0.0 {
                outside
            } else {
                (hi - lo).length() * 0.5 * 1e-3
            }
        })
        .reduce(f64::min)
}

/// A sphere around every vertex: the box's centre and half diagonal.
fn bounding_sphere(models: &[PreparedModel]) -> Option<(DVec3, f64)> {
    let (lo, hi) = models
        .iter()
        .filter_map(|m| m.mesh.bounds())
        .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))?;
    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
    Some(((lo + hi) * 0.5, (hi - lo).length() * 0.5))
}
