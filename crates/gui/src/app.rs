//! The app: the document, the views' state, the render job, and
//! [`App::run`], where every [`Command`] is carried out. `App::ui` lays
//! out the panel, the canvas and the dialogs each frame.

use std::path::{Path, PathBuf};

use eframe::egui;
use txtmp_core::Scene;
use txtmp_core::scene::{Projection, Shading};

use crate::canvas::Canvas;
use crate::commands::Command;
use crate::dialogs::{Dialogs, Discard, FileDialog, FilePurpose};
use crate::doc::Document;
use crate::render_job::{RenderJob, Rendered};

/// Grid sizes of thesis A.1, in pixels.
pub const GRID_SIZES: [u32; 5] = [2, 4, 8, 16, 32];

/// The panel's own settings (not part of the document).
#[derive(Debug)]
pub struct PanelState {
    /// MODEL FILE NAME.
    pub model_file: String,
    /// TEXTURE FILE NAME as typed.
    pub texture_file: String,
    /// Why the typed texture was refused.
    pub texture_error: Option<String>,
    /// GRID ON/OFF.
    pub grid: bool,
    /// GRID SIZE, pixels.
    pub grid_size: u32,
    /// T-MAP renders at the canvas size (else at the scene's output size).
    pub fit_canvas: bool,
}

/// A finished T-MAP and the document revision it shows.
pub struct Shown {
    /// The render.
    pub rendered: Rendered,
    /// The scene it rendered (its output size the canvas's).
    pub scene: Scene,
    /// `Document::revision` when it started.
    pub revision: u64,
}

/// The live preview while the paint brush is open: the model textured
/// with the canvas, re-rendered after each stroke ends.
#[derive(Default)]
pub struct Preview {
    /// The render under way: the canvas revision it shows, and whether it
    /// uses the scene's filter (else a fast one).
    job: Option<(RenderJob, u64, bool)>,
    /// The last finished preview: the canvas revision and filter kind.
    pub shown: Option<(Rendered, u64, bool)>,
}

/// The whole app's state.
pub struct App {
    /// The scene being edited.
    pub doc: Document,
    /// Panel fields.
    pub panel: PanelState,
    /// The canvas: wireframe, overlays, pointer state.
    pub canvas: Canvas,
    /// Open windows.
    pub dialogs: Dialogs,
    /// The T-MAP under way, with the revision and scene it renders.
    pub job: Option<(RenderJob, u64, Scene)>,
    /// The last finished T-MAP.
    pub shown: Option<Shown>,
    /// The status line.
    pub status: String,
    /// Set once quitting is confirmed.
    pub quitting: bool,
    /// The paint brush's canvas and tools (kept while the app runs).
    pub paint: crate::paint::Paint,
    /// The paint canvas on screen.
    pub paint_view: crate::paint::ui::PaintView,
    /// The model with the paint canvas on it, while the paint brush is open.
    pub preview: Preview,
}

impl App {
    /// The app on `scene`; `path` names its file, if any.
    #[must_use]
    pub fn new(scene: Scene, path: Option<PathBuf>) -> Self {
        let mut doc = Document::new(scene);
        doc.path.clone_from(&path);
        let texture_file = doc.state().texture.to_string();
        Self {
            panel: PanelState {
                model_file: path.map_or_else(|| "model.toml".into(), |p| p.display().to_string()),
                texture_file,
                texture_error: None,
                grid: false,
                grid_size: 16,
                fit_canvas: true,
            },
            doc,
            canvas: Canvas::default(),
            dialogs: Dialogs::default(),
            job: None,
            shown: None,
            status: "Ready. Right-click the canvas to place points or pick a superquadric; \
                     T-MAP renders the textured image."
                .into(),
            quitting: false,
            paint: crate::paint::Paint::new(256, 256),
            paint_view: crate::paint::ui::PaintView::default(),
            preview: Preview::default(),
        }
    }

    /// The app on the file named on the command line, or the default
    /// scene (saying why, if the file did not load).
    #[must_use]
    pub fn open(path: Option<PathBuf>) -> Self {
        match path {
            None => Self::new(Scene::default_scene(), None),
            Some(p) => match Scene::from_file(&p) {
                Ok(s) => Self::new(s, Some(p)),
                Err(e) => {
                    let mut app = Self::new(Scene::default_scene(), None);
                    app.status = format!("Opened the default scene: {e}");
                    app
                }
            },
        }
    }

    /// Whether the canvas shows the last T-MAP (no edit since).
    #[must_use]
    pub fn shows_render(&self) -> bool {
        self.shown
            .as_ref()
            .is_some_and(|s| s.revision == self.doc.revision())
    }

    /// Carries out `cmd`.
    pub fn run(&mut self, cmd: Command) {
        match cmd {
            Command::Redisplay => {
                self.canvas.invalidate();
                if self.shown.is_some() {
                    self.t_map_again();
                }
            }
            Command::Save => {
                let path = PathBuf::from(self.panel.model_file.trim());
                self.save(&path);
            }
            Command::SaveAs => {
                self.dialogs.file =
                    Some(FileDialog::new(FilePurpose::Save, &self.panel.model_file));
            }
            Command::Load => {
                let path = PathBuf::from(self.panel.model_file.trim());
                self.discard_then(Discard::Load(path));
            }
            Command::Open => {
                self.dialogs.file =
                    Some(FileDialog::new(FilePurpose::Load, &self.panel.model_file));
            }
            Command::Clear => self.discard_then(Discard::Clear),
            Command::TMap => self.t_map(),
            Command::CancelRender => {
                if let Some((job, _, _)) = &self.job {
                    job.cancel();
                    self.status = "Cancelling the render…".into();
                }
            }
            Command::SaveScreen => {
                self.dialogs.file = Some(FileDialog::new(FilePurpose::SaveScreen, "screen.png"));
            }
            Command::SetSPars => self.dialogs.open_spars(&self.doc),
            Command::ViewRefPnt => self.dialogs.open_view_ref(&self.doc),
            Command::GridToggle => self.panel.grid = !self.panel.grid,
            Command::GridSize => {
                let k = GRID_SIZES.iter().position(|&s| s == self.panel.grid_size);
                self.panel.grid_size = GRID_SIZES[k.map_or(0, |k| (k + 1) % GRID_SIZES.len())];
            }
            Command::Transformations => self.dialogs.open_transform(),
            Command::Paint => self.dialogs.paint = true,
            Command::Undo => {
                let label = self.doc.undo_label().map(str::to_owned);
                self.status = match label {
                    Some(l) if self.doc.undo() => format!("Undid: {l}"),
                    _ => "Nothing to undo".into(),
                };
            }
            Command::Redo => {
                let label = self.doc.redo_label().map(str::to_owned);
                self.status = match label {
                    Some(l) if self.doc.redo() => format!("Redid: {l}"),
                    _ => "Nothing to redo".into(),
                };
            }
            Command::Projection => self.doc.edit("Projection", |s| {
                let cam = &mut s.scene.camera;
                let distance = (cam.target - cam.eye).length();
                cam.projection = match cam.projection {
                    Projection::Perspective { fov_y_deg } => Projection::Axonometric {
                        height: 2.0 * distance * (fov_y_deg.to_radians() / 2.0).tan(),
                    },
                    Projection::Axonometric { .. } => Projection::Perspective { fov_y_deg: 35.0 },
                    other => other,
                };
            }),
            Command::Shading => self.doc.edit("Shading", |s| {
                s.scene.render.shading = match s.scene.render.shading {
                    Shading::None => Shading::Gouraud,
                    _ => Shading::None,
                };
            }),
            Command::Phong => self.doc.edit("Phong", |s| {
                s.scene.render.shading = match s.scene.render.shading {
                    Shading::Phong => Shading::Gouraud,
                    _ => Shading::Phong,
                };
            }),
            Command::AddBumpLayer => {
                let text = self.panel.texture_file.clone();
                self.status = match self.doc.add_bump_layer(&text) {
                    Ok(()) => "Bump layer added: its strength is under Models and layers".into(),
                    Err(e) => e,
                };
            }
            Command::Quit => self.discard_then(Discard::Quit),
        }
    }

    /// Does `action` now, or asks first when it would lose unsaved work
    /// (quitting loses the paint canvas too).
    pub fn discard_then(&mut self, action: Discard) {
        let paint = action == Discard::Quit && self.paint.is_dirty();
        if self.doc.is_dirty() || paint {
            self.dialogs.confirm = Some(action);
        } else {
            self.discard(action);
        }
    }

    /// Does `action`, whatever is unsaved.
    pub fn discard(&mut self, action: Discard) {
        match action {
            Discard::Clear => {
                self.doc.clear();
                self.status = "Cleared. Triangle mesh: three left clicks make the first \
                               triangle; Bézier and B-spline: right clicks place control points."
                    .into();
            }
            Discard::Load(path) => self.load(&path),
            Discard::Quit => self.quitting = true,
            Discard::NewCanvas => self.paint.new_canvas(),
            Discard::ClosePaint => {
                self.dialogs.paint = false;
                self.paint = crate::paint::Paint::new(256, 256);
                self.paint_view = crate::paint::ui::PaintView::default();
                self.preview = Preview::default();
            }
        }
    }

    /// LOAD of `path`; a failure leaves the document as it was.
    pub fn load(&mut self, path: &Path) {
        match self.doc.load(path) {
            Ok(()) => {
                self.panel.model_file = path.display().to_string();
                self.panel.texture_file = self.doc.state().texture.to_string();
                self.status = format!("Loaded {}", path.display());
            }
            Err(e) => self.status = format!("Not loaded: {e}"),
        }
    }

    /// SAVE to `path`.
    pub fn save(&mut self, path: &Path) {
        self.status = match self.doc.save(path) {
            Ok(()) => {
                self.panel.model_file = path.display().to_string();
                format!("Saved {}", path.display())
            }
            Err(e) => format!("Not saved: {e}"),
        };
    }

    /// SAVE-SCREEN to `path`: the canvas as shown.
    pub fn save_screen(&mut self, path: &Path) {
        self.status = match crate::screen::save(self, path) {
            Ok(()) => format!("Saved the screen as {}", path.display()),
            Err(e) => format!("Screen not saved: {e}"),
        };
    }

    /// T-MAP: a transparent layer first if TRANSPARENCY asks for one, then
    /// a background render of the scene at the canvas size.
    pub fn t_map(&mut self) {
        if self.doc.add_transparent_layer() {
            self.status = "Added a transparent layer".into();
        }
        self.t_map_again();
    }

    fn t_map_again(&mut self) {
        if let Some((job, _, _)) = self.job.take() {
            job.cancel();
        }
        let mut scene = self.doc.render_scene();
        if self.panel.fit_canvas && self.canvas.size[0] > 0 && self.canvas.size[1] > 0 {
            scene.output.size = self.canvas.size;
        }
        let job = RenderJob::start(scene.clone());
        self.job = Some((job, self.doc.revision(), scene));
        self.status = "Rendering…".into();
    }

    /// Takes in a finished render, if there is one.
    pub fn poll_job(&mut self) {
        let Some((job, revision, _)) = &mut self.job else {
            return;
        };
        let revision = *revision;
        let Some(result) = job.poll() else { return };
        let Some((_, _, scene)) = self.job.take() else {
            return;
        };
        match result {
            Ok(rendered) => {
                let s = &rendered.stats;
                self.status = if s.cancelled {
                    "Render cancelled".into()
                } else {
                    format!(
                        "T-MAP {}×{} with {} in {:.0} ms: {} triangles drawn of {}, {} culled, {} pixels, {} samples",
                        rendered.target.width(),
                        rendered.target.height(),
                        scene.render.filter,
                        rendered.time.as_secs_f64() * 1e3,
                        s.drawn,
                        s.triangles_in,
                        s.culled,
                        s.pixels_shaded,
                        s.samples
                    )
                };
                if !s.cancelled {
                    self.shown = Some(Shown {
                        rendered,
                        scene,
                        revision,
                    });
                }
            }
            Err(e) => self.status = format!("Render failed: {e}"),
        }
    }

    /// What the canvas shows instead of the wireframe, with a key that
    /// changes when it does: the paint preview while the paint brush is
    /// open, else the last T-MAP if no edit came since.
    #[must_use]
    pub fn displayed(&self) -> Option<(u64, &Rendered)> {
        if self.dialogs.paint
            && let Some((r, rev, fine)) = &self.preview.shown
        {
            return Some((u64::MAX / 2 + 2 * rev + u64::from(*fine), r));
        }
        self.shown
            .as_ref()
            .filter(|s| s.revision == self.doc.revision())
            .map(|s| (s.revision, &s.rendered))
    }

    /// The scene with the paint canvas as the selected model's top layer.
    fn painted_scene(&self, source: txtmp_core::scene::TextureSource) -> Option<Scene> {
        let k = self.doc.state().selected?;
        let mut scene = self.doc.scene().clone();
        let model = scene.models.get_mut(k)?;
        match model.layers.last_mut() {
            Some(top) => top.texture = source,
            None => model.layers.push(txtmp_core::scene::Layer::new(source)),
        }
        scene
            .models
            .retain(|m| !crate::doc::is_empty_mesh(&m.model.geometry));
        if self.canvas.size[0] > 0 && self.canvas.size[1] > 0 {
            scene.output.size = self.canvas.size;
        }
        Some(scene)
    }

    /// Keeps the paint preview in step: after a stroke ends, a fast render
    /// of the model with the canvas; when that is done and nothing has
    /// changed, one with the scene's filter.
    fn poll_preview(&mut self) {
        if let Some((job, rev, fine)) = &mut self.preview.job
            && let Some(result) = job.poll()
        {
            let (rev, fine) = (*rev, *fine);
            self.preview.job = None;
            if let Ok(r) = result
                && !r.stats.cancelled
            {
                self.preview.shown = Some((r, rev, fine));
            }
        }
        if !self.dialogs.paint || self.preview.job.is_some() || self.paint.canvas.recording() {
            return;
        }
        let rev = self.paint.canvas.revision();
        let (stale, fine) = match &self.preview.shown {
            Some((_, r, fine)) if *r == rev => (false, *fine),
            _ => (true, false),
        };
        if !stale && fine {
            return;
        }
        let Some(mut scene) = self.painted_scene(self.paint.source(false)) else {
            return;
        };
        if stale {
            scene.render.filter = txtmp_core::scene::Filter::Bilinear;
            scene.render.colormap = txtmp_core::scene::Colormap::None;
        }
        self.preview.job = Some((RenderJob::start(scene), rev, !stale));
    }

    /// PREINTEGRATE: builds the summed-area table of the paint canvas (or
    /// its selection) and puts the canvas on the selected model's top
    /// layer, held in memory, so T-MAP maps it at once.
    pub fn preintegrate(&mut self, selection: bool) {
        let texture = self.paint.texture(selection);
        let (w, h) = (texture.width(), texture.height());
        let start = std::time::Instant::now();
        let tables =
            txtmp_core::sample::Tables::for_filter(texture.clone(), txtmp_core::scene::Filter::SAT);
        let built = start.elapsed();
        drop(tables);
        let source = txtmp_core::scene::TextureSource::Memory {
            name: "paint brush".into(),
            texture: std::sync::Arc::new(texture),
        };
        match self.doc.set_texture_source(source) {
            Ok(()) => {
                self.status = format!(
                    "Preintegrated the {w}×{h} canvas: summed-area table in {:.1} ms; T-MAP maps it",
                    built.as_secs_f64() * 1e3
                );
            }
            Err(e) => self.status = format!("Not mapped: {e}"),
        }
    }

    /// Runs the commands whose shortcuts were pressed.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        // egui matches Ctrl+Z on Ctrl+Shift+Z too: the longer first.
        let mut all = Command::ALL;
        all.sort_by_key(|c| !c.shortcut().is_some_and(|s| s.modifiers.shift));
        for cmd in all {
            if let Some(s) = cmd.shortcut()
                && ctx.input_mut(|i| i.consume_shortcut(&s))
            {
                self.run(cmd);
            }
        }
    }

    /// One frame of the whole UI.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_job();
        self.poll_preview();
        // Under the pointer, the paint brush takes its own keys first.
        let over_paint = self.dialogs.paint
            && ctx
                .pointer_hover_pos()
                .zip(self.paint_view.window)
                .is_some_and(|(p, r)| r.contains(p));
        if over_paint {
            crate::paint::ui::shortcuts(&mut self.paint, &ctx);
        }
        self.shortcuts(&ctx);
        if ctx.input(|i| i.viewport().close_requested()) && !self.quitting {
            if self.doc.is_dirty() || self.paint.is_dirty() {
                ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.dialogs.confirm = Some(Discard::Quit);
            } else {
                self.quitting = true;
            }
        }
        egui::Panel::top("menu").show(ui, |ui| crate::panel::menu_bar(self, ui));
        egui::Panel::bottom("status").show(ui, |ui| crate::panel::status_line(self, ui));
        egui::Panel::left("panel")
            .resizable(true)
            .default_size(300.0)
            .min_size(240.0)
            .show(ui, |ui| crate::panel::panel(self, ui));
        egui::CentralPanel::default().show(ui, |ui| crate::canvas::show(self, ui));
        crate::dialogs::show(self, &ctx);
        if self.job.is_some() || self.preview.job.is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        if self.quitting {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        App::ui(self, ui);
    }
}
