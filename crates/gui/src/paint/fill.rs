//! Flood fill: the 4-connected region of equal index under the seed,
//! found by scanlines with an explicit stack (no recursion, so a 4096²
//! region cannot overflow it) and a visited bitmap, then painted through
//! the pattern and raster operation. In wrap-around mode the region
//! continues across the canvas edges.

use super::canvas::Canvas;
use super::stroke::{Brush, span};

/// Fills from (x, y); returns the number of pixels in the region.
pub fn flood(canvas: &mut Canvas, x: u32, y: u32, brush: &Brush) -> u64 {
    let (w, h) = (canvas.width() as usize, canvas.height() as usize);
    if x as usize >= w || y as usize >= h {
        return 0;
    }
    if !brush.wrap {
        return flood_clipped(canvas, x as usize, y as usize, brush);
    }
    let target = canvas.at(x, y);
    let mut visited = vec![0u64; (w * h).div_ceil(64)];
    let seen = |v: &[u64], k: usize| v[k / 64] >> (k % 64) & 1 == 1;
    let mut stack = vec![(x as usize, y as usize)];
    let mut filled = 0;
    let mut paint = |px: u32, py: u32, old: u8| {
        if brush.pattern.covers(px, py) {
            brush.op.apply(brush.index, old)
        } else {
            old
        }
    };
    while let Some((sx, sy)) = stack.pop() {
        let at = |x: usize| sy * w + x;
        if seen(&visited, at(sx)) || canvas.at(sx as u32, sy as u32) != target {
            continue;
        }
        // Grow the span left and right (round the edges when wrapping),
        // over unvisited pixels of the target index: those still hold
        // their original value, as only visited pixels are painted.
        let open = |c: &Canvas, v: &[u64], x: usize| {
            !seen(v, sy * w + x) && c.at(x as u32, sy as u32) == target
        };
        let mut left = 0;
        while left + 1 < w {
            let x = if brush.wrap {
                (sx + w - left - 1) % w
            } else if sx > left {
                sx - left - 1
            } else {
                break;
            };
            if !open(canvas, &visited, x) {
                break;
            }
            left += 1;
        }
        let mut right = 0;
        while left + right + 1 < w {
            let x = if brush.wrap {
                (sx + right + 1) % w
            } else if sx + right + 1 < w {
                sx + right + 1
            } else {
                break;
            };
            if !open(canvas, &visited, x) {
                break;
            }
            right += 1;
        }
        let n = left + 1 + right;
        let x0 = sx as i64 - left as i64;
        for k in 0..n {
            let x = (x0 + k as i64).rem_euclid(w as i64) as usize;
            visited[at(x) / 64] |= 1 << (at(x) % 64);
        }
        filled += n as u64;
        // Seeds for the runs of the target index above and below.
        for dy in [-1i64, 1] {
            let ny = sy as i64 + dy;
            let ny = if brush.wrap {
                ny.rem_euclid(h as i64) as usize
            } else if (0..h as i64).contains(&ny) {
                ny as usize
            } else {
                continue;
            };
            let mut inside = false;
            for k in 0..n {
                let x = (x0 + k as i64).rem_euclid(w as i64) as usize;
                let ok = !seen(&visited, ny * w + x) && canvas.at(x as u32, ny as u32) == target;
                if ok && !inside {
                    stack.push((x, ny));
                }
                inside = ok;
            }
        }
        span(canvas, brush.wrap, sy as i64, x0, x0 + n as i64, &mut paint);
    }
    filled
}

/// Sets bits `a..b` of `bits`.
fn set_bits(bits: &mut [u64], a: usize, b: usize) {
    let mut k = a;
    while k < b {
        if k.is_multiple_of(64) && k + 64 <= b {
            bits[k / 64] = u64::MAX;
            k += 64;
        } else {
            bits[k / 64] |= 1 << (k % 64);
            k += 1;
        }
    }
}

/// The region of `target` 4-connected to (sx, sy) in the `w`-wide index
/// plane, as row spans (y, x0, x1), by scanlines over the slice itself.
fn region(index: &[u8], w: usize, h: usize, sx: usize, sy: usize) -> Vec<(usize, usize, usize)> {
    let target = index[sy * w + sx];
    let mut visited = vec![0u64; (w * h).div_ceil(64)];
    let seen = |v: &[u64], k: usize| v[k / 64] >> (k % 64) & 1 == 1;
    let mut spans = Vec::new();
    // Seeds carry the row they came from (dy) and the parent's span: the
    // row back towards the parent needs scanning only beyond the parent's
    // ends (Heckbert's seed fill), since the parent covered the rest.
    let mut stack = vec![(sx, sy, 0i8, 0usize, 0usize)];
    let scan =
        |visited: &[u64], stack: &mut Vec<_>, ny: usize, a: usize, b: usize, dy: i8, l, r| {
            let nbase = ny * w;
            let nrow = &index[nbase..nbase + w];
            let mut inside = false;
            for (nx, &v) in nrow.iter().enumerate().take(b).skip(a) {
                let open = v == target && !seen(visited, nbase + nx);
                if open && !inside {
                    stack.push((nx, ny, dy, l, r));
                }
                inside = open;
            }
        };
    while let Some((x, y, dy, pl, pr)) = stack.pop() {
        let base = y * w;
        let row = &index[base..base + w];
        if row[x] != target || seen(&visited, base + x) {
            continue;
        }
        let mut l = x;
        while l > 0 && row[l - 1] == target && !seen(&visited, base + l - 1) {
            l -= 1;
        }
        let mut r = x + 1;
        while r < w && row[r] == target && !seen(&visited, base + r) {
            r += 1;
        }
        set_bits(&mut visited, base + l, base + r);
        spans.push((y, l, r));
        for d in [-1i8, 1] {
            let ny = y.wrapping_add_signed(isize::from(d));
            if ny >= h {
                continue;
            }
            if dy != 0 && d == -dy {
                // Back towards the parent: only the leaks past its ends.
                scan(&visited, &mut stack, ny, l, pl.clamp(l, r), d, l, r);
                scan(&visited, &mut stack, ny, pr.clamp(l, r), r, d, l, r);
            } else {
                scan(&visited, &mut stack, ny, l, r, d, l, r);
            }
        }
    }
    spans
}

/// The fill without wrap-around: the region found on the index plane,
/// then painted span by span.
fn flood_clipped(canvas: &mut Canvas, x: usize, y: usize, brush: &Brush) -> u64 {
    let (w, h) = (canvas.width() as usize, canvas.height() as usize);
    let solid = brush.pattern == super::pattern::Pattern::Solid;
    if solid && brush.op == super::pattern::RasterOp::Copy {
        let target = canvas.at(x as u32, y as u32);
        if target == brush.index {
            // The region already holds the index: nothing to change.
            return region(canvas.image().index(), w, h, x, y)
                .iter()
                .map(|&(_, a, b)| (b - a) as u64)
                .sum();
        }
        return flood_replacing(canvas, x, y, brush.index);
    }
    let spans = region(canvas.image().index(), w, h, x, y);
    let mut filled = 0;
    for (y, x0, x1) in spans {
        filled += (x1 - x0) as u64;
        let y = y as u32;
        if solid && brush.op == super::pattern::RasterOp::Copy {
            canvas.write_span(y, x0 as u32, x1 as u32, |_, _| brush.index);
        } else {
            canvas.write_span(y, x0 as u32, x1 as u32, |px, old| {
                if brush.pattern.covers(px, y) {
                    brush.op.apply(brush.index, old)
                } else {
                    old
                }
            });
        }
    }
    filled
}

/// The common fill — COPY, solid, an index other than the region's — in
/// one pass: a painted pixel no longer holds the region's index, so the
/// canvas itself records what is done and no visited bitmap is needed.
fn flood_replacing(canvas: &mut Canvas, sx: usize, sy: usize, index: u8) -> u64 {
    let (w, h) = (canvas.width() as usize, canvas.height() as usize);
    let target = canvas.at(sx as u32, sy as u32);
    let mut stack = vec![(sx, sy, 0i8, 0usize, 0usize)];
    let mut filled = 0;
    while let Some((x, y, dy, pl, pr)) = stack.pop() {
        let (l, r) = {
            let row = &canvas.image().index()[y * w..(y + 1) * w];
            if row[x] != target {
                continue;
            }
            let mut l = x;
            while l > 0 && row[l - 1] == target {
                l -= 1;
            }
            let mut r = x + 1;
            while r < w && row[r] == target {
                r += 1;
            }
            (l, r)
        };
        canvas.write_span(y as u32, l as u32, r as u32, |_, _| index);
        filled += (r - l) as u64;
        for d in [-1i8, 1] {
            let ny = y.wrapping_add_signed(isize::from(d));
            if ny >= h {
                continue;
            }
            let nrow = &canvas.image().index()[ny * w..(ny + 1) * w];
            let ranges = if dy != 0 && d == -dy {
                [(l, pl.clamp(l, r)), (pr.clamp(l, r), r)]
            } else {
                [(l, r), (r, r)]
            };
            for (a, b) in ranges {
                let mut inside = false;
                for (nx, &v) in nrow.iter().enumerate().take(b).skip(a) {
                    let open = v == target;
                    if open && !inside {
                        stack.push((nx, ny, d, l, r));
                    }
                    inside = open;
                }
            }
        }
    }
    filled
}
