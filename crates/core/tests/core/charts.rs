//! Conformal charts of meshes without (u, v): a hemisphere (a disc) is
//! one chart, laid flat with small angle distortion and no triangle
//! flipped; a closed mesh is cut into discs, none flipped; every chart
//! lies in [0, 1]², and the charts do not overlap.

use std::f64::consts::{FRAC_PI_2, TAU};

use txtmp_core::glam::{DVec2, DVec3};
use txtmp_core::mesh::TriangleMesh;
use txtmp_core::mesh::charts::{distortion, parameterize, solve};

/// A hemisphere of `rings` rings of `around` vertices and its pole, the
/// equator its boundary: a disc.
fn hemisphere(rings: usize, around: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut p = vec![DVec3::Z];
    for r in 1..=rings {
        let lat = FRAC_PI_2 * (1.0 - r as f64 / rings as f64);
        for k in 0..around {
            let phi = TAU * k as f64 / around as f64;
            p.push(DVec3::new(
                lat.cos() * phi.cos(),
                lat.cos() * phi.sin(),
                lat.sin(),
            ));
        }
    }
    let at = |r: usize, k: usize| (1 + (r - 1) * around + k % around) as u32;
    let mut t = Vec::new();
    for k in 0..around {
        t.push([0, at(1, k), at(1, k + 1)]);
    }
    for r in 1..rings {
        for k in 0..around {
            let (a, b, c, d) = (at(r, k), at(r, k + 1), at(r + 1, k), at(r + 1, k + 1));
            t.push([a, c, d]);
            t.push([a, d, b]);
        }
    }
    (p, t)
}

/// Whether any two triangles of different charts overlap in (u, v):
/// sampled at each triangle's centroid against every other triangle.
fn overlaps(uv: &[DVec2], tris: &[[u32; 3]]) -> usize {
    let inside = |q: DVec2, t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| uv[i as usize]);
        let s = [
            (b - a).perp_dot(q - a),
            (c - b).perp_dot(q - b),
            (a - c).perp_dot(q - c),
        ];
        s.iter().all(|&x| x > 1e-12) || s.iter().all(|&x| x < -1e-12)
    };
    tris.iter()
        .enumerate()
        .filter(|(i, t)| {
            let q = t.iter().map(|&k| uv[k as usize]).sum::<DVec2>() / 3.0;
            tris.iter()
                .enumerate()
                .any(|(j, u)| j != *i && inside(q, u))
        })
        .count()
}

#[test]
fn a_hemisphere_is_one_chart_nearly_conformal_and_unflipped() {
    let (p, t) = hemisphere(12, 32);
    let c = parameterize(&p, &t);
    assert_eq!(c.charts, 1, "a disc is one chart");
    assert_eq!(c.source.len(), p.len(), "one chart: no vertex split");
    let uv = &c.uv;
    assert!(
        uv.iter()
            .all(|q| (0.0..=1.0).contains(&q.x) && (0.0..=1.0).contains(&q.y))
    );
    let positions: Vec<DVec3> = c.source.iter().map(|&v| p[v as usize]).collect();
    let d = distortion(&positions, uv, &c.triangles);
    assert_eq!(d.triangles, t.len());
    assert_eq!(d.flipped, 0, "{d:?}");
    // A smooth hemisphere has a conformal map (stereographic); a mesh of
    // it has its curvature at the vertices, which no flattening keeps, so
    // the angles move most at the thin triangles round the pole. Stated
    // bounds: mean angle error under 2°, worst under 10° — against the
    // planar projection's (the old default, (u, v) = (x, y)), whose rim
    // triangles stand on edge: at least five times worse on average.
    assert!(d.angle_mean < 2.0 && d.angle_max < 10.0, "{d:?}");
    let planar: Vec<DVec2> = positions.iter().map(|q| DVec2::new(q.x, q.y)).collect();
    let old = distortion(&positions, &planar, &c.triangles);
    assert!(old.angle_mean > 5.0 * d.angle_mean, "{old:?} vs {d:?}");
    // And it converges to conformal: twice the resolution, half the error.
    let (p2, t2) = hemisphere(24, 64);
    let c2 = parameterize(&p2, &t2);
    let positions2: Vec<DVec3> = c2.source.iter().map(|&v| p2[v as usize]).collect();
    let d2 = distortion(&positions2, &c2.uv, &c2.triangles);
    assert!(d2.angle_mean < 0.55 * d.angle_mean, "{d2:?} vs {d:?}");
    assert_eq!((c2.charts, d2.flipped), (1, 0));
    assert_eq!(overlaps(uv, &c.triangles), 0);
    // Conformal maps stretch areas: the pole's triangles shrink against
    // the rim's, but by a bounded factor (stereographic: 4× from pole to
    // equator in area).
    assert!(d.area_ratio[1] / d.area_ratio[0] < 6.0, "{d:?}");
}

/// A cube of 6 × `n` × `n` quads, vertices shared along its edges,
/// wound outwards: closed, so no single disc.
fn cube(n: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut id = |q: DVec3, positions: &mut Vec<DVec3>| {
        let key = (q * 1000.0).round().to_array().map(|x| x as i64);
        *index.entry(key).or_insert_with(|| {
            positions.push(q);
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::new();
    for axis in 0..3 {
        for side in [-1.0, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |i: usize, j: usize| {
                let mut q = DVec3::ZERO;
                q[axis] = side;
                q[u] = -1.0 + 2.0 * i as f64 / n as f64;
                q[v] = -1.0 + 2.0 * j as f64 / n as f64;
                q
            };
            for i in 0..n {
                for j in 0..n {
                    let [a, b, c, d] = [
                        corner(i, j),
                        corner(i + 1, j),
                        corner(i + 1, j + 1),
                        corner(i, j + 1),
                    ]
                    .map(|q| id(q, &mut positions));
                    // Outward winding: u × v is +axis.
                    if side > 0.0 {
                        triangles.push([a, b, c]);
                        triangles.push([a, c, d]);
                    } else {
                        triangles.push([a, c, b]);
                        triangles.push([a, d, c]);
                    }
                }
            }
        }
    }
    (positions, triangles)
}

#[test]
fn a_closed_mesh_is_cut_into_unflipped_discs() {
    let (positions, triangles) = cube(4);
    let c = parameterize(&positions, &triangles);
    assert_eq!(c.charts, 6, "a face per chart");
    let p: Vec<DVec3> = c.source.iter().map(|&v| positions[v as usize]).collect();
    let d = distortion(&p, &c.uv, &c.triangles);
    assert_eq!(d.flipped, 0, "{d:?}");
    assert!(d.angle_max < 1e-4, "flat faces lie flat: {d:?}");
    assert!(
        d.area_ratio[1] / d.area_ratio[0] < 1.0 + 1e-5,
        "one common scale: {d:?}"
    );
    assert_eq!(overlaps(&c.uv, &c.triangles), 0);
    // The render mesh: every triangle (u, v) from its chart; seams split.
    let mesh = TriangleMesh {
        positions: positions.clone(),
        uvs: None,
        triangles: triangles.clone(),
    }
    .to_mesh()
    .unwrap();
    assert_eq!(mesh.triangles.len(), triangles.len());
    assert!(
        mesh.vertices.len() > positions.len(),
        "split along the seams"
    );
    // Each copy keeps the shared (averaged) normal: corners point out
    // diagonally, not along their chart's face.
    let corner = mesh
        .vertices
        .iter()
        .find(|v| v.position.abs().min_element() > 0.99)
        .unwrap();
    assert!(
        corner.normal.abs().min_element() > 0.3,
        "{:?}",
        corner.normal
    );
}

#[test]
fn charts_are_the_same_every_time() {
    // The segmentation walks hash maps, each with its own seed: the
    // charts (hence the solver's unknowns and every bit of the result)
    // must not depend on their order.
    let (p, t) = cube(6);
    let first = solve(&p, &t);
    for _ in 0..6 {
        let again = solve(&p, &t);
        assert_eq!(again.triangles, first.triangles);
        assert!(
            again
                .uv
                .iter()
                .zip(&first.uv)
                .all(|(a, b)| a.to_array().map(f64::to_bits) == b.to_array().map(f64::to_bits))
        );
    }
}
