//! The named choices of a scene file's render options and layers, each
//! spelled once: the enum and its scene-file names. The filter's own
//! choices (filter, wrap, colour space) live with the filters, in
//! `sample/filter.rs`.

use crate::named::named_enum;

named_enum! {
    /// How surfaces are lit (thesis A.1 SHADING, with Phong beside it).
    Shading {
        /// Light computed at each vertex and interpolated (§3.1).
        Gouraud = "gouraud",
        /// Texture colour as is.
        None = "none",
        /// The normal interpolated and lit at each pixel (Phong shading).
        Phong = "phong",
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

impl Mapping {
    /// Whether a layer's `template` means something to this mapping (the
    /// `normal-*` ones and `solid`).
    #[must_use]
    pub fn reads_template(self) -> bool {
        self.template_shape().is_some() || self == Self::Solid
    }

    /// Whether a layer's `ray` does (the `normal-*` mappings).
    #[must_use]
    pub fn reads_ray(self) -> bool {
        self.template_shape().is_some()
    }

    /// Whether a layer's `finish` and `roughness` do (`environment`).
    #[must_use]
    pub fn reads_finish(self) -> bool {
        self == Self::Environment
    }

    /// The template a `normal-*` mapping intersects.
    #[must_use]
    pub fn template_shape(self) -> Option<crate::mapping::TemplateShape> {
        use crate::mapping::TemplateShape;
        match self {
            Self::NormalPlane => Some(TemplateShape::Plane),
            Self::NormalCylinder => Some(TemplateShape::Cylinder),
            Self::NormalSphere => Some(TemplateShape::Sphere),
            Self::NormalBox => Some(TemplateShape::Box),
            _ => None,
        }
    }
}
