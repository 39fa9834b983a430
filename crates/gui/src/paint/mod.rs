//! The paint brush (thesis §2.2, A.3): an 8-bit indexed canvas and its
//! tools, without egui. `canvas.rs` holds the image, its CLUT and the
//! tile-delta undo; `pattern.rs` the patterns and raster operations;
//! `stroke.rs` the pen and duster (tiny-skia); `fill.rs` the flood fill;
//! `select.rs` the scissors; `generate.rs` the mathematical textures;
//! `file.rs` the files; `ui.rs` the window. [`Paint`] is what the window
//! drives: pointer presses, drags and releases in canvas coordinates.

pub mod canvas;
pub mod file;
pub mod fill;
pub mod generate;
pub mod pattern;
pub mod select;
pub mod stroke;
pub mod ui;

use std::path::Path;
use std::sync::Arc;

use txtmp_core::scene::{Dither, TextureSource};
use txtmp_core::texture::Texture;

use canvas::{Canvas, Rect};
use generate::Generator;
use pattern::{Pattern, RasterOp};
use select::Clip;
use stroke::Brush;

/// A tool of the vertical panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tool {
    /// Paints the pattern with the current index.
    Pen,
    /// Erases to the background index.
    Duster,
    /// Fills the region of equal index under the cursor.
    Fill,
    /// Selects a rectangle; dragging inside it moves it.
    Scissors,
    /// Pastes the clipboard where clicked, as often as clicked.
    Paste,
    /// Picks the index under the cursor as the current one.
    Picker,
}

impl Tool {
    /// Every tool, in the panel's order.
    pub const ALL: [Tool; 6] = [
        Tool::Pen,
        Tool::Duster,
        Tool::Fill,
        Tool::Scissors,
        Tool::Paste,
        Tool::Picker,
    ];

    /// Its name (the accessibility tree's too).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Tool::Pen => "pen",
            Tool::Duster => "duster",
            Tool::Fill => "flood fill",
            Tool::Scissors => "scissors",
            Tool::Paste => "paste",
            Tool::Picker => "picker",
        }
    }

    /// Its key (no modifier; while the canvas has the pointer).
    #[must_use]
    pub fn key(self) -> eframe::egui::Key {
        use eframe::egui::Key;
        match self {
            Tool::Pen => Key::P,
            Tool::Duster => Key::D,
            Tool::Fill => Key::F,
            Tool::Scissors => Key::S,
            Tool::Paste => Key::V,
            Tool::Picker => Key::I,
        }
    }

    /// What it does.
    #[must_use]
    pub fn tooltip(self) -> &'static str {
        match self {
            Tool::Pen => {
                "Pen: paints the pattern in the current index at the brush size, through the operation"
            }
            Tool::Duster => "Duster: erases to the background index",
            Tool::Fill => {
                "Flood fill: the 4-connected region of the index under the cursor, through the operation"
            }
            Tool::Scissors => {
                "Scissors: drag a rectangle to select; drag inside it to move it; Ctrl+X cuts, Ctrl+C copies"
            }
            Tool::Paste => "Paste: each click places the clipboard there (replicates a figure)",
            Tool::Picker => {
                "Picker: the index under the cursor becomes the current one (Alt-click with any tool)"
            }
        }
    }
}

/// The paint brush's state.
pub struct Paint {
    /// The image being painted.
    pub canvas: Canvas,
    /// The tool in hand.
    pub tool: Tool,
    /// Index, size, pattern, operation, wrap-around.
    pub brush: Brush,
    /// The selected rectangle.
    pub selection: Option<Rect>,
    /// What cut and copy took.
    pub clipboard: Option<Clip>,
    /// The file name field.
    pub file: String,
    /// Dithering when a true-colour file is quantized.
    pub dither: Dither,
    /// The PSNR of the last true-colour load.
    pub psnr: Option<f64>,
    /// The generator and its parameters.
    pub generator: Generator,
    /// The last message.
    pub status: String,
    /// Magnification, 1 to 16.
    pub zoom: f32,
    /// The size a new canvas gets.
    pub new_size: [u32; 2],
    /// Set when the user asked for a new canvas (the app asks first if
    /// the canvas is unsaved).
    pub wants_new: bool,
    /// The canvas revision at the last save or load.
    saved: u64,
    /// The pointer's last canvas position during a stroke.
    last: Option<[f32; 2]>,
    /// Where a scissors drag started (a canvas pixel, possibly outside the
    /// canvas), and whether it moves the selection.
    anchor: Option<([i64; 2], bool)>,
    /// The offset a selection is being moved by.
    pub moving: Option<[i64; 2]>,
}

/// The pixel of a canvas position, wherever it is (the view shows the
/// neighbouring copies in wrap-around mode).
fn free(p: [f32; 2]) -> [i64; 2] {
    [p[0].floor() as i64, p[1].floor() as i64]
}

/// Canvas pixel of a canvas position (clamped into the canvas).
fn pixel(canvas: &Canvas, p: [f32; 2]) -> [u32; 2] {
    [
        (p[0].floor().max(0.0) as u32).min(canvas.width() - 1),
        (p[1].floor().max(0.0) as u32).min(canvas.height() - 1),
    ]
}

impl Paint {
    /// A blank `width × height` canvas with the pen in hand.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        let canvas = Canvas::blank(width, height);
        let saved = canvas.revision();
        Self {
            canvas,
            tool: Tool::Pen,
            brush: Brush {
                index: 1,
                size: 4,
                pattern: Pattern::Solid,
                op: RasterOp::Copy,
                wrap: false,
            },
            selection: None,
            clipboard: None,
            file: "texture.txi".into(),
            dither: Dither::Fs,
            psnr: None,
            generator: Generator::Checker { checks: 8 },
            status: String::new(),
            zoom: 1.0,
            new_size: [width, height],
            wants_new: false,
            saved,
            last: None,
            anchor: None,
            moving: None,
        }
    }

    /// A blank canvas of `new_size` in place of this one (its undo history
    /// goes with it); the tools and clipboard stay.
    pub fn new_canvas(&mut self) {
        let [w, h] = self
            .new_size
            .map(|s| s.clamp(1, txtmp_core::limits::MAX_TEXTURE_SIDE));
        self.canvas = Canvas::blank(w, h);
        self.saved = self.canvas.revision();
        self.selection = None;
        self.psnr = None;
        self.status = format!("New {w}×{h} canvas");
    }

    /// Whether there are changes since the last save or load.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.canvas.revision() != self.saved
    }

    /// The pointer goes down at canvas position `p` (pixels, fractional);
    /// `pick` (Alt) picks the index instead of using the tool.
    pub fn press(&mut self, p: [f32; 2], pick: bool) {
        let [x, y] = pixel(&self.canvas, p);
        if pick || self.tool == Tool::Picker {
            self.brush.index = self.canvas.at(x, y);
            self.status = format!("Index {} picked", self.brush.index);
            return;
        }
        match self.tool {
            Tool::Pen | Tool::Duster => {
                self.canvas.begin(self.tool.name());
                self.last = Some(p);
                self.paint_segment(p, p);
            }
            Tool::Fill => {
                self.canvas.begin("flood fill");
                let n = fill::flood(&mut self.canvas, x, y, &self.brush);
                self.canvas.end();
                self.status = format!("Filled {n} pixels");
            }
            Tool::Scissors => {
                let inside = self
                    .selection
                    .is_some_and(|r| select::contains(&self.canvas, r, x, y));
                self.anchor = Some((free(p), inside));
                if inside {
                    self.moving = Some([0, 0]);
                }
            }
            Tool::Paste => {
                if let Some(clip) = &self.clipboard {
                    self.canvas.begin("paste");
                    select::paste(
                        &mut self.canvas,
                        clip,
                        i64::from(x),
                        i64::from(y),
                        self.brush.op,
                        self.brush.wrap,
                    );
                    self.canvas.end();
                } else {
                    self.status = "Nothing to paste: cut or copy a selection first".into();
                }
            }
            Tool::Picker => {}
        }
    }

    /// The pointer moves to `p` with the button down.
    pub fn drag(&mut self, p: [f32; 2]) {
        match self.tool {
            Tool::Pen | Tool::Duster => {
                if let Some(last) = self.last {
                    self.paint_segment(last, p);
                    self.last = Some(p);
                }
            }
            Tool::Scissors => {
                let b = free(p);
                match self.anchor {
                    Some((a, false)) if self.brush.wrap => {
                        self.selection = Some(select::rect_wrapped(&self.canvas, a, b));
                    }
                    Some((a, false)) => {
                        let clamp = |v: [i64; 2]| {
                            pixel(&self.canvas, [v[0] as f32 + 0.5, v[1] as f32 + 0.5])
                        };
                        self.selection = select::rect(&self.canvas, clamp(a), clamp(b));
                    }
                    Some((a, true)) => self.moving = Some([b[0] - a[0], b[1] - a[1]]),
                    None => {}
                }
            }
            _ => {}
        }
    }

    /// The button comes up at `p`.
    pub fn release(&mut self, p: [f32; 2]) {
        self.drag(p);
        match self.tool {
            Tool::Pen | Tool::Duster => {
                self.canvas.end();
                self.last = None;
            }
            Tool::Scissors => {
                if let (Some((_, true)), Some(d), Some(r)) =
                    (self.anchor, self.moving, self.selection)
                {
                    self.move_selection(r, d);
                }
                self.anchor = None;
                self.moving = None;
            }
            _ => {}
        }
    }

    fn paint_segment(&mut self, a: [f32; 2], b: [f32; 2]) {
        if self.tool == Tool::Duster {
            let duster = Brush {
                index: self.canvas.background,
                pattern: Pattern::Solid,
                op: RasterOp::Copy,
                ..self.brush
            };
            stroke::segment(&mut self.canvas, a, b, &duster, duster.index);
        } else {
            let brush = self.brush;
            stroke::segment(&mut self.canvas, a, b, &brush, brush.index);
        }
    }

    fn move_selection(&mut self, r: Rect, d: [i64; 2]) {
        if d == [0, 0] {
            return;
        }
        self.canvas.begin("move");
        let (x, y) = (i64::from(r.x0) + d[0], i64::from(r.y0) + d[1]);
        select::move_to(&mut self.canvas, r, x, y, self.brush.wrap);
        self.canvas.end();
        let (w, h) = (
            i64::from(self.canvas.width()),
            i64::from(self.canvas.height()),
        );
        if self.brush.wrap {
            // The selection follows, round the edges.
            let (nw, nh) = (i64::from(r.x1 - r.x0), i64::from(r.y1 - r.y0));
            let (x0, y0) = (x.rem_euclid(w), y.rem_euclid(h));
            self.selection = Some(Rect {
                x0: x0 as u32,
                y0: y0 as u32,
                x1: (x0 + nw) as u32,
                y1: (y0 + nh) as u32,
            });
            return;
        }
        // The selection follows, clipped to the canvas.
        let clamp = |v: i64, hi: i64| v.clamp(0, hi) as u32;
        self.selection = Some(Rect {
            x0: clamp(x, w),
            y0: clamp(y, h),
            x1: clamp(x + i64::from(r.x1 - r.x0), w),
            y1: clamp(y + i64::from(r.y1 - r.y0), h),
        })
        .filter(|r| r.x0 < r.x1 && r.y0 < r.y1);
    }

    /// Escape: drops the selection or a move under way.
    pub fn cancel(&mut self) {
        self.anchor = None;
        self.moving = None;
        self.selection = None;
    }

    /// Copies the selection to the clipboard.
    pub fn copy(&mut self) -> bool {
        let Some(r) = self.selection else {
            return false;
        };
        self.clipboard = Some(select::copy(&self.canvas, r));
        true
    }

    /// Cuts the selection to the clipboard, leaving the background.
    pub fn cut(&mut self) -> bool {
        let Some(r) = self.selection else {
            return false;
        };
        self.canvas.begin("cut");
        self.clipboard = Some(select::cut(&mut self.canvas, r));
        self.canvas.end();
        true
    }

    /// Sets the current CLUT entry's colour (live: every pixel of that
    /// index changes); a slider drag is one undo step until `end`.
    pub fn set_entry(&mut self, rgb: [u8; 3]) {
        if !self.canvas.recording() {
            self.canvas.begin("colour");
        }
        self.canvas.set_entry(self.brush.index, rgb);
    }

    /// Writes the generator's texture over the canvas (one undo step).
    pub fn generate(&mut self) {
        let img = self
            .generator
            .image(self.canvas.width(), self.canvas.height());
        self.canvas.replace("generate", &img);
    }

    /// Saves to `path` (`.txi` or indexed `.png`).
    ///
    /// # Errors
    /// As [`file::save`].
    pub fn save(&mut self, path: &Path) -> Result<(), String> {
        self.canvas.end();
        file::save(path, self.canvas.image())?;
        self.saved = self.canvas.revision();
        Ok(())
    }

    /// Loads `path` in place of the canvas (one undo step); a failure
    /// changes nothing.
    ///
    /// # Errors
    /// As [`file::load`].
    pub fn load(&mut self, path: &Path) -> Result<(), String> {
        let loaded = file::load(path, self.dither)?;
        self.canvas.end();
        self.canvas.replace("load", &loaded.image);
        self.psnr = loaded.psnr;
        self.selection = None;
        self.saved = self.canvas.revision();
        Ok(())
    }

    /// The canvas (or the selection) as a texture, in true colour.
    #[must_use]
    pub fn texture(&self, selection_only: bool) -> Texture {
        let img = self.canvas.image();
        let r = self.selection.filter(|_| selection_only).unwrap_or(Rect {
            x0: 0,
            y0: 0,
            x1: img.width(),
            y1: img.height(),
        });
        let clut = img.clut;
        let rgb: Vec<[u8; 3]> = (r.y0..r.y1)
            .flat_map(|y| (r.x0..r.x1).map(move |x| (x, y)))
            .map(|(x, y)| clut[usize::from(self.canvas.at(x, y))])
            .collect();
        Texture::from_top_rows(r.x1 - r.x0, r.y1 - r.y0, &rgb).expect("canvas sizes are valid")
    }

    /// The canvas as a layer's texture source, held in memory.
    #[must_use]
    pub fn source(&self, selection_only: bool) -> TextureSource {
        TextureSource::Memory {
            name: "paint brush".into(),
            texture: Arc::new(self.texture(selection_only)),
        }
    }
}
