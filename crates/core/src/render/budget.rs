//! The memory budget `prepare` checks before it allocates anything: every
//! texture's tables (from its size alone — a file's header), every
//! model's mesh (from its parameters) and the frame, weighed against
//! `render.memory_limit` (default: half of physical memory).

use super::layers::LayerTexture;
use crate::error::{Error, Location, Result};
use crate::memory::{default_limit, format_bytes};
use crate::sample::Tables;
use crate::scene::{Filter, FilterSpace, Mapping, Scene, TextureSource, Wrap};

/// Heap bytes a vertex takes while a model is prepared and drawn: the
/// object- and world-space copies, the weld map of the normals and the
/// clip-space vertex of a frame.
const VERTEX_BYTES: u64 = 2 * 32 + 48 + 40;

/// Heap bytes a triangle takes: two index copies and its share of a
/// frame's scratch (the screen triangle, its draw-order and bin entries).
const TRIANGLE_BYTES: u64 = 2 * 12 + 176;

/// Heap bytes a pixel of the frame takes: colour, depth, coverage and the
/// 8-bit display's copies.
const PIXEL_BYTES: u64 = 3 + 4 + 2 + 7;

/// What a scene will take, by part.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Estimate {
    /// Texels and tables of every distinct texture.
    pub textures: u64,
    /// Meshes of every model.
    pub meshes: u64,
    /// The frame.
    pub frame: u64,
    /// The largest part: its field and bytes.
    pub largest: Option<(String, u64)>,
}

impl Estimate {
    /// The whole.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.textures
            .saturating_add(self.meshes)
            .saturating_add(self.frame)
    }

    fn add(&mut self, field: impl FnOnce() -> String, bytes: u64) {
        if self.largest.as_ref().is_none_or(|(_, b)| bytes > *b) {
            self.largest = Some((field(), bytes));
        }
    }
}

/// The distinct textures of a scene, each once: what `prepare` builds a
/// [`Tables`] for.
pub(crate) struct Distinct<'a> {
    /// The texture.
    pub source: &'a TextureSource,
    /// The distinct wraps its layers use, in the order first used.
    pub wraps: Vec<Wrap>,
    /// The first layer that names it: `model[k].layer[l].texture`.
    pub field: String,
    /// Whether a layer filters it (every layer but a diffuse
    /// environment's, which reads only its irradiance): else it needs no
    /// filter tables.
    pub filtered: bool,
    /// Whether environment layers use it: built as an environment (a
    /// lat-long image with rows past each pole, or a cube's atlas; see
    /// [`environment_texture`](super::layers::environment_texture)), and
    /// distinct from the same image used otherwise.
    pub environment: bool,
    /// Whether a diffuse environment layer uses it (its irradiance).
    pub diffuse: bool,
    /// Whether bump layers use it: built as its gradient (see
    /// [`gradient_texture`](super::bump::gradient_texture)), distinct from
    /// the same image used for colour, and filtered in RGB whatever the
    /// scene's filter space (the gradient's codes are linear).
    pub bump: bool,
}

impl Distinct<'_> {
    /// The colour space its tables average in: the scene's, or RGB for a
    /// bump layer's gradient.
    pub fn space(&self, scene_space: FilterSpace) -> FilterSpace {
        if self.bump {
            FilterSpace::Rgb
        } else {
            scene_space
        }
    }

    /// The filter its tables serve: the scene's, or point sampling (no
    /// tables) when no layer filters it.
    pub fn filter(&self, scene_filter: Filter) -> Filter {
        if self.filtered {
            scene_filter
        } else {
            Filter::Point
        }
    }
}

/// Each distinct texture of `scene` once, and for every layer (by model,
/// then layer) the index of its texture in that list (or the solid
/// texture it names, which has no texels).
pub(crate) fn distinct_textures(scene: &Scene) -> (Vec<Distinct<'_>>, Vec<Vec<LayerTexture>>) {
    let mut seen: Vec<Distinct<'_>> = Vec::new();
    let index = scene
        .models
        .iter()
        .enumerate()
        .map(|(k, m)| {
            m.layers
                .iter()
                .enumerate()
                .map(|(l, layer)| {
                    if let TextureSource::Solid(solid) = layer.texture {
                        return LayerTexture::Solid(solid);
                    }
                    let diffuse = layer.is_diffuse_environment();
                    let filtered = !diffuse;
                    let environment = layer.mapping == Mapping::Environment;
                    let bump = layer.bump.is_some();
                    let same = |d: &Distinct<'_>| {
                        *d.source == layer.texture && d.environment == environment && d.bump == bump
                    };
                    LayerTexture::Texels(match seen.iter().position(same) {
                        Some(i) => {
                            if !seen[i].wraps.contains(&layer.wrap) {
                                seen[i].wraps.push(layer.wrap);
                            }
                            seen[i].filtered |= filtered;
                            seen[i].diffuse |= diffuse;
                            i
                        }
                        None => {
                            seen.push(Distinct {
                                source: &layer.texture,
                                wraps: vec![layer.wrap],
                                field: format!("model[{k}].layer[{l}].texture"),
                                filtered,
                                environment,
                                diffuse,
                                bump,
                            });
                            seen.len() - 1
                        }
                    })
                })
                .collect()
        })
        .collect();
    (seen, index)
}

/// What `scene` will take in memory, estimated from sizes alone; reads
/// image headers, nothing more.
///
/// # Errors
/// A texture whose header cannot be read, named by its layer.
pub fn estimate(scene: &Scene) -> Result<Estimate> {
    estimate_of(scene, &distinct_textures(scene).0)
}

fn estimate_of(scene: &Scene, seen: &[Distinct<'_>]) -> Result<Estimate> {
    let mut est = Estimate::default();
    let opts = &scene.render;
    for (k, m) in scene.models.iter().enumerate() {
        let (v, t) = m.model.geometry.mesh_size();
        let bytes = v
            .saturating_mul(VERTEX_BYTES)
            .saturating_add(t.saturating_mul(TRIANGLE_BYTES));
        est.meshes = est.meshes.saturating_add(bytes);
        est.add(
            || format!("model[{k}] ({v} vertices, {t} triangles)"),
            bytes,
        );
    }
    for d in seen {
        let (source, field) = (d.source, &d.field);
        let (w, mut h) = source.dimensions().map_err(|e| super::at_layer(e, field))?;
        if d.environment {
            // Rows past the poles (a cube's atlas is smaller than its cross).
            h += 2 * crate::mapping::environment::pole_rows(h);
        }
        let filter = d.filter(opts.filter);
        let bytes = Tables::estimate_bytes(w, h, filter, d.space(opts.filter_space), d.wraps.len());
        est.textures = est.textures.saturating_add(bytes);
        est.add(
            || format!("{field} ({source}, {w}×{h}, with {filter})"),
            bytes,
        );
    }
    let [w, h] = scene.output.size;
    est.frame = u64::from(w) * u64::from(h) * PIXEL_BYTES;
    Ok(est)
}

/// Refuses `scene` if its estimate of `textures` (its distinct textures)
/// and the rest is over its memory limit.
///
/// # Errors
/// The estimate, its parts and the limit, at `render.memory_limit`.
pub(crate) fn check(scene: &Scene, textures: &[Distinct<'_>]) -> Result<()> {
    let (limit, whose) = match scene.render.memory_limit {
        Some(l) => (l, "render.memory_limit"),
        None => (
            default_limit(),
            "the default, half of this machine's memory",
        ),
    };
    let est = estimate_of(scene, textures)?;
    if est.total() <= limit {
        return Ok(());
    }
    let largest = est
        .largest
        .as_ref()
        .map(|(what, b)| format!("; the largest part is {what} at {}", format_bytes(*b)))
        .unwrap_or_default();
    Err(Error::limit(
        Location::field("render.memory_limit"),
        format!(
            "the scene needs about {} (textures and their tables {}, meshes {}, frame {}){largest}; \
             the memory limit is {} ({whose}). Use smaller textures or segments, a filter with \
             fewer tables, or raise the limit (`memory_limit` in [render], or --memory-limit)",
            format_bytes(est.total()),
            format_bytes(est.textures),
            format_bytes(est.meshes),
            format_bytes(est.frame),
            format_bytes(limit),
        ),
    ))
}
