//! The paint brush's document: an 8-bit indexed image and its CLUT (the
//! thesis's display, [`Indexed8`]), written through spans that record, the
//! first time an action touches a 64×64 tile, what the tile held — so undo
//! keeps tile deltas, not whole images, within a memory budget — and that
//! grow the dirty rectangle the display re-uploads.

use txtmp_core::colormap::Indexed8;

/// Side of an undo tile, pixels.
pub const TILE: u32 = 64;

/// Memory the undo history may hold, bytes.
pub const UNDO_BUDGET: usize = 256 << 20;

/// The CLUT: 256 RGB entries.
pub type Clut = [[u8; 3]; 256];

/// One undoable action: the tiles it changed and the CLUT before it, each
/// holding the other side's content once undone.
#[derive(Debug)]
struct Action {
    label: String,
    tiles: Vec<(u32, Vec<u8>)>,
    clut: Option<Box<Clut>>,
}

impl Action {
    fn bytes(&self) -> usize {
        self.tiles.iter().map(|(_, t)| t.len()).sum::<usize>()
            + self.clut.as_ref().map_or(0, |_| 768)
    }
}

/// A pixel rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left.
    pub x0: u32,
    /// Top.
    pub y0: u32,
    /// Right, exclusive.
    pub x1: u32,
    /// Bottom, exclusive.
    pub y1: u32,
}

impl Rect {
    fn union(self, o: Rect) -> Rect {
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }

    /// Pixels inside.
    #[must_use]
    pub fn area(self) -> u64 {
        u64::from(self.x1 - self.x0) * u64::from(self.y1 - self.y0)
    }
}

/// The indexed image being painted, with undo.
#[derive(Debug)]
pub struct Canvas {
    image: Indexed8,
    tiles_x: u32,
    /// The index the duster and cuts leave.
    pub background: u8,
    undo: Vec<Action>,
    redo: Vec<Action>,
    held: usize,
    /// The action being recorded, with the tiles it has already saved.
    open: Option<(Action, Vec<bool>)>,
    dirty: Option<Rect>,
    clut_changed: bool,
    revision: u64,
}

impl Canvas {
    /// A canvas of `image`.
    #[must_use]
    pub fn new(image: Indexed8) -> Self {
        let tiles_x = image.width().div_ceil(TILE);
        let full = Rect {
            x0: 0,
            y0: 0,
            x1: image.width(),
            y1: image.height(),
        };
        Self {
            image,
            tiles_x,
            background: 0,
            undo: Vec::new(),
            redo: Vec::new(),
            held: 0,
            open: None,
            dirty: Some(full),
            clut_changed: true,
            revision: 0,
        }
    }

    /// A blank canvas of `width × height` of index 0, with a CLUT whose
    /// entry 0 is white, 1 black, and the rest the uniform palette.
    #[must_use]
    pub fn blank(width: u32, height: u32) -> Self {
        let mut clut = txtmp_core::colormap::uniform_palette();
        clut[0] = [255; 3];
        clut[1] = [0; 3];
        let index = vec![0; width as usize * height as usize];
        Self::new(Indexed8::new(width, height, clut, index).expect("sizes match"))
    }

    /// The image.
    #[must_use]
    pub fn image(&self) -> &Indexed8 {
        &self.image
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.image.width()
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.image.height()
    }

    /// The index at (x, y).
    #[must_use]
    pub fn at(&self, x: u32, y: u32) -> u8 {
        self.image.index()[y as usize * self.width() as usize + x as usize]
    }

    /// A number that changes with every change of the image or CLUT.
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Starts recording an undoable action (ending one still open).
    pub fn begin(&mut self, label: &str) {
        self.end();
        let tiles = (self.tiles_x * self.height().div_ceil(TILE)) as usize;
        self.open = Some((
            Action {
                label: label.to_owned(),
                tiles: Vec::new(),
                clut: None,
            },
            vec![false; tiles],
        ));
    }

    /// Ends the action being recorded, keeping only the tiles it changed;
    /// one that changed nothing leaves no undo step.
    pub fn end(&mut self) {
        let Some((mut action, _)) = self.open.take() else {
            return;
        };
        // Tiles written with what they held already are no change.
        let tiles = std::mem::take(&mut action.tiles);
        action.tiles = tiles
            .into_iter()
            .filter(|(t, old)| *old != self.read_tile(*t))
            .collect();
        if action.clut.as_deref() == Some(&self.image.clut) {
            action.clut = None;
        }
        if action.tiles.is_empty() && action.clut.is_none() {
            return;
        }
        self.redo.clear();
        self.held = self.undo.iter().map(Action::bytes).sum::<usize>() + action.bytes();
        self.undo.push(action);
        while self.held > UNDO_BUDGET && self.undo.len() > 1 {
            self.held -= self.undo.remove(0).bytes();
        }
    }

    /// Whether an action is being recorded.
    #[must_use]
    pub fn recording(&self) -> bool {
        self.open.is_some()
    }

    /// The label undo would take back.
    #[must_use]
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|a| a.label.as_str())
    }

    /// How many actions undo can take back.
    #[must_use]
    pub fn undo_depth(&self) -> usize {
        self.undo.len()
    }

    /// Whether there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Bytes the undo history holds.
    #[must_use]
    pub fn undo_bytes(&self) -> usize {
        self.undo.iter().chain(&self.redo).map(Action::bytes).sum()
    }

    fn tile_rect(&self, tile: u32) -> Rect {
        let (tx, ty) = (tile % self.tiles_x, tile / self.tiles_x);
        Rect {
            x0: tx * TILE,
            y0: ty * TILE,
            x1: ((tx + 1) * TILE).min(self.width()),
            y1: ((ty + 1) * TILE).min(self.height()),
        }
    }

    fn read_tile(&self, tile: u32) -> Vec<u8> {
        let r = self.tile_rect(tile);
        let w = self.width() as usize;
        let mut out = Vec::with_capacity(r.area() as usize);
        for y in r.y0..r.y1 {
            let row = y as usize * w;
            out.extend_from_slice(&self.image.index()[row + r.x0 as usize..row + r.x1 as usize]);
        }
        out
    }

    /// Swaps tile `tile`'s pixels with `data`.
    fn swap_tile(&mut self, tile: u32, data: &mut [u8]) {
        let r = self.tile_rect(tile);
        let w = self.width() as usize;
        let tw = (r.x1 - r.x0) as usize;
        let index = self.image.index_mut();
        for (k, y) in (r.y0..r.y1).enumerate() {
            let row = y as usize * w + r.x0 as usize;
            index[row..row + tw].swap_with_slice(&mut data[k * tw..(k + 1) * tw]);
        }
        self.mark(r);
    }

    fn mark(&mut self, r: Rect) {
        self.dirty = Some(self.dirty.map_or(r, |d| d.union(r)));
        self.revision += 1;
    }

    /// Saves, for undo, the tiles of row `y` from `x0` to `x1` not yet
    /// saved by the open action.
    fn record_span(&mut self, y: u32, x0: u32, x1: u32) {
        let ty = y / TILE;
        for tx in x0 / TILE..=(x1 - 1) / TILE {
            let t = ty * self.tiles_x + tx;
            match &self.open {
                Some((_, seen)) if !seen[t as usize] => {}
                _ => continue,
            }
            let data = self.read_tile(t);
            if let Some((action, seen)) = &mut self.open {
                seen[t as usize] = true;
                action.tiles.push((t, data));
            }
        }
    }

    /// Writes row `y` from `x0` to `x1` (clipped to the canvas): each pixel
    /// becomes `f(x, old index)`. The one way pixels change.
    pub fn write_span(&mut self, y: u32, x0: u32, x1: u32, mut f: impl FnMut(u32, u8) -> u8) {
        let x1 = x1.min(self.width());
        if y >= self.height() || x0 >= x1 {
            return;
        }
        self.record_span(y, x0, x1);
        let row = y as usize * self.width() as usize;
        let index = self.image.index_mut();
        for (x, p) in (x0..x1).zip(&mut index[row + x0 as usize..row + x1 as usize]) {
            *p = f(x, *p);
        }
        self.mark(Rect {
            x0,
            y0: y,
            x1,
            y1: y + 1,
        });
    }

    /// The CLUT.
    #[must_use]
    pub fn clut(&self) -> &Clut {
        &self.image.clut
    }

    /// Sets CLUT entry `slot` (every pixel of that index changes colour).
    pub fn set_entry(&mut self, slot: u8, rgb: [u8; 3]) {
        if self.image.clut[usize::from(slot)] == rgb {
            return;
        }
        if let Some((action, _)) = &mut self.open
            && action.clut.is_none()
        {
            action.clut = Some(Box::new(self.image.clut));
        }
        self.image.clut[usize::from(slot)] = rgb;
        self.clut_changed = true;
        self.revision += 1;
    }

    /// Replaces the whole CLUT (as one change).
    pub fn set_clut(&mut self, clut: &Clut) {
        for (k, &c) in clut.iter().enumerate() {
            self.set_entry(k as u8, c);
        }
    }

    /// Takes back the last action; false if there was none.
    pub fn undo(&mut self) -> bool {
        self.end();
        self.step(true)
    }

    /// Makes the last undone action again; false if there was none.
    pub fn redo(&mut self) -> bool {
        self.end();
        self.step(false)
    }

    fn step(&mut self, back: bool) -> bool {
        let action = if back {
            self.undo.pop()
        } else {
            self.redo.pop()
        };
        let Some(mut action) = action else {
            return false;
        };
        for (t, data) in &mut action.tiles {
            self.swap_tile(*t, data);
        }
        if let Some(clut) = &mut action.clut {
            std::mem::swap(&mut self.image.clut, clut);
            self.clut_changed = true;
            self.revision += 1;
        }
        if back {
            self.redo.push(action);
        } else {
            self.undo.push(action);
        }
        true
    }

    /// The rectangle changed since the last call (and whether the CLUT
    /// changed, which repaints everything), for the display.
    pub fn take_dirty(&mut self) -> (Option<Rect>, bool) {
        (self.dirty.take(), std::mem::take(&mut self.clut_changed))
    }

    /// Replaces the image (a load, a generator), as one undoable action.
    pub fn replace(&mut self, label: &str, image: &Indexed8) {
        if (image.width(), image.height()) != (self.width(), self.height()) {
            *self = Self::new(image.clone());
            return;
        }
        self.begin(label);
        self.set_clut(&image.clut);
        let w = self.width() as usize;
        for y in 0..self.height() {
            let src = &image.index()[y as usize * w..(y as usize + 1) * w];
            self.write_span(y, 0, self.width(), |x, _| src[x as usize]);
        }
        self.end();
    }
}
