//! Documented limits on user input. Anything beyond them is a
//! [`crate::Error::Limit`], never an attempt to allocate.

/// Most segments along one parameter direction of a generated surface.
pub const MAX_SEGMENTS: u32 = 4096;

/// Most quadrilateral cells (`nu × nv`) of one generated surface: 2^22, so at
/// most 8 388 608 triangles (about 140 MB of vertices and indices).
pub const MAX_CELLS: u64 = 1 << 22;

/// Most control points along one direction of a Bézier surface (its degree
/// is one less). Bernstein evaluation costs grow with the square of it.
pub const MAX_BEZIER_POINTS: usize = 64;

/// Most control points along one direction of a B-spline surface.
pub const MAX_BSPLINE_POINTS: usize = 1024;

/// Most vertices of an imported or hand-built triangle mesh.
pub const MAX_MESH_VERTICES: usize = 1 << 24;

/// Most triangles of an imported or hand-built triangle mesh.
pub const MAX_MESH_TRIANGLES: usize = 1 << 24;

/// Widest and tallest output image, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// Largest procedural texture side, in texels.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// Largest file read (OBJ, images), in bytes (1 GiB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Largest scene or model file read, in bytes (64 MiB): a TOML document
/// takes tens of bytes of memory per value, so a 1 GiB one could take tens
/// of GB. Meshes that large belong in an OBJ file.
pub const MAX_TOML_BYTES: u64 = 64 << 20;

/// Most models in one scene.
pub const MAX_MODELS: usize = 4096;

/// Most texture layers on one model.
pub const MAX_LAYERS: usize = 16;

/// Most transformation steps on one model.
pub const MAX_TRANSFORMS: usize = 256;

/// Most render threads. Each worker is an OS thread with its own stack
/// and the pool hands out tiles of a frame: past the core count threads
/// only add switching, and the largest machines txtmp targets have 256
/// hardware threads or fewer. The CLI refuses more; `Renderer::new`
/// clamps to it.
pub const MAX_THREADS: usize = 256;

/// Largest |coordinate| of the camera's eye, target and `up`, and largest
/// axonometric view height: far beyond any scene's size, and small enough
/// that the view's products stay exact in f64 and its clip coordinates
/// finite in f32.
pub const MAX_CAMERA_COORDINATE: f64 = 1e15;

/// Whether `x` is finite in the f32 that positions, normals and (u, v)
/// are stored in (not only in the f64 they are read and computed in).
#[must_use]
pub fn fits_f32(x: f64) -> bool {
    x.is_finite() && x.abs() <= f64::from(f32::MAX)
}
