//! The canvas (thesis A.2): the wireframe while editing or the last T-MAP,
//! grid lines, control-point dots and the rubber-band triangle; and the
//! pointer: right button places control points (or opens the superquadric
//! menu), left drag adds a triangle to the nearest edge or moves a control
//! point, middle button removes the last triangle; the wheel zooms, a
//! Ctrl-drag orbits and a Shift-drag pans.

use eframe::egui::{
    self, Color32, ColorImage, PointerButton, Pos2, Rect, Sense, Stroke, TextureHandle,
    TextureOptions, Vec2,
};
use txtmp_core::glam::{DQuat, DVec3, Vec2 as GVec2};
use txtmp_core::mesh::Shape;
use txtmp_core::scene::Projection;
use txtmp_core::view::View;

use crate::app::App;
use crate::doc::{Document, Kind};
use crate::params::control_points;
use crate::pick::{nearest_point, on_plane, snap};
use crate::wire::Wireframe;

/// What a drag is doing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Drag {
    /// Nothing.
    #[default]
    None,
    /// A new triangle from the nearest edge to `to`, following the cursor.
    Rubber {
        /// The cursor's world point.
        to: DVec3,
    },
    /// Control point `index` of model `model`, moved in the plane through
    /// it that faces the viewer.
    Point {
        /// The model.
        model: usize,
        /// The point, row by row.
        index: usize,
    },
    /// Orbiting the view about its target.
    Orbit,
    /// Panning the view.
    Pan,
}

/// The canvas's state between frames.
#[derive(Default)]
pub struct Canvas {
    /// The wireframe drawer (its target is what SAVE-SCREEN saves while
    /// editing).
    pub wire: Wireframe,
    /// The view of the last wireframe: pixel ↔ world for the pointer.
    pub view: Option<View>,
    /// The canvas size in pixels.
    pub size: [u32; 2],
    /// The canvas rectangle, in points.
    pub rect: Option<Rect>,
    /// The drag under way.
    pub drag: Drag,
    /// The last wireframe's error, if it could not be drawn.
    pub error: Option<String>,
    /// Time of the last wireframe redraw.
    pub wire_time: std::time::Duration,
    /// Bumped by REDISPLAY: forces a redraw.
    generation: u64,
    /// What the wireframe texture shows: (revision, size, generation).
    wire_key: Option<(u64, [u32; 2], u64)>,
    wire_texture: Option<TextureHandle>,
    /// The revision the render texture shows.
    shown_key: Option<(u64, [u32; 2])>,
    shown_texture: Option<TextureHandle>,
}

impl Canvas {
    /// Forgets what is drawn, so the next frame draws it again.
    pub fn invalidate(&mut self) {
        self.generation += 1;
    }

    /// Redraws the wireframe of `doc`'s scene if it changed since the
    /// last; whether it did.
    pub fn update_wireframe(&mut self, doc: &Document) -> bool {
        let key = (doc.revision(), self.size, self.generation);
        if self.wire_key == Some(key) {
            return false;
        }
        let start = std::time::Instant::now();
        match self.wire.draw(doc.render_scene(), self.size) {
            Ok(view) => {
                self.view = Some(view);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
        self.wire_time = start.elapsed();
        self.wire_key = Some(key);
        true
    }
}

fn upload(
    ctx: &egui::Context,
    slot: &mut Option<TextureHandle>,
    name: &str,
    size: [u32; 2],
    rgb: &[[u8; 3]],
) {
    let bytes: Vec<u8> = rgb.iter().flatten().copied().collect();
    let image = ColorImage::from_rgb([size[0] as usize, size[1] as usize], &bytes);
    match slot {
        Some(t) => t.set(image, TextureOptions::LINEAR),
        None => *slot = Some(ctx.load_texture(name, image, TextureOptions::LINEAR)),
    }
}

/// The canvas rectangle inside `avail`: all of it, or the output size's
/// aspect when T-MAP renders at the output size.
fn canvas_rect(app: &App, avail: Rect) -> Rect {
    if app.panel.fit_canvas {
        return avail;
    }
    let [w, h] = app.doc.scene().output.size.map(|s| s as f32);
    let scale = (avail.width() / w).min(avail.height() / h);
    Rect::from_center_size(avail.center(), Vec2::new(w, h) * scale)
}

/// Draws the canvas and handles its pointer input.
pub fn show(app: &mut App, ui: &mut egui::Ui) {
    let avail = ui.available_rect_before_wrap();
    let rect = canvas_rect(app, avail);
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "canvas"));
    let ppp = ui.ctx().pixels_per_point();
    let size = [
        (rect.width() * ppp).round().max(1.0) as u32,
        (rect.height() * ppp).round().max(1.0) as u32,
    ];
    app.canvas.size = size;
    app.canvas.rect = Some(rect);
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_gray(20));
    let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
    // The view for the pointer is the wireframe's at the canvas size, kept
    // up to date even while a T-MAP is shown.
    if app.canvas.update_wireframe(&app.doc)
        && let Some(t) = app.canvas.wire.target()
    {
        let tsize = [t.width(), t.height()];
        upload(
            ui.ctx(),
            &mut app.canvas.wire_texture,
            "wireframe",
            tsize,
            t.color(),
        );
    }
    // The texture slot is taken out while `app` is borrowed for the image.
    let mut slot = app.canvas.shown_texture.take();
    let mut key = app.canvas.shown_key;
    let showing = if let Some((k, rendered)) = app.displayed() {
        let t = &rendered.target;
        let now = Some((k, [t.width(), t.height()]));
        if now != key {
            upload(
                ui.ctx(),
                &mut slot,
                "t-map",
                [t.width(), t.height()],
                &rendered.shown,
            );
            key = now;
        }
        true
    } else {
        false
    };
    app.canvas.shown_key = key;
    let texture = if showing {
        slot.as_ref()
    } else {
        app.canvas.wire_texture.as_ref()
    };
    if let Some(t) = texture {
        painter.image(t.id(), rect, uv, Color32::WHITE);
    }
    app.canvas.shown_texture = slot;
    if let Some(e) = &app.canvas.error {
        painter.text(
            rect.left_top() + Vec2::splat(8.0),
            egui::Align2::LEFT_TOP,
            e,
            egui::FontId::proportional(14.0),
            Color32::LIGHT_RED,
        );
    }
    let to_screen = |p: GVec2| rect.min + Vec2::new(p.x, p.y) / ppp;
    if app.panel.grid {
        grid(&painter, rect, app.panel.grid_size as f32 / ppp);
    }
    overlays(app, &painter, to_screen);
    input(app, ui, &response, rect, ppp);
}

fn grid(painter: &egui::Painter, rect: Rect, step: f32) {
    let stroke = Stroke::new(1.0, Color32::from_rgba_unmultiplied(120, 140, 170, 60));
    // Lines closer than 4 points would hide the picture: show every k-th.
    let step = step * (4.0 / step).ceil().max(1.0);
    let mut x = rect.left();
    while x <= rect.right() {
        painter.vline(x, rect.y_range(), stroke);
        x += step;
    }
    let mut y = rect.top();
    while y <= rect.bottom() {
        painter.hline(rect.x_range(), y, stroke);
        y += step;
    }
}

/// The world positions of the selected model's control points, if any.
fn selected_points(app: &App) -> Option<(usize, Vec<DVec3>)> {
    let k = app.doc.state().selected?;
    let m = &app.doc.scene().models.get(k)?.model;
    let grid = control_points(&m.geometry)?;
    let to_world = m.world_from_object();
    let points = grid
        .rows()
        .flatten()
        .map(|&p| to_world.transform_point3(p))
        .collect();
    Some((k, points))
}

fn overlays(app: &App, painter: &egui::Painter, to_screen: impl Fn(GVec2) -> Pos2) {
    let Some(view) = app.canvas.view else { return };
    let dot = |p: DVec3, color: Color32| {
        if let Some((q, _)) = view.project(p) {
            painter.circle_filled(to_screen(q), 3.5, color);
        }
    };
    if let Some((_, points)) = selected_points(app) {
        for p in points {
            dot(p, Color32::from_rgb(255, 200, 60));
        }
    }
    for &p in &app.doc.state().pending {
        dot(p, Color32::from_rgb(90, 220, 255));
    }
    if let (Drag::Rubber { to }, Some(mesh)) = (app.canvas.drag, app.doc.attachable_mesh())
        && let Some([a, b]) = mesh.nearest_edge(to)
    {
        let corners = [mesh.positions[a as usize], mesh.positions[b as usize], to];
        let pts: Vec<Pos2> = corners
            .iter()
            .filter_map(|&p| view.project(p).map(|(q, _)| to_screen(q)))
            .collect();
        if pts.len() == 3 {
            let stroke = Stroke::new(1.5, Color32::from_rgb(90, 220, 255));
            painter.add(egui::Shape::closed_line(pts, stroke));
        }
    }
}

/// The canvas pixel under `pos`, snapped to the grid when it is on.
fn pixel_at(app: &App, rect: Rect, ppp: f32, pos: Pos2) -> GVec2 {
    let p = (pos - rect.min) * ppp;
    let p = GVec2::new(p.x, p.y);
    if app.panel.grid {
        snap(p, app.panel.grid_size)
    } else {
        p
    }
}

/// The world point under `pixel` on the working plane (the Z slider's).
fn working_point(app: &App, pixel: GVec2) -> Option<DVec3> {
    let view = app.canvas.view?;
    let cam = &app.doc.scene().camera;
    on_plane(&view, cam.target, cam.target - cam.eye, pixel)
}

fn input(app: &mut App, ui: &egui::Ui, response: &egui::Response, rect: Rect, ppp: f32) {
    let modifiers = ui.input(|i| i.modifiers);
    let pos = response.interact_pointer_pos().or(response.hover_pos());
    let pixel = pos.map(|p| pixel_at(app, rect, ppp, p));
    let kind = app.doc.state().kind;
    // The wheel zooms.
    let scroll = if response.hovered() {
        ui.input(|i| i.smooth_scroll_delta.y)
    } else {
        0.0
    };
    if scroll != 0.0 {
        zoom(app, (-f64::from(scroll) / 400.0).exp());
    }
    if kind == Kind::Superquadric {
        response.context_menu(|ui| {
            for (label, shape) in [
                ("Superellipsoid", Shape::Superellipsoid),
                ("Superhyperboloid", Shape::Superhyperboloid { v_max: 1.0 }),
                ("Supertoroid", Shape::Supertoroid { k: 3.0 }),
            ] {
                if ui.button(label).clicked() {
                    if let Err(e) = app.doc.set_superquadric(shape) {
                        app.status = format!("Not made: {e}");
                    }
                    ui.close();
                }
            }
        });
    } else if response.secondary_clicked()
        && matches!(kind, Kind::Bezier | Kind::BSpline)
        && let Some(p) = pixel.and_then(|px| working_point(app, px))
    {
        let eye = app.doc.scene().camera.eye;
        let made = app.doc.add_control_point(p, eye);
        let need = app.doc.state().params.control_count();
        app.status = if made {
            "Surface made from its control points; drag a dot to move one".into()
        } else {
            format!(
                "Control point {} of {need} placed",
                app.doc.state().pending.len()
            )
        };
    }
    if response.clicked_by(PointerButton::Middle) && kind == Kind::Mesh {
        app.status = if app.doc.remove_last_triangle() {
            "Removed the last triangle".into()
        } else {
            "No triangle to remove".into()
        };
    }
    if response.drag_started_by(PointerButton::Primary) {
        // Where the button went down, not where the drag was noticed.
        let origin = ui
            .input(|i| i.pointer.press_origin())
            .map(|p| pixel_at(app, rect, ppp, p))
            .or(pixel);
        app.canvas.drag = if modifiers.command {
            Drag::Orbit
        } else if modifiers.shift {
            Drag::Pan
        } else {
            start_drag(app, kind, origin)
        };
    }
    if response.dragged_by(PointerButton::Primary) {
        let delta = response.drag_delta() * ppp;
        match app.canvas.drag {
            Drag::Orbit => orbit(app, delta),
            Drag::Pan => pan(app, delta),
            Drag::Rubber { .. } => {
                if let Some(to) = pixel.and_then(|px| working_point(app, px)) {
                    app.canvas.drag = Drag::Rubber { to };
                }
            }
            Drag::Point { model, index } => move_point(app, model, index, pixel),
            Drag::None => {}
        }
    }
    if response.drag_stopped_by(PointerButton::Primary) {
        if let Drag::Rubber { to } = app.canvas.drag {
            let to = pixel.and_then(|px| working_point(app, px)).unwrap_or(to);
            app.status = if app.doc.attach(to) {
                "Added a triangle on the nearest edge".into()
            } else {
                "No free edge to attach to".into()
            };
        }
        app.canvas.drag = Drag::None;
        app.doc.end_live();
    }
    if response.clicked() && kind == Kind::Mesh && !modifiers.command && !modifiers.shift {
        mesh_click(app, pixel);
    }
}

fn start_drag(app: &App, kind: Kind, pixel: Option<GVec2>) -> Drag {
    let (Some(px), Some(view)) = (pixel, app.canvas.view) else {
        return Drag::None;
    };
    if matches!(kind, Kind::Bezier | Kind::BSpline)
        && let Some((model, points)) = selected_points(app)
        && let Some(index) = nearest_point(&view, &points, px, 8.0)
    {
        return Drag::Point { model, index };
    }
    if kind == Kind::Mesh
        && app.doc.attachable_mesh().is_some()
        && let Some(to) = working_point(app, px)
    {
        return Drag::Rubber { to };
    }
    Drag::None
}

/// A left click with the mesh kind: a corner of the first triangle, or a
/// triangle to the nearest edge.
fn mesh_click(app: &mut App, pixel: Option<GVec2>) {
    let Some(p) = pixel.and_then(|px| working_point(app, px)) else {
        return;
    };
    if app.doc.attachable_mesh().is_some() {
        if app.doc.attach(p) {
            app.status = "Added a triangle on the nearest edge".into();
        }
        return;
    }
    let eye = app.doc.scene().camera.eye;
    let placed = app.doc.add_corner(p, eye);
    app.status = if placed == 0 {
        "First triangle made; drag with the left button to add triangles".into()
    } else {
        format!("First triangle: corner {placed} of 3 placed")
    };
}

fn move_point(app: &mut App, model: usize, index: usize, pixel: Option<GVec2>) {
    let (Some(px), Some(view)) = (pixel, app.canvas.view) else {
        return;
    };
    let Some((_, points)) = selected_points(app) else {
        return;
    };
    let Some(&now) = points.get(index) else {
        return;
    };
    let cam = &app.doc.scene().camera;
    if let Some(p) = on_plane(&view, now, cam.target - cam.eye, px)
        && let Err(e) = app.doc.move_control_point(model, index, p)
    {
        app.status = format!("Not moved: {e}");
    }
}

/// Moves the eye towards the target by `factor` (axonometric: scales the
/// view's height), within the camera limits the scene reader checks, so
/// that a zoomed scene still saves and reads back.
pub fn zoom(app: &mut App, factor: f64) {
    let far = txtmp_core::limits::MAX_CAMERA_COORDINATE / 10.0;
    app.doc.edit_live("Zoom", |s| {
        let cam = &mut s.scene.camera;
        match &mut cam.projection {
            Projection::Axonometric { height } => *height = (*height * factor).clamp(1e-9, far),
            _ => {
                let d = (cam.eye - cam.target) * factor;
                let eye = cam.target + d;
                if d.length() > 1e-6 && eye.abs().max_element() < far {
                    cam.eye = eye;
                }
            }
        }
    });
}

/// Orbits the eye about the target by a drag of `delta` pixels.
pub fn orbit(app: &mut App, delta: Vec2) {
    let (yaw, pitch) = (-f64::from(delta.x) * 0.01, -f64::from(delta.y) * 0.01);
    app.doc.edit_live("Orbit", |s| {
        let cam = &mut s.scene.camera;
        let up = cam.up.normalize_or(DVec3::Z);
        let offset = cam.eye - cam.target;
        let right = offset.cross(up).normalize_or_zero();
        let turned = DQuat::from_axis_angle(up, yaw) * offset;
        let tilted = DQuat::from_axis_angle(right, pitch) * turned;
        // Never over the pole: the line of sight must not meet `up`.
        if tilted.normalize_or_zero().dot(up).abs() < 0.995 {
            cam.eye = cam.target + tilted;
        } else {
            cam.eye = cam.target + turned;
        }
    });
}

/// Pans eye and target together by a drag of `delta` pixels.
pub fn pan(app: &mut App, delta: Vec2) {
    let h = f64::from(app.canvas.size[1].max(1));
    app.doc.edit_live("Pan", |s| {
        let cam = &mut s.scene.camera;
        let sight = cam.target - cam.eye;
        let height = match cam.projection {
            Projection::Axonometric { height } => height,
            Projection::Perspective { fov_y_deg } => {
                2.0 * sight.length() * (fov_y_deg.to_radians() / 2.0).tan()
            }
            _ => 1.0,
        };
        let per_pixel = height / h;
        let right = sight.cross(cam.up).normalize_or_zero();
        let up = right.cross(sight).normalize_or_zero();
        let shift = (-right * f64::from(delta.x) + up * f64::from(delta.y)) * per_pixel;
        cam.eye += shift;
        cam.target += shift;
    });
}
