//! The app's windows: SET S-PARS (fig. A.2), VIEW-REF. PNT,
//! TRANSFORMATIONS, the paint brush's placeholder, the file chooser, and
//! the question asked before unsaved work is discarded. Each form keeps
//! its fields as text and shows a refused value's reason beside it.

use std::path::{Path, PathBuf};

use eframe::egui::{self, Ui};
use txtmp_core::glam::DVec3;
use txtmp_core::mesh::Transform;

use crate::app::App;
use crate::doc::Document;
use crate::params::SurfaceParams;

/// What would discard unsaved work.
#[derive(Clone, Debug, PartialEq)]
pub enum Discard {
    /// CLEAR.
    Clear,
    /// LOAD of a scene or model file.
    Load(PathBuf),
    /// Leaving the app.
    Quit,
    /// Closing the paint brush, which forgets its canvas.
    ClosePaint,
    /// A new paint canvas in place of the unsaved one.
    NewCanvas,
}

/// What a file chosen in the file dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilePurpose {
    /// LOAD a scene or model.
    Load,
    /// SAVE the scene or model.
    Save,
    /// SAVE-SCREEN.
    SaveScreen,
}

/// A file chooser: a folder's entries, filtered by extension, and a name.
#[derive(Debug)]
pub struct FileDialog {
    /// What the file is for.
    pub purpose: FilePurpose,
    /// The folder shown.
    pub dir: PathBuf,
    /// The file name typed or picked.
    pub name: String,
    entries: Vec<(String, bool)>,
    error: Option<String>,
}

impl FileDialog {
    /// A chooser starting at `current`'s folder, with its name filled in.
    #[must_use]
    pub fn new(purpose: FilePurpose, current: &str) -> Self {
        let path = Path::new(current.trim());
        let dir = path.parent().filter(|p| p.is_dir()).map_or_else(
            || std::env::current_dir().unwrap_or_default(),
            Path::to_path_buf,
        );
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut d = Self {
            purpose,
            dir,
            name,
            entries: Vec::new(),
            error: None,
        };
        d.refresh();
        d
    }

    /// The extensions listed.
    fn extensions(&self) -> &'static [&'static str] {
        match self.purpose {
            FilePurpose::SaveScreen => &["png", "exr", "txi"],
            _ => &["toml", "txm"],
        }
    }

    fn refresh(&mut self) {
        let exts = self.extensions();
        self.entries.clear();
        match std::fs::read_dir(&self.dir) {
            Ok(rd) => {
                for e in rd.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
                    let listed = is_dir
                        || Path::new(&name)
                            .extension()
                            .and_then(|x| x.to_str())
                            .is_some_and(|x| exts.contains(&x.to_ascii_lowercase().as_str()));
                    if listed && !name.starts_with('.') {
                        self.entries.push((name, is_dir));
                    }
                }
                self.entries
                    .sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
                self.error = None;
            }
            Err(e) => self.error = Some(format!("{}: {e}", self.dir.display())),
        }
    }

    /// The chosen path.
    #[must_use]
    pub fn path(&self) -> PathBuf {
        self.dir.join(self.name.trim())
    }

    /// Shows the chooser; `Some(Some(path))` when chosen, `Some(None)` when
    /// cancelled.
    fn ui(&mut self, ui: &mut Ui) -> Option<Option<PathBuf>> {
        ui.label(format!("Folder: {}", self.dir.display()));
        let mut go = None;
        egui::ScrollArea::vertical()
            .max_height(240.0)
            .show(ui, |ui| {
                if ui.selectable_label(false, "⬆ ..").clicked() {
                    go = self.dir.parent().map(Path::to_path_buf);
                }
                for (name, is_dir) in &self.entries {
                    let label = if *is_dir {
                        format!("🗀 {name}")
                    } else {
                        name.clone()
                    };
                    if ui.selectable_label(*name == self.name, label).clicked() {
                        if *is_dir {
                            go = Some(self.dir.join(name));
                        } else {
                            self.name.clone_from(name);
                        }
                    }
                }
            });
        if let Some(dir) = go {
            self.dir = dir;
            self.refresh();
        }
        ui.horizontal(|ui| {
            let l = ui.label("File name");
            ui.text_edit_singleline(&mut self.name).labelled_by(l.id);
        });
        ui.label(format!("Kinds: {}", self.extensions().join(", ")));
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
        let mut out = None;
        ui.horizontal(|ui| {
            let verb = match self.purpose {
                FilePurpose::Load => "Load",
                _ => "Save",
            };
            if ui.button(verb).clicked() {
                if self.name.trim().is_empty() {
                    self.error = Some("type or pick a file name".into());
                } else {
                    out = Some(Some(self.path()));
                }
            }
            if ui.button("Cancel").clicked() {
                out = Some(None);
            }
        });
        out
    }
}

/// SET S-PARS as text fields, with each field's error.
#[derive(Debug)]
pub struct SParsForm {
    /// Field name → text, in the window's order.
    pub fields: Vec<(&'static str, String)>,
    /// The refused field and why.
    pub error: Option<(&'static str, String)>,
}

/// The Fig. A.2 fields: label, scene-file field name.
const SPARS: [(&str, &str); 15] = [
    ("m (north–south exponent)", "m"),
    ("n (west–east exponent)", "n"),
    ("a1 (x coefficient)", "a"),
    ("a2 (y coefficient)", "a"),
    ("a3 (z coefficient)", "a"),
    ("k (supertoroid radius)", "k"),
    ("v_max (superhyperboloid)", "v_max"),
    ("control point rows", "control_points"),
    ("control points a row", "control_points"),
    ("generated points along u", "segments"),
    ("generated points along v", "segments"),
    ("B-spline order u", "order"),
    ("B-spline order v", "order"),
    ("initial x", "location"),
    ("initial y", "location"),
];

impl SParsForm {
    fn new(p: &SurfaceParams) -> Self {
        let values = [
            p.m.to_string(),
            p.n.to_string(),
            p.a[0].to_string(),
            p.a[1].to_string(),
            p.a[2].to_string(),
            p.k.to_string(),
            p.v_max.to_string(),
            p.control[0].to_string(),
            p.control[1].to_string(),
            p.generated[0].to_string(),
            p.generated[1].to_string(),
            p.order[0].to_string(),
            p.order[1].to_string(),
            p.location.x.to_string(),
            p.location.y.to_string(),
        ];
        let mut fields: Vec<(&'static str, String)> =
            SPARS.iter().map(|(l, _)| *l).zip(values).collect();
        fields.push(("initial z", p.location.z.to_string()));
        Self {
            fields,
            error: None,
        }
    }

    /// The parameters the fields hold.
    ///
    /// # Errors
    /// The label of a field that is not a number, and why.
    pub fn params(&self) -> Result<SurfaceParams, (&'static str, String)> {
        let f = |k: usize| -> Result<f64, (&'static str, String)> {
            let (label, text) = &self.fields[k];
            text.trim()
                .parse::<f64>()
                .map_err(|_| (*label, format!("\"{text}\" is not a number")))
        };
        let u = |k: usize| -> Result<u32, (&'static str, String)> {
            let (label, text) = &self.fields[k];
            text.trim()
                .parse::<u32>()
                .map_err(|_| (*label, format!("\"{text}\" is not a whole number ≥ 0")))
        };
        Ok(SurfaceParams {
            m: f(0)?,
            n: f(1)?,
            a: [f(2)?, f(3)?, f(4)?],
            k: f(5)?,
            v_max: f(6)?,
            control: [u(7)?, u(8)?],
            generated: [u(9)?, u(10)?],
            order: [u(11)?, u(12)?],
            location: DVec3::new(f(13)?, f(14)?, f(15)?),
        })
    }

    /// Sets field `label`'s text.
    pub fn set(&mut self, label: &str, text: &str) {
        if let Some((_, t)) = self.fields.iter_mut().find(|(l, _)| *l == label) {
            *t = text.to_owned();
        }
    }
}

/// Applies the S-PARS form; on a refusal the error goes beside the field
/// the core names.
pub fn apply_spars(doc: &mut Document, form: &mut SParsForm) -> bool {
    let params = match form.params() {
        Ok(p) => p,
        Err(e) => {
            form.error = Some(e);
            return false;
        }
    };
    match doc.apply_params(params) {
        Ok(()) => {
            form.error = None;
            true
        }
        Err(e) => {
            let label = SPARS
                .iter()
                .find(|(_, f)| *f == e.field)
                .map_or("m (north–south exponent)", |(l, _)| *l);
            form.error = Some((label, e.message));
            false
        }
    }
}

/// TRANSFORMATIONS as text fields.
#[derive(Debug)]
pub struct TransformForm {
    /// 0 translate, 1 rotate, 2 scale.
    pub which: usize,
    /// x, y, z, angle.
    pub fields: [String; 4],
    /// Why the last step was refused.
    pub error: Option<String>,
}

impl TransformForm {
    /// The step the form describes.
    ///
    /// # Errors
    /// A field that is not a number.
    pub fn step(&self) -> Result<Transform, String> {
        let v: Vec<f64> = self
            .fields
            .iter()
            .zip(["x", "y", "z", "angle"])
            .map(|(t, name)| {
                t.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("{name}: \"{t}\" is not a number"))
            })
            .collect::<Result<_, _>>()?;
        let xyz = DVec3::new(v[0], v[1], v[2]);
        Ok(match self.which {
            0 => Transform::Translate(xyz),
            1 => Transform::Rotate {
                axis: xyz,
                angle_deg: v[3],
            },
            _ => Transform::Scale(xyz),
        })
    }
}

/// The open windows.
#[derive(Debug, Default)]
pub struct Dialogs {
    /// Asking before discarding unsaved work.
    pub confirm: Option<Discard>,
    /// The file chooser.
    pub file: Option<FileDialog>,
    /// SET S-PARS.
    pub spars: Option<SParsForm>,
    /// VIEW-REF. PNT: x and y, and why a value was refused.
    pub view_ref: Option<([String; 2], Option<String>)>,
    /// TRANSFORMATIONS.
    pub transform: Option<TransformForm>,
    /// The paint brush's window.
    pub paint: bool,
}

impl Dialogs {
    /// Opens SET S-PARS on the document's parameters.
    pub fn open_spars(&mut self, doc: &Document) {
        self.spars = Some(SParsForm::new(&doc.state().params));
    }

    /// Opens VIEW-REF. PNT on the eye's x and y.
    pub fn open_view_ref(&mut self, doc: &Document) {
        let eye = doc.scene().camera.eye;
        self.view_ref = Some(([eye.x.to_string(), eye.y.to_string()], None));
    }

    /// Opens TRANSFORMATIONS.
    pub fn open_transform(&mut self) {
        self.transform = Some(TransformForm {
            which: 0,
            fields: ["0".into(), "0".into(), "0".into(), "0".into()],
            error: None,
        });
    }
}

/// Moves the eye to x, y (the view reference point; its depth is the Z
/// slider's).
///
/// # Errors
/// A value that is not a number, or a view that would look along `up`.
pub fn apply_view_ref(doc: &mut Document, xy: &[String; 2]) -> Result<(), String> {
    let parse = |t: &String, name: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{name}: \"{t}\" is not a number"))
    };
    let (x, y) = (parse(&xy[0], "x")?, parse(&xy[1], "y")?);
    let cam = &doc.scene().camera;
    let eye = DVec3::new(x, y, cam.eye.z);
    let sight = cam.target - eye;
    if sight.cross(cam.up).length_squared() <= 1e-12 * sight.length_squared() {
        return Err("the viewer would look straight along the up direction".into());
    }
    doc.edit("View reference point", |s| s.scene.camera.eye = eye);
    Ok(())
}

/// One row of a form grid: the label, the field tied to it, the error.
fn labelled(ui: &mut Ui, label: &str, text: &mut String, error: Option<&str>) {
    let l = ui.label(label);
    ui.add(egui::TextEdit::singleline(text).desired_width(90.0))
        .labelled_by(l.id);
    if let Some(e) = error {
        ui.colored_label(egui::Color32::LIGHT_RED, e);
    }
    ui.end_row();
}

/// A form's rows in a grid, so the fields line up.
fn form(ui: &mut Ui, id: &str, rows: impl FnOnce(&mut Ui)) {
    egui::Grid::new(id)
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, rows);
}

/// Where window `slot` opens: over the canvas, clear of the panel, each
/// a step from the last so none hides another.
fn home(app: &App, slot: f32) -> egui::Pos2 {
    let at = app.canvas.rect.map_or(egui::pos2(320.0, 40.0), |r| {
        r.left_top() + egui::vec2(16.0, 16.0)
    });
    at + egui::vec2(slot * 48.0, slot * 32.0)
}

/// Shows every open window.
pub fn show(app: &mut App, ctx: &egui::Context) {
    spars(app, ctx);
    view_ref(app, ctx);
    transform(app, ctx);
    if app.dialogs.paint {
        // Over the panel, leaving the main canvas (and its live preview of
        // the model) in view.
        let mut open = true;
        let shown = egui::Window::new("Paint brush")
            .default_pos(egui::pos2(8.0, 60.0))
            .default_width(640.0)
            .open(&mut open)
            .show(ctx, |ui| {
                crate::paint::ui::show(&mut app.paint, &mut app.paint_view, ui)
            });
        app.paint_view.window = shown.as_ref().map(|r| r.response.rect);
        if let Some(crate::paint::ui::Request::Preintegrate { selection }) =
            shown.and_then(|r| r.inner).flatten()
        {
            app.preintegrate(selection);
        }
        if std::mem::take(&mut app.paint.wants_new) {
            if app.paint.is_dirty() {
                app.dialogs.confirm = Some(Discard::NewCanvas);
            } else {
                app.paint.new_canvas();
            }
        }
        // Closing it with an unsaved canvas asks first.
        if !open {
            if app.paint.is_dirty() {
                app.dialogs.confirm = Some(Discard::ClosePaint);
            } else {
                app.dialogs.paint = false;
            }
        }
    }
    file(app, ctx);
    confirm(app, ctx);
}

fn spars(app: &mut App, ctx: &egui::Context) {
    let at = home(app, 0.0);
    let Some(form) = &mut app.dialogs.spars else {
        return;
    };
    let mut open = true;
    let mut close = false;
    egui::Window::new("SET S-PARS")
        .default_pos(at)
        .open(&mut open)
        .show(ctx, |ui| {
            let error = form.error.clone();
            self::form(ui, "s-pars", |ui| {
                for (label, text) in &mut form.fields {
                    let e = error
                        .as_ref()
                        .filter(|(l, _)| l == label)
                        .map(|(_, m)| m.as_str());
                    labelled(ui, label, text, e);
                }
            });
            ui.horizontal(|ui| {
                if ui.button("Apply").clicked() && apply_spars(&mut app.doc, form) {
                    app.status = "Surface parameters set".into();
                }
                if ui.button("Close").clicked() {
                    close = true;
                }
            });
        });
    if !open || close {
        app.dialogs.spars = None;
    }
}

fn view_ref(app: &mut App, ctx: &egui::Context) {
    let at = home(app, 2.0);
    let Some((xy, error)) = &mut app.dialogs.view_ref else {
        return;
    };
    let mut open = true;
    let z = app.doc.scene().camera.eye.z;
    egui::Window::new("VIEW-REF. PNT")
        .default_pos(at)
        .open(&mut open)
        .show(ctx, |ui| {
            form(ui, "view-ref", |ui| {
                labelled(ui, "view x", &mut xy[0], None);
                labelled(ui, "view y", &mut xy[1], None);
            });
            ui.label(format!("z = {z:.3} (the Z slider moves it)"));
            if let Some(e) = error {
                ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
            }
            if ui.button("Apply").clicked() {
                *error = apply_view_ref(&mut app.doc, xy).err();
            }
        });
    if !open {
        app.dialogs.view_ref = None;
    }
}

fn transform(app: &mut App, ctx: &egui::Context) {
    let at = home(app, 1.0);
    let Some(form) = &mut app.dialogs.transform else {
        return;
    };
    let mut open = true;
    egui::Window::new("TRANSFORMATIONS")
        .default_pos(at)
        .open(&mut open)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                for (k, name) in ["translate", "rotate", "scale"].iter().enumerate() {
                    ui.radio_value(&mut form.which, k, *name);
                }
            });
            let names = ["x", "y", "z", "angle (degrees, rotate only)"];
            self::form(ui, "transform", |ui| {
                for (text, name) in form.fields.iter_mut().zip(names) {
                    labelled(ui, name, text, None);
                }
            });
            if let Some(e) = &form.error {
                ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
            }
            if ui.button("Apply").clicked() {
                form.error = form.step().and_then(|step| app.doc.transform(step)).err();
                if form.error.is_none() {
                    app.status = "Transformation appended to the selected model".into();
                }
            }
        });
    if !open {
        app.dialogs.transform = None;
    }
}

fn file(app: &mut App, ctx: &egui::Context) {
    let Some(dialog) = &mut app.dialogs.file else {
        return;
    };
    let title = match dialog.purpose {
        FilePurpose::Load => "Load a scene or model",
        FilePurpose::Save => "Save the scene or model",
        FilePurpose::SaveScreen => "Save the screen",
    };
    let purpose = dialog.purpose;
    let mut chosen = None;
    egui::Modal::new(egui::Id::unique("file dialog")).show(ctx, |ui| {
        ui.heading(title);
        chosen = dialog.ui(ui);
    });
    let Some(chosen) = chosen else { return };
    app.dialogs.file = None;
    let Some(path) = chosen else { return };
    match purpose {
        FilePurpose::Load => app.discard_then(Discard::Load(path)),
        FilePurpose::Save => app.save(&path),
        FilePurpose::SaveScreen => app.save_screen(&path),
    }
}

fn confirm(app: &mut App, ctx: &egui::Context) {
    let Some(action) = app.dialogs.confirm.clone() else {
        return;
    };
    let what = match &action {
        Discard::Clear => "CLEAR discards every model.".to_owned(),
        Discard::Load(p) => format!("LOAD of {} replaces the scene.", p.display()),
        Discard::Quit => "Quitting leaves them unsaved.".to_owned(),
        Discard::ClosePaint => {
            "Closing the paint brush discards the canvas (save it first to keep it).".to_owned()
        }
        Discard::NewCanvas => "A new canvas replaces the unsaved one.".to_owned(),
    };
    let mut answer = None;
    egui::Modal::new(egui::Id::unique("confirm discard")).show(ctx, |ui| {
        ui.heading("Discard unsaved changes?");
        ui.label(what);
        ui.horizontal(|ui| {
            if ui.button("Discard").clicked() {
                answer = Some(true);
            }
            if ui.button("Keep editing").clicked() {
                answer = Some(false);
            }
        });
    });
    if let Some(discard) = answer {
        app.dialogs.confirm = None;
        if discard {
            app.discard(action);
        }
    }
}
