//! What the canvas costs a frame: the editing wireframe of the default
//! scene at 1280×800 on one core, a control-point drag on a 16×16-point
//! Bézier surface at 64×64 segments (re-tessellation and wireframe), and
//! a T-MAP of the default scene at the canvas size with `sat`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use txtmp_core::Scene;
use txtmp_core::glam::DVec3;
use txtmp_core::mesh::{BezierSurface, ControlGrid, Geometry, Model};
use txtmp_core::scene::{Filter, Layer, SceneModel, TextureSource};
use txtmp_gui::doc::Document;
use txtmp_gui::render_job::RenderJob;
use txtmp_gui::wire::Wireframe;

/// The canvas of a 1280×800 window, as the app lays it out.
const CANVAS: [u32; 2] = [964, 734];

fn bezier_doc() -> Document {
    let rows: Vec<Vec<DVec3>> = (0..16)
        .map(|j| {
            (0..16)
                .map(|i| {
                    let (x, y) = (f64::from(i) / 7.5 - 1.0, f64::from(j) / 7.5 - 1.0);
                    DVec3::new(x, y, 0.3 * (3.0 * x).sin() * (2.0 * y).cos())
                })
                .collect()
        })
        .collect();
    let control = ControlGrid::from_rows(&rows, 64).unwrap();
    let mut scene = Scene::default_scene();
    scene.models = vec![SceneModel {
        name: None,
        model: Model::new(Geometry::Bezier(BezierSurface {
            control,
            segments: [64, 64],
        })),
        material: txtmp_core::scene::Material::default(),
        layers: vec![Layer::new(TextureSource::Checker {
            size: 256,
            checks: 8,
        })],
    }];
    Document::new(scene)
}

fn canvas(c: &mut Criterion) {
    let doc = Document::new(Scene::default_scene());
    let mut wire = Wireframe::new();
    c.bench_function("wireframe default scene 1280x800", |b| {
        b.iter(|| black_box(wire.draw(doc.render_scene(), [1280, 800]).unwrap()));
    });
    let mut doc = bezier_doc();
    let mut wire = Wireframe::new();
    let mut k = 0u32;
    c.bench_function("bezier 16x16 drag at 64x64 segments 1280x800", |b| {
        b.iter(|| {
            k += 1;
            let p = DVec3::new(0.1, 0.2, 0.5 + f64::from(k % 64) * 0.01);
            doc.move_control_point(0, 17, p).unwrap();
            black_box(wire.draw(doc.render_scene(), [1280, 800]).unwrap())
        });
    });
    let mut scene = Scene::default_scene();
    scene.output.size = CANVAS;
    scene.render.filter = Filter::SAT;
    let mut group = c.benchmark_group("t-map");
    group.sample_size(20);
    group.bench_function("default scene at the canvas size, sat", |b| {
        b.iter(|| black_box(RenderJob::start(scene.clone()).wait().unwrap().stats));
    });
    group.finish();
}

criterion_group!(benches, canvas);
criterion_main!(benches);
