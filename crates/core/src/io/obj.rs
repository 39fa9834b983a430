//! Wavefront OBJ: import of triangle and polygon meshes into a
//! [`TriangleMesh`], export of [`Mesh`]es with `v`, `vt`, `vn` and `f`.
//!
//! Import reads `v`, `vt` and `f` (corners `v`, `v/vt`, `v//vn`, `v/vt/vn`,
//! negative indices counting back); a face of more than three corners is
//! split as a fan, which is exact for the planar convex quads and polygons
//! modelling tools write. `vn` is checked but not used: txtmp averages face
//! normals as the thesis does (§3.1). Texture coordinates must be given for
//! every corner or for none (then [`TriangleMesh`] makes conformal
//! charts). Other statements (`o`, `g`, `s`, `usemtl`, …)
//! are ignored. Every error names the file and line.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use glam::{DVec2, DVec3};

use crate::error::{Error, Location, Result};
use crate::limits::{MAX_MESH_TRIANGLES, MAX_MESH_VERTICES};
use crate::mesh::{Mesh, TriangleMesh};

/// Reads an OBJ file.
///
/// # Errors
/// I/O failure, a malformed statement, an index out of range, non-finite
/// numbers, a mesh without faces, or sizes beyond [`crate::limits`]; the
/// error names the file and line.
pub fn read_obj(path: &Path) -> Result<TriangleMesh> {
    let text = super::read_text(path)?;
    parse_obj(&text).map_err(|e| e.in_file(path))
}

fn err(line: usize, field: &str, message: impl Into<String>) -> Error {
    Error::input(
        Location {
            line: Some(line),
            field: Some(field.to_owned()),
            ..Location::default()
        },
        message,
    )
}

fn numbers<const N: usize>(
    words: &mut std::str::SplitWhitespace<'_>,
    line: usize,
    field: &str,
    min: usize,
) -> Result<[f64; N]> {
    let mut out = [0.0; N];
    let mut count = 0;
    for word in words {
        let x: f64 = word
            .parse()
            .map_err(|_| err(line, field, format!("\"{word}\" is not a number")))?;
        // Stored as f32: finite there too (found by the OBJ fuzzer: a `vt`
        // of 2e150 passed here and failed later, far from its line).
        if !crate::limits::fits_f32(x) {
            return Err(err(
                line,
                field,
                format!("\"{word}\" is not finite (or beyond ±3.4e38, the f32 range)"),
            ));
        }
        if count < N {
            out[count] = x;
        }
        count += 1;
    }
    if count < min {
        return Err(err(
            line,
            field,
            format!("needs at least {min} numbers, found {count}"),
        ));
    }
    Ok(out)
}

/// Resolves a 1-based or negative OBJ index against `len` items.
fn resolve(word: &str, len: usize, line: usize, what: &str) -> Result<usize> {
    let i: i64 = word
        .parse()
        .map_err(|_| err(line, "f", format!("\"{word}\" is not a {what} index")))?;
    let len_i = i64::try_from(len).unwrap_or(i64::MAX);
    let k = if i > 0 { i - 1 } else { len_i + i };
    if i == 0 || k < 0 || k >= len_i {
        return Err(err(
            line,
            "f",
            format!("{what} index {i} is out of range ({len} defined so far)"),
        ));
    }
    Ok(k as usize)
}

/// Parses OBJ text (errors carry lines but no file).
///
/// # Errors
/// As [`read_obj`].
pub fn parse_obj(text: &str) -> Result<TriangleMesh> {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut tex: Vec<DVec2> = Vec::new();
    let mut normals = 0usize;
    let mut mesh = TriangleMesh::new();
    let mut uvs: Vec<DVec2> = Vec::new();
    let mut corner_index: HashMap<(usize, Option<usize>), u32> = HashMap::new();
    let mut with_uv: Option<bool> = None;

    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("");
        let mut words = content.split_whitespace();
        match words.next() {
            Some("v") => {
                let [x, y, z] = numbers::<3>(&mut words, line, "v", 3)?;
                positions.push(DVec3::new(x, y, z));
            }
            Some("vt") => {
                let [u, v] = numbers::<2>(&mut words, line, "vt", 1)?;
                tex.push(DVec2::new(u, v));
            }
            Some("vn") => {
                numbers::<3>(&mut words, line, "vn", 3)?;
                normals += 1;
            }
            Some("f") => {
                let mut face: Vec<u32> = Vec::with_capacity(4);
                for corner in words {
                    let mut parts = corner.split('/');
                    let v = resolve(parts.next().unwrap_or(""), positions.len(), line, "vertex")?;
                    let vt = match parts.next() {
                        None | Some("") => None,
                        Some(w) => Some(resolve(w, tex.len(), line, "texture")?),
                    };
                    if let Some(w) = parts.next().filter(|w| !w.is_empty()) {
                        resolve(w, normals, line, "normal")?;
                    }
                    if *with_uv.get_or_insert(vt.is_some()) != vt.is_some() {
                        return Err(err(
                            line,
                            "f",
                            "texture coordinates are given for some corners but not all",
                        ));
                    }
                    let next = u32::try_from(mesh.positions.len()).unwrap_or(u32::MAX);
                    let index = *corner_index.entry((v, vt)).or_insert_with(|| {
                        mesh.positions.push(positions[v]);
                        if let Some(t) = vt {
                            uvs.push(tex[t]);
                        }
                        next
                    });
                    face.push(index);
                }
                if face.len() < 3 {
                    return Err(err(
                        line,
                        "f",
                        format!("a face needs 3 corners, found {}", face.len()),
                    ));
                }
                for w in 1..face.len() - 1 {
                    mesh.triangles.push([face[0], face[w], face[w + 1]]);
                }
                if mesh.triangles.len() > MAX_MESH_TRIANGLES
                    || mesh.positions.len() > MAX_MESH_VERTICES
                {
                    return Err(Error::limit(
                        Location {
                            line: Some(line),
                            ..Location::default()
                        },
                        format!(
                            "more than {MAX_MESH_TRIANGLES} triangles or {MAX_MESH_VERTICES} vertices"
                        ),
                    ));
                }
            }
            _ => {}
        }
    }
    if mesh.triangles.is_empty() {
        return Err(Error::input(Location::field("f"), "the file has no faces"));
    }
    if with_uv == Some(true) {
        mesh.uvs = Some(uvs);
    }
    Ok(mesh)
}

/// Writes meshes as one OBJ text: an `o` group per mesh, each vertex as one
/// `v`, `vt` and `vn` line, faces as `f v/vt/vn`. Numbers are written in
/// the shortest form that reads back to the same f32. A name is written on
/// one line, its control characters and whitespace as `_`.
#[must_use]
pub fn obj_text(meshes: &[(&str, &Mesh)]) -> String {
    let mut out = String::from("# written by txtmp\n");
    let mut base = 1usize;
    for (name, mesh) in meshes {
        let name: String = name
            .chars()
            .map(|c| {
                if c.is_whitespace() || c.is_control() {
                    '_'
                } else {
                    c
                }
            })
            .collect();
        let _ = writeln!(out, "o {name}");
        for v in &mesh.vertices {
            let (p, t, n) = (v.position, v.uv, v.normal);
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
            let _ = writeln!(out, "vt {} {}", t.x, t.y);
            let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
        }
        for tri in &mesh.triangles {
            let [a, b, c] = tri.map(|i| i as usize + base);
            let _ = writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
        }
        base += mesh.vertices.len();
    }
    out
}

/// Writes meshes to an OBJ file atomically (see [`obj_text`]), if
/// [`read_obj`] would read it back: finite numbers, indices in range, and
/// no more vertices, triangles or bytes than its limits.
///
/// # Errors
/// A mesh beyond those (nothing is written), or I/O failure.
pub fn write_obj(path: &Path, meshes: &[(&str, &Mesh)]) -> Result<()> {
    let refuse = |message: String| Err(Error::limit(Location::file(path), message));
    let (mut vertices, mut triangles) = (0usize, 0usize);
    for (k, (name, mesh)) in meshes.iter().enumerate() {
        let n = mesh.vertices.len();
        if !mesh.is_finite() {
            return refuse(format!(
                "mesh {k} ({name}) has a position, normal or (u, v) that is not finite"
            ));
        }
        if mesh.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return refuse(format!("mesh {k} ({name}) has a vertex index out of range"));
        }
        vertices += n;
        triangles += mesh.triangles.len();
    }
    if meshes.is_empty() || triangles == 0 {
        return refuse("no triangles to write: an OBJ without faces does not read back".into());
    }
    if vertices > MAX_MESH_VERTICES || triangles > MAX_MESH_TRIANGLES {
        return refuse(format!(
            "{vertices} vertices and {triangles} triangles; an OBJ is read with at most \
             {MAX_MESH_VERTICES} and {MAX_MESH_TRIANGLES}"
        ));
    }
    let text = obj_text(meshes);
    if text.len() as u64 > crate::limits::MAX_FILE_BYTES {
        return refuse(format!(
            "{} bytes of OBJ; files are read up to {}",
            text.len(),
            crate::limits::MAX_FILE_BYTES
        ));
    }
    super::write_atomic(path, text.as_bytes())
}
