//! Shared helpers: independent truths the tests compare against.

/// The workspace root, where `examples/` lives.
pub const WORKSPACE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

use glam::DVec3;
use txtmp_core::mesh::{Shape, Superquadric};
use txtmp_core::scene::Wrap;

/// `|c|^e`, written out for the implicit forms.
fn p(c: f64, e: f64) -> f64 {
    c.abs().powf(e)
}

/// The implicit inside-outside function of a superquadric, split into its
/// two terms so that a test can judge the error relative to their size:
/// the surface is where `first + sign·second = 1`.
pub fn implicit_terms(q: &Superquadric, x: DVec3) -> (f64, f64, f64) {
    let [a1, a2, a3] = q.a;
    let (m, n) = (q.m, q.n);
    let ring = p(x.x / a1, 2.0 / m) + p(x.y / a2, 2.0 / m);
    let zt = p(x.z / a3, 2.0 / n);
    match q.shape {
        Shape::Superellipsoid => (p(ring, m / n), zt, 1.0),
        Shape::Superhyperboloid { .. } => (p(ring, m / n), zt, -1.0),
        Shape::Supertoroid { k } => (p(p(ring, m / 2.0) - k, 2.0 / n), zt, 1.0),
        other => panic!("no implicit form for {other:?}"),
    }
}

/// The implicit function value (1 on the surface).
pub fn implicit(q: &Superquadric, x: DVec3) -> f64 {
    let (a, b, s) = implicit_terms(q, x);
    a + s * b
}

/// Central-difference gradient of the implicit function, pointing outward
/// (towards growing values for ellipsoid and toroid; for the hyperboloid
/// the function grows outward too).
pub fn gradient(q: &Superquadric, x: DVec3) -> DVec3 {
    let h = 1e-6 * x.length().max(1e-3);
    let d = |e: DVec3| (implicit(q, x + h * e) - implicit(q, x - h * e)) / (2.0 * h);
    DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z))
}

/// Every shape with the given exponents and coefficients.
pub fn shapes(m: f64, n: f64, a: [f64; 3], segments: [u32; 2]) -> [Superquadric; 3] {
    [
        Shape::Superellipsoid,
        Shape::Superhyperboloid { v_max: 1.0 },
        Shape::Supertoroid { k: 2.5 },
    ]
    .map(|shape| Superquadric {
        shape,
        m,
        n,
        a,
        segments,
    })
}

/// A seeded xorshift generator, so the tests are repeatable.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// Texel i of a side n wrapped by hand.
pub fn wrapped(i: i64, n: u32, wrap: Wrap) -> u32 {
    let n = i64::from(n);
    (match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
        other => panic!("no reference for wrap {other:?}"),
    }) as u32
}
