//! The panel (thesis A.1): the command buttons, MODEL and TEXTURE FILE
//! NAME, GEOMETRIC MODEL, the Z slider, TRANSPARENCY, PROJECTION, SHADING,
//! BUMP-HEIGHT and BUMP-WIDTH; then what a user expects today — Phong's
//! light, filter and quality, colour space, colormap emulation, the light,
//! the output size, the selected model's colour and highlight and its
//! layers (bump layers among them) — and the status line.

use eframe::egui::{self, Ui};
use txtmp_core::glam::DVec3;
use txtmp_core::scene::{
    Bumps, Colormap, Dither, Filter, FilterSpace, Finish, Layer, Level, Mapping, Material,
    Projection, Ray, Shading, Wrap,
};

use crate::app::App;
use crate::commands::Command;
use crate::doc::Kind;

/// A button for `cmd`, with its tooltip and shortcut; runs it on click.
pub fn command_button(app: &mut App, ui: &mut Ui, cmd: Command) {
    let hint = cmd.hint(ui.ctx());
    if ui
        .add_enabled(enabled(app, cmd), egui::Button::new(cmd.label()))
        .on_hover_text(hint.clone())
        .on_disabled_hover_text(hint)
        .clicked()
    {
        app.run(cmd);
    }
}

/// The menu bar: every command again, grouped, with its shortcut.
pub fn menu_bar(app: &mut App, ui: &mut Ui) {
    use Command as C;
    let menus: [(&str, &[Command]); 4] = [
        (
            "File",
            &[C::Open, C::Load, C::Save, C::SaveAs, C::SaveScreen, C::Quit],
        ),
        (
            "Edit",
            &[C::Undo, C::Redo, C::Clear, C::SetSPars, C::Transformations],
        ),
        (
            "View",
            &[
                C::Redisplay,
                C::TMap,
                C::CancelRender,
                C::ViewRefPnt,
                C::Projection,
                C::Shading,
                C::Phong,
                C::GridToggle,
                C::GridSize,
            ],
        ),
        ("Texture", &[C::Paint, C::AddBumpLayer]),
    ];
    egui::MenuBar::new().ui(ui, |ui| {
        for (title, cmds) in menus {
            ui.menu_button(title, |ui| {
                for &cmd in cmds {
                    let shortcut = cmd
                        .shortcut()
                        .map(|s| ui.ctx().format_shortcut(&s))
                        .unwrap_or_default();
                    let button = egui::Button::new(cmd.label()).shortcut_text(shortcut);
                    if ui
                        .add_enabled(enabled(app, cmd), button)
                        .on_hover_text(cmd.tooltip())
                        .clicked()
                    {
                        app.run(cmd);
                        ui.close();
                    }
                }
            });
        }
    });
}

/// Whether `cmd` can run now.
fn enabled(app: &App, cmd: Command) -> bool {
    match cmd {
        Command::CancelRender => app.job.is_some(),
        Command::Undo => app.doc.undo_label().is_some(),
        Command::Redo => app.doc.redo_label().is_some(),
        _ => true,
    }
}

/// A text field tied to its label (for screen readers and tests).
fn field(ui: &mut Ui, label: &str, text: &mut String, hint: &str) -> egui::Response {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        ui.add(egui::TextEdit::singleline(text).desired_width(150.0))
            .labelled_by(l.id)
            .on_hover_text(hint)
    })
    .inner
}

/// A choice among `names`; the new name when the user picks another.
fn choice(ui: &mut Ui, label: &str, current: &str, names: &[&'static str]) -> Option<&'static str> {
    let mut picked = None;
    egui::ComboBox::from_label(label)
        .selected_text(current)
        .show_ui(ui, |ui| {
            for &n in names {
                if ui.selectable_label(n == current, n).clicked() && n != current {
                    picked = Some(n);
                }
            }
        });
    picked
}

/// The whole panel.
pub fn panel(app: &mut App, ui: &mut Ui) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.heading("txtmp");
        egui::Grid::new("commands")
            .num_columns(2)
            .spacing([6.0, 4.0])
            .show(ui, |ui| {
                let rows = [
                    [Command::Redisplay, Command::TMap],
                    [Command::Save, Command::Load],
                    [Command::SaveAs, Command::Open],
                    [Command::Clear, Command::SaveScreen],
                    [Command::SetSPars, Command::ViewRefPnt],
                    [Command::GridToggle, Command::GridSize],
                    [Command::Transformations, Command::Paint],
                    [Command::Undo, Command::Redo],
                ];
                for row in rows {
                    for cmd in row {
                        command_button(app, ui, cmd);
                    }
                    ui.end_row();
                }
            });
        ui.label(format!(
            "Grid: {}, {} px",
            if app.panel.grid { "on" } else { "off" },
            app.panel.grid_size
        ));
        ui.separator();
        files(app, ui);
        ui.separator();
        model(app, ui);
        ui.separator();
        egui::CollapsingHeader::new("Render")
            .default_open(true)
            .show(ui, |ui| render(app, ui));
        egui::CollapsingHeader::new("Models and layers")
            .default_open(false)
            .show(ui, |ui| layers(app, ui));
    });
}

fn files(app: &mut App, ui: &mut Ui) {
    field(
        ui,
        "MODEL FILE NAME",
        &mut app.panel.model_file,
        "The file SAVE writes and LOAD reads: .toml for the scene, .txm for the selected model",
    );
    let r = field(
        ui,
        "TEXTURE FILE NAME",
        &mut app.panel.texture_file,
        "PNG, JPEG, EXR or .txi; or checker:SIZE:CHECKS, zoneplate:SIZE. Enter applies it",
    );
    let apply = ui
        .horizontal(|ui| {
            let apply = ui
                .button("Apply texture")
                .on_hover_text("Load the texture and put it on the selected model's top layer")
                .clicked();
            command_button(app, ui, Command::AddBumpLayer);
            apply
        })
        .inner;
    if apply || (r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter))) {
        let text = app.panel.texture_file.clone();
        app.panel.texture_error = app.doc.set_texture(&text).err();
        if app.panel.texture_error.is_none() {
            app.status = format!("Texture {text}");
        }
    }
    if let Some(e) = &app.panel.texture_error {
        ui.colored_label(egui::Color32::LIGHT_RED, e);
    }
}

fn model(app: &mut App, ui: &mut Ui) {
    let kind = app.doc.state().kind;
    ui.label("GEOMETRIC MODEL");
    ui.horizontal_wrapped(|ui| {
        for k in Kind::ALL {
            if ui
                .selectable_label(kind == k, k.label())
                .on_hover_text(match k {
                    Kind::Mesh => {
                        "Left drag: a triangle on the nearest edge; middle click: remove the last"
                    }
                    Kind::Bezier | Kind::BSpline => {
                        "Right click: place control points, rows × columns of them"
                    }
                    Kind::Superquadric => {
                        "Right click: choose superellipsoid, superhyperboloid or supertoroid"
                    }
                })
                .clicked()
            {
                app.doc.set_kind(k);
                app.status = match k {
                    Kind::Mesh if app.doc.attachable_mesh().is_none() => {
                        "Triangle mesh: click three corners for the first triangle".into()
                    }
                    Kind::Mesh => "Triangle mesh: drag from an edge to add a triangle".into(),
                    Kind::Bezier | Kind::BSpline => format!(
                        "{}: right-click {} control points, row by row",
                        k.label(),
                        app.doc.state().params.control_count()
                    ),
                    Kind::Superquadric => {
                        "Superquadric: right-click the canvas to choose one".into()
                    }
                };
            }
        }
    });
    let mut depth = app.doc.state().depth;
    let r = ui
        .add(egui::Slider::new(&mut depth, -10.0..=10.0).text("Z"))
        .on_hover_text("Depth of new points; moving it moves the viewer along the line of sight");
    if r.changed() {
        app.doc.set_depth(depth);
    }
    if r.drag_stopped() {
        app.doc.end_live();
    }
    let mut t = app.doc.state().transparency;
    let r = ui
        .add(egui::Slider::new(&mut t, 0.0..=1.0).text("TRANSPARENCY"))
        .on_hover_text("Above 0, the next T-MAP adds a layer of the texture over the previous one");
    if r.changed() {
        app.doc.edit_live("Transparency", |s| s.transparency = t);
    }
    if r.drag_stopped() {
        app.doc.end_live();
    }
    let cam = &app.doc.scene().camera;
    let axonometric = matches!(cam.projection, Projection::Axonometric { .. });
    ui.horizontal(|ui| {
        ui.label("PROJECTION");
        let hint = Command::Projection.hint(ui.ctx());
        if ui
            .selectable_label(!axonometric, "perspective")
            .on_hover_text(hint.clone())
            .clicked()
            && axonometric
        {
            app.run(Command::Projection);
        }
        if ui
            .selectable_label(axonometric, "axonometric")
            .on_hover_text(hint)
            .clicked()
            && !axonometric
        {
            app.run(Command::Projection);
        }
    });
    let shading = app.doc.scene().render.shading;
    ui.horizontal(|ui| {
        let mut on = shading != Shading::None;
        if ui
            .checkbox(&mut on, "SHADING")
            .on_hover_text(Command::Shading.hint(ui.ctx()))
            .changed()
        {
            app.run(Command::Shading);
        }
        let mut phong = shading == Shading::Phong;
        if ui
            .checkbox(&mut phong, "PHONG")
            .on_hover_text(Command::Phong.hint(ui.ctx()))
            .changed()
        {
            app.run(Command::Phong);
        }
    });
    bumps(app, ui);
}

/// BUMP-HEIGHT and BUMP-WIDTH (thesis A.1): 1 maps no bumps.
fn bumps(app: &mut App, ui: &mut Ui) {
    let b = app.doc.scene().render.bumps;
    type Set = fn(&mut Bumps, u32);
    let sliders: [(u32, &str, &str, Set); 2] = [
        (
            b.height,
            "BUMP-HEIGHT",
            "How strongly the thesis's bumps alter the intensity: 1 maps none",
            |b, v| b.height = v,
        ),
        (
            b.width,
            "BUMP-WIDTH",
            "The bumps' period in texels of the bottom texture: 1 maps none",
            |b, v| b.width = v,
        ),
    ];
    for (mut v, label, hint, set) in sliders {
        let r = ui
            .add(egui::Slider::new(&mut v, 1..=64).text(label))
            .on_hover_text(hint);
        if r.changed() {
            app.doc
                .edit_live(label, |s| set(&mut s.scene.render.bumps, v));
        }
        if r.drag_stopped() {
            app.doc.end_live();
        }
    }
    if (b.height > 1) != (b.width > 1) {
        ui.label("Bumps need both above 1");
    }
}

fn render(app: &mut App, ui: &mut Ui) {
    let opts = app.doc.scene().render.clone();
    let filter = opts.filter.to_string();
    let filters: Vec<&'static str> = Filter::EACH_KIND
        .iter()
        .copied()
        .chain(["super:8", "auto"])
        .collect();
    let shown = if let Filter::Auto(_) = opts.filter {
        "auto"
    } else {
        filter.as_str()
    };
    if let Some(name) = choice(ui, "Filter", shown, &filters)
        && let Ok(f) = Filter::parse(name)
    {
        app.doc.edit("Filter", |s| s.scene.render.filter = f);
    }
    if let Filter::Auto(level) = opts.filter {
        let mut q = level.quality();
        let r = ui
            .add(
                egui::Slider::new(&mut q, 0.0..=1.0)
                    .step_by(0.25)
                    .text("quality"),
            )
            .on_hover_text("auto's quality knob: 0 bilinear … 1 the most exact filter");
        if r.changed() {
            let f = Filter::Auto(Level::of_quality(q));
            app.doc.edit_live("Quality", |s| s.scene.render.filter = f);
        }
        if r.drag_stopped() {
            app.doc.end_live();
        }
    }
    if let Some(n) = choice(
        ui,
        "Filter space",
        opts.filter_space.name(),
        FilterSpace::NAMES,
    ) && let Some(v) = FilterSpace::from_name(n)
    {
        app.doc
            .edit("Filter space", |s| s.scene.render.filter_space = v);
    }
    if let Some(n) = choice(ui, "8-bit colormap", opts.colormap.name(), Colormap::NAMES)
        && let Some(v) = Colormap::from_name(n)
    {
        app.doc.edit("Colormap", |s| s.scene.render.colormap = v);
    }
    if opts.colormap != Colormap::None
        && let Some(n) = choice(ui, "Dither", opts.dither.name(), Dither::NAMES)
        && let Some(v) = Dither::from_name(n)
    {
        app.doc.edit("Dither", |s| s.scene.render.dither = v);
    }
    ui.label("Light direction");
    let mut d = app.doc.scene().light.direction;
    let changed = ui
        .horizontal(|ui| {
            let mut any = false;
            for (v, name) in [
                (&mut d.x, "light x"),
                (&mut d.y, "light y"),
                (&mut d.z, "light z"),
            ] {
                any |= ui
                    .add(egui::DragValue::new(v).speed(0.05))
                    .on_hover_text(name)
                    .changed();
            }
            any
        })
        .inner;
    if changed && d != DVec3::ZERO {
        app.doc.edit_live("Light", |s| s.scene.light.direction = d);
    }
    ui.checkbox(&mut app.panel.fit_canvas, "T-MAP at the canvas size")
        .on_hover_text("Render at the canvas's size; off, at the scene's output size below");
    let mut size = app.doc.scene().output.size;
    let changed = ui
        .add_enabled_ui(!app.panel.fit_canvas, |ui| {
            ui.horizontal(|ui| {
                ui.label("Output");
                let a = ui
                    .add(egui::DragValue::new(&mut size[0]).range(1..=16384))
                    .on_hover_text("output width, pixels")
                    .changed();
                let b = ui
                    .add(egui::DragValue::new(&mut size[1]).range(1..=16384))
                    .on_hover_text("output height, pixels")
                    .changed();
                a || b
            })
            .inner
        })
        .inner;
    if changed {
        app.doc
            .edit_live("Output size", |s| s.scene.output.size = size);
    }
}

fn layers(app: &mut App, ui: &mut Ui) {
    let count = app.doc.scene().models.len();
    if count == 0 {
        ui.label("No models. Build one on the canvas.");
        return;
    }
    let selected = app.doc.state().selected;
    for k in 0..count {
        let m = &app.doc.scene().models[k];
        let name = m
            .name
            .clone()
            .unwrap_or_else(|| format!("model {k}: {}", m.model.geometry.kind()));
        if ui.selectable_label(selected == Some(k), name).clicked() {
            app.doc.edit("Select model", |s| {
                s.selected = Some(k);
                s.kind = Kind::of(&s.scene.models[k].model.geometry);
                s.pending.clear();
            });
        }
    }
    let Some(k) = app.doc.state().selected else {
        return;
    };
    material(app, ui, k);
    let layers = app.doc.scene().models[k].layers.clone();
    for (i, l) in layers.iter().enumerate() {
        ui.separator();
        ui.label(format!("Layer {i}: {}", l.texture));
        mapping(app, ui, k, i, l);
        bump(app, ui, k, i, l);
        if let Some(n) = choice(ui, &format!("wrap {i}"), l.wrap.name(), Wrap::NAMES)
            && let Some(v) = Wrap::from_name(n)
        {
            app.doc
                .edit("Wrap", |s| s.scene.models[k].layers[i].wrap = v);
        }
        let mut r = [l.repeat.x, l.repeat.y];
        let changed = ui
            .horizontal(|ui| {
                ui.label("repeat");
                let a = ui
                    .add(
                        egui::DragValue::new(&mut r[0])
                            .speed(0.05)
                            .range(0.01..=1000.0),
                    )
                    .on_hover_text(format!("layer {i}: repeats along s"))
                    .changed();
                let b = ui
                    .add(
                        egui::DragValue::new(&mut r[1])
                            .speed(0.05)
                            .range(0.01..=1000.0),
                    )
                    .on_hover_text(format!("layer {i}: repeats along t"))
                    .changed();
                a || b
            })
            .inner;
        if changed {
            app.doc.edit_live("Repeat", |s| {
                s.scene.models[k].layers[i].repeat = txtmp_core::glam::DVec2::new(r[0], r[1]);
            });
        }
    }
}

/// Model `k`'s colour and highlight.
fn material(app: &mut App, ui: &mut Ui, k: usize) {
    let m = app.doc.scene().models[k].material;
    let mut c = m.color;
    ui.horizontal(|ui| {
        let l = ui.label("colour");
        let r = ui
            .color_edit_button_srgb(&mut c)
            .labelled_by(l.id)
            .on_hover_text(
                "the surface's colour under its layers (all a model without layers shows)",
            );
        if r.changed() {
            app.doc
                .edit_live("Colour", |s| s.scene.models[k].material.color = c);
        }
    });
    /// A slider: value, range, label, tooltip, logarithmic, setter.
    type Row = (
        f64,
        std::ops::RangeInclusive<f64>,
        &'static str,
        &'static str,
        bool,
        fn(&mut Material, f64),
    );
    let sliders: [Row; 2] = [
        (
            m.specular,
            0.0..=1.0,
            "specular",
            "the highlight's weight (Blinn–Phong): 0 is matte",
            false,
            |m, v| m.specular = v,
        ),
        (
            m.glossiness,
            1.0..=1000.0,
            "glossiness",
            "the highlight's exponent: larger is smaller and sharper",
            true,
            |m, v| m.glossiness = v,
        ),
    ];
    for (mut v, range, label, hint, log, set) in sliders {
        let r = ui
            .add(
                egui::Slider::new(&mut v, range)
                    .logarithmic(log)
                    .text(label),
            )
            .on_hover_text(hint);
        if r.changed() {
            app.doc
                .edit_live(label, |s| set(&mut s.scene.models[k].material, v));
        }
        if r.drag_stopped() {
            app.doc.end_live();
        }
    }
}

/// Whether layer `i` bumps rather than colours, and how high.
fn bump(app: &mut App, ui: &mut Ui, k: usize, i: usize, l: &Layer) {
    let can = l.mapping != Mapping::Environment;
    ui.horizontal(|ui| {
        let mut on = l.bump.is_some();
        let r = ui
            .add_enabled(can, egui::Checkbox::new(&mut on, format!("bump {i}")))
            .on_hover_text("the texture's brightness is a height that tilts the normal (Blinn), instead of a colour")
            .on_disabled_hover_text("an environment has no heights on the surface");
        if r.changed() {
            app.doc.edit("Bump layer", |s| {
                let layer = &mut s.scene.models[k].layers[i];
                layer.bump = on.then_some(crate::doc::DEFAULT_BUMP);
                layer.transparency = 0.0;
            });
        }
        if let Some(mut b) = l.bump {
            let r = ui
                .add(egui::DragValue::new(&mut b).speed(0.001).range(-10.0..=10.0))
                .on_hover_text(format!("layer {i}: the height of white over black, world units"));
            if r.changed() {
                app.doc
                    .edit_live("Bump height", |s| s.scene.models[k].layers[i].bump = Some(b));
            }
        }
    });
    if l.bump.is_some() && app.doc.scene().render.shading == Shading::None {
        ui.label("Bumps show only in the light: turn SHADING on");
    }
}

/// A layer's mapping (thesis §4) and the options of the one chosen: the
/// template's ray, an environment's finish and roughness.
fn mapping(app: &mut App, ui: &mut Ui, k: usize, i: usize, l: &Layer) {
    let needed = l.texture.required_mapping();
    let mut picked = None;
    egui::ComboBox::from_label(format!("mapping {i}"))
        .selected_text(l.mapping.name())
        .show_ui(ui, |ui| {
            for &n in Mapping::NAMES {
                let ready = needed.is_none_or(|m| m.name() == n);
                let r = ui
                    .add_enabled(ready, egui::Button::selectable(n == l.mapping.name(), n))
                    .on_hover_text(mapping_hint(n))
                    .on_disabled_hover_text(format!(
                        "{}: this texture needs the {} mapping",
                        l.texture,
                        needed.map_or("", Mapping::name)
                    ));
                if r.clicked() {
                    picked = Mapping::from_name(n);
                }
            }
        });
    if let Some(v) = picked.filter(|&v| v != l.mapping) {
        app.doc
            .edit("Mapping", |s| s.scene.models[k].layers[i].set_mapping(v));
    }
    if l.mapping.reads_ray()
        && let Some(n) = choice(ui, &format!("ray {i}"), l.ray.name(), Ray::NAMES)
        && let Some(v) = Ray::from_name(n)
    {
        app.doc.edit("Ray", |s| s.scene.models[k].layers[i].ray = v);
    }
    if l.mapping.reads_finish() {
        if let Some(n) = choice(ui, &format!("finish {i}"), l.finish.name(), Finish::NAMES)
            && let Some(v) = Finish::from_name(n)
        {
            app.doc.edit("Finish", |s| {
                let layer = &mut s.scene.models[k].layers[i];
                layer.finish = v;
                layer.roughness = if v == Finish::Glossy { 0.2 } else { 0.0 };
            });
        }
        if l.finish == Finish::Glossy {
            let mut r = l.roughness;
            let changed = ui
                .add(
                    egui::Slider::new(&mut r, 0.0..=std::f64::consts::FRAC_PI_2)
                        .text(format!("roughness {i}")),
                )
                .on_hover_text("the glossy lobe's width, radians")
                .changed();
            if changed {
                app.doc
                    .edit_live("Roughness", |s| s.scene.models[k].layers[i].roughness = r);
            }
            let filter = app.doc.scene().render.filter;
            if !filter.reads_footprint() {
                ui.label(format!(
                    "{filter} reads no footprint: glossy shows as a mirror (pick trilinear, sat or ewa)"
                ))
                .on_hover_text("the lobe widens the pixel's footprint, which this filter does not read");
            }
        }
    }
}

/// What a mapping does, for its tooltip.
fn mapping_hint(name: &str) -> &'static str {
    match Mapping::from_name(name) {
        Some(Mapping::Uv) => "the surface's own parameters (u, v)",
        Some(Mapping::NormalPlane) => "the normal meets a plane across the bounding box",
        Some(Mapping::NormalCylinder) => "the normal meets a cylinder about the longest axis",
        Some(Mapping::NormalSphere) => "the normal meets a sphere about the bounding box",
        Some(Mapping::NormalBox) => "the normal meets the bounding box",
        Some(Mapping::Environment) => "the reflected view ray looks up a lat-long environment",
        Some(Mapping::Solid) => {
            "the object-space point: a solid texture, or the image swept along an axis"
        }
        _ => "",
    }
}

/// The status line: the last message, the render's progress with its
/// cancel button, and the document's state.
pub fn status_line(app: &mut App, ui: &mut Ui) {
    ui.horizontal(|ui| {
        if let Some((job, _, _)) = &app.job {
            let p = job.progress();
            ui.add(
                egui::ProgressBar::new(p)
                    .desired_width(160.0)
                    .text(format!("{:.0} %", p * 100.0)),
            );
            command_button(app, ui, Command::CancelRender);
        }
        let dirty = if app.doc.is_dirty() {
            "* unsaved"
        } else {
            "saved"
        };
        ui.label(dirty);
        ui.label(format!(
            "wireframe {:.1} ms",
            app.canvas.wire_time.as_secs_f64() * 1e3
        ));
        ui.label(&app.status);
    });
}
