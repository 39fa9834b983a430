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
