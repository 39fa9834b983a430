//! Tessellation cost per model kind and size, and OBJ export.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use txtmp::glam::DVec3;
use txtmp::io::obj::obj_text;
use txtmp::limits::MAX_BSPLINE_POINTS;
use txtmp::mesh::{BSplineSurface, ControlGrid, Shape, Superquadric};

fn superquadrics(c: &mut Criterion) {
    let mut group = c.benchmark_group("tessellate");
    for n in [64u32, 256, 1024] {
        group.throughput(Throughput::Elements(u64::from(n) * u64::from(n)));
        for (name, shape) in [
            ("superellipsoid", Shape::Superellipsoid),
            ("supertoroid", Shape::Supertoroid { k: 2.5 }),
        ] {
            let q = Superquadric {
                shape,
                m: 0.7,
                n: 1.3,
                a: [1.0, 1.0, 1.0],
                segments: [n, n],
            };
            group.bench_with_input(BenchmarkId::new(name, n), &q, |b, q| {
                b.iter(|| black_box(q.to_mesh().unwrap()));
            });
        }
        let rows: Vec<Vec<DVec3>> = (0..8)
            .map(|j| {
                (0..8)
                    .map(|i| DVec3::new(f64::from(i), f64::from(j), f64::from((i * j) % 3)))
                    .collect()
            })
            .collect();
        let bspline = BSplineSurface {
            control: ControlGrid::from_rows(&rows, MAX_BSPLINE_POINTS).unwrap(),
            order: [4, 4],
            segments: [n, n],
        };
        group.bench_with_input(BenchmarkId::new("bspline8x8", n), &bspline, |b, s| {
            b.iter(|| black_box(s.to_mesh().unwrap()));
        });
    }
    group.finish();
}

fn export(c: &mut Criterion) {
    let mesh = Superquadric::superellipsoid(0.5, 0.5, [256, 128])
        .to_mesh()
        .unwrap();
    c.bench_function("obj_text/superellipsoid256x128", |b| {
        b.iter(|| black_box(obj_text(&[("m", &mesh)])));
    });
}

criterion_group!(benches, superquadrics, export);
criterion_main!(benches);
