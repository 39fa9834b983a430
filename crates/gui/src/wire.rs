//! The canvas while editing: the scene's hidden-surface-free wireframe
//! (thesis fig. 3.3) drawn by the core at the canvas size on one thread,
//! into a target kept from frame to frame.

use txtmp_core::scene::Mode;
use txtmp_core::view::View;
use txtmp_core::{Control, Renderer, Result, Scene, Target};

/// Draws wireframes, keeping its renderer and target.
pub struct Wireframe {
    renderer: Renderer,
    target: Option<Target>,
}

impl Default for Wireframe {
    fn default() -> Self {
        Self::new()
    }
}

impl Wireframe {
    /// A wireframe drawer on one thread.
    #[must_use]
    pub fn new() -> Self {
        Self {
            renderer: Renderer::new(1),
            target: None,
        }
    }

    /// Draws `scene` (its layers ignored: no texture is loaded) at `size`
    /// and returns the view it was drawn with.
    ///
    /// # Errors
    /// An invalid model or size, as the core says.
    pub fn draw(&mut self, mut s: Scene, size: [u32; 2]) -> Result<View> {
        for m in &mut s.models {
            m.layers.clear();
        }
        s.output.size = size;
        s.render.mode = Mode::Wireframe;
        let prepared = self.renderer.prepare(&s)?;
        let target = match self.target.take() {
            Some(t) if [t.width(), t.height()] == size => t,
            _ => prepared.new_target()?,
        };
        let target = self.target.insert(target);
        self.renderer
            .render(&prepared, target, &Control::default())?;
        Ok(*prepared.view())
    }

    /// The last wireframe drawn.
    #[must_use]
    pub fn target(&self) -> Option<&Target> {
        self.target.as_ref()
    }
}
