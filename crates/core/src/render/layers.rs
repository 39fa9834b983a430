//! A scene's layer made ready to draw: where its colour comes from — a
//! texture at the (s, t) of its mapping, an environment's irradiance or a
//! solid texture — and how it blends.

use glam::{DAffine3, DVec3};

use std::path::Path;

use crate::error::{Error, Location, Result};
use crate::mapping::Layout;
use crate::mapping::cube::{Cube, FACES, is_cross};
use crate::mapping::environment::{Irradiance, pad_poles};
use crate::mapping::solid::{Solid, SolidTexture};
use crate::mapping::{Finish, Map, Procedural, TemplateShape};
use crate::scene::{Layer, Mapping, TextureSource, Wrap};
use crate::texture::Texture;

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
    /// A bump layer's heights (its texture is then their gradient).
    pub bump: Option<Bump>,
}

/// A bump layer's heights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bump {
    /// World units of height per unit luminance.
    pub strength: f32,
    /// Luminance per texel that one gradient code stands for (0 for a
    /// solid texture, whose heights are differenced where they are read).
    pub step: f32,
}

impl PreparedLayer {
    /// Whether the layer reads the surface at each pixel (everything but
    /// a `uv` colour layer: a bump layer tilts the surface's normal).
    pub(crate) fn needs_surface(&self) -> bool {
        self.bump.is_some() || !matches!(self.source, Source::Texture { map: None, .. })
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

/// An environment as prepared: how its texture is laid out, and its
/// irradiance if a diffuse layer reads it.
#[derive(Clone, Debug)]
pub(crate) struct Environment {
    pub layout: Layout,
    pub irradiance: Option<Irradiance>,
}

/// The texture an environment layer filters — a lat-long image with rows
/// past its poles, or a cube's atlas (from a `cube:` folder or a cross
/// layout image) — with its layout, and its irradiance if `diffuse`.
///
/// # Errors
/// As the texture's loading, or a cube whose faces do not match.
pub(crate) fn environment_texture(
    source: &TextureSource,
    diffuse: bool,
) -> Result<(Texture, Environment)> {
    let cube = match source {
        TextureSource::Cube(dir) => Cube::from_faces(
            FACES
                .iter()
                .map(|f| cube_face(dir, f))
                .collect::<Result<Vec<_>>>()?,
        )?,
        _ => {
            let t = source.texture()?;
            if !is_cross(t.width(), t.height()) {
                let env = Environment {
                    layout: Layout::LatLong { rows: t.height() },
                    irradiance: diffuse.then(|| Irradiance::of(&t)),
                };
                return Ok((pad_poles(&t)?, env));
            }
            Cube::from_cross(&t)?
        }
    };
    let env = Environment {
        layout: Layout::Cube { size: cube.size },
        irradiance: diffuse.then(|| Irradiance::of_cube(&cube)),
    };
    Ok((cube.atlas()?, env))
}

/// The face `name` of the cube in folder `dir`: the first of
/// NAME.png, NAME.jpg, NAME.jpeg, NAME.exr that exists.
fn cube_face(dir: &Path, name: &str) -> Result<Texture> {
    let path = ["png", "jpg", "jpeg", "exr"]
        .iter()
        .map(|e| dir.join(format!("{name}.{e}")))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            Error::input(
                Location::file(dir),
                format!("the cube folder has no face {name} ({name}.png, .jpg, .jpeg or .exr)"),
            )
        })?;
    Texture::load(&path)
}

/// What `prepare` built of each distinct texture besides its tables: an
/// environment's layout and irradiance, a bump texture's code step.
#[derive(Clone, Debug, Default)]
pub(crate) struct Built {
    pub environment: Option<Environment>,
    pub bump_step: f32,
}

/// `layer` ready to draw, with its `texture` (`built[i]` for texture i).
pub(crate) fn prepare_layer(
    layer: &Layer,
    texture: LayerTexture,
    built: &[Built],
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
            layout: match texture {
                LayerTexture::Texels(t) => built[t]
                    .environment
                    .as_ref()
                    .map_or(Layout::LatLong { rows: 1 }, |e| e.layout),
                LayerTexture::Solid(_) => Layout::LatLong { rows: 1 },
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
        LayerTexture::Texels(t)
            if layer.is_diffuse_environment()
                && let Some(Built {
                    environment:
                        Some(Environment {
                            irradiance: Some(irradiance),
                            ..
                        }),
                    ..
                }) = built.get(t) =>
        {
            Source::Irradiance(irradiance.clone())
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
        bump: layer.bump.map(|strength| Bump {
            strength: strength as f32,
            step: match texture {
                LayerTexture::Texels(t) => built[t].bump_step,
                LayerTexture::Solid(_) => 0.0,
            },
        }),
    }
}
