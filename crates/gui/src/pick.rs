//! From the canvas to the world and back: the working plane new points go
//! on (through the camera's target, facing the viewer — the Z slider moves
//! both), grid snapping, and finding the control point under the cursor.

use txtmp_core::glam::{DVec3, DVec4, Vec2};
use txtmp_core::view::View;

/// The world point under `pixel` on the plane through `origin` with
/// normal `normal`; `None` if the ray through the pixel runs along it.
/// The canvas's working plane passes through the camera's target and
/// faces the viewer.
#[must_use]
pub fn on_plane(view: &View, origin: DVec3, normal: DVec3, pixel: Vec2) -> Option<DVec3> {
    let [w, h] = view.size.map(f64::from);
    let (x, y) = (
        2.0 * f64::from(pixel.x) / w - 1.0,
        1.0 - 2.0 * f64::from(pixel.y) / h,
    );
    let inverse = view.clip_from_world.inverse();
    let at = |z: f64| {
        let p = inverse * DVec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    // Two points on the ray through the pixel (any two depths will do).
    let (a, b) = (at(1.0), at(0.5));
    let normal = normal.normalize_or_zero();
    let denom = (b - a).dot(normal);
    if denom.abs() < 1e-300 {
        return None;
    }
    let t = (origin - a).dot(normal) / denom;
    let p = a + (b - a) * t;
    p.is_finite().then_some(p)
}

/// `pixel` moved to the nearest grid crossing of spacing `size` pixels.
#[must_use]
pub fn snap(pixel: Vec2, size: u32) -> Vec2 {
    let s = size.max(1) as f32;
    (pixel / s).round() * s
}

/// The index of the point of `points` (world space) drawn nearest to
/// `pixel`, if one is within `radius` pixels.
#[must_use]
pub fn nearest_point(view: &View, points: &[DVec3], pixel: Vec2, radius: f32) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter_map(|(k, &p)| view.project(p).map(|(q, _)| (k, q.distance(pixel))))
        .filter(|&(_, d)| d <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}
