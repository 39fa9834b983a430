//! `render` allocates nothing once a target has seen the scene: counted by
//! a global allocator. No test harness (`harness = false`): libtest's own
//! threads would allocate while it counts (its main thread's first wait on
//! a channel does, at a moment that depends on the load).

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use txtmp_core::{Control, Renderer, Scene};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn main() {
    render_allocates_nothing_after_the_first_frame();
    println!("render allocates nothing after the first frame: ok");
}

/// A supertoroid, moved (so its templates live in its own frame), with a
/// layer of each of `layers` (a checker unless a layer names its texture).
fn mapped(layers: &[&str]) -> String {
    let mut text = String::from(
        "[[model]]\nkind = \"supertoroid\"\nk = 2\nsegments = [64, 32]\n\
         transform = [{ rotate = { axis = [1, 0, 0], angle_deg = 30 } }]\n",
    );
    for l in layers {
        let texture = if l.contains("texture") {
            ""
        } else {
            "texture = \"checker:256:16\"\n"
        };
        text.push_str(&format!("[[model.layer]]\n{texture}{l}\n"));
    }
    text
}

fn render_allocates_nothing_after_the_first_frame() {
    let base = "[output]\nsize = [200, 150]\n[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n";
    let torus = "[[model]]\nkind = \"supertoroid\"\nk = 2\nsegments = [64, 32]\n[[model.layer]]\ntexture = \"checker:64:8\"\n[[model.layer]]\ntexture = \"checker:32:2\"\ntransparency = 0.5\n";
    let fine = "[[model]]\nkind = \"supertoroid\"\nk = 2\nsegments = [64, 32]\n[[model.layer]]\ntexture = \"checker:1024:4\"\n";
    let cases = [
        format!("{base}[render]\nfilter = \"bilinear\"\n{torus}"),
        format!(
            "{base}[render]\nfilter = \"point\"\nhidden = \"depth-sort\"\nshading = \"none\"\n{torus}"
        ),
        format!("{base}[render]\nmode = \"wireframe\"\n{torus}"),
        // The table filters' batch paths and auto's sorting by filter, on
        // a texture fine enough that most footprints are minified.
        format!("{base}[render]\nfilter = \"sat\"\n{fine}"),
        format!("{base}[render]\nfilter = \"ewa\"\n{fine}"),
        format!("{base}[render]\nfilter = \"auto:0.75\"\n{fine}"),
        format!("{base}[render]\nfilter = \"auto:1\"\n{fine}"),
        format!("{base}[render]\nfilter = \"sat\"\nfilter_space = \"linear\"\n{fine}"),
        // Every mapping of §4: templates by each ray, environments of each
        // finish, the extruded template and a procedural solid.
        format!(
            "{base}[render]\nfilter = \"ewa\"\n{}",
            mapped(&[
                "mapping = \"normal-sphere\"",
                "mapping = \"normal-box\"\nray = \"centroid\"\ntransparency = 0.5",
                "mapping = \"normal-cylinder\"\nray = \"reflection\"\ntransparency = 0.5",
            ])
        ),
        format!(
            "{base}[render]\nfilter = \"trilinear\"\n{}",
            mapped(&[
                "texture = \"sky:64\"\nmapping = \"environment\"",
                "texture = \"sky:64\"\nmapping = \"environment\"\nfinish = \"glossy\"\nroughness = 0.2\ntransparency = 0.5",
                "texture = \"sky:64\"\nmapping = \"environment\"\nfinish = \"diffuse\"\ntransparency = 0.5",
                "texture = \"cube:../../examples/textures/sky_cube\"\nmapping = \"environment\"\nfinish = \"glossy\"\nroughness = 0.1\ntransparency = 0.5",
            ])
        ),
        format!(
            "{base}[render]\nfilter = \"sat\"\n{}",
            mapped(&[
                "mapping = \"solid\"",
                "texture = \"marble:3\"\nmapping = \"solid\"\ntransparency = 0.5",
                "texture = \"checker3d:4\"\nmapping = \"solid\"\ntransparency = 0.5",
            ])
        ),
        // Phong's light with highlights, bump layers of a texture (uv and
        // mapped) and of a solid, and the thesis's bumps.
        format!(
            "{base}[render]\nfilter = \"ewa\"\nshading = \"phong\"\nbump_height = 4\nbump_width = 8\n{}",
            mapped(&[
                "texture = \"checker:64:8\"",
                "bump = 0.05",
                "mapping = \"normal-sphere\"\nbump = 0.02",
                "texture = \"noise:4\"\nmapping = \"solid\"\nbump = 0.01",
            ])
            .replacen(
                "]\n[[model.layer]]",
                "]\nspecular = 0.5\n[[model.layer]]",
                1
            )
        ),
        format!(
            "{base}[render]\nfilter = \"point\"\nbump_height = 3\nbump_width = 4\n{}",
            mapped(&["texture = \"checker:64:8\"", "bump = 0.05"])
        ),
    ];
    for threads in [1, 2, 3] {
        let renderer = Renderer::new(threads);
        for text in &cases {
            let scene = Scene::from_toml(text, Path::new("alloc.toml"), Path::new(".")).unwrap();
            let prepared = renderer.prepare(&scene).unwrap();
            let mut target = prepared.new_target().unwrap();
            let control = Control::default();
            let first = renderer.render(&prepared, &mut target, &control).unwrap();
            assert!(first.pixels_shaded > 0);
            if text.contains("checker:1024") {
                assert!(
                    first.samples_magnified * 2 < first.samples,
                    "mostly magnified, so the filters' tables are not read: {first:?}"
                );
            }
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            for _ in 0..3 {
                let again = renderer.render(&prepared, &mut target, &control).unwrap();
                assert_eq!(again, first);
            }
            let after = ALLOCATIONS.load(Ordering::SeqCst);
            assert_eq!(
                after - before,
                0,
                "{threads} threads: {} allocations in 3 frames of\n{text}",
                after - before
            );
        }
    }
}
