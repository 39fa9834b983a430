//! The paint brush window (thesis fig. A.5): a horizontal panel (R, G, B
//! sliders of the current CLUT slot with the strip of all 256 swatches,
//! operation, brush size, undo, file name, save, load, preintegrate, the
//! current pattern), a vertical panel of tool and pattern icons drawn
//! with egui's painter, and the zoomable, scrollable canvas. The canvas
//! texture is updated by dirty rectangles only.

use eframe::egui::{
    self, Color32, ColorImage, Pos2, Rect, Role, Sense, Stroke, TextureHandle, TextureOptions, Ui,
    Vec2,
};

use super::pattern::{Pattern, RasterOp};
use super::stroke::SIZES;
use super::{Paint, Tool, generate::Generator};

/// The canvas's texture on screen, kept in step with the canvas by dirty
/// rectangles.
#[derive(Default)]
pub struct PaintView {
    texture: Option<TextureHandle>,
    /// Bytes uploaded by the last update (for tests and the status line).
    pub uploaded: usize,
    /// The canvas rectangle on screen, in points.
    pub rect: Option<Rect>,
    /// Where the window is on screen (shortcuts go to it under the pointer).
    pub window: Option<Rect>,
}

/// What the window asks the app to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Request {
    /// Map the canvas (or the selection) onto the selected model.
    Preintegrate {
        /// Only the selection.
        selection: bool,
    },
}

impl PaintView {
    /// Uploads what changed since the last call: the dirty rectangle, or
    /// everything after a CLUT change (every pixel of an index recolours).
    pub fn update(&mut self, ctx: &egui::Context, paint: &mut Paint) {
        let (dirty, clut) = paint.canvas.take_dirty();
        let img = paint.canvas.image();
        let (w, h) = (img.width(), img.height());
        let size_changed = self
            .texture
            .as_ref()
            .is_some_and(|t| t.size() != [w as usize, h as usize]);
        self.uploaded = 0;
        let full = clut || size_changed || self.texture.is_none();
        let r = if full {
            super::canvas::Rect {
                x0: 0,
                y0: 0,
                x1: w,
                y1: h,
            }
        } else if let Some(r) = dirty {
            r
        } else {
            return;
        };
        let (rw, rh) = ((r.x1 - r.x0) as usize, (r.y1 - r.y0) as usize);
        let image = ColorImage::new([rw, rh], display_pixels(img, r));
        self.uploaded = rw * rh * 4;
        ctx.request_repaint();
        match &mut self.texture {
            Some(t) if !full => t.set_partial(
                [r.x0 as usize, r.y0 as usize],
                image,
                TextureOptions::NEAREST,
            ),
            Some(t) => t.set(image, TextureOptions::NEAREST),
            None => {
                self.texture =
                    Some(ctx.load_texture("paint canvas", image, TextureOptions::NEAREST));
            }
        }
    }
}

/// What the display shows of rectangle `r`: each index through the CLUT
/// (one table lookup a pixel; a CLUT change costs just this).
#[must_use]
pub fn display_pixels(
    img: &txtmp_core::colormap::Indexed8,
    r: super::canvas::Rect,
) -> Vec<Color32> {
    let lut: [Color32; 256] = std::array::from_fn(|k| {
        let [cr, cg, cb] = img.clut[k];
        Color32::from_rgb(cr, cg, cb)
    });
    let w = img.width() as usize;
    let mut out = Vec::with_capacity(r.area() as usize);
    for y in r.y0 as usize..r.y1 as usize {
        let row = &img.index()[y * w + r.x0 as usize..y * w + r.x1 as usize];
        out.extend(row.iter().map(|&i| lut[usize::from(i)]));
    }
    out
}

/// A square icon button painted by `draw`, with an accessible name.
fn icon(
    ui: &mut Ui,
    name: &str,
    tooltip: &str,
    selected: bool,
    draw: impl FnOnce(&egui::Painter, Rect),
) -> bool {
    let (rect, response) = ui.allocate_exact_size(Vec2::splat(30.0), Sense::click());
    response.widget_info(|| egui::WidgetInfo::selected(Role::Button, true, selected, name));
    let visuals = ui.style().interact_selectable(&response, selected);
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, visuals.weak_bg_fill);
    draw(&painter, rect.shrink(6.0));
    response.on_hover_text(tooltip).clicked()
}

fn draw_tool(tool: Tool, p: &egui::Painter, r: Rect) {
    let ink = Stroke::new(2.0, Color32::from_gray(230));
    let (a, b, c) = (r.left_top(), r.right_bottom(), r.center());
    match tool {
        Tool::Pen => {
            p.line_segment([r.right_top(), r.left_bottom() + Vec2::new(4.0, -4.0)], ink);
            p.circle_filled(
                r.left_bottom() + Vec2::new(3.0, -3.0),
                2.5,
                Color32::from_gray(230),
            );
        }
        Tool::Duster => {
            let block = Rect::from_center_size(c, Vec2::new(r.width(), r.height() * 0.5));
            p.rect_stroke(block, 2.0, ink, egui::StrokeKind::Inside);
            p.line_segment([block.center_top(), block.center_bottom()], ink);
        }
        Tool::Fill => {
            let bucket = Rect::from_min_max(a + Vec2::new(0.0, 6.0), b - Vec2::new(6.0, 0.0));
            p.rect_stroke(bucket, 2.0, ink, egui::StrokeKind::Inside);
            p.circle_filled(
                b - Vec2::new(2.0, 4.0),
                2.5,
                Color32::from_rgb(90, 170, 255),
            );
        }
        Tool::Scissors => {
            p.circle_stroke(r.left_bottom() + Vec2::new(3.0, -3.0), 3.0, ink);
            p.circle_stroke(r.right_bottom() - Vec2::new(3.0, 3.0), 3.0, ink);
            p.line_segment([r.left_top(), r.right_bottom() - Vec2::new(5.0, 5.0)], ink);
            p.line_segment([r.right_top(), r.left_bottom() + Vec2::new(5.0, -5.0)], ink);
        }
        Tool::Paste => {
            p.rect_stroke(
                r.shrink2(Vec2::new(2.0, 0.0)),
                2.0,
                ink,
                egui::StrokeKind::Inside,
            );
            p.rect_filled(
                Rect::from_center_size(r.center_top(), Vec2::new(8.0, 4.0)),
                1.0,
                Color32::from_gray(230),
            );
        }
        Tool::Picker => {
            p.line_segment([r.right_top() + Vec2::new(-3.0, 3.0), r.left_bottom()], ink);
            p.circle_filled(
                r.right_top() + Vec2::new(-3.0, 3.0),
                4.0,
                Color32::from_gray(230),
            );
        }
    }
}

fn draw_pattern(pattern: Pattern, p: &egui::Painter, r: Rect) {
    // Nine pattern pixels across, each two or more screen pixels.
    let cell = r.width() / 9.0;
    for y in 0..9 {
        for x in 0..9 {
            if pattern.covers(x, y) {
                let min = r.min + Vec2::new(x as f32, y as f32) * cell;
                p.rect_filled(
                    Rect::from_min_size(min, Vec2::splat(cell)),
                    0.0,
                    Color32::from_gray(220),
                );
            }
        }
    }
}

fn slider(ui: &mut Ui, value: &mut u8, label: &str) -> egui::Response {
    let mut v = u32::from(*value);
    let r = ui.add(egui::Slider::new(&mut v, 0..=255).text(label));
    *value = v as u8;
    r
}

/// The horizontal panel; returns a request for the app, if any.
fn top_panel(paint: &mut Paint, ui: &mut Ui) -> Option<Request> {
    let mut request = None;
    ui.horizontal_wrapped(|ui| {
        let slot = paint.brush.index;
        let mut rgb = paint.canvas.clut()[usize::from(slot)];
        let mut changed = false;
        let mut stopped = false;
        for (c, name) in rgb.iter_mut().zip(["R", "G", "B"]) {
            let r = slider(ui, c, name);
            changed |= r.changed();
            stopped |= r.drag_stopped();
        }
        if changed {
            paint.set_entry(rgb);
        }
        if stopped {
            paint.canvas.end();
        }
        slider(ui, &mut paint.brush.index, "CLUT slot")
            .on_hover_text("The index the pen and fill paint; the R, G, B sliders edit its colour");
        if ui
            .button("background")
            .on_hover_text(format!(
                "Make this slot the background the duster and cuts leave (now {})",
                paint.canvas.background
            ))
            .clicked()
        {
            paint.canvas.background = paint.brush.index;
        }
        let swatch = egui::Color32::from_rgb(rgb[0], rgb[1], rgb[2]);
        let (r, _) = ui.allocate_exact_size(Vec2::splat(18.0), Sense::hover());
        ui.painter().rect_filled(r, 2.0, swatch);
    });
    // The 256 swatches, two rows.
    let (strip, response) = ui.allocate_exact_size(
        Vec2::new(ui.available_width().min(768.0), 24.0),
        Sense::click(),
    );
    response.widget_info(|| egui::WidgetInfo::labeled(Role::Button, true, "CLUT swatches"));
    let cell = Vec2::new(strip.width() / 128.0, strip.height() / 2.0);
    for k in 0..256usize {
        let c = paint.canvas.clut()[k];
        let min = strip.min + Vec2::new((k % 128) as f32 * cell.x, (k / 128) as f32 * cell.y);
        ui.painter().rect_filled(
            Rect::from_min_size(min, cell),
            0.0,
            Color32::from_rgb(c[0], c[1], c[2]),
        );
        if k == usize::from(paint.brush.index) {
            ui.painter().rect_stroke(
                Rect::from_min_size(min, cell),
                0.0,
                Stroke::new(1.5, Color32::YELLOW),
                egui::StrokeKind::Inside,
            );
        }
    }
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        let i = ((p.x - strip.min.x) / cell.x).floor() as usize
            + 128 * ((p.y - strip.min.y) / cell.y).floor() as usize;
        paint.brush.index = i.min(255) as u8;
    }
    ui.horizontal_wrapped(|ui| {
        egui::ComboBox::from_label("operation")
            .selected_text(paint.brush.op.name())
            .show_ui(ui, |ui| {
                for op in RasterOp::ALL {
                    ui.selectable_value(&mut paint.brush.op, op, op.name()).on_hover_text(
                        "How the painted index meets the canvas's: the raster operation on the 8-bit indices, as the thesis's colour-mapped display did",
                    );
                }
            })
            .response
            .on_hover_text("COPY, AND, OR, XOR of the painted index with the canvas index (bitwise, on the 8-bit indices)");
        egui::ComboBox::from_label("brush size")
            .selected_text(paint.brush.size.to_string())
            .show_ui(ui, |ui| {
                for s in SIZES {
                    ui.selectable_value(&mut paint.brush.size, s, s.to_string());
                }
            });
        ui.checkbox(&mut paint.brush.wrap, "wrap-around")
            .on_hover_text("Strokes, fills and pastes wrap across the edges; the view shows the neighbouring copies");
        egui::ComboBox::from_label("zoom")
            .selected_text(format!("{}×", paint.zoom))
            .show_ui(ui, |ui| {
                for z in [1.0, 2.0, 4.0, 8.0, 16.0] {
                    ui.selectable_value(&mut paint.zoom, z, format!("{z}×"));
                }
            });
        if ui.add_enabled(paint.canvas.undo_label().is_some(), egui::Button::new("undo")).on_hover_text("Take back the last action (Ctrl+Z)").clicked() {
            paint.canvas.undo();
        }
        if ui.add_enabled(paint.canvas.can_redo(), egui::Button::new("redo")).on_hover_text("Make it again (Ctrl+Shift+Z)").clicked() {
            paint.canvas.redo();
        }
    });
    ui.horizontal_wrapped(|ui| {
        let l = ui.label("file");
        ui.add(egui::TextEdit::singleline(&mut paint.file).desired_width(180.0))
            .labelled_by(l.id)
            .on_hover_text(".txi or indexed .png; load also takes true-colour PNG, JPEG and EXR");
        let path = std::path::PathBuf::from(paint.file.trim());
        if ui.button("save").on_hover_text("Save the canvas (atomically)").clicked() {
            paint.status = match paint.save(&path) {
                Ok(()) => format!("Saved {}", path.display()),
                Err(e) => format!("Not saved: {e}"),
            };
        }
        if ui.button("load").on_hover_text("Load into the canvas; true colour is quantized adaptively").clicked() {
            paint.status = match paint.load(&path) {
                Ok(()) => match paint.psnr {
                    Some(p) => format!("Loaded {} (quantized: PSNR {p:.1} dB)", path.display()),
                    None => format!("Loaded {}", path.display()),
                },
                Err(e) => format!("Not loaded: {e}"),
            };
        }
        ui.label("new canvas");
        ui.add(egui::DragValue::new(&mut paint.new_size[0]).range(1..=8192))
            .on_hover_text("width of a new canvas");
        ui.add(egui::DragValue::new(&mut paint.new_size[1]).range(1..=8192))
            .on_hover_text("height of a new canvas");
        if ui
            .button("new")
            .on_hover_text("A blank canvas of this size (asks first if this one is unsaved)")
            .clicked()
        {
            paint.wants_new = true;
        }
        egui::ComboBox::from_label("dither")
            .selected_text(paint.dither.name())
            .show_ui(ui, |ui| {
                for &n in txtmp_core::scene::Dither::NAMES {
                    if let Some(d) = txtmp_core::scene::Dither::from_name(n) {
                        ui.selectable_value(&mut paint.dither, d, n);
                    }
                }
            });
        if ui
            .button("preintegrate")
            .on_hover_text("Build the summed-area table of the canvas (or the selection) and map it onto the selected model for T-MAP")
            .clicked()
        {
            request = Some(Request::Preintegrate {
                selection: paint.selection.is_some(),
            });
        }
        let (r, _) = ui.allocate_exact_size(Vec2::splat(22.0), Sense::hover());
        draw_pattern(paint.brush.pattern, &ui.painter_at(r), r);
    });
    egui::CollapsingHeader::new("generate").show(ui, |ui| generator(paint, ui));
    request
}

fn generator(paint: &mut Paint, ui: &mut Ui) {
    let names = [
        "checker",
        "stripes",
        "zone plate",
        "noise",
        "turbulence",
        "marble",
        "wood",
    ];
    let current = match paint.generator {
        Generator::Checker { .. } => 0,
        Generator::Stripes { .. } => 1,
        Generator::Zoneplate => 2,
        Generator::Noise {
            turbulence: false, ..
        } => 3,
        Generator::Noise { .. } => 4,
        Generator::Marble { .. } => 5,
        Generator::Wood { .. } => 6,
    };
    let mut pick = current;
    egui::ComboBox::from_label("texture")
        .selected_text(names[current])
        .show_ui(ui, |ui| {
            for (k, n) in names.iter().enumerate() {
                ui.selectable_value(&mut pick, k, *n);
            }
        });
    if pick != current {
        paint.generator = match pick {
            0 => Generator::Checker { checks: 8 },
            1 => Generator::Stripes {
                period: 16.0,
                angle_deg: 30.0,
            },
            2 => Generator::Zoneplate,
            3 | 4 => Generator::Noise {
                scale: 4.0,
                octaves: 5,
                turbulence: pick == 4,
                seed: 1,
            },
            5 => Generator::Marble {
                veins: 4.0,
                strength: 3.0,
                seed: 1,
            },
            _ => Generator::Wood {
                rings: 6.0,
                strength: 0.8,
                seed: 1,
            },
        };
    }
    match &mut paint.generator {
        Generator::Checker { checks } => {
            ui.add(egui::Slider::new(checks, 1..=64).text("checks"));
        }
        Generator::Stripes { period, angle_deg } => {
            ui.add(egui::Slider::new(period, 2.0..=256.0).text("period"));
            ui.add(egui::Slider::new(angle_deg, 0.0..=180.0).text("angle"));
        }
        Generator::Zoneplate => {}
        Generator::Noise {
            scale,
            octaves,
            seed,
            ..
        } => {
            ui.add(egui::Slider::new(scale, 1.0..=64.0).text("scale"));
            ui.add(egui::Slider::new(octaves, 1..=8).text("octaves"));
            ui.add(egui::Slider::new(seed, 0..=999).text("seed"));
        }
        Generator::Marble {
            veins,
            strength,
            seed,
        } => {
            ui.add(egui::Slider::new(veins, 1.0..=32.0).text("veins"));
            ui.add(egui::Slider::new(strength, 0.0..=10.0).text("strength"));
            ui.add(egui::Slider::new(seed, 0..=999).text("seed"));
        }
        Generator::Wood {
            rings,
            strength,
            seed,
        } => {
            ui.add(egui::Slider::new(rings, 1.0..=32.0).text("rings"));
            ui.add(egui::Slider::new(strength, 0.0..=4.0).text("strength"));
            ui.add(egui::Slider::new(seed, 0..=999).text("seed"));
        }
    }
    if ui.button("write into the canvas").clicked() {
        paint.generate();
    }
}

fn tool_panel(paint: &mut Paint, ui: &mut Ui) {
    // Tools in one column, patterns in the next: short enough for the
    // window to fit a 1280×800 screen.
    ui.vertical(|ui| {
        ui.set_max_width(32.0);
        for tool in Tool::ALL {
            let tip = format!("{} ({})", tool.tooltip(), tool.key().name());
            if icon(ui, tool.name(), &tip, paint.tool == tool, |p, r| {
                draw_tool(tool, p, r)
            }) {
                paint.tool = tool;
            }
        }
    });
    ui.vertical(|ui| {
        ui.set_max_width(32.0);
        for pattern in Pattern::ALL {
            let tip = format!("Pattern: {}", pattern.name());
            if icon(
                ui,
                pattern.name(),
                &tip,
                paint.brush.pattern == pattern,
                |p, r| {
                    draw_pattern(pattern, p, r);
                },
            ) {
                paint.brush.pattern = pattern;
            }
        }
    });
}

fn canvas(paint: &mut Paint, view: &mut PaintView, ui: &mut Ui) {
    let (w, h) = (paint.canvas.width() as f32, paint.canvas.height() as f32);
    let zoom = paint.zoom;
    egui::ScrollArea::both()
        .auto_shrink(false)
        .max_width(560.0)
        .max_height(360.0)
        .show(ui, |ui| {
            // In wrap-around mode the neighbouring copies show around it.
            let margin = if paint.brush.wrap {
                Vec2::new(w, h) * zoom * 0.25
            } else {
                Vec2::ZERO
            };
            let (outer, response) = ui.allocate_exact_size(
                Vec2::new(w, h) * zoom + 2.0 * margin,
                Sense::click_and_drag(),
            );
            response.widget_info(|| egui::WidgetInfo::labeled(Role::Canvas, true, "paint canvas"));
            let rect = Rect::from_min_size(outer.min + margin, Vec2::new(w, h) * zoom);
            view.rect = Some(rect);
            let painter = ui.painter_at(outer);
            if let Some(t) = &view.texture {
                let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
                let copies: &[(f32, f32)] = if paint.brush.wrap {
                    &[
                        (-1.0, -1.0),
                        (0.0, -1.0),
                        (1.0, -1.0),
                        (-1.0, 0.0),
                        (0.0, 0.0),
                        (1.0, 0.0),
                        (-1.0, 1.0),
                        (0.0, 1.0),
                        (1.0, 1.0),
                    ]
                } else {
                    &[(0.0, 0.0)]
                };
                for &(dx, dy) in copies {
                    let tint = if (dx, dy) == (0.0, 0.0) {
                        Color32::WHITE
                    } else {
                        Color32::from_gray(150)
                    };
                    painter.image(
                        t.id(),
                        rect.translate(Vec2::new(dx * rect.width(), dy * rect.height())),
                        uv,
                        tint,
                    );
                }
            }
            if zoom >= 8.0 {
                let stroke = Stroke::new(1.0, Color32::from_black_alpha(60));
                for x in 0..=paint.canvas.width() {
                    painter.vline(rect.left() + x as f32 * zoom, rect.y_range(), stroke);
                }
                for y in 0..=paint.canvas.height() {
                    painter.hline(rect.x_range(), rect.top() + y as f32 * zoom, stroke);
                }
            }
            if let Some(s) = paint.selection {
                let d = paint.moving.unwrap_or([0, 0]);
                let sel = Rect::from_min_max(
                    rect.min
                        + Vec2::new(s.x0 as f32 + d[0] as f32, s.y0 as f32 + d[1] as f32) * zoom,
                    rect.min
                        + Vec2::new(s.x1 as f32 + d[0] as f32, s.y1 as f32 + d[1] as f32) * zoom,
                );
                // Marching ants: a dashed outline whose phase moves with time.
                let t = ui.input(|i| i.time) as f32;
                let corners = [
                    sel.left_top(),
                    sel.right_top(),
                    sel.right_bottom(),
                    sel.left_bottom(),
                    sel.left_top(),
                ];
                // Black under white dashes: visible on any canvas.
                painter.add(egui::Shape::line(
                    corners.to_vec(),
                    Stroke::new(1.5, Color32::BLACK),
                ));
                let ants = egui::Shape::dashed_line_with_offset(
                    &corners,
                    Stroke::new(1.5, Color32::WHITE),
                    &[4.0],
                    &[4.0],
                    (t * 8.0) % 8.0,
                );
                painter.extend(ants);
                ui.ctx()
                    .request_repaint_after(std::time::Duration::from_millis(100));
            }
            let to_canvas = |p: Pos2| {
                let q = (p - rect.min) / zoom;
                [q.x, q.y]
            };
            let alt = ui.input(|i| i.modifiers.alt);
            if response.drag_started() {
                let origin = ui
                    .input(|i| i.pointer.press_origin())
                    .or(response.interact_pointer_pos());
                if let Some(o) = origin {
                    paint.press(to_canvas(o), alt);
                }
            }
            if response.dragged()
                && let Some(p) = response.interact_pointer_pos()
            {
                paint.drag(to_canvas(p));
            }
            if response.drag_stopped()
                && let Some(p) = response.interact_pointer_pos()
            {
                paint.release(to_canvas(p));
            }
            if response.clicked()
                && let Some(p) = response.interact_pointer_pos()
            {
                paint.press(to_canvas(p), alt);
                paint.release(to_canvas(p));
            }
            if response.hovered() {
                ui.input(|i| {
                    for tool in Tool::ALL {
                        if i.key_pressed(tool.key()) && i.modifiers.is_none() {
                            paint.tool = tool;
                        }
                    }
                });
            }
        });
}

/// The paint keys: undo, redo, cut, copy, paste and Escape, taken from
/// the input before the app sees them (the caller checks the pointer is
/// over the window).
pub fn shortcuts(paint: &mut Paint, ctx: &egui::Context) {
    use egui::{Key, KeyboardShortcut, Modifiers};
    let cmd = |k| KeyboardShortcut::new(Modifiers::COMMAND, k);
    let shift = |k| KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), k);
    ctx.input_mut(|i| {
        if i.consume_shortcut(&shift(Key::Z)) {
            paint.canvas.redo();
        } else if i.consume_shortcut(&cmd(Key::Z)) {
            paint.canvas.undo();
        }
        if i.consume_shortcut(&cmd(Key::X)) {
            paint.cut();
        }
        if i.consume_shortcut(&cmd(Key::C)) {
            paint.copy();
        }
        if i.consume_shortcut(&cmd(Key::V)) && paint.clipboard.is_some() {
            paint.tool = Tool::Paste;
        }
        if i.key_pressed(Key::Escape) {
            paint.cancel();
        }
    });
}

/// The window's contents; returns a request for the app, if any.
pub fn show(paint: &mut Paint, view: &mut PaintView, ui: &mut Ui) -> Option<Request> {
    let request = top_panel(paint, ui);
    ui.separator();
    ui.horizontal_top(|ui| {
        tool_panel(paint, ui);
        // A gap, not a separator: a vertical separator takes all the
        // height it is offered and would grow the window to the screen.
        ui.add_space(8.0);
        canvas(paint, view, ui);
    });
    view.update(ui.ctx(), paint);
    ui.label(format!(
        "{} × {}, {}{}",
        paint.canvas.width(),
        paint.canvas.height(),
        if paint.is_dirty() { "unsaved" } else { "saved" },
        if paint.status.is_empty() {
            String::new()
        } else {
            format!(" — {}", paint.status)
        }
    ));
    request
}
