//! Superquadric vertices against their implicit equations; normals against
//! the implicit gradient.

use txtmp_core::mesh::{Shape, Superquadric};

use crate::support::{gradient, implicit_terms, shapes};

const EXPONENTS: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 3.5, 5.0];
const COEFFICIENTS: [[f64; 3]; 4] = [
    [1.0, 1.0, 1.0],
    [0.01, 0.01, 0.01],
    [100.0, 100.0, 100.0],
    [0.01, 1.0, 100.0],
];

#[test]
fn vertices_satisfy_the_implicit_equation() {
    let mut worst = 0.0f64;
    let mut worst_distance = 0.0f64;
    let mut checked = 0usize;
    for m in EXPONENTS {
        for n in EXPONENTS {
            for a in COEFFICIENTS {
                for q in shapes(m, n, a, [24, 12]) {
                    let mesh = q.to_mesh().unwrap();
                    let [nu, nv] = q.segments;
                    for v in &mesh.vertices {
                        let what = || format!("{:?} m={m} n={n} a={a:?} uv {:?}", q.shape, v.uv);
                        // The vertex is its grid point, computed in f64 and
                        // rounded to f32 …
                        let i = (v.uv.x * nu as f32).round() as u32;
                        let j = (v.uv.y * nv as f32).round() as u32;
                        let exact = q.grid_point(i, j);
                        assert_eq!(v.position, exact.as_vec3(), "{}", what());
                        // … which satisfies the implicit equation …
                        let (t1, t2, sign) = implicit_terms(&q, exact);
                        let rel = (t1 + sign * t2 - 1.0).abs() / (t1 + t2).max(1.0);
                        assert!(rel <= 1e-5, "{}: {exact:?} is {rel:e} off", what());
                        worst = worst.max(rel);
                        // … and the stored f32 point lies on the surface to
                        // f32 precision: first-order distance |F − 1|/|∇F|,
                        // relative to the model's size (where ∇F exists).
                        checked += 1;
                        if undefined_normal(&q, v.uv) {
                            continue;
                        }
                        let p = v.position.as_dvec3();
                        let g = gradient(&q, p).length();
                        let size = a.iter().fold(0.0f64, |s, &x| s.max(x)) * 3.5;
                        let (t1, t2, sign) = implicit_terms(&q, p);
                        let off = (t1 + sign * t2 - 1.0).abs();
                        if g.is_finite() && g > 0.0 {
                            let distance = off / g / size;
                            assert!(distance <= 1e-5, "{}: {p:?} is {distance:e} off", what());
                            worst_distance = worst_distance.max(distance);
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 100_000, "only {checked} vertices checked");
    println!(
        "worst implicit error {worst:e} (f64 points), worst relative distance {worst_distance:e} \
         (f32 vertices), over {checked} vertices"
    );
}

/// Whether the normal at a vertex is decided by the tessellation rather
/// than the surface: at a pole or seam, or — for an exponent of 2 or more,
/// whose cross-section has creases or cusps where cos or sin is zero —
/// within a cell and a half of such an angle.
fn undefined_normal(q: &Superquadric, uv: glam::Vec2) -> bool {
    let [nu, nv] = q.segments.map(|s| s as f32);
    let near =
        |x: f32, cell: f32, quarters: &[f32]| quarters.iter().any(|&c| (x - c).abs() < 1.5 * cell);
    let edge = !(0.05..=0.95).contains(&uv.x) || !(0.05..=0.95).contains(&uv.y);
    let all = [0.0, 0.25, 0.5, 0.75, 1.0];
    let crease_u = q.m >= 2.0 && near(uv.x, 1.0 / nu, &all);
    let v_quarters: &[f32] = match q.shape {
        Shape::Supertoroid { .. } => &all,
        _ => &[0.0, 0.5, 1.0],
    };
    let crease_v = q.n >= 2.0 && near(uv.y, 1.0 / nv, v_quarters);
    edge || crease_u || crease_v
}

#[test]
fn normals_are_unit_and_point_outward() {
    for m in EXPONENTS {
        for n in EXPONENTS {
            for q in shapes(m, n, [1.0, 0.5, 2.0], [64, 32]) {
                let mesh = q.to_mesh().unwrap();
                // Smooth shapes must agree closely; sharp ones must at least
                // point to the outside.
                let smooth = (0.5..=2.0).contains(&m) && (0.5..=2.0).contains(&n);
                let min_cos = if smooth { 0.95 } else { 0.0 };
                for v in &mesh.vertices {
                    let len = v.normal.length();
                    assert!((len - 1.0).abs() < 1e-5, "normal length {len}");
                    if undefined_normal(&q, v.uv) {
                        continue;
                    }
                    let g = gradient(&q, v.position.as_dvec3());
                    let Some(g) = g.try_normalize() else { continue };
                    let cos = g.dot(v.normal.as_dvec3());
                    assert!(
                        cos > min_cos,
                        "{:?} m={m} n={n}: normal {:?} at {:?} (uv {:?}) is {cos} from the gradient",
                        q.shape,
                        v.normal,
                        v.position,
                        v.uv
                    );
                }
            }
        }
    }
}

#[test]
fn seams_and_poles_are_welded() {
    for q in shapes(0.7, 1.3, [1.0, 1.0, 1.0], [16, 8]) {
        let mesh = q.to_mesh().unwrap();
        // Vertices sharing a position share a normal exactly.
        for a in &mesh.vertices {
            for b in &mesh.vertices {
                if a.position == b.position {
                    assert_eq!(a.normal, b.normal, "{:?} at {:?}", q.shape, a.position);
                }
            }
        }
        // The u seam exists: u = 0 and u = 1 at the same position.
        let seam = mesh.vertices.iter().filter(|v| v.uv.x == 1.0).count();
        assert!(seam > 0);
        for v in mesh.vertices.iter().filter(|v| v.uv.x == 1.0) {
            assert!(
                mesh.vertices
                    .iter()
                    .any(|w| w.uv.x == 0.0 && w.position == v.position),
                "{:?}: no u = 0 partner for {:?}",
                q.shape,
                v.position
            );
        }
    }
    // Poles of the superellipsoid are single points with vertical normals.
    let q = &shapes(1.0, 1.0, [1.0, 1.0, 1.0], [12, 6])[0];
    let mesh = q.to_mesh().unwrap();
    for v in mesh
        .vertices
        .iter()
        .filter(|v| v.uv.y == 0.0 || v.uv.y == 1.0)
    {
        assert_eq!(v.position.x, 0.0);
        assert_eq!(v.position.y, 0.0);
        assert!((v.normal.z.abs() - 1.0).abs() < 1e-6, "{:?}", v.normal);
    }
}

#[test]
fn closed_surfaces_enclose_their_volume() {
    // Signed volume by the divergence theorem: positive exactly when the
    // triangles wind outward, and close to the analytic volume of a sphere.
    let q = &shapes(1.0, 1.0, [1.0, 2.0, 3.0], [256, 128])[0];
    let mesh = q.to_mesh().unwrap();
    let volume: f64 = (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.triangle_positions(t).map(|p| p.as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    let exact = 4.0 / 3.0 * std::f64::consts::PI * 6.0;
    assert!(
        (volume - exact).abs() / exact < 1e-3,
        "volume {volume} vs {exact}"
    );
}
