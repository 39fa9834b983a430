//! The app driven as a user would, through egui_kittest and the
//! accessibility tree (no window, no GPU): panel buttons by their labels,
//! fields by theirs, and the canvas by simulated pointer events.

use std::path::{Path, PathBuf};
use std::time::Duration;

use eframe::egui::{self, Event, Modifiers, PointerButton, Pos2, accesskit::Role};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use txtmp_core::Scene;
use txtmp_core::glam::{DVec3, Vec2};
use txtmp_core::mesh::Geometry;
use txtmp_gui::App;
use txtmp_gui::doc::Kind;

fn tempdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn harness(app: App) -> Harness<'static, App> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app);
    h.run_steps(3);
    h
}

fn default_app() -> Harness<'static, App> {
    harness(App::new(Scene::default_scene(), None))
}

fn press(h: &mut Harness<'_, App>, label: &str) {
    h.get_by_label(label).click();
    h.run_steps(3);
}

/// The screen position of canvas pixel `p`.
fn screen(h: &Harness<'_, App>, p: Vec2) -> Pos2 {
    let rect = h.state().canvas.rect.expect("the canvas is laid out");
    let ppp = h.ctx.pixels_per_point();
    rect.min + egui::vec2(p.x, p.y) / ppp
}

fn button_event(h: &Harness<'_, App>, pos: Pos2, button: PointerButton, pressed: bool) {
    h.event(Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

fn click_canvas(h: &mut Harness<'_, App>, p: Vec2, button: PointerButton) {
    let pos = screen(h, p);
    h.event(Event::PointerMoved(pos));
    h.step();
    button_event(h, pos, button, true);
    h.step();
    button_event(h, pos, button, false);
    h.run_steps(2);
}

fn drag_canvas(h: &mut Harness<'_, App>, from: Vec2, to: Vec2) {
    let (a, b) = (screen(h, from), screen(h, to));
    h.event(Event::PointerMoved(a));
    h.step();
    button_event(h, a, PointerButton::Primary, true);
    h.step();
    for k in 1..=10 {
        h.event(Event::PointerMoved(a + (b - a) * (k as f32 / 10.0)));
        h.step();
    }
    button_event(h, b, PointerButton::Primary, false);
    h.run_steps(2);
}

/// Steps until the T-MAP under way is done.
fn finish_render(h: &mut Harness<'_, App>) {
    for _ in 0..2000 {
        h.step();
        if h.state().job.is_none() {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the render did not finish");
}

#[test]
fn every_command_but_five_is_a_panel_button() {
    let h = default_app();
    use txtmp_gui::commands::Command;
    for cmd in Command::ALL {
        let on_panel = !matches!(
            cmd,
            Command::Quit
                | Command::CancelRender
                | Command::Projection
                | Command::Shading
                | Command::Phong
        );
        if on_panel {
            let node = h.get_by_label(cmd.label());
            assert_eq!(node.accesskit_node().role(), Role::Button, "{cmd:?}");
        }
    }
}

#[test]
fn the_geometric_model_buttons_switch_the_kind() {
    let mut h = default_app();
    assert_eq!(h.state().doc.state().kind, Kind::Superquadric);
    for (label, kind) in [
        ("Bézier", Kind::Bezier),
        ("B-spline", Kind::BSpline),
        ("Triangle mesh", Kind::Mesh),
        ("Superquadric", Kind::Superquadric),
    ] {
        press(&mut h, label);
        assert_eq!(h.state().doc.state().kind, kind, "{label}");
    }
    // Undo walks back through them.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().doc.state().kind, Kind::Mesh);
}

#[test]
fn set_s_pars_applies_values_and_refuses_a_bad_one_with_a_message() {
    let mut h = default_app();
    press(&mut h, "SET S-PARS");
    h.get_by_role_and_label(Role::TextInput, "m (north–south exponent)")
        .set_text_value_accesskit("0.25");
    h.get_by_role_and_label(Role::TextInput, "generated points along u")
        .set_text_value_accesskit("40");
    h.run_steps(2);
    press(&mut h, "Apply");
    let Geometry::Superquadric(q) = &h.state().doc.selected().unwrap().model.geometry else {
        panic!("not a superquadric");
    };
    assert_eq!((q.m, q.segments[0]), (0.25, 40));
    // A bad exponent: refused, the reason beside the field, nothing changed.
    let before = h.state().doc.state().clone();
    h.get_by_role_and_label(Role::TextInput, "n (west–east exponent)")
        .set_text_value_accesskit("25");
    h.run_steps(2);
    press(&mut h, "Apply");
    assert_eq!(h.state().doc.state(), &before);
    h.get_by_label_contains("exponent must be between");
    // Not a number at all: said so.
    h.get_by_role_and_label(Role::TextInput, "n (west–east exponent)")
        .set_text_value_accesskit("two");
    h.run_steps(2);
    press(&mut h, "Apply");
    h.get_by_label_contains("is not a number");
    assert_eq!(h.state().doc.state(), &before);
}

#[test]
fn t_map_renders_the_canvas_size_exactly_as_the_core_renders_the_scene() {
    let mut h = default_app();
    press(&mut h, "T-MAP");
    finish_render(&mut h);
    h.run_steps(2);
    let app = h.state();
    assert!(app.shows_render(), "{}", app.status);
    let shown = app.shown.as_ref().unwrap();
    let t = &shown.rendered.target;
    assert_eq!([t.width(), t.height()], app.canvas.size);
    // `txtmp render` of the same scene: written, read back, rendered.
    let text = shown.scene.to_toml(Path::new(".")).unwrap();
    let scene = Scene::from_toml(&text, Path::new("tmap.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.output.size, app.canvas.size);
    let renderer = txtmp_core::Renderer::new(2);
    let prepared = renderer.prepare(&scene).unwrap();
    let mut want = prepared.new_target().unwrap();
    renderer
        .render(&prepared, &mut want, &txtmp_core::Control::default())
        .unwrap();
    assert!(want.color() == shown.rendered.shown.as_slice());
    assert!(shown.rendered.stats.pixels_shaded > 10_000);
    // An edit returns the canvas to the wireframe.
    press(&mut h, "Bézier");
    assert!(!h.state().shows_render());
}

#[test]
fn save_then_load_restores_the_document_exactly() {
    let dir = tempdir("ui_save_load");
    let path = dir.join("scene.toml");
    let mut h = default_app();
    press(&mut h, "TRANSFORMATIONS");
    h.get_by_role_and_label(Role::TextInput, "x")
        .set_text_value_accesskit("0.5");
    h.run_steps(2);
    press(&mut h, "Apply");
    assert_eq!(h.state().doc.selected().unwrap().model.transform.len(), 1);
    h.get_by_role_and_label(Role::TextInput, "MODEL FILE NAME")
        .set_text_value_accesskit(path.to_str().unwrap());
    h.run_steps(2);
    press(&mut h, "SAVE");
    assert!(path.exists(), "{}", h.state().status);
    assert!(!h.state().doc.is_dirty());
    let saved = h.state().doc.scene().clone();
    // Change it, then LOAD: asked first, then restored exactly.
    press(&mut h, "SHADING");
    assert!(h.state().doc.is_dirty());
    press(&mut h, "LOAD");
    h.get_by_label("Discard unsaved changes?");
    assert_ne!(h.state().doc.scene(), &saved);
    press(&mut h, "Discard");
    assert_eq!(h.state().doc.scene(), &saved);
    assert!(!h.state().doc.is_dirty());
}

#[test]
fn clear_with_unsaved_changes_asks_first() {
    let mut h = default_app();
    // Not dirty: CLEAR clears at once.
    press(&mut h, "CLEAR");
    assert!(h.state().doc.scene().models.is_empty());
    assert!(h.query_by_label("Discard unsaved changes?").is_none());
    press(&mut h, "UNDO");
    assert_eq!(h.state().doc.scene().models.len(), 1);
    assert!(!h.state().doc.is_dirty());
    // Now dirty: asked; keeping leaves everything as it was.
    press(&mut h, "SHADING");
    assert!(h.state().doc.is_dirty());
    press(&mut h, "CLEAR");
    h.get_by_label("Discard unsaved changes?");
    press(&mut h, "Keep editing");
    assert_eq!(h.state().doc.scene().models.len(), 1);
    press(&mut h, "CLEAR");
    press(&mut h, "Discard");
    assert!(h.state().doc.scene().models.is_empty());
}

#[test]
fn undo_after_a_transformation_restores_the_vertices_bit_for_bit() {
    let mut h = default_app();
    let before = h
        .state()
        .doc
        .selected()
        .unwrap()
        .model
        .world_mesh()
        .unwrap();
    press(&mut h, "TRANSFORMATIONS");
    press(&mut h, "rotate");
    for (field, v) in [
        ("x", "1"),
        ("y", "2"),
        ("z", "0.5"),
        ("angle (degrees, rotate only)", "47"),
    ] {
        h.get_by_role_and_label(Role::TextInput, field)
            .set_text_value_accesskit(v);
    }
    h.run_steps(2);
    press(&mut h, "Apply");
    let turned = h
        .state()
        .doc
        .selected()
        .unwrap()
        .model
        .world_mesh()
        .unwrap();
    assert!(turned != before);
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    let back = h
        .state()
        .doc
        .selected()
        .unwrap()
        .model
        .world_mesh()
        .unwrap();
    let bits = |m: &txtmp_core::Mesh| -> Vec<u32> {
        m.vertices
            .iter()
            .flat_map(|v| [v.position.to_array(), v.normal.to_array()].concat())
            .map(f32::to_bits)
            .collect()
    };
    assert_eq!(bits(&back), bits(&before));
    // Redo with Ctrl+Shift+Z.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    assert!(
        h.state()
            .doc
            .selected()
            .unwrap()
            .model
            .world_mesh()
            .unwrap()
            == turned
    );
}

#[test]
fn right_clicks_place_control_points_at_the_z_depth_and_a_drag_moves_one() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut h = harness(App::new(scene, None));
    press(&mut h, "Bézier");
    // The Z slider to 1.5: the viewer and the working plane move.
    h.get_by_role_and_label(Role::Slider, "Z")
        .set_value_accesskit(1.5);
    h.run_steps(3);
    assert_eq!(h.state().doc.state().depth, 1.5);
    let [w, hgt] = h.state().canvas.size.map(|s| s as f32);
    let mut clicked = Vec::new();
    for j in 0..4 {
        for i in 0..4 {
            let p = Vec2::new(
                (w * (0.3 + 0.13 * i as f32)).round(),
                (hgt * (0.25 + 0.15 * j as f32 + 0.02 * i as f32)).round(),
            );
            click_canvas(&mut h, p, PointerButton::Secondary);
            clicked.push(p);
        }
    }
    let app = h.state();
    let model = app.doc.selected().expect("a surface was made");
    let Geometry::Bezier(b) = model.model.geometry.clone() else {
        panic!("not a Bézier surface: {}", app.status);
    };
    // Each point is the core's unprojection of a clicked pixel at the
    // depth of the working plane (through the moved target).
    let view = app.canvas.view.unwrap();
    let cam = &app.doc.scene().camera;
    let (_, depth) = view.project(cam.target).unwrap();
    let points: Vec<DVec3> = b.control.rows().flatten().copied().collect();
    assert_eq!(points.len(), 16);
    for p in &clicked {
        let want = view.unproject(*p, depth).unwrap();
        let nearest = points
            .iter()
            .map(|q| q.distance(want))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-4, "{p}: nearest control point {nearest} away");
    }
    // Drag the first clicked point elsewhere: it follows, the others stay.
    let k = points
        .iter()
        .position(|q| q.distance(view.unproject(clicked[0], depth).unwrap()) < 1e-4)
        .unwrap();
    let to = clicked[0] + Vec2::new(-40.0, -30.0);
    drag_canvas(&mut h, clicked[0], to);
    let app = h.state();
    let Geometry::Bezier(moved) = &app.doc.selected().unwrap().model.geometry else {
        panic!()
    };
    let after: Vec<DVec3> = moved.control.rows().flatten().copied().collect();
    let view = app.canvas.view.unwrap();
    let (q, _) = view.project(after[k]).unwrap();
    assert!(q.distance(to) < 0.05, "moved to {q}, dragged to {to}");
    for (i, (a, b)) in points.iter().zip(&after).enumerate() {
        if i != k {
            assert_eq!(a, b, "point {i} moved");
        }
    }
    // The whole drag is one undo step.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    let Geometry::Bezier(back) = &h.state().doc.selected().unwrap().model.geometry else {
        panic!()
    };
    assert_eq!(back.control, b.control);
}

#[test]
fn a_left_drag_adds_a_triangle_on_the_nearest_edge_and_a_middle_click_removes_it() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut h = harness(App::new(scene, None));
    press(&mut h, "Triangle mesh");
    let [w, hgt] = h.state().canvas.size.map(|s| s as f32);
    for (x, y) in [(0.4, 0.4), (0.6, 0.4), (0.5, 0.6)] {
        click_canvas(&mut h, Vec2::new(w * x, hgt * y), PointerButton::Primary);
    }
    let mesh = h
        .state()
        .doc
        .attachable_mesh()
        .expect("the first triangle")
        .clone();
    assert_eq!(mesh.triangles.len(), 1);
    // Drag from the right edge out to the right.
    let to = Vec2::new(w * 0.7, hgt * 0.55);
    drag_canvas(&mut h, Vec2::new(w * 0.56, hgt * 0.5), to);
    let app = h.state();
    let after = app.doc.attachable_mesh().unwrap();
    assert_eq!(after.triangles.len(), 2, "{}", app.status);
    let new = after.triangles[1];
    let p = after.positions[new[2] as usize];
    let edge = mesh.nearest_edge(p).unwrap();
    assert!(new.contains(&edge[0]) && new.contains(&edge[1]));
    let (q, _) = app.canvas.view.unwrap().project(p).unwrap();
    assert!(q.distance(to) < 0.05, "{q} vs {to}");
    click_canvas(&mut h, Vec2::new(w * 0.1, hgt * 0.9), PointerButton::Middle);
    assert_eq!(
        h.state().doc.attachable_mesh().unwrap().triangles,
        mesh.triangles
    );
}

#[test]
fn the_right_button_offers_the_superquadrics() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut h = harness(App::new(scene, None));
    let [w, hgt] = h.state().canvas.size.map(|s| s as f32);
    click_canvas(
        &mut h,
        Vec2::new(w * 0.5, hgt * 0.5),
        PointerButton::Secondary,
    );
    press(&mut h, "Supertoroid");
    let m = h.state().doc.selected().expect("a supertoroid");
    assert_eq!(m.model.geometry.kind(), "supertoroid");
}

#[test]
fn the_menus_and_the_keyboard_run_the_same_commands() {
    let mut h = default_app();
    let perspective = |h: &Harness<'_, App>| {
        matches!(
            h.state().doc.scene().camera.projection,
            txtmp_core::scene::Projection::Perspective { .. }
        )
    };
    assert!(perspective(&h));
    press(&mut h, "View");
    let item = h
        .get_all_by_label_contains("PROJECTION")
        .find(|n| n.accesskit_node().role() != Role::Label)
        .expect("a PROJECTION menu item");
    item.click();
    h.run_steps(3);
    assert!(!perspective(&h));
    // Ctrl+Shift+P, the same command, switches back; Ctrl+T starts a T-MAP.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::P);
    h.run_steps(2);
    assert!(perspective(&h));
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::T);
    h.step();
    assert!(h.state().job.is_some() || h.state().shown.is_some());
    finish_render(&mut h);
    h.step();
    assert!(h.state().shows_render());
}

#[test]
fn save_screen_writes_what_the_canvas_shows_as_png_exr_and_txi() {
    let dir = tempdir("ui_save_screen");
    let mut h = default_app();
    // While editing: the wireframe.
    h.state_mut().save_screen(&dir.join("wire.png"));
    let wire = image::open(dir.join("wire.png")).unwrap().to_rgb8();
    let t = h.state().canvas.wire.target().unwrap();
    assert_eq!(wire.as_raw(), &t.rgb_bytes().to_vec());
    // After a T-MAP with the 8-bit colormap on: the display's colours.
    h.state_mut().doc.edit("Colormap", |s| {
        s.scene.render.colormap = txtmp_core::scene::Colormap::Uniform
    });
    press(&mut h, "T-MAP");
    finish_render(&mut h);
    h.run_steps(2);
    for name in ["shot.png", "shot.exr", "shot.txi"] {
        h.state_mut().save_screen(&dir.join(name));
        assert!(
            h.state().status.starts_with("Saved the screen"),
            "{}",
            h.state().status
        );
    }
    let app = h.state();
    let shown = &app.shown.as_ref().unwrap().rendered;
    let indexed = shown.indexed.as_ref().expect("the colormap is on");
    assert!(shown.shown == indexed.to_rgb());
    let png = image::open(dir.join("shot.png")).unwrap().to_rgb8();
    let want: Vec<u8> = shown.shown.iter().flatten().copied().collect();
    assert!(png.as_raw() == &want);
    let txi = txtmp_core::colormap::read_indexed(&dir.join("shot.txi")).unwrap();
    assert_eq!(&txi, indexed);
    let exr = txtmp_core::texture::Texture::load(&dir.join("shot.exr")).unwrap();
    assert_eq!([exr.width(), exr.height()], app.canvas.size);
    // A format it does not write: said so, nothing written.
    h.state_mut().save_screen(&dir.join("shot.bmp"));
    assert!(h.state().status.contains("Screen not saved"));
    assert!(!dir.join("shot.bmp").exists());
}

#[test]
fn transparency_adds_a_layer_over_the_previous_one_at_t_map() {
    let mut h = default_app();
    h.get_by_role_and_label(Role::TextInput, "TEXTURE FILE NAME")
        .set_text_value_accesskit("zoneplate:64");
    h.run_steps(2);
    press(&mut h, "Apply texture");
    assert_eq!(h.state().doc.selected().unwrap().layers.len(), 1);
    h.get_by_role_and_label(Role::Slider, "TRANSPARENCY")
        .set_value_accesskit(0.5);
    h.run_steps(2);
    press(&mut h, "T-MAP");
    finish_render(&mut h);
    let layers = &h.state().doc.selected().unwrap().layers;
    assert_eq!(layers.len(), 2);
    assert_eq!(layers[1].transparency, 0.5);
    assert_eq!(layers[1].texture.to_string(), "zoneplate:64");
    assert!(h.state().shown.as_ref().unwrap().rendered.stats.blends > 0);
    // A texture that does not load: refused beside the field.
    h.get_by_role_and_label(Role::TextInput, "TEXTURE FILE NAME")
        .set_text_value_accesskit("/no/such/texture.png");
    h.run_steps(2);
    press(&mut h, "Apply texture");
    h.get_by_label_contains("texture.png");
    assert_eq!(h.state().doc.selected().unwrap().layers.len(), 2);
}

#[test]
fn the_grid_snaps_points_and_view_ref_moves_the_viewer() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut h = harness(App::new(scene, None));
    press(&mut h, "Bézier");
    press(&mut h, "GRID ON/OFF");
    assert!(h.state().panel.grid);
    press(&mut h, "GRID SIZE");
    assert_eq!(h.state().panel.grid_size, 32);
    click_canvas(&mut h, Vec2::new(203.0, 290.0), PointerButton::Secondary);
    let p = h.state().doc.state().pending[0];
    let (q, _) = h.state().canvas.view.unwrap().project(p).unwrap();
    assert!(q.distance(Vec2::new(192.0, 288.0)) < 1e-3, "{q}");
    // VIEW-REF. PNT: x and y of the eye; its z stays.
    let eye = h.state().doc.scene().camera.eye;
    press(&mut h, "VIEW-REF. PNT");
    h.get_by_role_and_label(Role::TextInput, "view x")
        .set_text_value_accesskit("-3");
    h.get_by_role_and_label(Role::TextInput, "view y")
        .set_text_value_accesskit("7.5");
    h.run_steps(2);
    press(&mut h, "Apply");
    assert_eq!(
        h.state().doc.scene().camera.eye,
        DVec3::new(-3.0, 7.5, eye.z)
    );
}

#[test]
fn orbit_and_zoom_keep_the_target_and_undo_in_one_step() {
    let mut h = default_app();
    let cam = h.state().doc.scene().camera.clone();
    let distance = (cam.eye - cam.target).length();
    let [w, hgt] = h.state().canvas.size.map(|s| s as f32);
    let (a, b) = (
        Vec2::new(w * 0.5, hgt * 0.5),
        Vec2::new(w * 0.6, hgt * 0.45),
    );
    let (pa, pb) = (screen(&h, a), screen(&h, b));
    h.event(Event::PointerMoved(pa));
    h.step();
    // Ctrl held through the drag.
    h.event(Event::ModifiersChanged(Modifiers::COMMAND));
    h.event(Event::PointerButton {
        pos: pa,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: Modifiers::COMMAND,
    });
    for k in 1..=10 {
        h.event(Event::PointerMoved(pa + (pb - pa) * (k as f32 / 10.0)));
        h.step();
    }
    h.event(Event::PointerButton {
        pos: pb,
        button: PointerButton::Primary,
        pressed: false,
        modifiers: Modifiers::COMMAND,
    });
    h.run_steps(2);
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    let now = h.state().doc.scene().camera.clone();
    assert_ne!(now.eye, cam.eye);
    assert_eq!(now.target, cam.target);
    assert!(((now.eye - now.target).length() - distance).abs() < 1e-9);
    // The wheel zooms in.
    h.event(Event::PointerMoved(pa));
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 120.0),
        phase: egui::TouchPhase::Move,
        modifiers: Modifiers::NONE,
        source: egui::MouseWheelSource::Wheel,
    });
    h.run_steps(10);
    let zoomed = h.state().doc.scene().camera.clone();
    assert!((zoomed.eye - zoomed.target).length() < distance * 0.99);
    // Two undos: the zoom, then the whole orbit.
    press(&mut h, "UNDO");
    press(&mut h, "UNDO");
    assert_eq!(h.state().doc.scene().camera, cam);
}

#[test]
fn a_cancelled_t_map_shows_nothing_new_and_quitting_dirty_asks() {
    let mut h = default_app();
    // A render too large to finish before the cancel arrives.
    h.state_mut().panel.fit_canvas = false;
    h.state_mut().doc.edit("size", |s| {
        s.scene.output.size = [4096, 4096];
        s.scene.render.filter = txtmp_core::scene::Filter::Ewa;
    });
    press(&mut h, "T-MAP");
    assert!(h.state().job.is_some());
    h.key_press(egui::Key::Escape);
    finish_render(&mut h);
    assert!(h.state().shown.is_none(), "{}", h.state().status);
    assert!(
        h.state().status.contains("cancelled"),
        "{}",
        h.state().status
    );
    // The document is dirty: QUIT asks, and keeping editing keeps the app.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Q);
    h.run_steps(2);
    h.get_by_label("Discard unsaved changes?");
    press(&mut h, "Keep editing");
    assert!(!h.state().quitting);
}

/// The default scene's app, tall enough that the layers at the panel's
/// foot are on screen (clicks land where a node is drawn), its model
/// selected.
fn tall_app_with_its_model_selected() -> Harness<'static, App> {
    let mut h = Harness::builder()
        .with_size([1280.0, 2000.0])
        .build_ui_state(
            |ui, app: &mut App| app.ui(ui),
            App::new(Scene::default_scene(), None),
        );
    h.run_steps(3);
    h.state_mut()
        .doc
        .edit("Select model", |s| s.selected = Some(0));
    h.run_steps(3);
    h
}

#[test]
fn a_layer_takes_every_mapping_with_its_options() {
    use txtmp_core::scene::{Finish, Mapping, Ray};
    let mut h = tall_app_with_its_model_selected();
    press(&mut h, "Models and layers");
    let layer = |h: &Harness<'_, App>| h.state().doc.scene().models[0].layers[0].clone();
    press(&mut h, "mapping 0");
    press(&mut h, "normal-sphere");
    assert_eq!(layer(&h).mapping, Mapping::NormalSphere);
    // The template's ray appears with a template mapping.
    press(&mut h, "ray 0");
    press(&mut h, "reflection");
    assert_eq!(layer(&h).ray, Ray::Reflection);
    // An environment offers its finish; leaving the template resets its ray.
    press(&mut h, "mapping 0");
    press(&mut h, "environment");
    assert_eq!(
        (layer(&h).mapping, layer(&h).ray),
        (Mapping::Environment, Ray::Normal)
    );
    press(&mut h, "finish 0");
    press(&mut h, "glossy");
    assert_eq!(layer(&h).finish, Finish::Glossy);
    assert!(layer(&h).roughness > 0.0);
    assert!(
        h.query_all_by_label_contains("roughness 0")
            .next()
            .is_some()
    );
    // Under a filter that reads no footprint (bilinear) the lobe cannot
    // widen: the panel says so, and not under ewa.
    let said = |h: &Harness<'_, App>| {
        h.query_all_by_label_contains("reads no footprint")
            .next()
            .is_some()
    };
    h.state_mut().doc.edit("Filter", |s| {
        s.scene.render.filter = txtmp_core::scene::Filter::Bilinear
    });
    h.run_steps(3);
    assert!(!h.state().doc.scene().render.filter.reads_footprint());
    assert!(said(&h));
    h.state_mut().doc.edit("Filter", |s| {
        s.scene.render.filter = txtmp_core::scene::Filter::Ewa
    });
    h.run_steps(3);
    assert!(!said(&h));
    // The frame renders with it (prepare accepts every mapping).
    let scene = h.state().doc.scene().clone();
    let r = txtmp_core::Renderer::new(1);
    r.prepare(&scene).expect("an environment layer prepares");
    // A solid texture by name makes the layer solid, and only solid is
    // offered for it.
    h.state_mut().doc.set_texture("marble:4").unwrap();
    h.run_steps(3);
    assert_eq!(layer(&h).mapping, Mapping::Solid);
    assert_eq!(
        layer(&h).finish,
        Finish::Mirror,
        "the finish only an environment reads is reset, so the scene reads back"
    );
    let scene = h.state().doc.scene().clone();
    let text = scene.to_toml(std::path::Path::new(".")).unwrap();
    let back = Scene::from_toml(
        &text,
        std::path::Path::new("s.toml"),
        std::path::Path::new("."),
    );
    assert_eq!(back.unwrap(), scene);
    press(&mut h, "mapping 0");
    assert!(h.get_by_label("uv").accesskit_node().is_disabled());
}

#[test]
fn bumps_phong_and_a_highlight_from_the_panel() {
    use txtmp_core::scene::Shading;
    let mut h = tall_app_with_its_model_selected();
    let scene = |h: &Harness<'_, App>| h.state().doc.scene().clone();
    // BUMP-HEIGHT and BUMP-WIDTH: both above 1 map bumps.
    h.get_by_role_and_label(Role::Slider, "BUMP-HEIGHT")
        .set_value_accesskit(5.0);
    h.run_steps(3);
    assert_eq!(scene(&h).render.bumps.height, 5);
    assert!(h.query_by_label("Bumps need both above 1").is_some());
    h.get_by_role_and_label(Role::Slider, "BUMP-WIDTH")
        .set_value_accesskit(8.0);
    h.run_steps(3);
    assert!(scene(&h).render.bumps.are_on());
    assert!(h.query_by_label("Bumps need both above 1").is_none());
    // PHONG and SHADING.
    press(&mut h, "PHONG");
    assert_eq!(scene(&h).render.shading, Shading::Phong);
    press(&mut h, "SHADING");
    assert_eq!(scene(&h).render.shading, Shading::None);
    press(&mut h, "SHADING");
    assert_eq!(scene(&h).render.shading, Shading::Gouraud);
    press(&mut h, "PHONG");
    assert_eq!(scene(&h).render.shading, Shading::Phong);
    // ADD BUMP LAYER takes the texture the field names; a cube map is
    // refused with a reason, and nothing changes.
    let layers = |h: &Harness<'_, App>| scene(h).models[0].layers.clone();
    let cube = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/textures/sky_cube"
    );
    h.get_by_role_and_label(Role::TextInput, "TEXTURE FILE NAME")
        .set_text_value_accesskit(&format!("cube:{cube}"));
    h.run_steps(2);
    press(&mut h, "ADD BUMP LAYER");
    assert_eq!(layers(&h).len(), 1);
    assert!(
        h.state().status.contains("environment"),
        "{}",
        h.state().status
    );
    h.get_by_role_and_label(Role::TextInput, "TEXTURE FILE NAME")
        .set_text_value_accesskit("checker:64:8");
    h.run_steps(2);
    press(&mut h, "ADD BUMP LAYER");
    assert_eq!(layers(&h).len(), 2, "{}", h.state().status);
    assert_eq!(layers(&h)[1].bump, Some(txtmp_gui::doc::DEFAULT_BUMP));
    // The model's highlight and the layer's bump under Models and layers.
    press(&mut h, "Models and layers");
    h.get_by_role_and_label(Role::Slider, "specular")
        .set_value_accesskit(0.5);
    h.run_steps(3);
    assert_eq!(scene(&h).models[0].material.specular, 0.5);
    press(&mut h, "bump 1");
    assert_eq!(layers(&h)[1].bump, None, "unticked, the layer colours");
    press(&mut h, "bump 1");
    assert!(layers(&h)[1].bump.is_some());
    // What the panel made renders, reads back, and is one UNDO away.
    let made = scene(&h);
    let r = txtmp_core::Renderer::new(1);
    let stats = {
        let p = r.prepare(&made).unwrap();
        let mut t = p.new_target().unwrap();
        r.render(&p, &mut t, &txtmp_core::Control::default())
            .unwrap()
    };
    assert!(
        stats.bump_lookups > 0 && stats.pixel_normals > 0,
        "{stats:?}"
    );
    let text = made.to_toml(std::path::Path::new(".")).unwrap();
    let back = Scene::from_toml(
        &text,
        std::path::Path::new("s.toml"),
        std::path::Path::new("."),
    );
    assert_eq!(back.unwrap(), made);
    press(&mut h, "UNDO");
    assert_eq!(layers(&h)[1].bump, None);
}
