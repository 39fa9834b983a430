//! Per-sample cost of each texture filter by footprint size and shape, and
//! the cost of building the tables, on seeded random RGB8 textures.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use txtmp::sample::{
    Bilinear, Ewa, Footprint, MipPyramid, Point, Repeated, RepeatedTable, Sampler, Sat,
    SatAdaptive, SumTable, Super, Tables, Trilinear,
};
use txtmp::sample::{Order, Samples};
use txtmp::scene::{Filter, FilterSpace, Wrap};
use txtmp::texture::Texture;

/// xorshift64, seeded: the same inputs on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn texture(n: u32) -> Texture {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let texels: Vec<[u8; 3]> = (0..n * n)
        .map(|_| [0; 3].map(|_: u8| (rng.next() * 256.0) as u8))
        .collect();
    Texture::from_top_rows(n, n, &texels).unwrap()
}

/// 4096 footprints `width` texels across, `aspect` : 1, at random
/// positions and orientations.
fn footprints(width: f32, aspect: f32) -> Vec<Footprint> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    (0..4096)
        .map(|_| {
            let angle = rng.next() * std::f32::consts::TAU;
            let (c, s) = (angle.cos(), angle.sin());
            Footprint {
                s: rng.next() * 1024.0,
                t: rng.next() * 1024.0,
                d_dx: [width * c, width * s],
                d_dy: [-width / aspect * s, width / aspect * c],
            }
        })
        .collect()
}

/// 4096 footprints `width` texels across along a scanline: neighbouring
/// samples one pixel apart, as a rasterizer asks for them.
fn scanline(width: f32) -> Vec<Footprint> {
    (0..4096)
        .map(|i| Footprint {
            s: 17.25 + (i % 512) as f32 * width,
            t: 40.5 + (i / 512) as f32 * width,
            d_dx: [width, 0.0],
            d_dy: [0.0, width],
        })
        .collect()
}

fn run<S: Sampler>(sampler: &S, t: &Tables, fps: &[Footprint]) {
    // Through the batch entry point, as the renderer calls it, in runs of
    // 64 (a row segment); each run's colours are stored and handed to
    // black_box, so none can be skipped.
    let mut out = [[0u8; 3]; 64];
    for f in fps.chunks(64) {
        t.sample_batch(sampler, Wrap::Repeat, f, &mut out);
        black_box(&out);
    }
}

fn per_sample(c: &mut Criterion) {
    let base = texture(1024);
    let point = Tables::for_filter(base.clone(), Filter::Point);
    let tri = Tables::for_filter(base.clone(), Filter::Trilinear);
    let sat = Tables::for_filter(base.clone(), Filter::SAT);
    let ri2 = Tables::for_filter(
        base.clone(),
        Filter::RepeatedIntegration(Order::new(2).unwrap()),
    );
    let ri4 = Tables::for_filter(base, Filter::RepeatedIntegration(Order::new(4).unwrap()));
    let shapes: Vec<(String, f32, f32)> = [1.0, 4.0, 16.0, 64.0, 256.0]
        .iter()
        .map(|&w| (format!("w{w}"), w, 1.0))
        .chain([
            ("w64_aniso4".to_owned(), 64.0, 4.0),
            ("w64_aniso16".to_owned(), 64.0, 16.0),
        ])
        .collect();
    let mut group = c.benchmark_group("sample");
    group.throughput(Throughput::Elements(4096));
    // One filter on one footprint set.
    let mut bench = |filter: &str, shape: &str, fps: &[Footprint], each: &dyn Fn(&[Footprint])| {
        group.bench_with_input(BenchmarkId::new(filter, shape), fps, |b, f| {
            b.iter(|| each(f))
        });
    };
    for (name, width, aspect) in &shapes {
        let fps = footprints(*width, *aspect);
        bench("point", name, &fps, &|f| run(&Point, &point, f));
        bench("bilinear", name, &fps, &|f| run(&Bilinear, &point, f));
        bench("trilinear", name, &fps, &|f| run(&Trilinear, &tri, f));
        bench("sat", name, &fps, &|f| run(&Sat, &sat, f));
        bench("sat-adaptive", name, &fps, &|f| run(&SatAdaptive, &sat, f));
        bench("ri2", name, &fps, &|f| {
            run(&Repeated::new(Order::new(2).unwrap()), &ri2, f)
        });
        bench("ri4", name, &fps, &|f| {
            run(&Repeated::new(Order::new(4).unwrap()), &ri4, f)
        });
        bench("ewa", name, &fps, &|f| run(&Ewa, &tri, f));
        bench("super4", name, &fps, &|f| {
            run(&Super::new(Samples::new(4).unwrap()), &point, f)
        });
    }
    // The same filters on coherent, scanline-ordered footprints.
    for width in [1.0f32, 4.0] {
        let fps = scanline(width);
        let name = format!("scanline_w{width}");
        bench("bilinear", &name, &fps, &|f| run(&Bilinear, &point, f));
        bench("trilinear", &name, &fps, &|f| run(&Trilinear, &tri, f));
        bench("sat", &name, &fps, &|f| run(&Sat, &sat, f));
    }
    group.finish();
}

/// Filtering in linear light and U*V*W* against RGB, footprints 16 texels
/// wide.
fn spaces(c: &mut Criterion) {
    let base = texture(1024);
    let fps = footprints(16.0, 1.0);
    let mut group = c.benchmark_group("space");
    group.throughput(Throughput::Elements(4096));
    for space in [FilterSpace::Rgb, FilterSpace::Linear, FilterSpace::Uvw] {
        let tables = |filter| Tables::for_layers(base.clone(), filter, space, &[Wrap::Repeat]);
        let (point, sat, tri) = (
            tables(Filter::Point),
            tables(Filter::SAT),
            tables(Filter::Trilinear),
        );
        let mut bench = |filter: &str, each: &dyn Fn(&[Footprint])| {
            group.bench_with_input(BenchmarkId::new(filter, space.name()), &fps, |b, f| {
                b.iter(|| each(f))
            });
        };
        bench("bilinear", &|f| run(&Bilinear, &point, f));
        bench("sat", &|f| run(&Sat, &sat, f));
        bench("ewa", &|f| run(&Ewa, &tri, f));
    }
    group.finish();
}

fn tables(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group.sample_size(10);
    for n in [512u32, 2048, 8192] {
        let t = texture(n);
        group.throughput(Throughput::Elements(u64::from(n) * u64::from(n)));
        group.bench_with_input(BenchmarkId::new("sat", n), &t, |b, t| {
            b.iter(|| black_box(SumTable::new(t)))
        });
        group.bench_with_input(BenchmarkId::new("mips", n), &t, |b, t| {
            b.iter(|| black_box(MipPyramid::new(t)))
        });
        // Order 4 on top of a built pyramid; skipped at 8192² (about 1.5
        // GB of tables, beyond what a shared bench machine should hold).
        if n <= 2048 {
            let mips = MipPyramid::new(&t);
            group.bench_with_input(BenchmarkId::new("ri4", n), &t, |b, t| {
                b.iter(|| {
                    black_box(RepeatedTable::new(
                        t,
                        &mips,
                        Order::new(4).unwrap(),
                        Wrap::Repeat,
                    ))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, per_sample, spaces, tables);
criterion_main!(benches);
