//! A scene's layer made ready to draw: where its colour comes from — a
//! texture at the (s, t) of its mapping, an environment's irradiance or a
//! solid texture — and how it blends.

use glam::{DAffine3, DVec3};

use crate::mapping::environment::Irradiance;
use crate::mapping::solid::{Solid, SolidTexture};
use crate::mapping::{Finish, Map, Procedural, TemplateShape};
use crate::sample::Tables;
use crate::scene::{Layer, Mapping, Wrap};

/// Where a layer's colour comes from.
#[derive(Clone, Debug)]
pub(crate) enum Source {
    /// `textures[texture]`, filtered at the surface's (u, v) (`map` is
    /// `None`) or at the (s, t) of `map`.
    Texture {
        texture: usize,
        map: Option<Box<Map>>,
    },
    /// A diffuse surface under an environment.
    Irradiance(Irradiance),
    /// A procedural solid texture.
    Solid(Box<Procedural>),
}

/// A layer ready to draw.
#[derive(Clone, Debug)]
pub(crate) struct PreparedLayer {
    pub source: Source,
    pub wrap: Wrap,
    pub repeat: [f32; 2],
    pub flip_v: bool,
    /// Weight of what lies below, in 1/256 (transparency · 256).
    pub keep: u32,
}

impl PreparedLayer {
    /// Whether the layer reads the surface at each pixel (everything but
    /// `uv`).
    pub(crate) fn needs_surface(&self) -> bool {
        !matches!(self.source, Source::Texture { map: None, .. })
    }
}

/// Where a model's templates fit: its bounds before its transform, and
/// object from world (`None` when the model has no transform).
pub(crate) struct Placing {
    pub lo: DVec3,
    pub hi: DVec3,
    pub object: Option<DAffine3>,
}

/// A layer's texture: the index of its texels in the prepared textures,
/// or the solid texture it evaluates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LayerTexture {
    Texels(usize),
    Solid(Solid),
}

/// `layer` ready to draw, with its `texture` (`textures[i]` built from an
/// image of `heights[i]` rows, before any pole rows).
pub(crate) fn prepare_layer(
    layer: &Layer,
    texture: LayerTexture,
    textures: &[Tables],
    heights: &[u32],
    place: &Placing,
) -> PreparedLayer {
    let Placing { lo, hi, object } = *place;
    let resolve = |shape| layer.template.resolve(shape, lo, hi);
    let map = match (layer.mapping, layer.mapping.template_shape()) {
        (_, Some(shape)) => Some(Map::Template {
            template: resolve(shape),
            ray: layer.ray,
            centroid: (lo + hi) * 0.5,
            object,
        }),
        (Mapping::Environment, _) => Some(Map::Environment {
            roughness: if layer.finish == Finish::Glossy {
                layer.roughness
            } else {
                0.0
            },
            rows: match texture {
                LayerTexture::Texels(t) => heights[t],
                LayerTexture::Solid(_) => 0,
            },
        }),
        (Mapping::Solid, _) => Some(Map::Extruded {
            template: resolve(TemplateShape::Plane),
            object,
        }),
        _ => None,
    };
    let source = match texture {
        LayerTexture::Solid(solid) => Source::Solid(Box::new(Procedural {
            texture: SolidTexture::new(solid),
            template: resolve(TemplateShape::Box),
            object,
        })),
        LayerTexture::Texels(t) if layer.is_diffuse_environment() => {
            Source::Irradiance(Irradiance::of(&textures[t].texture))
        }
        LayerTexture::Texels(texture) => Source::Texture {
            texture,
            map: map.map(Box::new),
        },
    };
    PreparedLayer {
        source,
        wrap: layer.wrap,
        repeat: [layer.repeat.x as f32, layer.repeat.y as f32],
        flip_v: layer.flip_v,
        keep: (layer.transparency * 256.0).round() as u32,
    }
}
