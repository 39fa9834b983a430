//! The paint brush driven through egui_kittest: tools picked by their
//! accessible names, painting by simulated pointer input, the CLUT
//! sliders, dirty-rectangle uploads, and the painted canvas on the model.

use std::path::{Path, PathBuf};
use std::time::Duration;

use eframe::egui::{self, Event, Modifiers, PointerButton, Pos2, accesskit::Role};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use txtmp_core::Scene;
use txtmp_gui::App;
use txtmp_gui::paint::Tool;

fn tempdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn open_paint() -> Harness<'static, App> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(
            |ui, app: &mut App| app.ui(ui),
            App::new(Scene::default_scene(), None),
        );
    h.run_steps(2);
    h.get_by_label("PAINT").click();
    // The window sizes itself over a few frames.
    h.run_steps(10);
    assert!(h.state().dialogs.paint);
    h
}

/// The screen position of paint-canvas position `p`.
fn at(h: &Harness<'_, App>, p: [f32; 2]) -> Pos2 {
    let r = h
        .state()
        .paint_view
        .rect
        .expect("the paint canvas is laid out");
    let z = h.state().paint.zoom;
    r.min + egui::vec2(p[0], p[1]) * z
}

fn button(h: &Harness<'_, App>, pos: Pos2, pressed: bool) {
    h.event(Event::PointerButton {
        pos,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

fn stroke(h: &mut Harness<'_, App>, points: &[[f32; 2]]) {
    let first = at(h, points[0]);
    h.event(Event::PointerMoved(first));
    h.step();
    button(h, first, true);
    h.step();
    for &p in &points[1..] {
        h.event(Event::PointerMoved(at(h, p)));
        h.step();
    }
    button(h, at(h, *points.last().unwrap()), false);
    h.run_steps(2);
}

fn click(h: &mut Harness<'_, App>, p: [f32; 2]) {
    let pos = at(h, p);
    h.event(Event::PointerMoved(pos));
    h.step();
    button(h, pos, true);
    h.step();
    button(h, pos, false);
    h.run_steps(2);
}

fn pick(h: &mut Harness<'_, App>, name: &str) {
    h.get_by_label(name).click();
    h.run_steps(2);
}

#[test]
fn tools_picked_by_name_paint_the_canvas() {
    let mut h = open_paint();
    for tool in Tool::ALL {
        pick(&mut h, tool.name());
        assert_eq!(h.state().paint.tool, tool);
    }
    // The pen: a horizontal stroke of size 4 in index 1.
    pick(&mut h, "pen");
    stroke(&mut h, &[[20.5, 30.5], [60.5, 30.5], [100.5, 30.5]]);
    let c = &h.state().paint.canvas;
    assert_eq!((c.at(20, 30), c.at(80, 30), c.at(100, 31)), (1, 1, 1));
    assert_eq!((c.at(80, 27), c.at(80, 34), c.at(10, 30)), (0, 0, 0));
    // The duster erases part of it to the background: 0, then slot 9.
    pick(&mut h, "duster");
    stroke(&mut h, &[[50.5, 30.5], [60.5, 30.5]]);
    let c = &h.state().paint.canvas;
    assert_eq!((c.at(55, 30), c.at(80, 30)), (0, 1));
    h.state_mut().paint.brush.index = 9;
    h.run_steps(2);
    h.get_by_label("background").click();
    h.run_steps(2);
    assert_eq!(h.state().paint.canvas.background, 9);
    // Away from the button, so its tooltip goes.
    h.event(Event::PointerMoved(at(&h, [200.0, 200.0])));
    h.run_steps(5);
    stroke(&mut h, &[[90.5, 30.5], [98.5, 30.5]]);
    assert_eq!(h.state().paint.canvas.at(94, 30), 9);
    h.state_mut().paint.canvas.background = 0;
    h.state_mut().paint.brush.index = 1;
    // Flood fill of the white around it with index 7.
    h.state_mut().paint.brush.index = 7;
    pick(&mut h, "flood fill");
    click(&mut h, [5.5, 200.5]);
    let c = &h.state().paint.canvas;
    assert_eq!((c.at(0, 0), c.at(255, 255), c.at(80, 30)), (7, 7, 1));
    // The picker takes the index under the cursor.
    pick(&mut h, "picker");
    click(&mut h, [80.5, 30.5]);
    assert_eq!(h.state().paint.brush.index, 1);
    // Scissors select, Ctrl+X cuts, the paste tool places it twice.
    pick(&mut h, "scissors");
    stroke(&mut h, &[[70.0, 25.0], [90.0, 36.0]]);
    assert!(h.state().paint.selection.is_some());
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::X);
    h.run_steps(2);
    assert_eq!(
        h.state().paint.canvas.at(80, 30),
        0,
        "cut leaves the background"
    );
    pick(&mut h, "paste");
    click(&mut h, [150.5, 100.5]);
    click(&mut h, [150.5, 150.5]);
    let c = &h.state().paint.canvas;
    assert_eq!((c.at(160, 105), c.at(160, 155)), (1, 1));
    // Ctrl+Z over the window undoes the paste, not the scene.
    let scene_undo = h.state().doc.undo_label().map(str::to_owned);
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().paint.canvas.at(160, 155), 7);
    assert_eq!(h.state().doc.undo_label().map(str::to_owned), scene_undo);
}

#[test]
fn the_clut_sliders_recolour_every_pixel_of_the_slot_at_once() {
    let mut h = open_paint();
    pick(&mut h, "pen");
    stroke(&mut h, &[[10.5, 10.5], [200.5, 120.5]]);
    let painted = h
        .state()
        .paint
        .canvas
        .image()
        .index()
        .iter()
        .filter(|&&i| i == 1)
        .count();
    assert!(painted > 500);
    h.get_by_role_and_label(Role::Slider, "R")
        .set_value_accesskit(200.0);
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.paint.canvas.clut()[1][0], 200);
    // What the display shows: every pixel of index 1 has the new red, and
    // the whole canvas was re-uploaded (a colour-mapped display's point).
    let shown = app.paint.texture(false);
    let (w, hh) = (shown.width(), shown.height());
    let mut seen = 0;
    for y in 0..hh {
        for x in 0..w {
            if app.paint.canvas.at(x, y) == 1 {
                assert_eq!(shown.texel(x, hh - 1 - y)[0], 200);
                seen += 1;
            }
        }
    }
    assert_eq!(seen, painted);
    // A swatch click selects the slot.
    let strip = h.get_by_label("CLUT swatches").rect();
    let cell = strip.width() / 128.0;
    let pos = strip.min + egui::vec2(cell * 5.5, strip.height() * 0.25);
    h.event(Event::PointerMoved(pos));
    h.step();
    button(&h, pos, true);
    h.step();
    button(&h, pos, false);
    h.run_steps(2);
    assert_eq!(h.state().paint.brush.index, 5);
}

#[test]
fn a_stroke_uploads_only_its_dirty_rectangle() {
    let mut h = open_paint();
    pick(&mut h, "pen");
    let full = 256 * 256 * 4;
    let pos = at(&h, [100.5, 100.5]);
    h.event(Event::PointerMoved(pos));
    h.step();
    button(&h, pos, true);
    h.step();
    h.event(Event::PointerMoved(at(&h, [110.5, 104.5])));
    h.step();
    let uploaded = h.state().paint_view.uploaded;
    // One segment of size 4 from (100, 100) to (110, 104): a box of at most
    // 16 × 10 pixels (the press's dot and the segment), RGBA.
    assert!(
        uploaded > 0 && uploaded <= 16 * 12 * 4,
        "{uploaded} bytes (full: {full})"
    );
    button(&h, at(&h, [110.5, 104.5]), false);
    h.run_steps(2);
}

#[test]
fn a_painted_canvas_maps_onto_the_model_as_its_saved_file_does() {
    let dir = tempdir("paint_tmap");
    let mut h = open_paint();
    h.state_mut().paint.generator = txtmp_gui::paint::generate::Generator::Wood {
        rings: 5.0,
        strength: 0.7,
        seed: 3,
    };
    h.state_mut().paint.generate();
    pick(&mut h, "pen");
    stroke(&mut h, &[[30.5, 40.5], [220.5, 200.5]]);
    h.run_steps(5);
    h.get_by_label("preintegrate").click();
    h.run_steps(2);
    assert!(
        h.state().status.contains("Preintegrated"),
        "{}",
        h.state().status
    );
    h.get_by_label("T-MAP").click_accesskit();
    for _ in 0..2000 {
        h.step();
        if h.state().job.is_none() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let app = h.state();
    let shown = app.shown.as_ref().expect("T-MAP finished");
    // The same canvas saved as a .txi file, on the same scene.
    let file = dir.join("painted.txi");
    txtmp_core::colormap::write_indexed(&file, app.paint.canvas.image()).unwrap();
    let mut scene = shown.scene.clone();
    let k = app.doc.state().selected.unwrap();
    scene.models[k].layers.last_mut().unwrap().texture =
        txtmp_core::scene::TextureSource::Image(file);
    let renderer = txtmp_core::Renderer::new(2);
    let prepared = renderer.prepare(&scene).unwrap();
    let mut want = prepared.new_target().unwrap();
    renderer
        .render(&prepared, &mut want, &txtmp_core::Control::default())
        .unwrap();
    assert!(want.color() == shown.rendered.target.color());
    // And the wood is on the model: many colours, none of them the old
    // checker's pure black and white only.
    let colours: std::collections::HashSet<[u8; 3]> =
        shown.rendered.target.color().iter().copied().collect();
    assert!(colours.len() > 100, "{} colours", colours.len());
}

#[test]
fn closing_the_paint_brush_with_an_unsaved_canvas_asks_first() {
    let mut h = open_paint();
    // Unchanged: closes at once.
    h.get_by_label("Close window").click();
    h.run_steps(3);
    assert!(!h.state().dialogs.paint);
    h.get_by_label("PAINT").click();
    h.run_steps(10);
    pick(&mut h, "pen");
    stroke(&mut h, &[[20.5, 20.5], [40.5, 20.5]]);
    assert!(h.state().paint.is_dirty());
    h.get_by_label("Close window").click();
    h.run_steps(3);
    h.get_by_label("Discard unsaved changes?");
    h.get_by_label("Keep editing").click();
    h.run_steps(3);
    assert!(h.state().dialogs.paint);
    assert_eq!(h.state().paint.canvas.at(30, 20), 1);
    h.get_by_label("Close window").click();
    h.run_steps(3);
    h.get_by_label("Discard").click();
    h.run_steps(3);
    assert!(!h.state().dialogs.paint);
    assert_eq!(h.state().paint.canvas.at(30, 20), 0);
}

#[test]
fn a_new_canvas_of_another_size_asks_before_replacing_unsaved_work() {
    let mut h = open_paint();
    h.state_mut().paint.new_size = [64, 32];
    h.get_by_label("new").click();
    h.run_steps(3);
    assert_eq!(h.state().paint.canvas.width(), 64);
    pick(&mut h, "pen");
    stroke(&mut h, &[[5.5, 5.5], [30.5, 20.5]]);
    h.state_mut().paint.new_size = [128, 128];
    h.get_by_label("new").click();
    h.run_steps(3);
    h.get_by_label("Discard unsaved changes?");
    h.get_by_label("Discard").click();
    h.run_steps(3);
    let c = &h.state().paint.canvas;
    assert_eq!((c.width(), c.height()), (128, 128));
    assert!(!h.state().paint.is_dirty());
}
