//! The hand-built triangle mesh of thesis A.2.

use glam::{DVec2, DVec3};
use txtmp_core::mesh::TriangleMesh;

use crate::support::Rng;

/// Distance from p to segment [a, b], written independently of the library.
fn dist(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let samples = 20_000;
    (0..=samples)
        .map(|k| a.lerp(b, f64::from(k) / f64::from(samples)).distance(p))
        .fold(f64::INFINITY, f64::min)
}

/// Directed edges used by exactly one triangle.
fn boundary(mesh: &TriangleMesh) -> Vec<[u32; 2]> {
    let edges: Vec<[u32; 2]> = mesh
        .triangles
        .iter()
        .flat_map(|&[a, b, c]| [[a, b], [b, c], [c, a]])
        .collect();
    edges
        .iter()
        .copied()
        .filter(|&[a, b]| {
            edges
                .iter()
                .filter(|&&[x, y]| (x == a && y == b) || (x == b && y == a))
                .count()
                == 1
        })
        .collect()
}

#[test]
fn new_triangles_attach_to_the_nearest_free_edge_with_matching_winding() {
    let mut mesh = TriangleMesh::new();
    assert_eq!(mesh.attach(DVec3::ONE), None, "nothing to attach to yet");
    mesh.add_triangle(DVec3::ZERO, DVec3::X, DVec3::Y);
    let mut rng = Rng::new(42);
    for _ in 0..30 {
        let p = DVec3::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-0.5, 0.5),
        );
        let free = boundary(&mesh);
        let best = free
            .iter()
            .map(|&[a, b]| dist(p, mesh.positions[a as usize], mesh.positions[b as usize]))
            .fold(f64::INFINITY, f64::min);
        let t = mesh.attach(p).unwrap();
        let [x, y, z] = mesh.triangles[t];
        assert_eq!(mesh.positions[z as usize], p);
        // The shared edge runs y → x in the new triangle, so x → y in its
        // neighbour: a free edge, at the least distance.
        assert!(free.contains(&[y, x]), "edge {y}→{x} was not free");
        let d = dist(p, mesh.positions[x as usize], mesh.positions[y as usize]);
        assert!(
            (d - best).abs() < 1e-3,
            "attached at distance {d}, nearest is {best}"
        );
    }
    assert_eq!(mesh.triangles.len(), 31);
    let render = mesh.to_mesh().unwrap();
    assert!(render.is_finite());
    assert!(
        render
            .vertices
            .iter()
            .all(|v| (0.0..=1.0).contains(&v.uv.x) && (0.0..=1.0).contains(&v.uv.y))
    );
}

#[test]
fn remove_last_undoes_attach_exactly() {
    let mut mesh = TriangleMesh::new();
    mesh.add_triangle(DVec3::ZERO, DVec3::X, DVec3::Y);
    let before = mesh.clone();
    mesh.attach(DVec3::new(1.0, 1.0, 0.3)).unwrap();
    mesh.attach(DVec3::new(-1.0, 0.2, 0.0)).unwrap();
    assert!(mesh.remove_last());
    assert!(mesh.remove_last());
    assert_eq!(mesh, before);
    assert!(mesh.remove_last());
    assert!(mesh.positions.is_empty());
    assert!(!mesh.remove_last());
}

#[test]
fn a_flat_mesh_without_uvs_keeps_its_shape_in_uv() {
    let mut mesh = TriangleMesh::new();
    // In the x-z plane, a right triangle with legs 2 and 4.
    mesh.add_triangle(
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 4.0),
    );
    let m = mesh.to_mesh().unwrap();
    let uv: Vec<_> = m.vertices.iter().map(|v| v.uv.as_dvec2()).collect();
    assert!(
        uv.iter()
            .all(|q| q.min_element() >= 0.0 && q.max_element() <= 1.0 + 1e-6)
    );
    // Similar to the 3-D triangle, counter-clockwise, filling [0, 1]² on
    // its longer side.
    let (a, b) = (uv[1] - uv[0], uv[2] - uv[0]);
    assert!(a.dot(b).abs() < 1e-6, "the right angle stays: {uv:?}");
    assert!((b.length() / a.length() - 2.0).abs() < 1e-5, "{uv:?}");
    assert!(a.perp_dot(b) > 0.0, "not flipped: {uv:?}");
    let extent = uv.iter().fold(DVec2::ZERO, |e, q| e.max(*q));
    assert!((extent.max_element() - 1.0).abs() < 1e-6, "{uv:?}");
}
