//! The 8-bit colormap: mapping cost per pixel through a 256-entry
//! palette (lookup structure built once), palette building and dithering
//! per megapixel, on the astronaut photograph when `../shared/data/` is
//! beside the checkout and on a seeded synthetic image otherwise.

use std::hint::black_box;
use std::path::Path;

use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main,
};
use txtmp::colormap::{Nearest, adaptive_palette, fill_palette, quantize, uniform_palette};
use txtmp::scene::{Colormap, Dither};

/// A test image: (name, width, height, pixels).
type Image = (String, u32, u32, Vec<[u8; 3]>);

/// The photographs, or a synthetic image when they are not there.
fn images() -> Vec<Image> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let photos: Vec<Image> = ["astronaut", "chelsea"]
        .into_iter()
        .filter_map(|name| {
            let img = image::open(data.join(format!("{name}.png")))
                .ok()?
                .to_rgb8();
            let (w, h) = img.dimensions();
            Some((name.into(), w, h, img.pixels().map(|p| p.0).collect()))
        })
        .collect();
    if photos.is_empty() {
        vec![synthetic()]
    } else {
        photos
    }
}

fn synthetic() -> Image {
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
    let mut group = c.benchmark_group("colormap");
    group.sample_size(10);
    for image in images() {
        one_image(&mut group, &image);
    }
    group.finish();
}

fn one_image(group: &mut BenchmarkGroup<'_, WallTime>, (name, w, h, rgb): &Image) {
    let (w, h) = (*w, *h);
    group.throughput(Throughput::Elements(u64::from(w) * u64::from(h)));
    // Mapping through a palette built once (the image's adaptive one).
    let (clut, used) = adaptive_palette(rgb, 256);
    let nearest = Nearest::new(&clut, used);
    group.bench_function(BenchmarkId::new("map", name), |b| {
        let mut out = vec![0u8; rgb.len()];
        b.iter(|| {
            nearest.find_into(rgb, &mut out);
            black_box(&out);
        })
    });
    group.bench_function(BenchmarkId::new("nearest_new", name), |b| {
        b.iter(|| black_box(Nearest::new(&clut, used)))
    });
    group.bench_function(BenchmarkId::new("palette_fill", name), |b| {
        b.iter(|| black_box(fill_palette(rgb, 256)))
    });
    group.bench_function(BenchmarkId::new("palette_uniform", name), |b| {
        b.iter(|| black_box(uniform_palette()))
    });
    group.bench_function(BenchmarkId::new("palette_adaptive", name), |b| {
        b.iter(|| black_box(adaptive_palette(rgb, 256)))
    });
    // Whole quantizations: palette, lookup, mapping.
    for (strategy, s) in [
        ("uniform", Colormap::Uniform),
        ("adaptive", Colormap::Adaptive),
    ] {
        for (dither, d) in [
            ("none", Dither::None),
            ("ordered", Dither::Ordered),
            ("fs", Dither::Fs),
        ] {
            let id = BenchmarkId::new(format!("{strategy}_{dither}"), name);
            group.bench_function(id, |b| b.iter(|| black_box(quantize(w, h, rgb, s, d, 256))));
        }
    }
}

criterion_group!(benches, colormap);
criterion_main!(benches);
