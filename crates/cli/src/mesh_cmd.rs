//! `txtmp mesh`: tessellate a scene's models and write them as one OBJ.

use std::path::PathBuf;

use clap::Args;
use txtmp_core::io::{model_file, obj};
use txtmp_core::{Mesh, Model, Scene};

/// Write a scene's models, after their transformations, as one OBJ file.
///
/// Each model becomes an `o` group with one `v`, `vt` (its surface
/// parameters u, v) and `vn` (averaged normal) line per vertex. The input
/// may also be a model file (`.txm`). The OBJ is written atomically: on any
/// error no file is left behind.
#[derive(Args)]
pub struct MeshArgs {
    /// Scene file (.toml) or model file (.txm).
    input: PathBuf,
    /// Output OBJ file.
    #[arg(short, long, value_name = "OUT.obj")]
    output: PathBuf,
    /// Print the vertex and triangle counts of each model.
    #[arg(short, long)]
    verbose: bool,
}

pub fn run(args: &MeshArgs) -> txtmp_core::Result<()> {
    let is_model = args
        .input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("txm"));
    let named: Vec<(String, Model)> = if is_model {
        vec![("model".into(), model_file::read_model_file(&args.input)?)]
    } else {
        let scene = Scene::from_file(&args.input)?;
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
            e.at(txtmp_core::Location {
                file: Some(args.input.clone()),
                field: Some(format!("model[{k}]")),
                ..Default::default()
            })
        })?;
        if args.verbose {
            eprintln!(
                "{name}: {} vertices, {} triangles",
                mesh.vertices.len(),
                mesh.triangle_count()
            );
        }
        meshes.push((name, mesh));
    }
    let refs: Vec<(&str, &Mesh)> = meshes.iter().map(|(n, m)| (n.as_str(), m)).collect();
    obj::write_obj(&args.output, &refs)
}
