//! SAVE-SCREEN: the canvas as shown — the last T-MAP (as the 8-bit
//! display shows it, when a colormap is on) or the wireframe — as PNG,
//! EXR or the thesis's `.txi`, written atomically.

use std::path::Path;

use txtmp_core::colormap::{quantize, write_indexed};
use txtmp_core::render::write::write_frame;
use txtmp_core::scene::{Colormap, Dither};

use crate::app::App;

/// Saves what the canvas shows to `path`, by its extension.
///
/// # Errors
/// Nothing drawn yet, an unknown extension, or a write failure.
pub fn save(app: &App, path: &Path) -> Result<(), String> {
    let txi = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("txi"));
    let (target, view, indexed) = match (&app.shown, app.shows_render()) {
        (Some(s), true) => (
            &s.rendered.target,
            s.rendered.view,
            s.rendered.indexed.as_ref(),
        ),
        _ => {
            let target = app.canvas.wire.target().ok_or("nothing is drawn yet")?;
            let view = app.canvas.view.ok_or("nothing is drawn yet")?;
            (target, view, None)
        }
    };
    if txi {
        // The frame as the 8-bit display holds it: its own colormap, or an
        // adaptive one chosen for it.
        let img = match indexed {
            Some(i) => i.clone(),
            None => quantize(
                target.width(),
                target.height(),
                target.color(),
                Colormap::Adaptive,
                Dither::None,
                256,
            ),
        };
        return write_indexed(path, &img).map_err(|e| e.to_string());
    }
    match indexed {
        // A PNG or EXR of the colormapped display: the colours shown.
        Some(i) => {
            let mut shown = target.clone();
            shown.color_mut().copy_from_slice(&i.to_rgb());
            write_frame(path, &shown, &view)
        }
        None => write_frame(path, target, &view),
    }
    .map_err(|e| e.to_string())
}
