//! Continuous texture coordinates for a mesh that has none (thesis §4,
//! lines ~457–467): the mesh is cut into charts, each a topological disc —
//! the whole mesh if it is one, else the faces grouped by the dominant
//! axis of their normals, split further until every chart is a disc — and
//! each chart is flattened by least-squares conformal maps (Lévy et al.
//! 2002), then the charts are packed into [0, 1]² at one common scale.
//! Charts are at most [`MAX_CHART_TRIANGLES`], which bounds the solver's
//! time and memory; [`parameterize`] keeps its last results, so a scene
//! prepared again (the app redraws) does not solve again.
//!
//! The least-squares system is solved by its normal equations with the
//! sparse Cholesky factorization of `nalgebra-sparse`, the unknowns in
//! reverse Cuthill–McKee order so that the factor stays narrow.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use glam::{DVec2, DVec3};
use nalgebra::DMatrix;
use nalgebra_sparse::{CooMatrix, CscMatrix, factorization::CscCholesky};

/// Texture coordinates by chart: the mesh's vertices split along chart
/// seams.
#[derive(Clone, Debug, PartialEq)]
pub struct Charts {
    /// For each new vertex, the mesh vertex it copies.
    pub source: Vec<u32>,
    /// Its (u, v) in [0, 1]².
    pub uv: Vec<DVec2>,
    /// The triangles over the new vertices (same order as the mesh's).
    pub triangles: Vec<[u32; 3]>,
    /// Number of charts.
    pub charts: usize,
}

/// Recursion depth of splitting a chart that is not a disc.
const MAX_SPLITS: u32 = 24;

/// Most triangles in a chart: larger discs are halved too. The banded
/// Cholesky factor of a chart of n vertices costs about n·(4√n)² work and
/// n·4√n memory; at this size a chart takes about 0.2 s and 30 MB.
pub const MAX_CHART_TRIANGLES: usize = 8192;

/// Edges of a triangle list: for each undirected edge, its triangles.
fn edges_of(triangles: &[[u32; 3]], faces: &[usize]) -> HashMap<(u32, u32), Vec<usize>> {
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for &f in faces {
        let t = triangles[f];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    edges
}

/// The connected components of `faces` across edges that exactly two of
/// them share.
fn components(triangles: &[[u32; 3]], faces: &[usize]) -> Vec<Vec<usize>> {
    let edges = edges_of(triangles, faces);
    let mut neighbours: HashMap<usize, Vec<usize>> = HashMap::new();
    for fs in edges.values() {
        if let [a, b] = fs[..] {
            neighbours.entry(a).or_default().push(b);
            neighbours.entry(b).or_default().push(a);
        }
    }
    let mut seen: HashMap<usize, bool> = faces.iter().map(|&f| (f, false)).collect();
    let mut out = Vec::new();
    for &start in faces {
        if seen[&start] {
            continue;
        }
        let mut comp = vec![start];
        seen.insert(start, true);
        let mut k = 0;
        while k < comp.len() {
            let f = comp[k];
            k += 1;
            for &g in neighbours.get(&f).map_or(&[][..], |v| &v[..]) {
                if !seen[&g] {
                    seen.insert(g, true);
                    comp.push(g);
                }
            }
        }
        // In mesh order, whatever order the edge map visited them in: the
        // charts, hence the solver's unknowns, are the same every run.
        comp.sort_unstable();
        out.push(comp);
    }
    out
}

/// Whether connected `faces` form a disc: χ = V − E + F = 1 and every
/// edge has one or two faces.
fn is_disc(triangles: &[[u32; 3]], faces: &[usize]) -> bool {
    let edges = edges_of(triangles, faces);
    if edges.values().any(|f| f.len() > 2) {
        return false;
    }
    let mut vertices: Vec<u32> = faces.iter().flat_map(|&f| triangles[f]).collect();
    vertices.sort_unstable();
    vertices.dedup();
    vertices.len() as i64 - edges.len() as i64 + faces.len() as i64 == 1
}

fn face_normal(p: &[DVec3], t: [u32; 3]) -> DVec3 {
    let [a, b, c] = t.map(|i| p[i as usize]);
    (b - a).cross(c - a)
}

fn centroid(p: &[DVec3], t: [u32; 3]) -> DVec3 {
    t.iter().map(|&i| p[i as usize]).sum::<DVec3>() / 3.0
}

/// `faces` (connected) cut into discs of at most [`MAX_CHART_TRIANGLES`]:
/// kept if one, else halved across its longest side and each half's
/// components cut in turn.
fn discs(
    p: &[DVec3],
    triangles: &[[u32; 3]],
    faces: Vec<usize>,
    depth: u32,
    out: &mut Vec<Vec<usize>>,
) {
    let small = faces.len() <= MAX_CHART_TRIANGLES;
    if faces.len() <= 1 || depth >= MAX_SPLITS || (small && is_disc(triangles, &faces)) {
        out.push(faces);
        return;
    }
    let (lo, hi) = faces
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &f| {
            let c = centroid(p, triangles[f]);
            (lo.min(c), hi.max(c))
        });
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = (lo[axis] + hi[axis]) * 0.5;
    let (a, b): (Vec<usize>, Vec<usize>) = faces
        .iter()
        .partition(|&&f| centroid(p, triangles[f])[axis] <= mid);
    if a.is_empty() || b.is_empty() {
        out.push(faces);
        return;
    }
    for half in [a, b] {
        for comp in components(triangles, &half) {
            discs(p, triangles, comp, depth + 1, out);
        }
    }
}

/// The charts of a mesh: each connected component whole if it is a disc,
/// else its faces by the dominant axis (±x, ±y, ±z) of their normals, each
/// group's components cut into discs.
fn segment(p: &[DVec3], triangles: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let all: Vec<usize> = (0..triangles.len()).collect();
    let mut out = Vec::new();
    for comp in components(triangles, &all) {
        if comp.len() <= MAX_CHART_TRIANGLES && is_disc(triangles, &comp) {
            out.push(comp);
            continue;
        }
        let mut groups: [Vec<usize>; 6] = Default::default();
        for &f in &comp {
            let n = face_normal(p, triangles[f]);
            let a = n.abs();
            let axis = if a.x >= a.y && a.x >= a.z {
                0
            } else if a.y >= a.z {
                1
            } else {
                2
            };
            groups[axis * 2 + usize::from(n[axis] < 0.0)].push(f);
        }
        for g in groups.into_iter().filter(|g| !g.is_empty()) {
            for c in components(triangles, &g) {
                discs(p, triangles, c, 0, &mut out);
            }
        }
    }
    out
}

/// Reverse Cuthill–McKee order of `n` unknowns linked by `links`: a
/// breadth-first order from a low-degree vertex, reversed, which keeps
/// the factor's profile narrow.
fn rcm(n: usize, links: &[Vec<usize>]) -> Vec<usize> {
    let mut order = Vec::with_capacity(n);
    let mut seen = vec![false; n];
    let mut by_degree: Vec<usize> = (0..n).collect();
    by_degree.sort_by_key(|&i| links[i].len());
    for &start in &by_degree {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let first = order.len();
        order.push(start);
        let mut k = first;
        while k < order.len() {
            let v = order[k];
            k += 1;
            let mut next: Vec<usize> = links[v].iter().copied().filter(|&w| !seen[w]).collect();
            next.sort_by_key(|&w| links[w].len());
            for w in next {
                if !seen[w] {
                    seen[w] = true;
                    order.push(w);
                }
            }
        }
    }
    order.reverse();
    order
}

/// The least-squares conformal map of one chart: `verts` its vertices,
/// `tris` its triangles over them (local indices). Two vertices far
/// apart are pinned at (0, 0) and (1, 0); `None` if the system cannot be
/// factored.
fn lscm(pos: &[DVec3], tris: &[[usize; 3]]) -> Option<Vec<DVec2>> {
    let n = pos.len();
    if n < 3 {
        return Some(pos.iter().map(|_| DVec2::ZERO).collect());
    }
    // Pins: the vertex farthest from vertex 0, and the one farthest from it.
    let far = |from: DVec3| {
        (0..n)
            .max_by(|&a, &b| {
                pos[a]
                    .distance_squared(from)
                    .total_cmp(&pos[b].distance_squared(from))
            })
            .unwrap_or(0)
    };
    let p0 = far(pos[0]);
    let p1 = far(pos[p0]);
    if p0 == p1 {
        return None;
    }
    let pinned = |v: usize| match v {
        _ if v == p0 => Some(DVec2::ZERO),
        _ if v == p1 => Some(DVec2::X),
        _ => None,
    };
    // Unknown index of each free vertex (u at 2k, v at 2k + 1), in RCM
    // order of the vertex graph.
    let mut links = vec![Vec::new(); n];
    for t in tris {
        for k in 0..3 {
            links[t[k]].push(t[(k + 1) % 3]);
            links[t[(k + 1) % 3]].push(t[k]);
        }
    }
    let mut slot = vec![usize::MAX; n];
    let mut free = 0;
    for v in rcm(n, &links) {
        if pinned(v).is_none() {
            slot[v] = free;
            free += 1;
        }
    }
    let m = 2 * free;
    let mut ata: HashMap<(usize, usize), f64> = HashMap::new();
    let mut atb = vec![0.0; m];
    let scale = tris
        .iter()
        .map(|t| {
            (pos[t[1]] - pos[t[0]])
                .cross(pos[t[2]] - pos[t[0]])
                .length()
        })
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    for t in tris {
        let [a, b, c] = t.map(|i| pos[i]);
        let normal = (b - a).cross(c - a);
        let double_area = normal.length();
        if double_area <= 1e-12 * scale {
            continue;
        }
        // The triangle in its own orthonormal frame, counter-clockwise.
        let x = (b - a).normalize();
        let y = normal.normalize().cross(x);
        let z = [a, b, c].map(|p| DVec2::new((p - a).dot(x), (p - a).dot(y)));
        // W_j = z_{j+2} − z_{j+1}: Σ W_j·U_j vanishes for a similarity.
        let w = [0, 1, 2].map(|j| (z[(j + 2) % 3] - z[(j + 1) % 3]) / double_area.sqrt());
        // Two real rows: Re and Im of Σ (wr + i·wi)(u + i·v).
        let rows = [0, 1].map(|r| {
            let mut row: Vec<(usize, f64)> = Vec::with_capacity(6);
            let mut rhs = 0.0;
            for j in 0..3 {
                let (wr, wi) = (w[j].x, w[j].y);
                // Re: wr·u − wi·v; Im: wi·u + wr·v.
                let (cu, cv) = if r == 0 { (wr, -wi) } else { (wi, wr) };
                match pinned(t[j]) {
                    Some(fixed) => rhs -= cu * fixed.x + cv * fixed.y,
                    None => {
                        row.push((2 * slot[t[j]], cu));
                        row.push((2 * slot[t[j]] + 1, cv));
                    }
                }
            }
            (row, rhs)
        });
        for (row, rhs) in &rows {
            for &(i, a) in row {
                atb[i] += a * rhs;
                for &(j, b) in row {
                    *ata.entry((i, j)).or_insert(0.0) += a * b;
                }
            }
        }
    }
    // A small ridge keeps the system definite where triangles were
    // skipped (and pulls their vertices to the pins' side).
    let ridge = 1e-10 * ata.values().fold(0.0f64, |a, &v| a.max(v.abs())).max(1.0);
    let mut coo = CooMatrix::new(m, m);
    for ((i, j), v) in ata {
        coo.push(i, j, v);
    }
    for i in 0..m {
        coo.push(i, i, ridge);
    }
    let chol = CscCholesky::factor(&CscMatrix::from(&coo)).ok()?;
    let x = chol.solve(&DMatrix::from_column_slice(m, 1, &atb));
    let uv: Vec<DVec2> = (0..n)
        .map(|v| pinned(v).unwrap_or_else(|| DVec2::new(x[2 * slot[v]], x[2 * slot[v] + 1])))
        .collect();
    uv.iter().all(|q| q.is_finite()).then_some(uv)
}

/// A chart laid flat by projection onto the plane across its mean
/// normal: the fallback where the conformal map cannot be solved.
fn projected(pos: &[DVec3], tris: &[[usize; 3]]) -> Vec<DVec2> {
    let n = tris
        .iter()
        .map(|t| (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]))
        .sum::<DVec3>()
        .normalize_or(DVec3::Z);
    let x = n.any_orthonormal_vector();
    let y = n.cross(x);
    pos.iter().map(|p| DVec2::new(p.dot(x), p.dot(y))).collect()
}

/// Turns a flattened chart to the angle (in steps of 1°) whose bounding
/// box is smallest, so that its sides run along u and v (a square face
/// lies square, not on its diagonal, where the pins put it).
fn upright(q: &mut [DVec2]) {
    let area = |angle: f64| {
        let r = DVec2::from_angle(angle);
        let (lo, hi) = q
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &v| {
                let w = r.rotate(v);
                (lo.min(w), hi.max(w))
            });
        let e = hi - lo;
        e.x * e.y
    };
    let best = (0..90)
        .map(|d| f64::from(d).to_radians())
        .min_by(|&a, &b| area(a).total_cmp(&area(b)))
        .unwrap_or(0.0);
    let r = DVec2::from_angle(best);
    for v in q.iter_mut() {
        *v = r.rotate(*v);
    }
}

/// Meshes of more triangles than this are not kept by the cache.
const MAX_CACHED_TRIANGLES: usize = 1 << 20;

/// The last few meshes parameterized, with their charts.
type Cache = Vec<(Vec<DVec3>, Vec<[u32; 3]>, Arc<Charts>)>;

/// The charts of the mesh of positions `p` and counter-clockwise
/// `triangles`, flattened and packed into [0, 1]² — from the cache when
/// the same mesh was parameterized lately.
#[must_use]
pub fn parameterize(p: &[DVec3], triangles: &[[u32; 3]]) -> Arc<Charts> {
    static CACHE: Mutex<Cache> = Mutex::new(Vec::new());
    const KEEP: usize = 8;
    let same = |e: &(Vec<DVec3>, Vec<[u32; 3]>, Arc<Charts>)| e.0 == p && e.1 == triangles;
    if let Ok(cache) = CACHE.lock()
        && let Some(e) = cache.iter().find(|e| same(e))
    {
        return Arc::clone(&e.2);
    }
    let charts = Arc::new(solve(p, triangles));
    if triangles.len() <= MAX_CACHED_TRIANGLES
        && let Ok(mut cache) = CACHE.lock()
    {
        if cache.len() == KEEP {
            cache.remove(0);
        }
        cache.push((p.to_vec(), triangles.to_vec(), Arc::clone(&charts)));
    }
    charts
}

/// [`parameterize`] without the cache.
#[must_use]
pub fn solve(p: &[DVec3], triangles: &[[u32; 3]]) -> Charts {
    let mut source = Vec::new();
    let mut uv = Vec::new();
    let mut out = vec![[0u32; 3]; triangles.len()];
    let charts = segment(p, triangles);
    // Each chart's vertices as a run of `uv`, and the run's extent.
    let mut runs: Vec<(std::ops::Range<usize>, DVec2)> = Vec::with_capacity(charts.len());
    for chart in &charts {
        let mut local: HashMap<u32, usize> = HashMap::new();
        let mut verts: Vec<u32> = Vec::new();
        let tris: Vec<[usize; 3]> = chart
            .iter()
            .map(|&f| {
                triangles[f].map(|v| {
                    *local.entry(v).or_insert_with(|| {
                        verts.push(v);
                        verts.len() - 1
                    })
                })
            })
            .collect();
        let pos: Vec<DVec3> = verts.iter().map(|&v| p[v as usize]).collect();
        let q = flatten(&pos, &tris);
        let first = source.len();
        for (t, &f) in tris.iter().zip(chart) {
            out[f] = t.map(|i| (first + i) as u32);
        }
        source.extend(&verts);
        let size = q.iter().fold(DVec2::ZERO, |a, &v| a.max(v));
        uv.extend(q);
        runs.push((first..source.len(), size));
    }
    pack(&mut uv, &runs);
    Charts {
        source,
        uv,
        triangles: out,
        charts: charts.len(),
    }
}

/// One chart laid flat (its conformal map, else its projection), face
/// up, turned upright and scaled so that its (u, v) area is its 3-D area,
/// its lower-left corner at the origin.
fn flatten(pos: &[DVec3], tris: &[[usize; 3]]) -> Vec<DVec2> {
    let mut q = lscm(pos, tris).unwrap_or_else(|| projected(pos, tris));
    let (mut a3, mut a2) = (0.0, 0.0);
    for t in tris {
        a3 += (pos[t[1]] - pos[t[0]])
            .cross(pos[t[2]] - pos[t[0]])
            .length();
        a2 += (q[t[1]] - q[t[0]]).perp_dot(q[t[2]] - q[t[0]]);
    }
    if a2 < 0.0 {
        // Laid face down: turn it over.
        for v in &mut q {
            v.y = -v.y;
        }
        a2 = -a2;
    }
    let k = if a2 > 0.0 { (a3 / a2).sqrt() } else { 1.0 };
    upright(&mut q);
    let lo = q.iter().fold(DVec2::INFINITY, |a, &v| a.min(v));
    for v in &mut q {
        *v = (*v - lo) * k;
    }
    q
}

/// Packs the charts — `runs` of `uv`, each with its extent — into
/// [0, 1]² at one scale: shelves, tallest chart first, in rows about as
/// wide as the whole is tall, a gap of 1 % of the largest side between.
fn pack(uv: &mut [DVec2], runs: &[(std::ops::Range<usize>, DVec2)]) {
    let total: f64 = runs.iter().map(|(_, e)| e.x * e.y).sum();
    let widest = runs.iter().fold(0.0f64, |a, (_, e)| a.max(e.x).max(e.y));
    let gap = widest * 0.01;
    let row_width = total.sqrt().max(widest) * 1.1;
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by(|&a, &b| runs[b].1.y.total_cmp(&runs[a].1.y));
    let mut at = vec![DVec2::ZERO; runs.len()];
    let (mut x, mut y, mut row_height, mut extent) = (0.0, 0.0, 0.0f64, DVec2::ZERO);
    for &c in &order {
        let size = runs[c].1;
        if x > 0.0 && x + size.x > row_width {
            x = 0.0;
            y += row_height + gap;
            row_height = 0.0;
        }
        at[c] = DVec2::new(x, y);
        x += size.x + gap;
        row_height = row_height.max(size.y);
        extent = extent.max(DVec2::new(x - gap, y + size.y));
    }
    let fit = extent.max_element().max(f64::MIN_POSITIVE);
    for ((range, _), at) in runs.iter().zip(at) {
        for v in &mut uv[range.clone()] {
            *v = (*v + at) / fit;
        }
    }
}

/// How far a mesh's (u, v) are from its shape.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Distortion {
    /// Triangles measured (with area in 3-D).
    pub triangles: usize,
    /// Mean and largest |angle in (u, v) − angle in 3-D| over the
    /// triangles' corners, degrees.
    pub angle_mean: f64,
    /// See `angle_mean`.
    pub angle_max: f64,
    /// Mean |log₂| of each triangle's share of the (u, v) area over its
    /// share of the 3-D area (0: areas kept in proportion).
    pub area_log2_mean: f64,
    /// Smallest and largest of those ratios.
    pub area_ratio: [f64; 2],
    /// Triangles whose (u, v) winding is against the rest's (the fewer of
    /// the two windings).
    pub flipped: usize,
}

/// The distortion of (u, v) `uv` over positions `p` on `triangles`.
#[must_use]
pub fn distortion(p: &[DVec3], uv: &[DVec2], triangles: &[[u32; 3]]) -> Distortion {
    let angles3 = |a: DVec3, b: DVec3, c: DVec3| {
        [
            (b - a).angle_between(c - a),
            (c - b).angle_between(a - b),
            (a - c).angle_between(b - c),
        ]
    };
    let angles2 = |a: DVec2, b: DVec2, c: DVec2| {
        [
            (b - a).angle_to(c - a).abs(),
            (c - b).angle_to(a - b).abs(),
            (a - c).angle_to(b - c).abs(),
        ]
    };
    let mut d = Distortion {
        area_ratio: [f64::INFINITY, 0.0],
        ..Distortion::default()
    };
    let (mut total3, mut total2) = (0.0, 0.0);
    let mut measured = Vec::new();
    let mut reversed_or_not = 0;
    for t in triangles {
        let [a, b, c] = t.map(|i| p[i as usize]);
        let [u, v, w] = t.map(|i| uv[i as usize]);
        let a3 = (b - a).cross(c - a).length() / 2.0;
        let a2 = (v - u).perp_dot(w - u) / 2.0;
        if a3 <= 0.0 || !a3.is_finite() {
            continue;
        }
        total3 += a3;
        total2 += a2.abs();
        d.flipped += usize::from(a2 < 0.0);
        reversed_or_not += 1;
        let (x, y) = (angles3(a, b, c), angles2(u, v, w));
        for k in 0..3 {
            let e = (x[k] - y[k]).abs().to_degrees();
            d.angle_mean += e;
            d.angle_max = d.angle_max.max(e);
        }
        measured.push((a3, a2.abs()));
    }
    d.triangles = measured.len();
    d.flipped = d.flipped.min(reversed_or_not - d.flipped);
    if d.triangles == 0 || total2 <= 0.0 {
        return Distortion::default();
    }
    d.angle_mean /= 3.0 * d.triangles as f64;
    for (a3, a2) in measured {
        let r = (a2 / total2) / (a3 / total3);
        d.area_ratio = [d.area_ratio[0].min(r), d.area_ratio[1].max(r)];
        d.area_log2_mean += if r > 0.0 { r.log2().abs() } else { 0.0 };
    }
    d.area_log2_mean /= d.triangles as f64;
    d
}

/// The pieces of a triangle list: its connected components through shared
/// vertices (a mesh split along chart seams falls into its charts).
#[must_use]
pub fn pieces(triangles: &[[u32; 3]]) -> usize {
    let n = triangles
        .iter()
        .flatten()
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0);
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut v: usize) -> usize {
        while parent[v] != v {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        v
    }
    for t in triangles {
        let a = root(&mut parent, t[0] as usize);
        for &v in &t[1..] {
            let b = root(&mut parent, v as usize);
            parent[b] = a;
        }
    }
    let mut used = vec![false; n];
    for &v in triangles.iter().flatten() {
        used[v as usize] = true;
    }
    (0..n)
        .filter(|&v| used[v] && root(&mut parent, v) == v)
        .count()
}
