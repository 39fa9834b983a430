//! `txtmp mesh`: tessellate a scene's models and write them as one OBJ
//! (or as one model file of kind `mesh`).

use std::path::PathBuf;

use clap::Args;
use txtmp_core::io::{model_file, obj};
use txtmp_core::mesh::{TriangleMesh, charts};
use txtmp_core::scene::FieldLines;
use txtmp_core::{Error, Geometry, Location, Mesh, Model, Scene};

/// Write a scene's models, after their transformations, as one OBJ file.
///
/// Each model becomes an `o` group with one `v`, `vt` (its surface
/// parameters u, v) and `vn` (averaged normal) line per vertex. The input
/// may also be a model file (`.txm`); the output may be a model file too
/// (`.txm`, one triangle mesh with the surface parameters as its uvs). The
/// output is written atomically: on any error no file is left behind, and
/// it may not be the input.
#[derive(Args)]
pub struct MeshArgs {
    /// Scene file (.toml) or model file (.txm).
    input: PathBuf,
    /// Output file (.obj, or .txm).
    #[arg(short, long, value_name = "OUT.obj")]
    output: PathBuf,
    /// Print each model's vertex and triangle counts and the distortion of
    /// its (u, v): pieces (charts), angle error, area ratio, flipped
    /// triangles.
    #[arg(short, long)]
    verbose: bool,
}

fn has_extension(path: &std::path::Path, ext: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

pub fn run(args: &MeshArgs) -> txtmp_core::Result<()> {
    let as_model = has_extension(&args.output, "txm");
    if !as_model && !has_extension(&args.output, "obj") {
        return Err(Error::unsupported(
            Location::file(&args.output),
            "output must end in .obj (or .txm, a model file)",
        ));
    }
    crate::args::not_an_input(&args.output, [args.input.as_path()])?;
    let mut lines = FieldLines::default();
    let named: Vec<(String, Model)> = if has_extension(&args.input, "txm") {
        vec![("model".into(), model_file::read_model_file(&args.input)?)]
    } else {
        let scene = Scene::from_file(&args.input)?;
        lines = scene.lines;
        scene
            .models
            .into_iter()
            .enumerate()
            .map(|(k, m)| {
                let name = m
                    .name
                    .unwrap_or_else(|| format!("model{k}_{}", m.model.geometry.kind()));
                (name, m.model)
            })
            .collect()
    };
    let mut meshes: Vec<(String, Mesh)> = Vec::with_capacity(named.len());
    for (k, (name, model)) in named.into_iter().enumerate() {
        let mesh = model.world_mesh().map_err(|e| {
            let field = format!("model[{k}].{}", e.field);
            lines.locate(e.at(Location {
                file: Some(args.input.clone()),
                field: Some(field),
                ..Default::default()
            }))
        })?;
        if args.verbose {
            eprintln!(
                "{name}: {} vertices, {} triangles",
                mesh.vertices.len(),
                mesh.triangle_count()
            );
            // The (u, v) against the shape they were made for (before
            // the transform, which may stretch it).
            if let Ok(own) = model.geometry.to_mesh() {
                eprintln!("  {}", uv_report(&own));
            }
        }
        meshes.push((name, mesh));
    }
    if as_model {
        return model_file::write_model_file(&args.output, &one_model(&meshes));
    }
    let refs: Vec<(&str, &Mesh)> = meshes.iter().map(|(n, m)| (n.as_str(), m)).collect();
    obj::write_obj(&args.output, &refs)
}

/// The distortion of a mesh's (u, v), one line.
fn uv_report(mesh: &Mesh) -> String {
    let p: Vec<_> = mesh
        .vertices
        .iter()
        .map(|v| v.position.as_dvec3())
        .collect();
    let uv: Vec<_> = mesh.vertices.iter().map(|v| v.uv.as_dvec2()).collect();
    let d = charts::distortion(&p, &uv, &mesh.triangles);
    format!(
        "(u, v): {} pieces; angle error {:.2}° mean, {:.2}° max; area ratio {:.3}–{:.3} \
         (mean |log2| {:.3}); {} flipped of {} triangles",
        charts::pieces(&mesh.triangles),
        d.angle_mean,
        d.angle_max,
        d.area_ratio[0],
        d.area_ratio[1],
        d.area_log2_mean,
        d.flipped,
        d.triangles
    )
}

/// The meshes as one triangle-mesh model, their (u, v) kept as uvs.
fn one_model(meshes: &[(String, Mesh)]) -> Model {
    let mut all = Mesh::default();
    for (_, m) in meshes {
        all.append(m);
    }
    let mesh = TriangleMesh {
        positions: all.vertices.iter().map(|v| v.position.as_dvec3()).collect(),
        uvs: Some(all.vertices.iter().map(|v| v.uv.as_dvec2()).collect()),
        triangles: all.triangles,
    };
    Model::new(Geometry::Mesh(mesh))
}
