//! Model files and OBJ: exact round trips.

use std::path::Path;

use glam::{DVec2, DVec3};
use txtmp_core::Model;
use txtmp_core::io::model_file::{model_text, parse_model_str, read_model_file, write_model_file};
use txtmp_core::io::obj::{obj_text, parse_obj};
use txtmp_core::limits::{MAX_BEZIER_POINTS, MAX_BSPLINE_POINTS};
use txtmp_core::mesh::{
    BSplineSurface, BezierSurface, ControlGrid, Geometry, Shape, Superquadric, Transform,
    TriangleMesh,
};

use crate::support::Rng;

/// One model of every kind, with awkward numbers (0.1 + 0.2, 1e-300, …) and
/// every kind of transformation step.
pub fn every_kind() -> Vec<Model> {
    let mut rng = Rng::new(99);
    let mut r = move || rng.range(-1.0, 1.0) * 10f64.powi((rng.next_f64() * 8.0) as i32 - 4);
    let rows = |cu: usize, cv: usize, r: &mut dyn FnMut() -> f64| -> Vec<Vec<DVec3>> {
        (0..cv)
            .map(|_| (0..cu).map(|_| DVec3::new(r(), r(), r())).collect())
            .collect()
    };
    let steps = vec![
        Transform::Translate(DVec3::new(0.1 + 0.2, -1e-300, 12345.678)),
        Transform::Rotate {
            axis: DVec3::new(1.0, 2.0, 3.0),
            angle_deg: 1.0 / 3.0,
        },
        Transform::Scale(DVec3::new(2.0, -0.5, 1e10)),
    ];
    let mut geometries = vec![
        Geometry::Superquadric(Superquadric {
            shape: Shape::Superellipsoid,
            m: 0.1 + 0.2,
            n: 2.0 / 3.0,
            a: [1.0, 1e-3, 7.25],
            segments: [33, 17],
        }),
        Geometry::Superquadric(Superquadric {
            shape: Shape::Superhyperboloid {
                v_max: 1.234_567_890_123,
            },
            m: 1.0,
            n: 0.5,
            a: [2.0, 2.0, 1.0],
            segments: [20, 10],
        }),
        Geometry::Superquadric(Superquadric {
            shape: Shape::Supertoroid {
                k: std::f64::consts::E,
            },
            m: 3.0,
            n: 0.01,
            a: [1.0, 1.0, 1.0],
            segments: [40, 20],
        }),
        Geometry::Bezier(BezierSurface {
            control: ControlGrid::from_rows(&rows(4, 3, &mut r), MAX_BEZIER_POINTS).unwrap(),
            segments: [5, 6],
        }),
        Geometry::BSpline(BSplineSurface {
            control: ControlGrid::from_rows(&rows(6, 5, &mut r), MAX_BSPLINE_POINTS).unwrap(),
            order: [4, 3],
            segments: [12, 11],
        }),
        Geometry::Mesh(TriangleMesh {
            positions: vec![
                DVec3::ZERO,
                DVec3::new(r(), r(), r()),
                DVec3::new(0.3, 0.7, -0.1),
            ],
            uvs: Some(vec![
                DVec2::ZERO,
                DVec2::new(0.1, 0.9),
                DVec2::new(1.0 / 7.0, 1.0),
            ]),
            triangles: vec![[0, 1, 2]],
        }),
    ];
    let mut hand = TriangleMesh::new();
    hand.add_triangle(DVec3::ZERO, DVec3::X, DVec3::Y);
    hand.attach(DVec3::new(1.0, 1.0, 0.5));
    geometries.push(Geometry::Mesh(hand));
    geometries
        .into_iter()
        .map(|geometry| Model {
            geometry,
            transform: steps.clone(),
        })
        .collect()
}

#[test]
fn model_files_round_trip_every_kind_exactly() {
    let dir = tempdir("model_files");
    for (k, model) in every_kind().iter().enumerate() {
        let text = model_text(model);
        let back = parse_model_str(&text, Path::new("mem.txm"), Path::new("."))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(&back, model, "kind {}:\n{text}", model.geometry.kind());
        let path = dir.join(format!("m{k}.txm"));
        write_model_file(&path, model).unwrap();
        assert_eq!(&read_model_file(&path).unwrap(), model);
        // Saving what was loaded gives the same text.
        assert_eq!(model_text(&back), text);
    }
}

#[test]
fn obj_export_then_import_gives_the_same_mesh() {
    for model in every_kind() {
        let mesh = model.world_mesh().unwrap();
        let text = obj_text(&[("m", &mesh)]);
        let back = parse_obj(&text).unwrap();
        // The importer numbers vertices in order of first use; corner by
        // corner, every triangle has the same position and uv.
        let uvs = back.uvs.as_ref().unwrap();
        assert_eq!(
            back.triangles.len(),
            mesh.triangles.len(),
            "{}",
            model.geometry.kind()
        );
        assert_eq!(back.positions.len(), mesh.vertices.len());
        for (t, u) in back.triangles.iter().zip(&mesh.triangles) {
            for (&i, &j) in t.iter().zip(u) {
                let v = &mesh.vertices[j as usize];
                assert_eq!(back.positions[i as usize].as_vec3(), v.position);
                assert_eq!(uvs[i as usize].as_vec2(), v.uv);
            }
        }
        // Normals are recomputed from the same positions: the same.
        let again = back.to_mesh().unwrap();
        let mut expect = mesh.clone();
        expect.compute_normals();
        for (t, u) in again.triangles.iter().zip(&expect.triangles) {
            for (&i, &j) in t.iter().zip(u) {
                let (a, b) = (
                    again.vertices[i as usize].normal,
                    expect.vertices[j as usize].normal,
                );
                assert!((a - b).length() < 1e-4, "{a:?} vs {b:?}");
            }
        }
    }
}

#[test]
fn obj_import_reads_quads_polygons_and_negative_indices() {
    let text = "\
# a unit square as one quad, then a pentagon with relative indices
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
f 1 2 3 4
v 3 0 0
v 4 0 0
v 4.5 1 0
v 3.5 2 0
v 2.5 1 0
f -5 -4 -3 -2 -1
";
    let mesh = parse_obj(text).unwrap();
    assert_eq!(
        mesh.triangles,
        vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [4, 7, 8]]
    );
    assert!(mesh.uvs.is_none());
    let m = mesh.to_mesh().unwrap();
    assert!(m.vertices.iter().all(|v| v.normal == glam::Vec3::Z));
}

#[test]
fn example_obj_is_a_closed_outward_tetrahedron() {
    let tm = txtmp_core::io::obj::read_obj(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/tetrahedron.obj"
    )))
    .unwrap();
    let mesh = tm.to_mesh().unwrap();
    for t in 0..mesh.triangle_count() {
        let centre: glam::Vec3 = mesh.triangle_positions(t).iter().sum::<glam::Vec3>() / 3.0;
        assert!(
            mesh.face_normal(t).dot(centre) > 0.0,
            "face {t} points inward"
        );
    }
}

/// A fresh folder under the target directory for one test.
pub fn tempdir(name: &str) -> std::path::PathBuf {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}_{k}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
