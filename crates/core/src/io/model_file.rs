//! Model files (thesis A.1 SAVE/LOAD), extension `.txm`: a versioned TOML
//! text holding one model's parametric description — never just its
//! triangles — so a saved superquadric loads back as the same superquadric.
//!
//! ```toml
//! format = "txtmp-model"
//! version = 1
//! kind = "supertoroid"      # and the keys of a scene's [[model]] table
//! m = 1.0
//! n = 0.5
//! a = [1.0, 1.0, 1.0]
//! k = 3.0
//! segments = [48, 24]
//! transform = [{ rotate = { axis = [1.0, 0.0, 0.0], angle_deg = 30.0 } }]
//! ```
//!
//! Numbers are written in the shortest form that parses back to the same
//! f64, so load(save(m)) == m exactly. The model keys are those of a scene's
//! `[[model]]` table (see `docs/scene.md`); they are read here for both.

use std::fmt::Write as _;
use std::path::Path;

use glam::DVec3;

use crate::error::{Error, Location, Result};
use crate::limits::{MAX_BEZIER_POINTS, MAX_BSPLINE_POINTS, MAX_SEGMENTS, MAX_TRANSFORMS};
use crate::mesh::{
    BSplineSurface, BezierSurface, ControlGrid, Geometry, Model, Shape, Superquadric, Transform,
    TriangleMesh,
};
use crate::toml_read::{Source, Table, Value};

/// The `format` value of a model file.
pub const FORMAT: &str = "txtmp-model";
/// The newest model-file version this build reads and the one it writes.
pub const VERSION: u32 = 1;

/// How deep `kind = "mesh"` with a `path` may chain model files.
const MAX_NESTING: u32 = 8;

/// Reads a model file.
///
/// # Errors
/// I/O failure, a TOML syntax error, a wrong `format` or `version`, or any
/// invalid model field; the error names the file, line and field.
pub fn read_model_file(path: &Path) -> Result<Model> {
    read_model_file_nested(path, 0)
}

fn read_model_file_nested(path: &Path, depth: u32) -> Result<Model> {
    let text = super::read_text_at_most(path, crate::limits::MAX_TOML_BYTES)?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_model(&text, path, base, depth)
}

/// Parses model-file text; errors name `name` as the file and relative
/// mesh paths resolve against `base_dir`.
///
/// # Errors
/// As [`read_model_file`].
pub fn parse_model_str(text: &str, name: &Path, base_dir: &Path) -> Result<Model> {
    parse_model(text, name, base_dir, 0)
}

fn parse_model(text: &str, name: &Path, base_dir: &Path, depth: u32) -> Result<Model> {
    let src = Source::new(name, text);
    let doc = src.parse()?;
    let mut t = Table::root(&src, &doc);
    let format = t.need("format", |v| v.str())?;
    if format != FORMAT {
        return Err(t.error(
            "format",
            format!("expected \"{FORMAT}\", found \"{format}\""),
        ));
    }
    let version = t.need("version", |v| v.u32_in(1, u32::MAX))?;
    if version > VERSION {
        return Err(Error::unsupported(
            t.location("version"),
            format!("model file version {version}; this build reads up to {VERSION}"),
        ));
    }
    let model = read_model(&mut t, base_dir, depth)?;
    t.finish()?;
    Ok(model)
}

/// Reads the model keys of `t` (a model file's root or a scene's
/// `[[model]]`); relative `path`s resolve against `base_dir`.
pub(crate) fn read_model(t: &mut Table<'_>, base_dir: &Path, depth: u32) -> Result<Model> {
    const KINDS: [&str; 6] = [
        "superellipsoid",
        "superhyperboloid",
        "supertoroid",
        "bezier",
        "bspline",
        "mesh",
    ];
    let kind = t.need("kind", |v| v.choice(&KINDS))?;
    let mut model = match KINDS[kind] {
        "bezier" => {
            let control = control_grid(t, MAX_BEZIER_POINTS)?;
            let segments = segments(t, [16, 16])?;
            Model::new(Geometry::Bezier(BezierSurface { control, segments }))
        }
        "bspline" => {
            let control = control_grid(t, MAX_BSPLINE_POINTS)?;
            let order = t.need("order", |v| v.u32s::<2>(1, MAX_BSPLINE_POINTS as u32))?;
            let segments = segments(t, [16, 16])?;
            Model::new(Geometry::BSpline(BSplineSurface {
                control,
                order,
                segments,
            }))
        }
        "mesh" => read_mesh(t, base_dir, depth)?,
        name => Model::new(Geometry::Superquadric(superquadric(t, name)?)),
    };
    let placed = t
        .with("transform", |v| v.map_array(transform))?
        .unwrap_or_default();
    if placed.len() > MAX_TRANSFORMS {
        return Err(t.error("transform", format!("the most steps is {MAX_TRANSFORMS}")));
    }
    // A model loaded from a file keeps its own steps, then gets these.
    model.transform.extend(placed);
    model.geometry.validate().map_err(|e| t.param_error(e))?;
    Ok(model)
}

fn segments(t: &mut Table<'_>, default: [u32; 2]) -> Result<[u32; 2]> {
    Ok(t.with("segments", |v| v.u32s::<2>(1, MAX_SEGMENTS))?
        .unwrap_or(default))
}

fn superquadric(t: &mut Table<'_>, name: &str) -> Result<Superquadric> {
    let shape = match name {
        "superellipsoid" => Shape::Superellipsoid,
        "superhyperboloid" => Shape::Superhyperboloid {
            v_max: t.with("v_max", |v| v.f64())?.unwrap_or(1.0),
        },
        _ => Shape::Supertoroid {
            k: t.need("k", |v| v.f64())?,
        },
    };
    Ok(Superquadric {
        shape,
        m: t.with("m", |v| v.f64())?.unwrap_or(1.0),
        n: t.with("n", |v| v.f64())?.unwrap_or(1.0),
        a: t.with("a", |v| v.f64s::<3>())?.unwrap_or([1.0; 3]),
        segments: segments(t, [48, 24])?,
    })
}

fn control_grid(t: &mut Table<'_>, max: usize) -> Result<ControlGrid> {
    let rows = t.need("control_points", |v| {
        v.map_array(|row| row.map_array(|p| p.vec3()))
    })?;
    ControlGrid::from_rows(&rows, max).map_err(|e| t.param_error(e))
}

fn read_mesh(t: &mut Table<'_>, base_dir: &Path, depth: u32) -> Result<Model> {
    if let Some(path) = t.with("path", |v| Ok(base_dir.join(v.str()?)))? {
        if t.has("vertices") || t.has("triangles") || t.has("uvs") {
            return Err(t.error(
                "path",
                "give either `path` or `vertices` and `triangles`, not both",
            ));
        }
        return load_mesh_path(t, &path, depth);
    }
    let positions = t.need("vertices", |v| v.map_array(|p| p.vec3()))?;
    let triangles = t.need("triangles", |v| {
        v.map_array(|tri| tri.u32s::<3>(0, u32::MAX))
    })?;
    let uvs = t.with("uvs", |v| v.map_array(|uv| uv.vec2()))?;
    Ok(Model::new(Geometry::Mesh(TriangleMesh {
        positions,
        uvs,
        triangles,
    })))
}

/// Loads `kind = "mesh"`'s `path`: an OBJ file, or a model file (whose own
/// transformation steps come first).
fn load_mesh_path(t: &Table<'_>, path: &Path, depth: u32) -> Result<Model> {
    let is_obj = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
    if depth >= MAX_NESTING {
        return Err(t.error(
            "path",
            format!("model files nest deeper than {MAX_NESTING}"),
        ));
    }
    let loaded = if is_obj {
        super::obj::read_obj(path).map(|m| Model::new(Geometry::Mesh(m)))
    } else {
        read_model_file_nested(path, depth + 1)
    };
    // A file that cannot be opened is the scene's mistake: say where.
    loaded.map_err(|e| match e {
        Error::Io { path, source, .. } => {
            t.error("path", format!("cannot read {}: {source}", path.display()))
        }
        other => other,
    })
}

fn transform(v: Value<'_>) -> Result<Transform> {
    fn checked(v: &Value<'_>, step: Transform) -> Result<Transform> {
        step.validate().map(|()| step).map_err(|e| v.param_error(e))
    }
    let mut step = v.table()?;
    let mut found = Vec::new();
    if let Some(t) = step.with("translate", |v| {
        checked(&v, Transform::Translate(v.vec3()?))
    })? {
        found.push(t);
    }
    if let Some(s) = step.with("scale", |v| {
        let factors = match v.f64() {
            Ok(s) => DVec3::splat(s),
            Err(_) => v.vec3()?,
        };
        checked(&v, Transform::Scale(factors))
    })? {
        found.push(s);
    }
    if let Some(r) = step.with("rotate", |v| {
        let mut r = v.table()?;
        let axis = r.need("axis", |v| v.vec3())?;
        let angle_deg = r.need("angle_deg", |v| v.f64())?;
        let step = Transform::Rotate { axis, angle_deg };
        step.validate().map_err(|e| r.param_error(e))?;
        r.finish()?;
        Ok(step)
    })? {
        found.push(r);
    }
    step.finish()?;
    match found.as_slice() {
        [one] => Ok(*one),
        _ => Err(v.error("each step needs exactly one of `translate`, `scale`, `rotate`")),
    }
}

/// Writes a number so that it parses back to the same f64.
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}

pub(crate) fn vec3(p: DVec3) -> String {
    format!("[{}, {}, {}]", num(p.x), num(p.y), num(p.z))
}

/// Appends `model`'s keys as TOML (the body of a model file or of a scene's
/// `[[model]]` table).
pub(crate) fn write_model_keys(out: &mut String, model: &Model) {
    let g = &model.geometry;
    let _ = writeln!(out, "kind = \"{}\"", g.kind());
    let seg = |out: &mut String, s: [u32; 2]| {
        let _ = writeln!(out, "segments = [{}, {}]", s[0], s[1]);
    };
    let control = |out: &mut String, c: &ControlGrid| {
        out.push_str("control_points = [\n");
        for row in c.rows() {
            let pts: Vec<String> = row.iter().map(|&p| vec3(p)).collect();
            let _ = writeln!(out, "  [{}],", pts.join(", "));
        }
        out.push_str("]\n");
    };
    match g {
        Geometry::Superquadric(q) => {
            let _ = writeln!(out, "m = {}\nn = {}", num(q.m), num(q.n));
            let _ = writeln!(out, "a = {}", vec3(DVec3::from_array(q.a)));
            match q.shape {
                Shape::Superellipsoid => {}
                Shape::Superhyperboloid { v_max } => {
                    let _ = writeln!(out, "v_max = {}", num(v_max));
                }
                Shape::Supertoroid { k } => {
                    let _ = writeln!(out, "k = {}", num(k));
                }
            }
            seg(out, q.segments);
        }
        Geometry::Bezier(b) => {
            control(out, &b.control);
            seg(out, b.segments);
        }
        Geometry::BSpline(b) => {
            control(out, &b.control);
            let _ = writeln!(out, "order = [{}, {}]", b.order[0], b.order[1]);
            seg(out, b.segments);
        }
        Geometry::Mesh(m) => {
            out.push_str("vertices = [\n");
            for &p in &m.positions {
                let _ = writeln!(out, "  {},", vec3(p));
            }
            out.push_str("]\n");
            if let Some(uvs) = &m.uvs {
                out.push_str("uvs = [\n");
                for uv in uvs {
                    let _ = writeln!(out, "  [{}, {}],", num(uv.x), num(uv.y));
                }
                out.push_str("]\n");
            }
            out.push_str("triangles = [\n");
            for [a, b, c] in &m.triangles {
                let _ = writeln!(out, "  [{a}, {b}, {c}],");
            }
            out.push_str("]\n");
        }
    }
    if !model.transform.is_empty() {
        out.push_str("transform = [\n");
        for step in &model.transform {
            let s = match *step {
                Transform::Translate(t) => format!("translate = {}", vec3(t)),
                Transform::Scale(s) => format!("scale = {}", vec3(s)),
                Transform::Rotate { axis, angle_deg } => format!(
                    "rotate = {{ axis = {}, angle_deg = {} }}",
                    vec3(axis),
                    num(angle_deg)
                ),
            };
            let _ = writeln!(out, "  {{ {s} }},");
        }
        out.push_str("]\n");
    }
}

/// The model-file text of `model`.
#[must_use]
pub fn model_text(model: &Model) -> String {
    let mut out = format!(
        "# txtmp model file; format described in docs/scene.md\nformat = \"{FORMAT}\"\nversion = {VERSION}\n"
    );
    write_model_keys(&mut out, model);
    out
}

/// Saves `model` atomically.
///
/// # Errors
/// An invalid model (nothing is written), or I/O failure.
pub fn write_model_file(path: &Path, model: &Model) -> Result<()> {
    model.validate().map_err(|e| e.at(Location::file(path)))?;
    let text = model_text(model);
    let base = path.parent().unwrap_or(Path::new("."));
    super::refuse_unreadable(path, parse_model_str(&text, path, base))?;
    super::write_atomic(path, text.as_bytes())
}
