//! Whole frames: thread counts, statistics, cancellation, depth sort
//! against the z-buffer, file output.

use std::sync::atomic::Ordering;

use txtmp_core::render::write::{exr_bytes, png_bytes};
use txtmp_core::{Control, Renderer};

use crate::support::{AXONOMETRIC, PERSPECTIVE, one_model, render};

const TORUS: &str = "kind = \"supertoroid\"\nm = 0.7\nn = 0.6\nk = 2.0\na = [0.6, 0.6, 0.6]\nsegments = [64, 32]\n[[model.layer]]\ntexture = \"checker:128:8\"";

#[test]
fn frames_are_bit_identical_for_any_thread_count() {
    for (camera, render_opts) in [
        (PERSPECTIVE, "filter = \"bilinear\""),
        (AXONOMETRIC, "filter = \"point\"\nhidden = \"depth-sort\""),
        (PERSPECTIVE, "mode = \"wireframe\""),
    ] {
        let s = one_model([203, 157], camera, render_opts, TORUS);
        let (one, s1) = render(&s, 1);
        for threads in [2, 7] {
            let (many, sn) = render(&s, threads);
            assert_eq!(
                one.color(),
                many.color(),
                "{threads} threads, {render_opts}"
            );
            assert_eq!(
                one.depth().iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                many.depth().iter().map(|d| d.to_bits()).collect::<Vec<_>>()
            );
            assert_eq!(s1, sn);
        }
    }
}

#[test]
fn statistics_show_culling_and_clipping_skip_work() {
    let sphere = "kind = \"superellipsoid\"\nsegments = [64, 32]";
    let (_, on) = render(
        &one_model([128, 128], PERSPECTIVE, "culling = true", sphere),
        2,
    );
    let (_, off) = render(
        &one_model([128, 128], PERSPECTIVE, "culling = false", sphere),
        2,
    );
    assert_eq!(on.triangles_in, 64 * 32 * 2 - 2 * 64);
    // The back faces, counted independently from the world-space mesh:
    // those whose normal points away from the eye.
    let scene = one_model([128, 128], PERSPECTIVE, "", sphere);
    let mesh = scene.models[0].model.world_mesh().unwrap();
    let eye = scene.camera.eye.as_vec3();
    let away = (0..mesh.triangle_count())
        .filter(|&t| {
            let c: glam::Vec3 = mesh.triangle_positions(t).iter().sum::<glam::Vec3>() / 3.0;
            mesh.face_normal(t).dot(c - eye) >= 0.0
        })
        .count() as u64;
    assert!(
        on.culled.abs_diff(away) * 100 <= on.triangles_in,
        "culled {} vs {away} facing away",
        on.culled
    );
    assert_eq!(on.culled + on.empty + on.drawn, on.triangles_in);
    assert_eq!(off.culled, 0);
    assert_eq!(off.drawn + off.empty, off.triangles_in);
    assert!(on.pixels_shaded < off.pixels_shaded);
    // Behind the eye: everything is skipped before setup.
    let behind = one_model(
        [128, 128],
        "eye = [0, -5, 0]\ntarget = [0, -10, 0]",
        "",
        sphere,
    );
    let (t, stats) = render(&behind, 2);
    assert_eq!(stats.outside, stats.triangles_in);
    assert_eq!((stats.drawn, stats.pixels_shaded), (0, 0));
    assert!(t.color().iter().all(|&c| c == [20, 30, 40]));
    // Beside the view (but within the guard band): skipped too.
    let beside = one_model(
        [128, 128],
        "eye = [0, -5, 0]\ntarget = [3, -5, 0]\nfov_y_deg = 30",
        "",
        sphere,
    );
    let (_, stats) = render(&beside, 2);
    assert_eq!(stats.outside, stats.triangles_in, "{stats:?}");
    // The eye on a vertex of the sphere, looking in: the triangles around
    // it cross the near plane and are clipped, the rest are not.
    let on = one_model(
        [128, 128],
        "eye = [0, -1, 0]\ntarget = [0, 1, 0]",
        "culling = false",
        sphere,
    );
    let (_, stats) = render(&on, 2);
    assert!(stats.clipped > 0 && stats.clipped <= 8, "{stats:?}");
    assert!(
        stats.outside > 0 && stats.pixels_shaded == 128 * 128,
        "{stats:?}"
    );
}

#[test]
fn a_cancelled_frame_returns_with_the_background() {
    let s = one_model([256, 256], PERSPECTIVE, "", TORUS);
    let r = Renderer::new(2);
    let p = r.prepare(&s).unwrap();
    let mut t = p.new_target().unwrap();
    let control = Control::default();
    control.cancel.store(true, Ordering::Relaxed);
    let stats = r.render(&p, &mut t, &control).unwrap();
    assert!(stats.cancelled);
    assert_eq!(stats.pixels_shaded, 0);
    assert!(t.color().iter().all(|&c| c == [20, 30, 40]));
    assert!(t.depth().iter().all(|&d| d == 0.0));
    // The same target then renders the whole frame, and progress counts it.
    control.cancel.store(false, Ordering::Relaxed);
    let stats = r.render(&p, &mut t, &control).unwrap();
    assert!(!stats.cancelled && stats.pixels_shaded > 0);
    assert_eq!(control.bands_done.load(Ordering::Relaxed), p.bands());
    // Cancelled again, nothing of the frame before stays (bands clear
    // themselves as they are drawn, so a skipped one must too).
    control.cancel.store(true, Ordering::Relaxed);
    r.render(&p, &mut t, &control).unwrap();
    assert!(t.color().iter().all(|&c| c == [20, 30, 40]));
    assert!(t.depth().iter().all(|&d| d == 0.0));
}

#[test]
fn depth_sort_agrees_with_the_z_buffer_on_scenes_without_intersections() {
    let convex = "kind = \"superellipsoid\"\nm = 0.5\nn = 0.8\nsegments = [48, 24]\n[[model.layer]]\ntexture = \"checker:64:8\"";
    for camera in [PERSPECTIVE, AXONOMETRIC] {
        let (z, _) = render(
            &one_model([160, 120], camera, "hidden = \"zbuffer\"", convex),
            2,
        );
        let (d, _) = render(
            &one_model([160, 120], camera, "hidden = \"depth-sort\"", convex),
            2,
        );
        assert_eq!(z.color(), d.color(), "convex body");
        // The torus is not convex: the thesis's farthest-vertex order can
        // misplace a few triangles where the ring overlaps itself.
        let (z, _) = render(
            &one_model([160, 120], camera, "hidden = \"zbuffer\"", TORUS),
            2,
        );
        let (d, _) = render(
            &one_model([160, 120], camera, "hidden = \"depth-sort\"", TORUS),
            2,
        );
        let differ = z
            .color()
            .iter()
            .zip(d.color())
            .filter(|(a, b)| a != b)
            .count();
        assert!(differ * 100 < z.color().len(), "{differ} pixels differ");
    }
}

#[test]
fn png_and_exr_hold_the_frame() {
    let s = one_model([64, 48], PERSPECTIVE, "", TORUS);
    let r = Renderer::new(1);
    let p = r.prepare(&s).unwrap();
    let mut t = p.new_target().unwrap();
    r.render(&p, &mut t, &Control::default()).unwrap();
    let png = image::load_from_memory(&png_bytes(&t).unwrap())
        .unwrap()
        .to_rgb8();
    assert_eq!(png.as_raw().as_slice(), t.rgb_bytes());
    use exr::prelude::ReadChannels as _;
    use exr::prelude::ReadLayers as _;
    let exr = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(exr_bytes(&t, p.view()).unwrap()))
        .unwrap();
    let layer = &exr.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    assert_eq!(names, ["B", "G", "R", "Z"]);
    let z = &layer.channel_data.list[3].sample_data;
    let g = &layer.channel_data.list[1].sample_data;
    for i in 0..t.color().len() {
        let zi = z.value_by_flat_index(i).to_f32();
        if t.depth()[i] == 0.0 {
            assert!(zi.is_infinite());
        } else {
            // Depth is near/distance: the distance comes back.
            let want = p.view().near as f32 / t.depth()[i];
            assert!((zi - want).abs() <= want * 1e-6, "{zi} vs {want}");
            assert!(zi > 3.0 && zi < 9.0, "{zi}");
        }
        let gi = g.value_by_flat_index(i).to_f32();
        let srgb = f32::from(t.color()[i][1]) / 255.0;
        let lin = if srgb <= 0.04045 {
            srgb / 12.92
        } else {
            ((srgb + 0.055) / 1.055).powf(2.4)
        };
        assert!((gi - lin).abs() < 1e-6);
    }
}

#[test]
fn prepare_builds_only_the_tables_the_filter_reads_once_per_texture() {
    // Two layers on two models share one texture: built once.
    let text = |filter: &str, space: &str| {
        format!(
            "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[render]\nfilter = \"{filter}\"\nfilter_space = \"{space}\"\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"checker:64:8\"\n[[model]]\nkind = \"supertoroid\"\nk = 2\n[[model.layer]]\ntexture = \"checker:64:8\"\n[[model.layer]]\ntexture = \"checker:32:2\"\ntransparency = 0.5\n"
        )
    };
    let r = Renderer::new(1);
    for (filter, mips, sat) in [
        ("point", false, false),
        ("bilinear", false, false),
        ("super:3", false, false),
        ("trilinear", true, false),
        ("ewa", true, false),
        ("sat", false, true),
        ("sat-adaptive", false, true),
        ("ri3", true, false),
        ("auto:0", false, false),
        ("auto:0.25", false, true),
        ("auto:0.5", false, true),
        ("auto:0.75", false, true),
        ("auto:1", false, true),
    ] {
        for space in ["rgb", "linear", "uvw"] {
            let p = r
                .prepare(&crate::support::scene(&text(filter, space)))
                .unwrap();
            assert_eq!(
                p.textures().len(),
                2,
                "{filter}: one texture per distinct source"
            );
            for t in p.textures() {
                assert_eq!(t.space().name(), space);
                // Another space's tables are the working values'; the
                // texture's own then go unbuilt.
                let own = match t.working() {
                    None => t,
                    Some([high, low]) => {
                        assert!(t.mips().is_none() && t.sat().is_none() && t.repeated().is_empty());
                        assert_eq!(low.mips().is_some(), mips, "{filter} {space}");
                        assert_eq!(low.sat().is_some(), sat, "{filter} {space}");
                        high
                    }
                };
                assert_eq!(
                    (own.mips().is_some(), own.sat().is_some()),
                    (mips, sat),
                    "{filter} {space}"
                );
                let ri: Vec<_> = own
                    .repeated()
                    .iter()
                    .map(|r| (r.order(), r.wrap()))
                    .collect();
                let want = if filter == "ri3" {
                    vec![(3, txtmp_core::scene::Wrap::Repeat)]
                } else {
                    vec![]
                };
                assert_eq!(ri, want, "{filter} {space}: repeated-integration tables");
            }
        }
    }
}

/// A superellipsoid seen from (3, −4, 2), with `render` and `layers`
/// (bodies of `[render]` and of the model's layer tables), and maybe a
/// second model.
fn skipping_scene(render: &str, layers: &str, extra: &str) -> txtmp_core::Scene {
    crate::support::scene(&format!(
        "[output]\nsize = [96, 72]\n[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[render]\n{render}\n[[model]]\nkind = \"superellipsoid\"\nsegments = [32, 16]\n{layers}\n{extra}"
    ))
}

const ONE_LAYER: &str = "[[model.layer]]\ntexture = \"checker:64:8\"\n";

#[test]
fn a_frame_skips_what_its_scene_does_not_need() {
    let r = Renderer::new(2);
    let run = |scene: &txtmp_core::Scene| {
        let p = r.prepare(scene).unwrap();
        let mut t = p.new_target().unwrap();
        let stats = r.render(&p, &mut t, &Control::default()).unwrap();
        (p.stats(), stats, t)
    };
    // point, unshaded, one opaque layer: no table, no light, no blend.
    let (built, s, _) = run(&skipping_scene(
        "filter = \"point\"\nshading = \"none\"",
        ONE_LAYER,
        "",
    ));
    let mut one_texture = txtmp_core::PrepareStats::default();
    one_texture.textures = 1;
    assert_eq!(built, one_texture);
    assert!(s.pixels_shaded > 300, "{s:?}");
    assert_eq!((s.vertices_lit, s.blends, s.samples_magnified), (0, 0, 0));
    assert_eq!(s.samples, s.pixels_shaded);
    // Gouraud lights every vertex once; a wireframe lights none.
    let scene = skipping_scene("shading = \"gouraud\"", ONE_LAYER, "");
    let verts = scene.models[0].model.world_mesh().unwrap().vertices.len() as u64;
    assert_eq!(run(&scene).1.vertices_lit, verts);
    let wire = skipping_scene("shading = \"gouraud\"\nmode = \"wireframe\"", ONE_LAYER, "");
    assert_eq!(run(&wire).1.vertices_lit, 0);
    // A translucent second layer blends once per pixel; the opaque bottom
    // layer never does.
    let two =
        format!("{ONE_LAYER}[[model.layer]]\ntexture = \"checker:32:2\"\ntransparency = 0.5\n");
    let (built, s, _) = run(&skipping_scene("filter = \"sat\"", &two, ""));
    assert_eq!(
        (built.textures, built.sat_tables, built.mip_pyramids),
        (2, 2, 0)
    );
    assert_eq!(s.samples, 2 * s.pixels_shaded);
    assert_eq!(s.blends, s.pixels_shaded);
    // A second model behind the camera costs no triangle setup and adds
    // no texture twice.
    let behind = format!(
        "[[model]]\nkind = \"superellipsoid\"\nsegments = [8, 4]\ntransform = [{{ translate = [9, -12, 6] }}]\n{ONE_LAYER}"
    );
    let scene = skipping_scene("filter = \"sat\"", ONE_LAYER, &behind);
    let far = scene.models[1].model.world_mesh().unwrap().triangle_count() as u64;
    let (built, s2, _) = run(&scene);
    let (_, s1, _) = run(&skipping_scene("filter = \"sat\"", ONE_LAYER, ""));
    assert_eq!(built.sat_tables, 1, "one texture, one table");
    assert_eq!(s2.outside, s1.outside + far, "{s2:?}");
    assert_eq!((s2.drawn, s2.pixels_shaded), (s1.drawn, s1.pixels_shaded));
}

#[test]
fn magnified_pixels_take_no_table() {
    // So close that every footprint is under a texel: sat's frame is the
    // bilinear frame, and every sample counts as magnified.
    let r = Renderer::new(2);
    let close = |filter: &str| {
        crate::support::scene(&format!(
            "[output]\nsize = [64, 48]\n[camera]\neye = [0, -1.3, 0.2]\ntarget = [0, 0, 0.2]\nfov_y_deg = 20\n[render]\nfilter = \"{filter}\"\nshading = \"none\"\n[[model]]\nkind = \"superellipsoid\"\nsegments = [64, 32]\n[[model.layer]]\ntexture = \"checker:64:8\"\n"
        ))
    };
    let frame = |filter: &str| {
        let p = r.prepare(&close(filter)).unwrap();
        let mut t = p.new_target().unwrap();
        let stats = r.render(&p, &mut t, &Control::default()).unwrap();
        (stats, t.color().to_vec())
    };
    let (sat, sat_frame) = frame("sat");
    let (_, bilinear_frame) = frame("bilinear");
    assert!(sat.samples > 1000);
    assert_eq!(sat.samples_magnified, sat.samples, "{sat:?}");
    assert_eq!(sat_frame, bilinear_frame);
}
