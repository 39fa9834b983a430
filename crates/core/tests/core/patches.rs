//! Bézier and B-spline surfaces against independent evaluations.

use glam::DVec3;
use txtmp_core::limits::{MAX_BEZIER_POINTS, MAX_BSPLINE_POINTS};
use txtmp_core::mesh::{BSplineSurface, BezierSurface, ControlGrid, bspline_basis, bspline_knots};

use crate::support::Rng;

fn random_rows(rng: &mut Rng, cu: usize, cv: usize) -> Vec<Vec<DVec3>> {
    (0..cv)
        .map(|j| {
            (0..cu)
                .map(|i| DVec3::new(i as f64, j as f64, rng.range(-2.0, 2.0)))
                .collect()
        })
        .collect()
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// Bézier point by the textbook sum with binomial coefficients.
fn bezier_direct(rows: &[Vec<DVec3>], u: f64, v: f64) -> DVec3 {
    let (m, n) = (rows[0].len() - 1, rows.len() - 1);
    let b = |deg: usize, i: usize, t: f64| {
        binomial(deg, i) * t.powi(i as i32) * (1.0 - t).powi((deg - i) as i32)
    };
    let mut p = DVec3::ZERO;
    for (k, row) in rows.iter().enumerate() {
        for (j, q) in row.iter().enumerate() {
            p += *q * b(m, j, u) * b(n, k, v);
        }
    }
    p
}

#[test]
fn bezier_matches_the_bernstein_sum_and_interpolates_its_corners() {
    let mut rng = Rng::new(7);
    for (cu, cv) in [(2, 2), (4, 4), (3, 6), (8, 5)] {
        let rows = random_rows(&mut rng, cu, cv);
        let surface = BezierSurface {
            control: ControlGrid::from_rows(&rows, MAX_BEZIER_POINTS).unwrap(),
            segments: [10, 7],
        };
        let mesh = surface.to_mesh().unwrap();
        for v in &mesh.vertices {
            let direct = bezier_direct(&rows, f64::from(v.uv.x), f64::from(v.uv.y));
            assert!(
                (direct - v.position.as_dvec3()).length() < 1e-5,
                "{cu}×{cv} at {:?}: {direct:?} vs {:?}",
                v.uv,
                v.position
            );
        }
        for (u, v, corner) in [
            (0.0, 0.0, rows[0][0]),
            (1.0, 0.0, rows[0][cu - 1]),
            (0.0, 1.0, rows[cv - 1][0]),
            (1.0, 1.0, rows[cv - 1][cu - 1]),
        ] {
            let vert = mesh
                .vertices
                .iter()
                .find(|x| x.uv == glam::Vec2::new(u, v))
                .unwrap();
            assert_eq!(vert.position, corner.as_vec3(), "corner ({u}, {v})");
        }
    }
}

#[test]
fn bezier_lies_in_the_control_points_bounding_box() {
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let rows: Vec<Vec<DVec3>> = (0..5)
            .map(|_| {
                (0..4)
                    .map(|_| {
                        DVec3::new(
                            rng.range(-3.0, 3.0),
                            rng.range(-3.0, 3.0),
                            rng.range(-3.0, 3.0),
                        )
                    })
                    .collect()
            })
            .collect();
        let lo = rows
            .iter()
            .flatten()
            .fold(DVec3::INFINITY, |a, &p| a.min(p));
        let hi = rows
            .iter()
            .flatten()
            .fold(DVec3::NEG_INFINITY, |a, &p| a.max(p));
        let surface = BezierSurface {
            control: ControlGrid::from_rows(&rows, MAX_BEZIER_POINTS).unwrap(),
            segments: [17, 13],
        };
        for v in &surface.to_mesh().unwrap().vertices {
            let p = v.position.as_dvec3();
            let eps = 1e-6;
            assert!(
                p.cmpge(lo - eps).all() && p.cmple(hi + eps).all(),
                "{p:?} outside [{lo:?}, {hi:?}]"
            );
        }
    }
}

#[test]
fn degree_elevation_leaves_the_surface_unchanged() {
    let mut rng = Rng::new(3);
    let rows = random_rows(&mut rng, 4, 3);
    let surface = BezierSurface {
        control: ControlGrid::from_rows(&rows, MAX_BEZIER_POINTS).unwrap(),
        segments: [12, 9],
    };
    let raised = surface.elevate_u().unwrap().elevate_u().unwrap();
    assert_eq!(raised.control.count_u(), 6);
    let (a, b) = (surface.to_mesh().unwrap(), raised.to_mesh().unwrap());
    assert_eq!(a.vertices.len(), b.vertices.len());
    for (x, y) in a.vertices.iter().zip(&b.vertices) {
        assert!((x.position - y.position).length() < 1e-5, "{x:?} vs {y:?}");
        assert!((x.normal - y.normal).length() < 1e-4);
    }
}

#[test]
fn bspline_basis_is_a_partition_of_unity_everywhere() {
    for order in 2..=6 {
        for count in order..=12 {
            let samples = 1000;
            for s in 0..=samples {
                let x = f64::from(s) / f64::from(samples);
                let basis = bspline_basis(order, count, x).unwrap();
                assert!(
                    basis.iter().all(|&b| b >= 0.0),
                    "negative basis at {x}: {basis:?}"
                );
                let sum: f64 = basis.iter().sum();
                assert!(
                    (sum - 1.0).abs() < 1e-12,
                    "order {order} count {count} x {x}: sum {sum}"
                );
            }
            // The ends interpolate the end control points.
            assert_eq!(bspline_basis(order, count, 0.0).unwrap()[0], 1.0);
            assert_eq!(bspline_basis(order, count, 1.0).unwrap()[count - 1], 1.0);
        }
    }
    assert!(bspline_basis(5, 4, 0.5).is_none());
    assert!(bspline_basis(1, 4, 0.5).is_none());
}

#[test]
fn bspline_knots_follow_the_thesis() {
    // n = 5 (six points), t = 3: 0 0 0 1 2 3 4 4 4.
    assert_eq!(
        bspline_knots(3, 6),
        vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0]
    );
}

#[test]
fn interior_cubic_spans_match_the_uniform_b_spline_matrix() {
    // With 16 points and order 4 the knots are 0 0 0 0 1 2 … 12 13 13 13 13;
    // spans [3, 4] … [9, 10] lie where all the knots they use are uniform.
    let (order, count) = (4, 16);
    let top = (count - order + 1) as f64;
    for span in 3..10 {
        for s in 0..=20 {
            let t = f64::from(s) / 20.0;
            let u = span as f64 + t;
            let basis = bspline_basis(order, count, u / top).unwrap();
            let w = [
                (1.0 - t).powi(3) / 6.0,
                (3.0 * t.powi(3) - 6.0 * t * t + 4.0) / 6.0,
                (-3.0 * t.powi(3) + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
                t.powi(3) / 6.0,
            ];
            // Span [span, span + 1] is knot interval span + 3, whose
            // nonzero functions are N_(span) … N_(span + 3).
            for (k, wk) in w.iter().enumerate() {
                let got = basis[span + k];
                assert!(
                    (got - wk).abs() < 1e-12,
                    "span {span} t {t}: N{} = {got}, want {wk}",
                    span + k
                );
            }
        }
    }
}

/// Cox–de Boor by the recursive definition, 0/0 = 0, last interval closed.
fn cox_de_boor(knots: &[f64], i: usize, order: usize, u: f64) -> f64 {
    if order == 1 {
        let last = knots[knots.len() - 1];
        let inside = knots[i] <= u && u < knots[i + 1];
        let at_end = u == last && knots[i] < knots[i + 1] && knots[i + 1] == last;
        return if inside || at_end { 1.0 } else { 0.0 };
    }
    let ratio = |a: f64, b: f64| if b == 0.0 { 0.0 } else { a / b };
    ratio(u - knots[i], knots[i + order - 1] - knots[i]) * cox_de_boor(knots, i, order - 1, u)
        + ratio(knots[i + order] - u, knots[i + order] - knots[i + 1])
            * cox_de_boor(knots, i + 1, order - 1, u)
}

#[test]
fn bspline_surface_matches_the_recursive_definition() {
    let mut rng = Rng::new(5);
    for (cu, cv, s, t) in [(4, 4, 4, 4), (6, 5, 3, 2), (7, 4, 4, 3), (2, 3, 2, 3)] {
        let rows = random_rows(&mut rng, cu, cv);
        let surface = BSplineSurface {
            control: ControlGrid::from_rows(&rows, MAX_BSPLINE_POINTS).unwrap(),
            order: [s, t],
            segments: [9, 8],
        };
        let (ku, kv) = (bspline_knots(s as usize, cu), bspline_knots(t as usize, cv));
        let (tu, tv) = (ku[ku.len() - 1], kv[kv.len() - 1]);
        let mesh = surface.to_mesh().unwrap();
        for v in &mesh.vertices {
            let (u, w) = (f64::from(v.uv.x) * tu, f64::from(v.uv.y) * tv);
            let mut p = DVec3::ZERO;
            for (k, row) in rows.iter().enumerate() {
                for (j, q) in row.iter().enumerate() {
                    p += *q
                        * cox_de_boor(&ku, j, s as usize, u)
                        * cox_de_boor(&kv, k, t as usize, w);
                }
            }
            assert!(
                (p - v.position.as_dvec3()).length() < 1e-5,
                "{cu}×{cv} orders ({s}, {t}) at {:?}: {p:?} vs {:?}",
                v.uv,
                v.position
            );
        }
        // Corners are the corner control points.
        assert!((surface.eval(1.0, 1.0).unwrap() - rows[cv - 1][cu - 1]).length() < 1e-12);
        assert!((surface.eval(0.0, 0.0).unwrap() - rows[0][0]).length() < 1e-12);
    }
}
