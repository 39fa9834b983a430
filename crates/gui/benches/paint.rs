//! What the paint brush costs: a pen stroke segment of brush size 32 on a
//! 2048² canvas, a flood fill of a 4096² single region, and moving a CLUT
//! slider on a 2048² canvas (the entry set, then the display's colours for
//! the whole canvas through the CLUT: what the upload computes).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use txtmp_gui::paint::canvas::Canvas;
use txtmp_gui::paint::fill::flood;
use txtmp_gui::paint::pattern::{Pattern, RasterOp};
use txtmp_gui::paint::stroke::{Brush, segment};

fn brush(size: u32) -> Brush {
    Brush {
        index: 3,
        size,
        pattern: Pattern::Solid,
        op: RasterOp::Copy,
        wrap: false,
    }
}

fn paint(c: &mut Criterion) {
    let mut canvas = Canvas::blank(2048, 2048);
    let b = brush(32);
    let mut k = 0u32;
    canvas.begin("pen");
    c.bench_function("pen segment size 32 on 2048x2048", |bench| {
        bench.iter(|| {
            k = (k + 1) % 1800;
            let (x, y) = (100.0 + k as f32, 100.0 + (k % 300) as f32);
            segment(&mut canvas, [x, y], [x + 12.0, y + 5.0], &b, 3);
        });
    });
    canvas.end();
    let mut group = c.benchmark_group("fill");
    group.sample_size(10);
    let mut big = Canvas::blank(4096, 4096);
    let mut index = 0u8;
    group.bench_function("flood fill 4096x4096 single region", |bench| {
        bench.iter(|| {
            index = index.wrapping_add(1);
            let b = Brush { index, ..brush(1) };
            // Outside an action: no undo copy, the fill itself.
            black_box(flood(&mut big, 7, 9, &b))
        });
    });
    group.finish();
    let mut canvas = Canvas::blank(2048, 2048);
    let mut red = 0u8;
    let all = txtmp_gui::paint::canvas::Rect {
        x0: 0,
        y0: 0,
        x1: 2048,
        y1: 2048,
    };
    c.bench_function(
        "clut slider on 2048x2048 (entry + display colours)",
        |bench| {
            bench.iter(|| {
                red = red.wrapping_add(1);
                canvas.set_entry(0, [red, 10, 20]);
                black_box(txtmp_gui::paint::ui::display_pixels(canvas.image(), all).len())
            });
        },
    );
}

criterion_group!(benches, paint);
criterion_main!(benches);
