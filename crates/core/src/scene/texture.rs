//! Where a layer's texture comes from: an image file or a procedural name.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::limits::MAX_TEXTURE_SIDE;

/// A layer's texture.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum TextureSource {
    /// An image file (PNG, JPEG, EXR or the thesis's format), resolved
    /// against the scene file's folder.
    Image(PathBuf),
    /// `checker:SIZE:CHECKS`: a SIZE×SIZE image whose texel (i, j), j the
    /// row from the top, is white when ⌊i·CHECKS/SIZE⌋ + ⌊j·CHECKS/SIZE⌋
    /// is even and black otherwise.
    Checker {
        /// Side in texels, 1 to [`MAX_TEXTURE_SIDE`].
        size: u32,
        /// Checks along each side, 1 to `size`.
        checks: u32,
    },
    /// `zoneplate:SIZE`: a SIZE×SIZE grey zone plate, the aliasing torture
    /// test: texel (i, j) has value round(127.5 + 127.5·cos(π r²/SIZE)),
    /// r the distance of its centre from the image centre in texels, so
    /// the rings' frequency rises linearly from 0 at the centre to the
    /// Nyquist limit (½ cycle per texel) at the middle of each edge.
    Zoneplate {
        /// Side in texels, 2 to [`MAX_TEXTURE_SIDE`].
        size: u32,
    },
    /// `sky:SIZE`: a 2·SIZE × SIZE lat-long environment (world z up): a
    /// sky brightening towards the horizon with a sun disc, over ground
    /// checked 24 × 6 in longitude and latitude.
    Sky {
        /// Height in texels, 2 to [`MAX_TEXTURE_SIDE`]/2.
        size: u32,
    },
    /// `cube:FOLDER`: a cube-map environment, the six faces `px`, `nx`,
    /// `py`, `ny`, `pz`, `nz` (`.png`, `.jpg`, `.jpeg` or `.exr`) in
    /// FOLDER, resolved against the scene file's folder; for
    /// `mapping = "environment"` only.
    Cube(PathBuf),
    /// A procedural solid texture (`noise:…`, `marble:…`, `wood:…`,
    /// `checker3d:…`, see [`crate::mapping::solid::Solid`]): for
    /// `mapping = "solid"` only; it has no texels.
    Solid(crate::mapping::solid::Solid),
    /// A texture held in memory (the app's paint brush canvas): mapped
    /// as it is, without a file. Scene files cannot name one; writing a
    /// scene that holds one is an error.
    Memory {
        /// What the app calls it (shown as `memory:NAME`).
        name: String,
        /// The texels.
        texture: Arc<crate::texture::Texture>,
    },
}

impl TextureSource {
    /// Parses a layer's `texture` string: `checker:SIZE:CHECKS`,
    /// `zoneplate:SIZE`, `sky:SIZE`, `cube:FOLDER`, a solid texture, or else an image path relative
    /// to `base_dir`.
    ///
    /// # Errors
    /// A malformed `checker:` description, or an empty path.
    pub fn parse(text: &str, base_dir: &Path) -> Result<Self, String> {
        if let Some(rest) = text.strip_prefix("checker:") {
            let bad = || {
                format!(
                    "\"{text}\": expected checker:SIZE:CHECKS with 1 ≤ CHECKS ≤ SIZE ≤ {MAX_TEXTURE_SIDE}"
                )
            };
            let (size, checks) = rest.split_once(':').ok_or_else(bad)?;
            let size: u32 = size.parse().map_err(|_| bad())?;
            let checks: u32 = checks.parse().map_err(|_| bad())?;
            if !(1..=MAX_TEXTURE_SIDE).contains(&size) || !(1..=size).contains(&checks) {
                return Err(bad());
            }
            return Ok(Self::Checker { size, checks });
        }
        if let Some(rest) = text.strip_prefix("zoneplate:") {
            let size = rest
                .parse()
                .ok()
                .filter(|s| (2..=MAX_TEXTURE_SIDE).contains(s));
            return size.map(|size| Self::Zoneplate { size }).ok_or_else(|| {
                format!("\"{text}\": expected zoneplate:SIZE with 2 ≤ SIZE ≤ {MAX_TEXTURE_SIDE}")
            });
        }
        if let Some(rest) = text.strip_prefix("sky:") {
            let size = rest
                .parse()
                .ok()
                .filter(|s| (2..=MAX_TEXTURE_SIDE / 2).contains(s));
            return size.map(|size| Self::Sky { size }).ok_or_else(|| {
                format!(
                    "\"{text}\": expected sky:SIZE with 2 ≤ SIZE ≤ {}",
                    MAX_TEXTURE_SIDE / 2
                )
            });
        }
        if let Some(dir) = text.strip_prefix("cube:") {
            if dir.is_empty() {
                return Err(format!("\"{text}\": expected cube:FOLDER"));
            }
            return Ok(Self::Cube(base_dir.join(dir)));
        }
        if let Some(solid) = crate::mapping::solid::Solid::parse(text) {
            return solid.map(Self::Solid);
        }
        if text.is_empty() {
            return Err("an empty texture path".into());
        }
        Ok(Self::Image(base_dir.join(text)))
    }
}

impl TextureSource {
    /// The texture this source names: generated, read from its file, or
    /// the one held in memory.
    ///
    /// # Errors
    /// As [`crate::texture::Texture::load`] for image files.
    pub fn texture(&self) -> crate::error::Result<crate::texture::Texture> {
        use crate::texture::Texture;
        match self {
            Self::Checker { size, checks } => Ok(Texture::checker(*size, *checks)),
            Self::Zoneplate { size } => Ok(Texture::zoneplate(*size)),
            Self::Sky { size } => crate::mapping::environment::sky(*size),
            Self::Image(path) => Texture::load(path),
            Self::Memory { texture, .. } => Ok((**texture).clone()),
            Self::Solid(solid) => Err(crate::error::Error::input(
                crate::error::Location::field("texture"),
                format!("{solid} is a solid texture: it has no image"),
            )),
            Self::Cube(dir) => Err(crate::error::Error::input(
                crate::error::Location::field("texture"),
                format!(
                    "cube:{} is a cube map: environment layers only",
                    dir.display()
                ),
            )),
        }
    }
}

impl TextureSource {
    /// The one mapping this texture can be used with, if it is bound to
    /// one: a cube map is an environment, a solid texture needs `solid`.
    #[must_use]
    pub fn required_mapping(&self) -> Option<super::Mapping> {
        match self {
            Self::Cube(_) => Some(super::Mapping::Environment),
            Self::Solid(_) => Some(super::Mapping::Solid),
            _ => None,
        }
    }
}

impl TextureSource {
    /// The texture's size in texels without making it: a file's header,
    /// a procedural texture's size (0 × 0 for a solid texture).
    ///
    /// # Errors
    /// As [`crate::texture::Texture::file_dimensions`].
    pub fn dimensions(&self) -> crate::error::Result<(u32, u32)> {
        match self {
            Self::Checker { size, .. } | Self::Zoneplate { size } => Ok((*size, *size)),
            Self::Sky { size } => Ok((2 * size, *size)),
            Self::Image(path) => crate::texture::Texture::file_dimensions(path),
            Self::Memory { texture, .. } => Ok((texture.width(), texture.height())),
            Self::Solid(_) => Ok((0, 0)),
            // Six faces: as many texels as a 3 × 2 atlas of them.
            Self::Cube(dir) => {
                let face = ["png", "jpg", "jpeg", "exr"]
                    .iter()
                    .map(|e| dir.join(format!("px.{e}")))
                    .find(|p| p.is_file())
                    .ok_or_else(|| {
                        crate::error::Error::input(
                            crate::error::Location::file(dir),
                            "the cube folder has no face px (px.png, .jpg, .jpeg or .exr)",
                        )
                    })?;
                let (w, h) = crate::texture::Texture::file_dimensions(&face)?;
                Ok((w.saturating_mul(3), h.saturating_mul(2)))
            }
        }
    }
}

/// The text [`TextureSource::parse`] reads: `checker:SIZE:CHECKS`,
/// `zoneplate:SIZE`, or the image path as it is held.
impl std::fmt::Display for TextureSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Checker { size, checks } => write!(f, "checker:{size}:{checks}"),
            Self::Zoneplate { size } => write!(f, "zoneplate:{size}"),
            Self::Sky { size } => write!(f, "sky:{size}"),
            Self::Image(path) => write!(f, "{}", path.display()),
            Self::Memory { name, .. } => write!(f, "memory:{name}"),
            Self::Solid(solid) => write!(f, "{solid}"),
            Self::Cube(dir) => write!(f, "cube:{}", dir.display()),
        }
    }
}
