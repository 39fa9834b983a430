//! Cube-map environments: six square faces in OpenGL's conventions (the
//! cube's +y up), read from a folder (`px`, `nx`, `py`, `ny`, `pz`, `nz`
//! images) or a cross layout (4 × 3 faces across, or 3 × 4 down), and
//! looked up by world direction with z up: the cube's (x, y, z) is the
//! world's (x, z, −y), so the cube's up face is the world's sky and its
//! −z face looks along world +y.
//!
//! For filtering, the faces go into one atlas, each with a border of
//! texels copied from the faces beyond its edges ([`Cube::atlas`]): a
//! footprint that crosses an edge reads the neighbouring face, and every
//! filter's tables serve all six.

use glam::{DVec2, DVec3};

use crate::error::{Error, Location, Result};
use crate::texture::Texture;

/// The faces in order: +x, −x, +y, −y, +z, −z.
pub const FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// The cube's direction for a world direction (z up).
#[must_use]
pub fn cube_from_world(d: DVec3) -> DVec3 {
    DVec3::new(d.x, d.z, -d.y)
}

/// The world direction for a cube direction.
#[must_use]
pub fn world_from_cube(c: DVec3) -> DVec3 {
    DVec3::new(c.x, -c.z, c.y)
}

/// The face a cube direction `c` points into and its (s, t) there, t
/// from the face image's top (OpenGL: sc, tc over the major axis).
#[must_use]
pub fn face_of(c: DVec3) -> (usize, DVec2) {
    let a = c.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if c.x > 0.0 {
            (0, -c.z, -c.y, a.x)
        } else {
            (1, c.z, -c.y, a.x)
        }
    } else if a.y >= a.z {
        if c.y > 0.0 {
            (2, c.x, c.z, a.y)
        } else {
            (3, c.x, -c.z, a.y)
        }
    } else if c.z > 0.0 {
        (4, c.x, -c.y, a.z)
    } else {
        (5, -c.x, -c.y, a.z)
    };
    let ma = ma.max(f64::MIN_POSITIVE);
    (face, DVec2::new(sc / ma + 1.0, tc / ma + 1.0) * 0.5)
}

/// The cube direction (not unit) through (s, t) of `face` (the inverse
/// of [`face_of`]; s, t may lie beyond [0, 1], past the face's edges).
#[must_use]
pub fn direction(face: usize, st: DVec2) -> DVec3 {
    let (sc, tc) = (st.x * 2.0 - 1.0, st.y * 2.0 - 1.0);
    match face {
        0 => DVec3::new(1.0, -tc, -sc),
        1 => DVec3::new(-1.0, -tc, sc),
        2 => DVec3::new(sc, 1.0, tc),
        3 => DVec3::new(sc, -1.0, -tc),
        4 => DVec3::new(sc, -tc, 1.0),
        _ => DVec3::new(-sc, -tc, -1.0),
    }
}

/// A cube's six faces, each `size` × `size`.
#[derive(Clone, Debug, PartialEq)]
pub struct Cube {
    /// The faces in [`FACES`] order.
    pub faces: Vec<Texture>,
    /// Their side in texels.
    pub size: u32,
}

/// Texels of border round each face in the atlas: an eighth of its side,
/// at least 2.
#[must_use]
pub fn border(size: u32) -> u32 {
    (size / 8).max(2)
}

/// Where the cells of a cross of `w` × `h` faces lie, in [`FACES`] order
/// (column, row); `None` if it is neither 4 × 3 nor 3 × 4.
fn cross_cells(w: u32, h: u32) -> Option<[(u32, u32); 6]> {
    if w * 3 == h * 4 {
        Some([(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)])
    } else if w * 4 == h * 3 {
        // The vertical cross: −z below −y, turned half round.
        Some([(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (1, 3)])
    } else {
        None
    }
}

/// Whether an image of `w` × `h` texels is a cross layout.
#[must_use]
pub fn is_cross(w: u32, h: u32) -> bool {
    cross_cells(w, h).is_some()
}

impl Cube {
    /// The faces of a cross-layout image (4 × 3 or 3 × 4 faces).
    ///
    /// # Errors
    /// Another aspect ratio.
    pub fn from_cross(t: &Texture) -> Result<Self> {
        let (w, h) = (t.width(), t.height());
        let cells = cross_cells(w, h).ok_or_else(|| {
            Error::input(
                Location::field("texture"),
                format!("a {w}×{h} image is not a cube cross (4 × 3 or 3 × 4 square faces)"),
            )
        })?;
        let size = if w * 3 == h * 4 { w / 4 } else { w / 3 };
        let vertical = w * 4 == h * 3;
        let faces = cells
            .iter()
            .enumerate()
            .map(|(f, &(c, r))| {
                let turned = vertical && f == 5;
                let rows: Vec<[u8; 3]> = (0..size * size)
                    .map(|k| {
                        let (mut i, mut j) = (k % size, k / size);
                        if turned {
                            (i, j) = (size - 1 - i, size - 1 - j);
                        }
                        // Row j from the top of the cell; texel rows count
                        // from the bottom of the image.
                        t.texel(c * size + i, h - 1 - (r * size + j))
                    })
                    .collect();
                Texture::from_top_rows(size, size, &rows)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { faces, size })
    }

    /// A cube from six face textures in [`FACES`] order.
    ///
    /// # Errors
    /// Faces that are not all square and of one size.
    pub fn from_faces(faces: Vec<Texture>) -> Result<Self> {
        let size = faces.first().map_or(0, Texture::width);
        if faces.len() != 6
            || faces
                .iter()
                .any(|f| f.width() != size || f.height() != size)
        {
            return Err(Error::input(
                Location::field("texture"),
                "a cube's six faces must be square and of one size",
            ));
        }
        Ok(Self { faces, size })
    }

    /// The texel a cube direction points at (nearest).
    #[must_use]
    pub fn texel(&self, c: DVec3) -> [u8; 3] {
        let (f, st) = face_of(c);
        let n = f64::from(self.size);
        let i = ((st.x * n) as u32).min(self.size - 1);
        let j = ((st.y * n) as u32).min(self.size - 1);
        self.faces[f].texel(i, self.size - 1 - j)
    }

    /// The atlas: the faces in 3 columns × 2 rows of cells of side
    /// size + 2·[`border`], each face in its cell's middle and its border
    /// the texels beyond its edges on the neighbouring faces.
    ///
    /// # Errors
    /// An atlas beyond the texture limits.
    pub fn atlas(&self) -> Result<Texture> {
        let (n, b) = (self.size, border(self.size));
        let cell = n + 2 * b;
        let (w, h) = (3 * cell, 2 * cell);
        let mut rows = vec![[0u8; 3]; w as usize * h as usize];
        for f in 0..6u32 {
            let (cx, cy) = (f % 3 * cell, f / 3 * cell);
            for j in 0..cell {
                for i in 0..cell {
                    // (s, t) of the texel's centre on face f, t from the top.
                    let st = DVec2::new(
                        (f64::from(i) - f64::from(b) + 0.5) / f64::from(n),
                        (f64::from(j) - f64::from(b) + 0.5) / f64::from(n),
                    );
                    let c = self.texel(direction(f as usize, st));
                    rows[((cy + j) * w + cx + i) as usize] = c;
                }
            }
        }
        Texture::from_top_rows(w, h, &rows)
    }
}

/// Where a face's (s, t) (t from the face's top) lies in an atlas of faces
/// of `size` texels: the atlas's (s, t) (bottom-up, as textures are
/// sampled) and the factor (s, t) derivatives take.
#[must_use]
pub fn atlas_st(face: usize, st: DVec2, size: u32) -> (DVec2, DVec2) {
    let (n, b) = (f64::from(size), f64::from(border(size)));
    let cell = n + 2.0 * b;
    let (w, h) = (3.0 * cell, 2.0 * cell);
    let (cx, cy) = ((face % 3) as f64 * cell, (face / 3) as f64 * cell);
    let x = cx + b + st.x * n;
    let y_from_top = cy + b + st.y * n;
    (
        DVec2::new(x / w, 1.0 - y_from_top / h),
        DVec2::new(n / w, -n / h),
    )
}
