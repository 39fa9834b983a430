//! Builds a supertoroid, saves it as a model file, loads it back and writes
//! its triangles as OBJ: `cargo run --example tessellate [OUT_DIR]`.

use std::path::PathBuf;

use txtmp::io::{model_file, obj};
use txtmp::mesh::{Shape, Superquadric, Transform};
use txtmp::{Geometry, Model};

fn main() -> txtmp::Result<()> {
    let dir = std::env::args_os()
        .nth(1)
        .map_or_else(std::env::temp_dir, PathBuf::from);
    let torus = Superquadric {
        shape: Shape::Supertoroid { k: 2.5 },
        m: 0.7,
        n: 0.5,
        a: [1.0, 1.0, 1.0],
        segments: [64, 32],
    };
    let model = Model {
        geometry: Geometry::Superquadric(torus),
        transform: vec![Transform::Rotate {
            axis: txtmp::glam::DVec3::X,
            angle_deg: 30.0,
        }],
    };
    let model_path = dir.join("torus.txm");
    model_file::write_model_file(&model_path, &model)?;
    let loaded = model_file::read_model_file(&model_path)?;
    assert_eq!(loaded, model, "model files round-trip exactly");
    let mesh = loaded.world_mesh()?;
    let obj_path = dir.join("torus.obj");
    obj::write_obj(&obj_path, &[("torus", &mesh)])?;
    println!(
        "{}: {} vertices, {} triangles; model in {}",
        obj_path.display(),
        mesh.vertices.len(),
        mesh.triangle_count(),
        model_path.display()
    );
    Ok(())
}
