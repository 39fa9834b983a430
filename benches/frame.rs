//! Whole frames: prepare once, then render into a reused target, on one
//! thread and on two (the pair the frame race against llvmpipe quotes):
//! a torus with each table filter, the default scene, and the peer's own
//! scenes (`examples/quality/peer_*`, the photo ones when the peer's
//! photograph is there).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use txtmp::{Control, Renderer, Scene};

fn scenes() -> Vec<(&'static str, Scene)> {
    let torus = |filter: &str| {
        format!(
            "[output]\nsize = [1024, 1024]\n[camera]\neye = [3.5, -4.5, 3.0]\ntarget = [0, 0, 0]\nfov_y_deg = 40\n[render]\nfilter = \"{filter}\"\n[[model]]\nkind = \"supertoroid\"\nm = 0.7\nn = 0.6\nk = 2.2\nsegments = [256, 128]\n[[model.layer]]\ntexture = \"checker:512:16\"\nrepeat = [4, 2]\n"
        )
    };
    let mut out = Vec::new();
    for (name, filter) in [
        ("torus1024_bilinear", "bilinear"),
        ("torus1024_trilinear", "trilinear"),
        ("torus1024_sat", "sat"),
        ("torus1024_ewa", "ewa"),
    ] {
        let s = Scene::from_toml(&torus(filter), "bench.toml".as_ref(), ".".as_ref()).unwrap();
        out.push((name, s));
    }
    let mut d = Scene::default_scene();
    d.output.size = [1024, 768];
    out.push(("default1024x768", d));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/quality");
    for (name, filter) in [
        ("peer_base_checker", "point"),
        ("peer_base_checker", "trilinear"),
        ("peer_tiled8_checker", "point"),
        ("peer_tiled8_checker", "bilinear"),
        ("peer_tiled8_checker", "trilinear"),
        ("peer_tiled8_checker", "sat"),
        ("peer_tiled8_checker", "ewa"),
        ("peer_base_photo", "trilinear"),
        ("peer_tiled8_photo", "trilinear"),
    ] {
        let mut s = Scene::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        s.render.filter = txtmp::scene::Filter::parse(filter).unwrap();
        let id: &'static str = Box::leak(format!("{name}_{filter}").into_boxed_str());
        out.push((id, s));
    }
    out
}

fn frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    group.sample_size(20);
    for threads in [1usize, 2] {
        let renderer = Renderer::new(threads);
        for (name, scene) in scenes() {
            // The photo scenes read the peer's photograph beside the
            // repository (`../shared/data/`): said, and skipped, without it.
            let prepared = match renderer.prepare(&scene) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("skipping {name}: {e}");
                    continue;
                }
            };
            let mut target = prepared.new_target().unwrap();
            let control = Control::default();
            let [w, h] = scene.output.size;
            group.throughput(Throughput::Elements(u64::from(w) * u64::from(h)));
            let id = BenchmarkId::new(name, format!("{}threads", renderer.threads()));
            group.bench_function(id, |b| {
                b.iter(|| black_box(renderer.render(&prepared, &mut target, &control).unwrap()));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
