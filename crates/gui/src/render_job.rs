//! T-MAP in the background: a thread prepares and renders the scene with
//! the core's progress counter and cancel flag, then maps the frame to the
//! 8-bit colormap when the scene asks for it, so the canvas shows what the
//! thesis's display would. The UI polls; it never waits.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::{Duration, Instant};

use txtmp_core::colormap::display;
use txtmp_core::render::BAND_ROWS;
use txtmp_core::view::View;
use txtmp_core::{Control, RenderStats, Renderer, Scene, Target};

/// A finished render.
pub struct Rendered {
    /// The frame as rendered (true colour, with depth).
    pub target: Target,
    /// The view it was rendered with.
    pub view: View,
    /// What the canvas shows: the frame, or its colormapped display.
    pub shown: Vec<[u8; 3]>,
    /// The colormapped image, when the scene uses a colormap.
    pub indexed: Option<txtmp_core::colormap::Indexed8>,
    /// The core's counts.
    pub stats: RenderStats,
    /// Wall time of prepare and render.
    pub time: Duration,
}

/// A render under way.
pub struct RenderJob {
    control: Arc<Control>,
    bands: usize,
    started: Instant,
    result: Receiver<Result<Rendered, String>>,
}

impl RenderJob {
    /// Starts rendering `scene` on a thread of its own (with a renderer on
    /// every core).
    #[must_use]
    pub fn start(scene: Scene) -> Self {
        let control = Arc::new(Control::default());
        let bands = scene.output.size[1].div_ceil(BAND_ROWS) as usize;
        let (send, result) = channel();
        let shared = Arc::clone(&control);
        std::thread::spawn(move || {
            let _ = send.send(run(&scene, &shared));
        });
        Self {
            control,
            bands,
            started: Instant::now(),
            result,
        }
    }

    /// Fraction of the frame's bands done, in [0, 1].
    #[must_use]
    pub fn progress(&self) -> f32 {
        let done = self
            .control
            .bands_done
            .load(std::sync::atomic::Ordering::Relaxed);
        (done as f32 / self.bands.max(1) as f32).min(1.0)
    }

    /// Time since the start.
    #[must_use]
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// Asks the render to stop (it ends at the next band).
    pub fn cancel(&self) {
        self.control
            .cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// The result, once there is one.
    pub fn poll(&mut self) -> Option<Result<Rendered, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err("the render thread stopped".into())),
        }
    }

    /// Waits for the result (tests and the batch path).
    pub fn wait(self) -> Result<Rendered, String> {
        self.result
            .recv()
            .unwrap_or_else(|_| Err("the render thread stopped".into()))
    }
}

fn run(scene: &Scene, control: &Control) -> Result<Rendered, String> {
    let started = Instant::now();
    let renderer = Renderer::new(0);
    let prepared = renderer.prepare(scene).map_err(|e| e.to_string())?;
    let mut target = prepared.new_target().map_err(|e| e.to_string())?;
    let stats = renderer
        .render(&prepared, &mut target, control)
        .map_err(|e| e.to_string())?;
    let indexed = if stats.cancelled {
        None
    } else {
        display(&target, scene.render.colormap, scene.render.dither)
    };
    let shown = indexed
        .as_ref()
        .map_or_else(|| target.color().to_vec(), |i| i.to_rgb());
    Ok(Rendered {
        view: *prepared.view(),
        target,
        shown,
        indexed,
        stats,
        time: started.elapsed(),
    })
}
