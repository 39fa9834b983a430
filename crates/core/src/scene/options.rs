//! The named choices of a scene file (render options and layer settings),
//! each spelled once: the enum, its scene-file names and its parser.

use std::fmt;

/// Declares an enum whose variants have scene-file names.
macro_rules! named_enum {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $text:literal,)+ }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)+
        }

        impl $name {
            /// Every variant's scene-file name, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($text,)+];
            const ALL: &'static [$name] = &[$($name::$variant,)+];

            /// The scene-file name.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self { $($name::$variant => $text,)+ }
            }

            /// The variant at `index` of [`Self::NAMES`].
            pub(crate) fn from_index(index: usize) -> Self {
                Self::ALL[index]
            }

            /// The variant named `text`, if any.
            #[must_use]
            pub fn from_name(text: &str) -> Option<Self> {
                Self::NAMES.iter().position(|n| *n == text).map(Self::from_index)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

named_enum! {
    /// Gouraud shading on or off (thesis A.1 SHADING).
    Shading {
        /// Per-vertex diffuse intensity, interpolated (§3.1).
        Gouraud = "gouraud",
        /// Texture colour as is.
        None = "none",
    }
}

named_enum! {
    /// Hidden-surface method.
    Hidden {
        /// Per-pixel depth test.
        ZBuffer = "zbuffer",
        /// Painter's algorithm by farthest depth, as the thesis (§3.4).
        DepthSort = "depth-sort",
    }
}

named_enum! {
    /// What a frame shows.
    Mode {
        /// Filled, textured and shaded triangles.
        Textured = "textured",
        /// Hidden-surface-eliminated wireframe (thesis figs. 3.3–3.5).
        Wireframe = "wireframe",
    }
}

named_enum! {
    /// How attributes are interpolated across a triangle on screen.
    Interpolation {
        /// Perspective-correct.
        Perspective = "perspective",
        /// Linear in screen space, for comparison.
        Affine = "affine",
    }
}

named_enum! {
    /// How the frame is mapped to the 8-bit, 256-entry colormap (§2.1).
    Colormap {
        /// True colour; no colormap.
        None = "none",
        /// Entries taken by colours in scan order, then nearest entry.
        Fill = "fill",
        /// A homogeneous preloaded palette.
        Uniform = "uniform",
        /// A palette chosen for the image.
        Adaptive = "adaptive",
    }
}

named_enum! {
    /// Dithering applied with a colormap.
    Dither {
        /// None.
        None = "none",
        /// Bayer 8×8 ordered dither.
        Ordered = "ordered",
        /// Floyd–Steinberg error diffusion, serpentine.
        Fs = "fs",
    }
}

named_enum! {
    /// Where a layer's texture coordinates come from (thesis §4).
    Mapping {
        /// Surface parameterization: (s, t) = (u, v).
        Uv = "uv",
        /// Normal-vector intersection with a plane template.
        NormalPlane = "normal-plane",
        /// Normal-vector intersection with a cylinder template.
        NormalCylinder = "normal-cylinder",
        /// Normal-vector intersection with a sphere template.
        NormalSphere = "normal-sphere",
        /// Normal-vector intersection with a box template.
        NormalBox = "normal-box",
        /// Environment mapping by the reflection vector.
        Environment = "environment",
        /// Solid texture: object-space position into a 3-D texture.
        Solid = "solid",
    }
}

named_enum! {
    /// The colour space a filter averages in (thesis §5.3).
    FilterSpace {
        /// The texels' own (sRGB-encoded) values, channel by channel.
        Rgb = "rgb",
        /// Linear light: the sRGB decoding.
        Linear = "linear",
        /// CIE U*V*W*, from linear light (thesis eq. (1), (2)).
        Uvw = "uvw",
    }
}

named_enum! {
    /// What happens to texture coordinates outside [0, 1].
    Wrap {
        /// Tile.
        Repeat = "repeat",
        /// Hold the edge texel.
        Clamp = "clamp",
        /// Tile, mirroring every other copy.
        Mirror = "mirror",
    }
}

/// The texture filter (thesis §5), as named in scenes and `--filter`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// Nearest texel.
    Point,
    /// Bilinear interpolation of the four nearest texels.
    Bilinear,
    /// Williams's mipmap pyramid, trilinear.
    Trilinear,
    /// Repeated integration of order 1–4 (Heckbert); order 1 is Crow's
    /// summed-area table, `sat`.
    RepeatedIntegration(u8),
    /// Glassner's adaptive summed-area table.
    SatAdaptive,
    /// Elliptical weighted average (Greene & Heckbert).
    Ewa,
    /// N×N regular supersampling.
    Super(u8),
    /// N×N stratified (jittered) supersampling, seeded.
    Jitter(u8),
    /// A filter per pixel from the footprint, at quality level 0–4
    /// (`auto:Q` or the scene's `quality` = Q, level = round(4·Q); see
    /// `sample/auto.rs`).
    Auto(u8),
}

/// Largest N of `super:N` and `jitter:N`.
pub const MAX_SUPERSAMPLES: u8 = 16;

impl Filter {
    /// The filter names a scene accepts (`N` stands for 1–16).
    pub const NAMES: &'static [&'static str] = &[
        "point",
        "bilinear",
        "trilinear",
        "sat",
        "sat-adaptive",
        "ri1",
        "ri2",
        "ri3",
        "ri4",
        "ewa",
        "super:N",
        "jitter:N",
        "auto",
        "auto:Q",
    ];

    /// One filter of each kind, from cheap to dear (supersampling at 4×4):
    /// what the quality harness and the reference images compare.
    pub const EACH_KIND: &'static [&'static str] = &[
        "point",
        "bilinear",
        "trilinear",
        "sat",
        "sat-adaptive",
        "ri2",
        "ri3",
        "ri4",
        "ewa",
        "super:4",
        "jitter:4",
    ];

    /// The `auto` level of quality `q` in [0, 1]: round(4·q).
    #[must_use]
    pub fn auto_level(q: f64) -> u8 {
        (q.clamp(0.0, 1.0) * 4.0).round() as u8
    }

    /// Parses a filter name.
    ///
    /// # Errors
    /// A message naming the accepted filters.
    pub fn parse(text: &str) -> Result<Self, String> {
        let samples = |n: &str| {
            n.parse::<u8>()
                .ok()
                .filter(|n| (1..=MAX_SUPERSAMPLES).contains(n))
                .ok_or_else(|| format!("\"{text}\": N must be from 1 to {MAX_SUPERSAMPLES}"))
        };
        Ok(match text {
            "point" => Self::Point,
            "bilinear" => Self::Bilinear,
            "trilinear" => Self::Trilinear,
            "sat" | "ri1" => Self::RepeatedIntegration(1),
            "ri2" => Self::RepeatedIntegration(2),
            "ri3" => Self::RepeatedIntegration(3),
            "ri4" => Self::RepeatedIntegration(4),
            "sat-adaptive" => Self::SatAdaptive,
            "ewa" => Self::Ewa,
            "auto" => Self::Auto(Self::auto_level(0.5)),
            _ => {
                if let Some(n) = text.strip_prefix("super:") {
                    Self::Super(samples(n)?)
                } else if let Some(n) = text.strip_prefix("jitter:") {
                    Self::Jitter(samples(n)?)
                } else if let Some(q) = text.strip_prefix("auto:") {
                    let q = q.parse::<f64>().ok().filter(|q| (0.0..=1.0).contains(q));
                    Self::Auto(Self::auto_level(q.ok_or_else(|| {
                        format!("\"{text}\": Q must be a quality from 0 to 1")
                    })?))
                } else {
                    return Err(format!(
                        "unknown filter \"{text}\"; expected one of: {}",
                        Self::NAMES.join(", ")
                    ));
                }
            }
        })
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Point => f.write_str("point"),
            Self::Bilinear => f.write_str("bilinear"),
            Self::Trilinear => f.write_str("trilinear"),
            Self::RepeatedIntegration(1) => f.write_str("sat"),
            Self::RepeatedIntegration(n) => write!(f, "ri{n}"),
            Self::SatAdaptive => f.write_str("sat-adaptive"),
            Self::Ewa => f.write_str("ewa"),
            Self::Super(n) => write!(f, "super:{n}"),
            Self::Jitter(n) => write!(f, "jitter:{n}"),
            Self::Auto(level) => write!(f, "auto:{}", f64::from(*level) / 4.0),
        }
    }
}
