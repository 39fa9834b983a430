//! The 8-bit colormap: mapping cost per pixel through a 256-entry
//! palette (lookup structure built once), palette building and dithering
//! per megapixel, on the astronaut photograph when `../shared/data/` is
//! beside the checkout and on a seeded synthetic image otherwise.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use txtmp::colormap::{Nearest, adaptive_palette, fill_palette, quantize, uniform_palette};
use txtmp::scene::{Colormap, Dither};

/// The test image: (name, width, height, pixels).
fn image() -> (String, u32, u32, Vec<[u8; 3]>) {
    let photo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/astronaut.png");
    if let Ok(img) = image::open(&photo) {
        let img = img.to_rgb8();
        let (w, h) = img.dimensions();
        return (
            "astronaut".into(),
            w,
            h,
            img.pixels().map(|p| p.0).collect(),
        );
    }
    // Smooth ramps with seeded noise: many distinct colours.
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let rgb = (0..512u32 * 512)
        .map(|i| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let (u, v) = (i % 512, i / 512);
            let n = (x >> 59) as u32;
            [
                (u / 2 + n) as u8,
                (v / 2 + n) as u8,
                ((u + v) / 4 + n) as u8,
            ]
        })
        .collect();
    ("synthetic".into(), 512, 512, rgb)
}

fn colormap(c: &mut Criterion) {
    let (name, w, h, rgb) = image();
    let mut group = c.benchmark_group("colormap");
    group.sample_size(10);
    group.throughput(Throughput::Elements(u64::from(w) * u64::from(h)));
    // Mapping through a palette built once (the image's adaptive one).
    let (clut, used) = adaptive_palette(&rgb, 256);
    let nearest = Nearest::new(&clut, used);
    group.bench_function(BenchmarkId::new("map", &name), |b| {
        b.iter(|| {
            rgb.iter()
                .map(|&c| nearest.find(c))
                .fold(0u32, |s, i| s + u32::from(i))
        })
    });
    group.bench_function(BenchmarkId::new("nearest_build", &name), |b| {
        b.iter(|| black_box(Nearest::new(&clut, used)))
    });
    group.bench_function(BenchmarkId::new("palette_fill", &name), |b| {
        b.iter(|| black_box(fill_palette(&rgb, 256)))
    });
    group.bench_function(BenchmarkId::new("palette_uniform", &name), |b| {
        b.iter(|| black_box(uniform_palette()))
    });
    group.bench_function(BenchmarkId::new("palette_adaptive", &name), |b| {
        b.iter(|| black_box(adaptive_palette(&rgb, 256)))
    });
    for (dither, d) in [
        ("none", Dither::None),
        ("ordered", Dither::Ordered),
        ("fs", Dither::Fs),
    ] {
        group.bench_function(BenchmarkId::new(format!("uniform_{dither}"), &name), |b| {
            b.iter(|| black_box(quantize(w, h, &rgb, Colormap::Uniform, d, 256)))
        });
    }
    group.finish();
}

criterion_group!(benches, colormap);
criterion_main!(benches);
