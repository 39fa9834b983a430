//! Scene files (TOML): output, camera, light, render options and models
//! with texture layers, read (`read.rs`) and written (`write.rs`). The
//! schema is documented in `docs/scene.md`; unknown keys are errors.

mod lines;
mod options;
mod read;
mod texture;
mod write;

pub use crate::mapping::{Finish, Placement, Ray};
/// The filter's own choices, named in scenes; they live with the filters.
pub use crate::sample::{Filter, FilterSpace, Level, MAX_SUPERSAMPLES, Order, Samples, Wrap};
pub use lines::FieldLines;
pub use options::{Colormap, Dither, Hidden, Interpolation, Mapping, Mode, Shading};
pub use texture::TextureSource;

use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};

use crate::error::Result;
use crate::mesh::Model;

/// The image to make.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Output {
    /// Width and height in pixels.
    pub size: [u32; 2],
    /// Background colour, 8-bit RGB.
    pub background: [u8; 3],
}

impl Default for Output {
    fn default() -> Self {
        Self {
            size: [512, 512],
            background: [0, 0, 0],
        }
    }
}

/// How the camera projects (thesis A.1 PROJECTION).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Projection {
    /// Perspective with a vertical field of view in degrees.
    Perspective {
        /// Vertical field of view, degrees, in (0, 180).
        fov_y_deg: f64,
    },
    /// Axonometric (orthographic) with the world-space height of the view.
    Axonometric {
        /// Height of the view volume, world units.
        height: f64,
    },
}

/// The camera: a right-handed look-at.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Camera {
    /// Projection and its parameter.
    pub projection: Projection,
    /// Eye position.
    pub eye: DVec3,
    /// Point looked at (not the eye).
    pub target: DVec3,
    /// Up direction (not along the line of sight).
    pub up: DVec3,
}

/// A directional light plus ambient, and further directional lights.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Light {
    /// Direction towards the light (need not be unit length).
    pub direction: DVec3,
    /// Diffuse intensity, ≥ 0.
    pub intensity: f64,
    /// Ambient intensity, in [0, 1].
    pub ambient: f64,
    /// More directional lights (at most [`MAX_EXTRA_LIGHTS`]), added to
    /// the first.
    pub extra: Vec<Directional>,
}

/// The most lights beside the first.
pub const MAX_EXTRA_LIGHTS: usize = 7;

/// A directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    /// Direction towards the light (not zero).
    pub direction: DVec3,
    /// Diffuse (and specular) intensity, ≥ 0.
    pub intensity: f64,
}

impl Default for Light {
    fn default() -> Self {
        Self {
            direction: DVec3::new(1.0, -1.0, 2.0),
            intensity: 1.0,
            ambient: 0.2,
            extra: Vec::new(),
        }
    }
}

/// Render options.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Texture filter.
    pub filter: Filter,
    /// The colour space the filter averages in.
    pub filter_space: FilterSpace,
    /// How surfaces are lit.
    pub shading: Shading,
    /// Back-face culling.
    pub culling: bool,
    /// Hidden-surface method.
    pub hidden: Hidden,
    /// Textured frame or wireframe.
    pub mode: Mode,
    /// Perspective-correct or affine interpolation.
    pub interpolation: Interpolation,
    /// Colormap emulation of the 8-bit display.
    pub colormap: Colormap,
    /// Dithering with the colormap.
    pub dither: Dither,
    /// The memory budget of `prepare` in bytes; `None` is
    /// [`crate::memory::default_limit`] (half of physical memory).
    pub memory_limit: Option<u64>,
    /// The thesis's periodic bumps (A.1 BUMP-HEIGHT, BUMP-WIDTH).
    pub bumps: Bumps,
}

/// The thesis's bumps (§5.4, A.1): the intensity altered periodically,
/// in cells of `width` texels of each model's bottom texture, by an
/// amount that grows with `height`. 1 and 1 map no bumps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bumps {
    /// BUMP-HEIGHT, 1 (none) to [`MAX_BUMP`].
    pub height: u32,
    /// BUMP-WIDTH: the period in texels, 1 (none) to [`MAX_BUMP`].
    pub width: u32,
}

/// The largest BUMP-HEIGHT and BUMP-WIDTH.
pub const MAX_BUMP: u32 = 256;

impl Default for Bumps {
    fn default() -> Self {
        Self {
            height: 1,
            width: 1,
        }
    }
}

impl Bumps {
    /// Whether bumps are mapped (both numbers above 1).
    #[must_use]
    pub fn are_on(self) -> bool {
        self.height > 1 && self.width > 1
    }
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            // Minified pixels filtered (summed-area boxes), magnified ones
            // bilinear: the accurate picture by default, at a price the
            // frame race measures.
            filter: Filter::AUTO,
            filter_space: FilterSpace::Rgb,
            shading: Shading::Gouraud,
            culling: true,
            hidden: Hidden::ZBuffer,
            mode: Mode::Textured,
            interpolation: Interpolation::Perspective,
            colormap: Colormap::None,
            dither: Dither::None,
            memory_limit: None,
            bumps: Bumps::default(),
        }
    }
}

/// One texture layer on a model (thesis §5.4: several textures blended by
/// a transparency coefficient).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Layer {
    /// The texture.
    pub texture: TextureSource,
    /// Where (s, t) come from.
    pub mapping: Mapping,
    /// 0 hides what lies below; 1 leaves it unchanged (thesis A.1).
    pub transparency: f64,
    /// Scale of s and t (how many times the texture repeats).
    pub repeat: DVec2,
    /// Wrap mode outside [0, 1].
    pub wrap: Wrap,
    /// Flip t (for textures uploaded with row 0 at t = 0).
    pub flip_v: bool,
    /// Where a `normal-*` mapping's template is (unset parts fit the
    /// model's bounding box).
    pub template: Placement,
    /// The line that carries a point to a `normal-*` mapping's template.
    pub ray: Ray,
    /// How an `environment` layer reflects its environment.
    pub finish: Finish,
    /// A `glossy` environment's lobe width in radians (0 to π/2).
    pub roughness: f64,
    /// `Some(strength)` makes this a bump layer: its texture's luminance
    /// (0 to 1) times `strength` is a height in world units, and the
    /// layer tilts the normal by that height's slope (Blinn) instead of
    /// colouring the surface.
    pub bump: Option<f64>,
}

impl Layer {
    /// An opaque `uv` layer of `texture` (of the mapping it requires, if
    /// any), repeated once, with wrap `repeat`: the defaults of a scene's
    /// `[[model.layer]]`.
    #[must_use]
    pub fn new(texture: TextureSource) -> Self {
        let mapping = texture.required_mapping().unwrap_or(Mapping::Uv);
        Self {
            texture,
            mapping,
            transparency: 0.0,
            repeat: DVec2::ONE,
            wrap: Wrap::Repeat,
            flip_v: false,
            template: Placement::default(),
            ray: Ray::Normal,
            finish: Finish::Mirror,
            roughness: 0.0,
            bump: None,
        }
    }

    /// Changes the mapping to `mapping`, resetting the options it does not
    /// read (a scene holding them would not read back).
    pub fn set_mapping(&mut self, mapping: Mapping) {
        self.mapping = mapping;
        if !mapping.reads_template() {
            self.template = Placement::default();
        }
        if !mapping.reads_ray() {
            self.ray = Ray::Normal;
        }
        if !mapping.reads_finish() {
            self.finish = Finish::Mirror;
            self.roughness = 0.0;
        }
    }

    /// Whether the layer reads only its environment's irradiance.
    #[must_use]
    pub fn is_diffuse_environment(&self) -> bool {
        self.mapping == Mapping::Environment && self.finish == Finish::Diffuse
    }
}

/// What a model's surface is made of (thesis §3.1: "colour, glossiness
/// can belong to an entire subobject").
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Material {
    /// The colour under the layers (all a model without layers shows).
    pub color: [u8; 3],
    /// Weight of the Blinn–Phong highlight, 0 (none) to 1.
    pub specular: f64,
    /// The highlight's exponent: larger is smaller and sharper, 1 to
    /// [`MAX_GLOSSINESS`].
    pub glossiness: f64,
}

/// The largest glossiness.
pub const MAX_GLOSSINESS: f64 = 10_000.0;

impl Default for Material {
    fn default() -> Self {
        Self {
            color: [255, 255, 255],
            specular: 0.0,
            glossiness: 32.0,
        }
    }
}

impl Material {
    /// A material of `color` with a highlight of weight `specular` and
    /// exponent `glossiness` (not checked: the scene reader checks).
    #[must_use]
    pub fn new(color: [u8; 3], specular: f64, glossiness: f64) -> Self {
        Self {
            color,
            specular,
            glossiness,
        }
    }
}

/// A model placed in the scene with its layers.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneModel {
    /// Optional name (used for OBJ groups and the app's lists).
    pub name: Option<String>,
    /// Geometry and transformation.
    pub model: Model,
    /// Its surface's colour and highlight.
    pub material: Material,
    /// Texture layers, bottom first.
    pub layers: Vec<Layer>,
}

/// A whole scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The image to make.
    pub output: Output,
    /// The camera.
    pub camera: Camera,
    /// The light.
    pub light: Light,
    /// Render options.
    pub render: RenderOptions,
    /// The models.
    pub models: Vec<SceneModel>,
    /// Where each field was in the scene's file (empty for a scene not
    /// read from one); not part of the scene's value.
    pub lines: FieldLines,
}

/// The scene the app opens with: a checker-mapped superellipsoid.
pub const DEFAULT_SCENE: &str = include_str!("default.toml");

impl Scene {
    /// Reads a scene file; relative paths in it resolve against its folder.
    ///
    /// # Errors
    /// I/O failure, TOML syntax, a missing or unknown key, a wrong type or
    /// an invalid value; the error names the file, line and field. Files
    /// the scene names (OBJ and model files) are read too, and their errors
    /// name them.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::io::read_text_at_most(path, crate::limits::MAX_TOML_BYTES)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml(&text, path, base)
    }

    /// Parses scene text; errors name `name` as the file, and relative
    /// paths resolve against `base_dir`.
    ///
    /// # Errors
    /// As [`Scene::from_file`].
    pub fn from_toml(text: &str, name: &Path, base_dir: &Path) -> Result<Self> {
        read::scene(text, name, base_dir)
    }

    /// The scene as scene-file text that [`Scene::from_toml`] with the same
    /// `base_dir` reads back to an equal scene. Image paths under
    /// `base_dir` are written relative to it.
    ///
    /// # Errors
    /// No models, an invalid model, or an image path that is not UTF-8;
    /// the error names the field.
    pub fn to_toml(&self, base_dir: &Path) -> Result<String> {
        write::scene(self, base_dir)
    }

    /// Saves the scene atomically at `path` (image paths relative to its
    /// folder where they lie under it).
    ///
    /// The text is read back before it is written: a scene the reader
    /// would refuse (built through the API past a limit the reader checks)
    /// is refused here, with the reader's message.
    ///
    /// # Errors
    /// As [`Scene::to_toml`] or the reader (nothing is written), or I/O
    /// failure.
    pub fn write_file(&self, path: &Path) -> Result<()> {
        let base = path.parent().unwrap_or(Path::new("."));
        let text = self.to_toml(base).map_err(|e| e.in_file(path))?;
        crate::io::refuse_unreadable(path, Self::from_toml(&text, path, base))?;
        crate::io::write_atomic(path, text.as_bytes())
    }

    /// The embedded default scene ([`DEFAULT_SCENE`]).
    ///
    /// # Panics
    /// Never: a test parses it.
    #[must_use]
    pub fn default_scene() -> Self {
        Self::from_toml(
            DEFAULT_SCENE,
            &PathBuf::from("<default scene>"),
            Path::new("."),
        )
        .expect("the embedded default scene is valid")
    }
}
