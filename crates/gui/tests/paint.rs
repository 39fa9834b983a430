//! The paint brush's tools against independent definitions on small
//! canvases: distances for the pen, a breadth-first search for the fill,
//! the bitwise operators, round trips for the scissors and the files, and
//! undo after random sequences of actions.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use txtmp_gui::paint::canvas::Canvas;
use txtmp_gui::paint::pattern::{Pattern, RasterOp};
use txtmp_gui::paint::stroke::{Brush, SIZES, segment};
use txtmp_gui::paint::{Paint, Tool, fill, select};

fn tempdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// xorshift64*: a fixed stream of test numbers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn coord(&mut self, n: u32) -> f32 {
        (self.below(u64::from(n) * 16) as f32) / 16.0
    }
}

fn brush(index: u8, size: u32) -> Brush {
    Brush {
        index,
        size,
        pattern: Pattern::Solid,
        op: RasterOp::Copy,
        wrap: false,
    }
}

/// Distance from `p` to the segment a–b.
fn distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    (qx * qx + qy * qy).sqrt()
}

fn indices(c: &Canvas) -> Vec<u8> {
    c.image().index().to_vec()
}

#[test]
fn pen_strokes_cover_the_pixels_within_the_brush_of_the_polyline() {
    let mut rng = Rng(7);
    for &size in &SIZES {
        for _ in 0..6 {
            let mut c = Canvas::blank(96, 80);
            let points: Vec<[f32; 2]> = (0..4).map(|_| [rng.coord(96), rng.coord(80)]).collect();
            for w in points.windows(2) {
                segment(&mut c, w[0], w[1], &brush(9, size), 9);
            }
            let r = size as f32 / 2.0;
            for y in 0..80 {
                for x in 0..96 {
                    let centre = [x as f32 + 0.5, y as f32 + 0.5];
                    let d = points
                        .windows(2)
                        .map(|w| distance(centre, w[0], w[1]))
                        .fold(f32::INFINITY, f32::min);
                    let painted = c.at(x, y) == 9;
                    // Exact up to the caps' chords (0.01 px) and f32.
                    if d < r - 0.02 {
                        assert!(painted, "size {size}: ({x}, {y}) at {d} not painted");
                    }
                    if d > r + 0.02 {
                        assert!(!painted, "size {size}: ({x}, {y}) at {d} painted");
                    }
                }
            }
        }
    }
}

#[test]
fn patterns_tile_in_canvas_space_so_strokes_join_seamlessly() {
    for pattern in Pattern::ALL {
        let b = Brush {
            pattern,
            ..brush(5, 16)
        };
        // One stroke, and the same path in two strokes the other way round.
        let mut one = Canvas::blank(64, 64);
        segment(&mut one, [4.0, 10.0], [60.0, 50.0], &b, 5);
        let mut two = Canvas::blank(64, 64);
        segment(&mut two, [60.0, 50.0], [32.0, 30.0], &b, 5);
        segment(&mut two, [32.0, 30.0], [4.0, 10.0], &b, 5);
        assert_eq!(indices(&one), indices(&two), "{}", pattern.name());
        // What is painted is exactly what the pattern covers under the brush.
        let mut solid = Canvas::blank(64, 64);
        segment(&mut solid, [4.0, 10.0], [60.0, 50.0], &brush(5, 16), 5);
        for y in 0..64 {
            for x in 0..64 {
                let want = solid.at(x, y) == 5 && pattern.covers(x, y);
                assert_eq!(one.at(x, y) == 5, want, "{} at ({x}, {y})", pattern.name());
            }
        }
    }
}

#[test]
fn raster_operations_are_the_bitwise_operators_on_indices() {
    let mut rng = Rng(3);
    for op in RasterOp::ALL {
        let mut c = Canvas::blank(32, 32);
        // A random destination.
        c.begin("noise");
        for y in 0..32 {
            let row: Vec<u8> = (0..32).map(|_| rng.below(256) as u8).collect();
            c.write_span(y, 0, 32, |x, _| row[x as usize]);
        }
        c.end();
        let before = indices(&c);
        let src = 0b1011_0110;
        segment(
            &mut c,
            [0.0, 16.0],
            [32.0, 16.0],
            &Brush {
                op,
                ..brush(src, 8)
            },
            src,
        );
        let mut solid = Canvas::blank(32, 32);
        segment(&mut solid, [0.0, 16.0], [32.0, 16.0], &brush(1, 8), 1);
        for (k, (&b, &a)) in before.iter().zip(c.image().index()).enumerate() {
            let want = if solid.image().index()[k] == 1 {
                match op {
                    RasterOp::Copy => src,
                    RasterOp::And => src & b,
                    RasterOp::Or => src | b,
                    RasterOp::Xor => src ^ b,
                }
            } else {
                b
            };
            assert_eq!(a, want, "{} at {k}", op.name());
        }
    }
}

/// The 4-connected region of `c` at (x, y), by breadth-first search.
fn bfs(c: &Canvas, x: u32, y: u32) -> Vec<bool> {
    let (w, h) = (c.width(), c.height());
    let target = c.at(x, y);
    let mut inside = vec![false; (w * h) as usize];
    let mut queue = VecDeque::from([(x, y)]);
    inside[(y * w + x) as usize] = true;
    while let Some((x, y)) = queue.pop_front() {
        let next = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in next {
            if nx < w && ny < h && !inside[(ny * w + nx) as usize] && c.at(nx, ny) == target {
                inside[(ny * w + nx) as usize] = true;
                queue.push_back((nx, ny));
            }
        }
    }
    inside
}

#[test]
fn flood_fill_equals_a_breadth_first_search() {
    let mut rng = Rng(11);
    for round in 0..20 {
        let (w, h) = (40 + round, 30 + round / 2);
        let mut c = Canvas::blank(w, h);
        // A maze of three indices, so regions are ragged.
        c.begin("maze");
        for y in 0..h {
            let row: Vec<u8> = (0..w).map(|_| (rng.below(10) / 4) as u8).collect();
            c.write_span(y, 0, w, |x, _| row[x as usize]);
        }
        c.end();
        let (x, y) = (
            rng.below(u64::from(w)) as u32,
            rng.below(u64::from(h)) as u32,
        );
        let region = bfs(&c, x, y);
        let before = indices(&c);
        // Odd rounds: XOR through the checks pattern (the general path);
        // even: a plain COPY (the one-pass path).
        let b = if round % 2 == 1 {
            Brush {
                pattern: Pattern::Checks,
                op: RasterOp::Xor,
                ..brush(0b1010_0101, 1)
            }
        } else {
            brush(200, 1)
        };
        let n = fill::flood(&mut c, x, y, &b);
        assert_eq!(n, region.iter().filter(|&&r| r).count() as u64);
        for (k, &r) in region.iter().enumerate() {
            let (px, py) = (k as u32 % w, k as u32 / w);
            let want = if r && b.pattern.covers(px, py) {
                b.op.apply(b.index, before[k])
            } else {
                before[k]
            };
            assert_eq!(c.image().index()[k], want, "round {round}, pixel {k}");
        }
    }
}

#[test]
fn flood_fill_of_a_huge_single_region_does_not_overflow() {
    let mut c = Canvas::blank(4096, 4096);
    assert_eq!(fill::flood(&mut c, 5, 7, &brush(3, 1)), 4096 * 4096);
    assert!(c.image().index().iter().all(|&i| i == 3));
}

#[test]
fn cut_paste_and_move_round_trip() {
    let mut rng = Rng(5);
    let mut c = Canvas::blank(48, 40);
    c.begin("noise");
    for y in 0..40 {
        let row: Vec<u8> = (0..48).map(|_| rng.below(256) as u8).collect();
        c.write_span(y, 0, 48, |x, _| row[x as usize]);
    }
    c.end();
    let original = indices(&c);
    let r = select::rect(&c, [30, 25], [5, 8]).unwrap();
    let copied = select::copy(&c, r);
    assert_eq!((copied.width, copied.height), (26, 18));
    c.background = 77;
    let cut = select::cut(&mut c, r);
    assert_eq!(cut, copied);
    assert!((r.y0..r.y1).all(|y| (r.x0..r.x1).all(|x| c.at(x, y) == 77)));
    select::paste(&mut c, &cut, 5, 8, RasterOp::Copy, false);
    assert_eq!(indices(&c), original);
    // Move right by 10 and back: the moved pixels come home; the uncovered
    // strip is background, and the rest is untouched.
    select::move_to(&mut c, r, 15, 8, false);
    for y in r.y0..r.y1 {
        for x in 15..31u32 {
            assert_eq!(c.at(x, y), original[(y * 48 + x - 10) as usize]);
        }
        for x in 5..15 {
            assert_eq!(c.at(x, y), 77);
        }
    }
    // Pasting with XOR twice is the identity.
    let before = indices(&c);
    select::paste(&mut c, &cut, 20, 20, RasterOp::Xor, true);
    select::paste(&mut c, &cut, 20, 20, RasterOp::Xor, true);
    assert_eq!(indices(&c), before);
}

#[test]
fn wrap_around_strokes_and_pastes_continue_across_the_edges() {
    let mut c = Canvas::blank(32, 32);
    let wrap = Brush {
        wrap: true,
        ..brush(4, 4)
    };
    // A stroke off the right edge comes back on the left.
    segment(&mut c, [28.0, 10.0], [36.0, 10.0], &wrap, 4);
    assert_eq!(c.at(31, 10), 4);
    assert_eq!(c.at(2, 10), 4);
    assert_eq!(c.at(10, 10), 0);
    // A fill of a region cut by the edge, in wrap mode, reaches both sides.
    let mut f = Canvas::blank(16, 8);
    f.begin("wall");
    for y in 0..8 {
        f.write_span(y, 6, 10, |_, _| 1);
    }
    f.end();
    let n = fill::flood(
        &mut f,
        0,
        0,
        &Brush {
            wrap: true,
            ..brush(2, 1)
        },
    );
    assert_eq!(n, 12 * 8);
    assert_eq!((f.at(15, 3), f.at(0, 3), f.at(7, 3)), (2, 2, 1));
    // A paste across the corner lands in all four.
    let clip = select::Clip {
        width: 4,
        height: 4,
        data: (0..16).collect(),
    };
    let mut p = Canvas::blank(8, 8);
    select::paste(&mut p, &clip, 6, 6, RasterOp::Copy, true);
    assert_eq!(
        (
            p.at(6, 6),
            p.at(7, 7),
            p.at(0, 6),
            p.at(1, 7),
            p.at(0, 0),
            p.at(1, 1)
        ),
        (0, 5, 2, 7, 10, 15)
    );
}

#[test]
fn undo_after_random_actions_restores_the_canvas_bit_for_bit() {
    for seed in 1..=4u64 {
        let mut rng = Rng(seed * 977);
        let mut p = Paint::new(70, 50);
        let mut states = vec![(indices(&p.canvas), *p.canvas.clut())];
        for _ in 0..50 {
            let at = [rng.coord(70), rng.coord(50)];
            p.brush.index = rng.below(256) as u8;
            p.brush.size = SIZES[rng.below(6) as usize];
            p.brush.pattern = Pattern::ALL[rng.below(7) as usize];
            p.brush.op = RasterOp::ALL[rng.below(4) as usize];
            p.brush.wrap = rng.below(2) == 0;
            match rng.below(6) {
                0 | 1 => {
                    p.tool = if rng.below(3) == 0 {
                        Tool::Duster
                    } else {
                        Tool::Pen
                    };
                    p.press(at, false);
                    for _ in 0..rng.below(5) {
                        p.drag([rng.coord(70), rng.coord(50)]);
                    }
                    p.release([rng.coord(70), rng.coord(50)]);
                }
                2 => {
                    p.tool = Tool::Fill;
                    p.press(at, false);
                }
                3 => {
                    // A press inside the selection moves it; outside, a
                    // new selection, then cut or copy.
                    p.tool = Tool::Scissors;
                    let moves = p.selection.is_some_and(|r| {
                        let (x, y) = (at[0] as u32, at[1] as u32);
                        (r.x0..r.x1).contains(&x) && (r.y0..r.y1).contains(&y)
                    });
                    p.press(at, false);
                    p.release([rng.coord(70), rng.coord(50)]);
                    if !moves && rng.below(2) == 0 {
                        p.cut();
                    } else if !moves {
                        p.copy();
                    }
                }
                4 => {
                    p.tool = Tool::Paste;
                    p.press(at, false);
                }
                _ => {
                    p.set_entry([rng.below(256) as u8, 7, 9]);
                    p.canvas.end();
                }
            }
            let now = (indices(&p.canvas), *p.canvas.clut());
            if now != *states.last().unwrap() {
                states.push(now);
            }
            assert_eq!(
                p.canvas.undo_depth() + 1,
                states.len(),
                "seed {seed}: one step per change"
            );
        }
        // Undo walks back through every distinct state, to the first.
        let steps = states.len() - 1;
        for k in (0..steps).rev() {
            assert!(p.canvas.undo(), "seed {seed}: undo {k} refused");
            assert!(
                (indices(&p.canvas), *p.canvas.clut()) == states[k],
                "seed {seed}: state {k} not restored"
            );
        }
        assert!(!p.canvas.undo());
        // And redo forward again to the last.
        for (k, state) in states.iter().enumerate().skip(1) {
            assert!(p.canvas.redo());
            assert!(
                (indices(&p.canvas), *p.canvas.clut()) == *state,
                "seed {seed}: redo {k}"
            );
        }
    }
}

#[test]
fn undo_keeps_tiles_not_whole_images() {
    let mut c = Canvas::blank(2048, 2048);
    c.begin("pen");
    segment(&mut c, [100.0, 100.0], [140.0, 110.0], &brush(1, 8), 1);
    c.end();
    // The stroke spans one or two 64×64 tiles: at most four tiles held.
    assert!(c.undo_bytes() <= 4 * 64 * 64, "{} bytes", c.undo_bytes());
    assert!(c.undo());
    assert!(c.image().index().iter().all(|&i| i == 0));
}

#[test]
fn files_round_trip_losslessly_and_true_colour_quantizes_deterministically() {
    let dir = tempdir("paint_files");
    let mut p = Paint::new(40, 30);
    p.generator = txtmp_gui::paint::generate::Generator::Marble {
        veins: 3.0,
        strength: 2.0,
        seed: 4,
    };
    p.generate();
    p.set_entry([1, 2, 3]);
    p.canvas.end();
    assert!(p.is_dirty());
    for name in ["t.txi", "t.png"] {
        let path = dir.join(name);
        p.save(&path).unwrap();
        assert!(!p.is_dirty());
        let mut q = Paint::new(8, 8);
        q.load(&path).unwrap();
        assert_eq!(q.canvas.image(), p.canvas.image(), "{name}");
        assert_eq!(q.psnr, None);
    }
    // A true-colour PNG: quantized adaptively, the same way twice.
    let rgb = p.texture(false);
    let tc = dir.join("true.png");
    let top: Vec<u8> = (0..30)
        .flat_map(|y| (0..40).map(move |x| (x, 29 - y)))
        .flat_map(|(x, k)| {
            let [r, g, b] = rgb.texel(x, k);
            [r, g.wrapping_add(x as u8), b]
        })
        .collect();
    image::RgbImage::from_raw(40, 30, top)
        .unwrap()
        .save(&tc)
        .unwrap();
    let mut a = Paint::new(8, 8);
    a.load(&tc).unwrap();
    let mut b = Paint::new(8, 8);
    b.load(&tc).unwrap();
    assert_eq!(a.canvas.image(), b.canvas.image());
    assert!(a.psnr.unwrap() > 25.0, "{:?}", a.psnr);
    // A failed load changes nothing; an unknown format is refused.
    let before = a.canvas.image().clone();
    assert!(
        a.load(&dir.join("missing.txi"))
            .unwrap_err()
            .contains("missing.txi")
    );
    assert!(a.save(&dir.join("t.bmp")).unwrap_err().contains(".bmp"));
    assert_eq!(a.canvas.image(), &before);
}

#[test]
fn wrap_around_selections_cross_the_edges() {
    let mut p = Paint::new(32, 32);
    p.canvas.begin("fill");
    for y in 0..32 {
        p.canvas.write_span(y, 0, 32, |x, _| (x + 100) as u8);
    }
    p.canvas.end();
    p.brush.wrap = true;
    p.tool = Tool::Scissors;
    // From near the right edge to past it: the selection runs round.
    p.press([28.5, 5.5], false);
    p.release([35.5, 8.5]);
    let r = p.selection.expect("a selection");
    assert_eq!((r.x0, r.x1, r.y0, r.y1), (28, 36, 5, 9));
    assert!(p.copy());
    let clip = p.clipboard.clone().unwrap();
    assert_eq!(&clip.data[..8], &[128, 129, 130, 131, 100, 101, 102, 103]);
    p.canvas.background = 7;
    // Dragging inside it moves it by 2, still round the edge: column 31
    // lands on 1, 28 on 30; the uncovered 28 and 29 take the background.
    p.press([1.5, 6.5], false);
    p.release([3.5, 6.5]);
    let c = &p.canvas;
    assert_eq!(
        (c.at(30, 6), c.at(1, 6), c.at(28, 6), c.at(6, 6)),
        (128, 131, 7, 106)
    );
    let r = p.selection.unwrap();
    assert_eq!((r.x0, r.x1), (30, 38));
    // Cutting it leaves the background all round the edge.
    assert!(p.cut());
    let c = &p.canvas;
    assert_eq!((c.at(31, 6), c.at(5, 6), c.at(6, 6)), (7, 7, 106));
}
