//! Extreme parameters and degenerate input still give finite meshes.

use glam::{DVec3, Vec3};
use txtmp_core::Mesh;
use txtmp_core::limits::MAX_BEZIER_POINTS;
use txtmp_core::mesh::{BSplineSurface, BezierSurface, ControlGrid};

use crate::support::shapes;

fn assert_sound(mesh: &Mesh, what: &str) {
    assert!(mesh.is_finite(), "{what}: non-finite values");
    assert!(!mesh.triangles.is_empty(), "{what}: no triangles");
    let n = mesh.vertices.len() as u32;
    assert!(
        mesh.triangles.iter().flatten().all(|&i| i < n),
        "{what}: index out of range"
    );
    for v in &mesh.vertices {
        assert!(
            (v.normal.length() - 1.0).abs() < 1e-5,
            "{what}: normal {:?}",
            v.normal
        );
    }
    for t in 0..mesh.triangle_count() {
        let n = mesh.face_normal(t);
        assert!((n.length() - 1.0).abs() < 1e-5, "{what}: face normal {n:?}");
    }
}

#[test]
fn extreme_exponents_and_segment_counts() {
    for (m, n) in [
        (0.01, 0.01),
        (0.01, 10.0),
        (10.0, 0.01),
        (10.0, 10.0),
        (1.0, 0.01),
    ] {
        for segments in [[3, 3], [3, 1024], [1024, 3], [37, 19]] {
            for a in [[0.01, 0.01, 0.01], [100.0, 1.0, 0.01]] {
                for q in shapes(m, n, a, segments) {
                    let mesh = q.to_mesh().unwrap();
                    assert_sound(&mesh, &format!("{:?} m={m} n={n} {segments:?}", q.shape));
                }
            }
        }
    }
}

#[test]
fn a_million_cells() {
    let q = &shapes(0.5, 2.0, [1.0; 3], [1024, 1024])[2];
    let mesh = q.to_mesh().unwrap();
    assert_eq!(mesh.triangle_count(), 2 * 1024 * 1024);
    assert!(mesh.is_finite());
}

#[test]
fn degenerate_control_grids() {
    let same = vec![vec![DVec3::ONE; 4]; 3];
    let collinear: Vec<Vec<DVec3>> = (0..3)
        .map(|j| (0..4).map(|i| DVec3::X * f64::from(i + 4 * j)).collect())
        .collect();
    let pinched: Vec<Vec<DVec3>> = vec![vec![DVec3::ZERO; 3], vec![DVec3::X, DVec3::Y, DVec3::Z]];
    for (name, rows) in [
        ("equal", &same),
        ("collinear", &collinear),
        ("pinched", &pinched),
    ] {
        let control = ControlGrid::from_rows(rows, MAX_BEZIER_POINTS).unwrap();
        let bezier = BezierSurface {
            control: control.clone(),
            segments: [8, 8],
        };
        assert_sound(&bezier.to_mesh().unwrap(), &format!("bezier {name}"));
        let bspline = BSplineSurface {
            control,
            order: [2, 2],
            segments: [8, 8],
        };
        assert_sound(&bspline.to_mesh().unwrap(), &format!("bspline {name}"));
    }
}

#[test]
fn near_zero_area_triangles_get_a_defined_normal() {
    let mut tm = txtmp_core::mesh::TriangleMesh::new();
    tm.add_triangle(DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1e-12, 0.0));
    tm.add_triangle(DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    let mesh = tm.to_mesh().unwrap();
    assert_sound(&mesh, "slivers");
    assert_eq!(mesh.vertices[0].normal, Vec3::Z);
}
