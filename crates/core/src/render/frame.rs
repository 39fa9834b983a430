//! One frame, in four phases (see the module above): vertices → triangles
//! (classify, clip, project, cull) in fixed chunks → binning into bands →
//! bands. Chunk and band boundaries depend only on the scene and the size,
//! never on the thread count, and each output pixel is written by one band
//! in a fixed triangle order: the frame is the same for any thread count.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec2;

use super::Target;
use super::clip::{self, ClipVert, MAX_CLIPPED, Outcome};
use super::pending::Pending;
use super::pool::{Cut, Pool};
use super::raster::{Lanes, PixelOp, RasterTri, ScreenVert, Setup};
use super::shade::{BandRows, Counts, Coverage, Scratch, Shade};
use super::target::fill_rgb;
use super::{BAND_ROWS, Control, Prepared, RenderStats};

use crate::error::{Error, Location, Result};
use crate::sample::{Sampler, WithSampler};
use crate::scene::{Hidden, Mode, Shading};

/// Vertices per task of the vertex phase.
const VERTEX_CHUNK: usize = 4_096;
/// Triangles per task of the triangle phase.
const TRIANGLE_CHUNK: usize = 4_096;

/// What the band phase does at each pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Pass {
    Shade,
    Coverage,
}

/// The guard band, in units of w, that keeps snapped coordinates
/// (1/256 pixel) well inside i32 and edge products inside i64.
fn guard_band(w: u32, h: u32) -> f32 {
    (65_536.0 / w.max(h) as f32 - 1.0).max(1.0)
}

/// The model whose range `starts[m]..starts[m + 1]` holds item `index`.
fn model_of(starts: &[usize], index: usize) -> usize {
    starts.partition_point(|&s| s <= index) - 1
}

/// Moves `m` forward to the model holding `index` (items visited in order).
#[inline]
fn advance(starts: &[usize], m: &mut usize, index: usize) {
    while starts[*m + 1] <= index {
        *m += 1;
    }
}

pub(super) fn render(
    pool: &Pool,
    p: &Prepared,
    target: &mut Target,
    control: &Control,
    pass: Pass,
) -> Result<RenderStats> {
    let [w, h] = p.view.size;
    if target.width() != w || target.height() != h {
        return Err(Error::input(
            Location::field("target"),
            format!(
                "target is {}×{}, the scene was prepared for {w}×{h}",
                target.width(),
                target.height()
            ),
        ));
    }
    // Colour and depth are cleared band by band as each is drawn (so the
    // rows are in cache when the triangles reach them), or all at once
    // below if the frame stops before its bands.
    if pass == Pass::Coverage {
        target.coverage.clear();
        target.coverage.resize(target.color.len(), 0);
    }
    control.bands_done.store(0, Ordering::Relaxed);
    let mut stats = RenderStats {
        triangles_in: *p.triangle_start.last().unwrap_or(&0) as u64,
        ..RenderStats::default()
    };

    stats.vertices_lit = transform_vertices(pool, p, &mut target.scratch);
    let chunks = build_triangles(pool, p, target, &mut stats);
    if control.cancel.load(Ordering::Relaxed) {
        fill_rgb(&mut target.color, p.background);
        target.depth.fill(0.0);
        stats.cancelled = true;
        return Ok(stats);
    }
    bin(p, &mut target.scratch, chunks);
    let counts = draw_bands(pool, p, target, control, pass, chunks);
    stats.pixels_shaded = counts.shaded;
    stats.samples = counts.samples;
    stats.samples_magnified = counts.magnified;
    stats.blends = counts.blends;
    stats.template_hits = counts.lookups.template_hits;
    stats.reflections = counts.lookups.reflections;
    stats.noise_octaves = counts.lookups.octaves;
    stats.irradiance = counts.lookups.irradiance;
    stats.pixel_normals = counts.normals;
    stats.bump_lookups = counts.bumps;
    stats.cancelled = control.cancel.load(Ordering::Relaxed);
    Ok(stats)
}

/// Phase 1: every vertex to clip space, with its Gouraud light when the
/// frame shows it, its outcode and its projection (used by the triangles
/// that need no clipping); returns the vertices lit.
fn transform_vertices(pool: &Pool, p: &Prepared, s: &mut super::target::Scratch) -> u64 {
    let total = *p.vertex_start.last().unwrap_or(&0);
    s.verts.resize(total, ClipVert::default());
    s.screen.resize(total, ScreenVert::default());
    s.codes.resize(total, 0);
    let clip_from_world = p.view.clip_from_world.as_mat4();
    let [w, h] = p.view.size;
    let g = guard_band(w, h);
    // A wireframe shows no shading.
    let lit = p.shading == Shading::Gouraud && p.mode != Mode::Wireframe;
    let chunks = (
        Cut::new(&mut s.verts, VERTEX_CHUNK),
        Cut::new(&mut s.screen, VERTEX_CHUNK),
        Cut::new(&mut s.codes, VERTEX_CHUNK),
    );
    pool.for_each_chunk_mut(total.div_ceil(VERTEX_CHUNK), chunks, &|c,
                                                                    (
        verts,
        screen,
        codes,
    )| {
        let start = c * VERTEX_CHUNK;
        let mut m = model_of(&p.vertex_start, start);
        for (k, ((o, sv), code)) in verts.iter_mut().zip(screen).zip(codes).enumerate() {
            let g_index = start + k;
            advance(&p.vertex_start, &mut m, g_index);
            let v = &p.models[m].mesh.vertices[g_index - p.vertex_start[m]];
            let shade = if lit {
                let l = &p.lighting;
                l.at(
                    v.normal,
                    || l.eye_from_vertex(v.position),
                    &p.models[m].material,
                )
            } else {
                Vec2::ONE
            };
            *o = ClipVert {
                pos: clip_from_world * v.position.extend(1.0),
                uv: v.uv,
                shade,
                normal: v.normal,
            };
            *code = clip::outcode(o.pos, g);
            *sv = ScreenVert::project(o, w, h);
        }
    });
    if lit { total as u64 } else { 0 }
}

/// Phase 2: classify, clip, project and cull every triangle, chunk by
/// chunk; returns the number of chunks used.
fn build_triangles(
    pool: &Pool,
    p: &Prepared,
    target: &mut Target,
    stats: &mut RenderStats,
) -> usize {
    let [w, h] = p.view.size;
    let g = guard_band(w, h);
    let total = *p.triangle_start.last().unwrap_or(&0);
    let count = total.div_ceil(TRIANGLE_CHUNK);
    let scratch = &mut target.scratch;
    if scratch.chunks.len() < count {
        scratch.chunks.resize_with(count, Vec::new);
    }
    let (verts, screen, codes) = (&scratch.verts, &scratch.screen, &scratch.codes);
    let lists = Cut::new(&mut scratch.chunks[..count], 1);
    let [outside, culled, clipped, drawn, empty] = [0; 5].map(AtomicU64::new);
    pool.for_each_chunk_mut(count, lists, &|c, list| {
        let list = &mut list[0];
        list.clear();
        let start = c * TRIANGLE_CHUNK;
        let end = (start + TRIANGLE_CHUNK).min(total);
        let mut m = model_of(&p.triangle_start, start);
        let mut local = [0u64; 5];
        let mut poly = [ClipVert::default(); MAX_CLIPPED];
        let mut sv = [ScreenVert::default(); MAX_CLIPPED];
        for t in start..end {
            advance(&p.triangle_start, &mut m, t);
            let base = p.vertex_start[m];
            let tri = p.models[m].mesh.triangles[t - p.triangle_start[m]];
            let at = tri.map(|i| base + i as usize);
            let n = match clip::classify(at.map(|i| codes[i])) {
                Outcome::Outside => {
                    local[0] += 1;
                    continue;
                }
                Outcome::Inside => {
                    for (s, &i) in sv.iter_mut().zip(&at) {
                        *s = screen[i];
                    }
                    3
                }
                Outcome::Crossing => {
                    local[2] += 1;
                    let n = clip::clip(&at.map(|i| verts[i]), g, &mut poly);
                    for (s, v) in sv.iter_mut().zip(&poly[..n]) {
                        *s = ScreenVert::project(v, w, h);
                    }
                    n
                }
            };
            if n < 3 {
                local[4] += 1;
                continue;
            }
            let before = list.len();
            let mut back = false;
            for k in 1..n - 1 {
                let v = [sv[0], sv[k], sv[k + 1]];
                let area = super::raster::signed_area(&v[0], &v[1], &v[2]);
                if p.culling && area < 0 {
                    back = true;
                    continue;
                }
                if let Some(rt) = RasterTri::new(v, m as u32, h) {
                    list.push(rt);
                }
            }
            match (list.len() - before, back) {
                (0, true) => local[1] += 1,
                (0, false) => local[4] += 1,
                (made, _) => local[3] += made as u64,
            }
        }
        for (a, l) in [&outside, &culled, &clipped, &drawn, &empty]
            .iter()
            .zip(local)
        {
            a.fetch_add(l, Ordering::Relaxed);
        }
    });
    stats.outside = outside.into_inner();
    stats.culled = culled.into_inner();
    stats.clipped = clipped.into_inner();
    stats.drawn = drawn.into_inner();
    stats.empty = empty.into_inner();
    count
}

/// Phase 3 (serial): the draw order (painter's order for the depth sort:
/// farthest first by each triangle's farthest vertex, as the thesis), then
/// each band's list of triangles in that order.
fn bin(p: &Prepared, s: &mut super::target::Scratch, chunks: usize) {
    let bands = p.bands();
    s.order.clear();
    if p.hidden == Hidden::DepthSort && p.mode == Mode::Textured {
        s.keys.clear();
        for (c, list) in s.chunks[..chunks].iter().enumerate() {
            for (i, t) in list.iter().enumerate() {
                let far =
                    t.v.iter()
                        .map(|v| v.z)
                        .fold(f32::INFINITY, f32::min)
                        .max(0.0);
                s.keys.push((far.to_bits(), c as u32, i as u32));
            }
        }
        s.keys.sort_unstable();
        s.order.extend(s.keys.iter().map(|&(_, c, i)| (c, i)));
    } else {
        for (c, list) in s.chunks[..chunks].iter().enumerate() {
            s.order
                .extend((0..list.len()).map(|i| (c as u32, i as u32)));
        }
    }
    let band_of = |row: i32| (row as u32 / BAND_ROWS) as usize;
    // A triangle's bands: those of the rows whose centres it may cover,
    // or for a wireframe those its edges can ink (the rows its corners'
    // y run through), so that each band sees every edge that reaches
    // it, wherever the band boundaries fall.
    let last_row = p.view.size[1] as i32 - 1;
    let wire = p.mode == Mode::Wireframe;
    let bands_of = |t: &RasterTri| {
        let [first, last] = if wire {
            let ys = t.v.map(|v| v.y >> super::raster::SUBPIXEL);
            [ys.into_iter().min(), ys.into_iter().max()].map(|y| y.unwrap_or(0).clamp(0, last_row))
        } else {
            t.rows
        };
        band_of(first)..=band_of(last)
    };
    s.bin_start.clear();
    s.bin_start.resize(bands + 1, 0);
    for &(c, i) in &s.order {
        for b in bands_of(&s.chunks[c as usize][i as usize]) {
            s.bin_start[b + 1] += 1;
        }
    }
    for b in 0..bands {
        s.bin_start[b + 1] += s.bin_start[b];
    }
    s.bin.clear();
    s.bin.resize(s.bin_start[bands] as usize, (0, 0));
    for &(c, i) in &s.order {
        for b in bands_of(&s.chunks[c as usize][i as usize]) {
            s.bin[s.bin_start[b] as usize] = (c, i);
            s.bin_start[b] += 1;
        }
    }
    for b in (1..=bands).rev() {
        s.bin_start[b] = s.bin_start[b - 1];
    }
    s.bin_start[0] = 0;
}

/// Phase 4: every band, in parallel; returns what the bands did.
fn draw_bands(
    pool: &Pool,
    p: &Prepared,
    target: &mut Target,
    control: &Control,
    pass: Pass,
    chunks: usize,
) -> Counts {
    let [w, h] = p.view.size;
    let w_us = w as usize;
    let scratch = &target.scratch;
    let lists = &scratch.chunks[..chunks];
    // Band b owns rows b·BAND_ROWS onwards of each buffer; the coverage
    // counts only in the coverage pass.
    let band_len = BAND_ROWS as usize * w_us;
    let coverage: &mut [u16] = if pass == Pass::Coverage {
        &mut target.coverage
    } else {
        &mut []
    };
    let cuts = (
        Cut::new(&mut target.color, band_len),
        Cut::new(&mut target.depth, band_len),
        Cut::new(coverage, band_len),
    );
    let totals: [AtomicU64; Counts::LEN] = std::array::from_fn(|_| AtomicU64::new(0));
    pool.for_each_chunk_mut(p.bands(), cuts, &|b, (color, depth, coverage)| {
        // Cleared here, just before its triangles are drawn into it (and
        // a band a cancel skips keeps the background).
        fill_rgb(color, p.background);
        depth.fill(0.0);
        if control.cancel.load(Ordering::Relaxed) {
            return;
        }
        let y0 = b as u32 * BAND_ROWS;
        let y1 = (y0 + BAND_ROWS).min(h);
        let mut rows = BandRows {
            color,
            depth,
            coverage,
            row: 0,
        };
        let entries =
            &scratch.bin[scratch.bin_start[b] as usize..scratch.bin_start[b + 1] as usize];
        let tris = || entries.iter().map(|&(c, i)| &lists[c as usize][i as usize]);
        let c = match pass {
            Pass::Coverage => Counts {
                shaded: band(
                    tris(),
                    y0,
                    y1,
                    w,
                    p.perspective,
                    &mut Coverage { rows: &mut rows },
                ),
                ..Counts::default()
            },
            Pass::Shade => p.filter.with_sampler(ShadeBand {
                p,
                tris: tris(),
                y0,
                y1,
                rows: &mut rows,
            }),
        };
        for (t, v) in totals.iter().zip(c.to_array()) {
            t.fetch_add(v, Ordering::Relaxed);
        }
        control.bands_done.fetch_add(1, Ordering::Relaxed);
    });
    Counts::from_array(totals.map(AtomicU64::into_inner))
}

/// [`shade_band`] with the scene's sampler, through
/// [`crate::sample::Filter::with_sampler`].
struct ShadeBand<'a, 'r, I> {
    p: &'a Prepared,
    tris: I,
    y0: u32,
    y1: u32,
    rows: &'a mut BandRows<'r>,
}

impl<'t, I: Iterator<Item = &'t RasterTri> + Clone> WithSampler for ShadeBand<'_, '_, I> {
    type Output = Counts;
    fn with<S: Sampler>(self, sampler: S) -> Counts {
        shade_band(self.p, sampler, self.tris, self.y0, self.y1, self.rows)
    }
}

fn shade_band<'t, S: Sampler>(
    p: &Prepared,
    sampler: S,
    tris: impl Iterator<Item = &'t RasterTri> + Clone,
    y0: u32,
    y1: u32,
    rows: &mut BandRows<'_>,
) -> Counts {
    let w = p.view.size[0];
    let wire = p.mode == Mode::Wireframe;
    let mut op = Shade {
        p,
        sampler,
        rows,
        depth_test: wire || p.hidden == Hidden::ZBuffer,
        depth_only: wire,
        pending: Pending::new(),
        scratch: Scratch::new(),
        counts: Counts::default(),
        y0,
    };
    let shaded = band(tris.clone(), y0, y1, w, p.perspective, &mut op);
    op.flush();
    let counts = Counts {
        shaded,
        ..op.counts
    };
    if wire {
        let ink = if p.background.iter().map(|&c| u32::from(c)).sum::<u32>() > 3 * 127 {
            [0; 3]
        } else {
            [255; 3]
        };
        for t in tris {
            wire_edges(t, y0, y1, w, ink, p.perspective, op.rows);
        }
    }
    counts
}

/// Scan-converts `tris` over rows `y0..y1`.
fn band<'t, P: PixelOp>(
    tris: impl Iterator<Item = &'t RasterTri>,
    y0: u32,
    y1: u32,
    w: u32,
    perspective: bool,
    op: &mut P,
) -> u64 {
    let mut n = 0;
    let mut lanes = Lanes::default();
    for t in tris {
        let first = (t.rows[0] as u32).max(y0);
        let last = (t.rows[1] as u32).min(y1 - 1);
        if first > last {
            // Binned for its edges only (a wireframe).
            continue;
        }
        let setup = Setup::new(t, w, perspective);
        let mut walk = setup.walk(i64::from(first));
        for y in first..=last {
            op.set_row(((y - y0) * w) as usize);
            n += setup.row(&mut walk, t.model, op, &mut lanes);
        }
    }
    n
}

/// Draws the triangle's edges where they are not hidden: a pixel on an
/// edge takes the ink if the triangle's own depth at the pixel centre is
/// within a small tolerance of the depth buffer (thesis figs. 3.3–3.5).
fn wire_edges(
    t: &RasterTri,
    y0: u32,
    y1: u32,
    w: u32,
    ink: [u8; 3],
    perspective: bool,
    rows: &mut BandRows<'_>,
) {
    let setup = Setup::new(t, w, perspective);
    let sub = f32::from(1u16 << super::raster::SUBPIXEL);
    for k in 0..3 {
        let (a, b) = (&t.v[k], &t.v[(k + 1) % 3]);
        let (ax, ay, bx, by) = (
            a.x as f32 / sub,
            a.y as f32 / sub,
            b.x as f32 / sub,
            b.y as f32 / sub,
        );
        let steps = (bx - ax).abs().max((by - ay).abs()).ceil().max(1.0) as u32;
        // Only the steps whose y can fall in this band (one step of slack
        // each way; the test below still decides), so an edge across many
        // bands is walked once in all, not once per band.
        let (first, last) = if by == ay {
            if ay.floor() < y0 as f32 || ay.floor() >= y1 as f32 {
                continue;
            }
            (0, steps)
        } else {
            let at = |y: f32| (y - ay) / (by - ay) * steps as f32;
            let (lo, hi) = (at(y0 as f32), at(y1 as f32));
            let (lo, hi) = (lo.min(hi), lo.max(hi));
            if hi < -1.0 || lo > steps as f32 + 1.0 {
                continue;
            }
            (
                (lo.floor() - 1.0).max(0.0) as u32,
                ((hi.ceil() + 1.0).max(0.0) as u32).min(steps),
            )
        };
        for s in first..=last {
            let f = s as f32 / steps as f32;
            let (x, y) = (ax + (bx - ax) * f, ay + (by - ay) * f);
            // Negative positions are off the frame; for the rest, `as`
            // truncation is the floor.
            if x < 0.0 || y < y0 as f32 {
                continue;
            }
            let (px, py) = (x as u32, y as u32);
            if px >= w || py < y0 || py >= y1 {
                continue;
            }
            let (px, py) = (px as f32, py as f32);
            let i = (py as u32 - y0) as usize * w as usize + px as usize;
            let z = setup.depth_at(px + 0.5, py + 0.5);
            if z >= rows.depth[i] * (1.0 - 1e-3) - 1e-7 {
                rows.color[i] = ink;
            }
        }
    }
}
