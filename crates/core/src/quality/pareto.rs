//! The trade-off between run time and error: which runs no other run
//! beats on both, and how far a run is from them.

/// Indices of the points (time, error) on the Pareto frontier, by
/// ascending time: those that no other point dominates (at most as slow
/// and at most as wrong, and strictly better in one).
#[must_use]
pub fn frontier(points: &[(f64, f64)]) -> Vec<usize> {
    let dominates =
        |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
    let mut on: Vec<usize> = (0..points.len())
        .filter(|&i| !points.iter().any(|&p| dominates(p, points[i])))
        .collect();
    on.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    on
}

/// How much slower a run of `time` and `error` is than the fastest of
/// `points` with at most that error (1 = as fast; under 1 = faster); 0
/// when none of them is that accurate (the run is beyond the frontier).
#[must_use]
pub fn slowdown(time: f64, error: f64, points: &[(f64, f64)]) -> f64 {
    points
        .iter()
        .filter(|p| p.1 <= error)
        .map(|p| p.0)
        .min_by(f64::total_cmp)
        .map_or(0.0, |fastest| time / fastest)
}
