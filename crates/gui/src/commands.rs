//! Every action of the app, once: its label (the thesis's panel names),
//! keyboard shortcut and tooltip. Panel buttons, the menu and the keyboard
//! all dispatch a [`Command`] to `App::run`.

use eframe::egui::{Key, KeyboardShortcut, Modifiers};

/// An action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Command {
    /// Redraw the canvas (and render again if it showed a T-MAP).
    Redisplay,
    /// Save the scene or model under MODEL FILE NAME.
    Save,
    /// Choose a file and save there.
    SaveAs,
    /// Load the scene or model named in MODEL FILE NAME.
    Load,
    /// Choose a file and load it.
    Open,
    /// Discard every model.
    Clear,
    /// Render the textured image in the background.
    TMap,
    /// Stop the render under way.
    CancelRender,
    /// Save the canvas as PNG, EXR or `.txi`.
    SaveScreen,
    /// Open the surface-parameter window.
    SetSPars,
    /// Open the view-reference-point window.
    ViewRefPnt,
    /// Grid lines and snapping on or off.
    GridToggle,
    /// The next grid size of 2, 4, 8, 16, 32.
    GridSize,
    /// Open the transformation window.
    Transformations,
    /// Open the paint brush.
    Paint,
    /// Take back the last edit.
    Undo,
    /// Make the last undone edit again.
    Redo,
    /// Perspective or axonometric.
    Projection,
    /// Shading on or off.
    Shading,
    /// Phong's per-pixel light on or off (Gouraud's vertices otherwise).
    Phong,
    /// A bump layer of the named texture on the selected model.
    AddBumpLayer,
    /// Leave the app.
    Quit,
}

const fn ctrl(key: Key) -> Option<KeyboardShortcut> {
    Some(KeyboardShortcut::new(Modifiers::COMMAND, key))
}

const fn ctrl_shift(key: Key) -> Option<KeyboardShortcut> {
    Some(KeyboardShortcut::new(
        Modifiers::COMMAND.plus(Modifiers::SHIFT),
        key,
    ))
}

impl Command {
    /// Every command, in menu order.
    pub const ALL: [Command; 22] = [
        Command::Redisplay,
        Command::Save,
        Command::SaveAs,
        Command::Load,
        Command::Open,
        Command::Clear,
        Command::TMap,
        Command::CancelRender,
        Command::SaveScreen,
        Command::SetSPars,
        Command::ViewRefPnt,
        Command::GridToggle,
        Command::GridSize,
        Command::Transformations,
        Command::Paint,
        Command::Undo,
        Command::Redo,
        Command::Projection,
        Command::Shading,
        Command::Phong,
        Command::AddBumpLayer,
        Command::Quit,
    ];

    /// The label on its button and menu entry.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Command::Redisplay => "REDISPLAY",
            Command::Save => "SAVE",
            Command::SaveAs => "SAVE AS…",
            Command::Load => "LOAD",
            Command::Open => "OPEN…",
            Command::Clear => "CLEAR",
            Command::TMap => "T-MAP",
            Command::CancelRender => "CANCEL",
            Command::SaveScreen => "SAVE-SCREEN",
            Command::SetSPars => "SET S-PARS",
            Command::ViewRefPnt => "VIEW-REF. PNT",
            Command::GridToggle => "GRID ON/OFF",
            Command::GridSize => "GRID SIZE",
            Command::Transformations => "TRANSFORMATIONS",
            Command::Paint => "PAINT",
            Command::Undo => "UNDO",
            Command::Redo => "REDO",
            Command::Projection => "PROJECTION",
            Command::Shading => "SHADING",
            Command::Phong => "PHONG",
            Command::AddBumpLayer => "ADD BUMP LAYER",
            Command::Quit => "QUIT",
        }
    }

    /// Its keyboard shortcut.
    #[must_use]
    pub fn shortcut(self) -> Option<KeyboardShortcut> {
        match self {
            Command::Redisplay => Some(KeyboardShortcut::new(Modifiers::NONE, Key::F5)),
            Command::Save => ctrl(Key::S),
            Command::SaveAs => ctrl_shift(Key::S),
            Command::Load => ctrl(Key::L),
            Command::Open => ctrl(Key::O),
            Command::Clear => ctrl_shift(Key::Delete),
            Command::TMap => ctrl(Key::T),
            Command::CancelRender => Some(KeyboardShortcut::new(Modifiers::NONE, Key::Escape)),
            Command::SaveScreen => ctrl(Key::E),
            Command::SetSPars => ctrl(Key::P),
            Command::ViewRefPnt => ctrl(Key::K),
            Command::GridToggle => ctrl(Key::G),
            Command::GridSize => ctrl_shift(Key::G),
            Command::Transformations => ctrl(Key::M),
            Command::Paint => ctrl(Key::B),
            Command::Undo => ctrl(Key::Z),
            Command::Redo => ctrl_shift(Key::Z),
            Command::Projection => ctrl_shift(Key::P),
            Command::Shading => ctrl_shift(Key::H),
            Command::Phong => ctrl_shift(Key::L),
            Command::AddBumpLayer => ctrl_shift(Key::B),
            Command::Quit => ctrl(Key::Q),
        }
    }

    /// What it does, for its tooltip.
    #[must_use]
    pub fn tooltip(self) -> &'static str {
        match self {
            Command::Redisplay => {
                "Draw the canvas again; after a T-MAP, render the textured image again"
            }
            Command::Save => {
                "Save under MODEL FILE NAME: .toml saves the whole scene, .txm the selected model"
            }
            Command::SaveAs => "Choose a file, then save the scene (.toml) or the model (.txm)",
            Command::Load => {
                "Load MODEL FILE NAME: a scene (.toml) replaces the document, a model (.txm) the selected model"
            }
            Command::Open => "Choose a scene (.toml) or model (.txm) file to load",
            Command::Clear => "Discard every model and start an empty scene",
            Command::TMap => {
                "Render the textured image with the current filter, in the background; \
                 with a TRANSPARENCY above 0 a new layer goes over the previous one"
            }
            Command::CancelRender => "Stop the render under way",
            Command::SaveScreen => "Save the canvas as shown: PNG, EXR or the thesis's .txi",
            Command::SetSPars => {
                "Surface parameters: superquadric exponents and coefficients, control and \
                 generated points, B-spline orders, initial location"
            }
            Command::ViewRefPnt => {
                "Move the viewer: x and y of the view reference point; z follows the Z slider"
            }
            Command::GridToggle => "Show grid lines and snap points to them, or not",
            Command::GridSize => "Grid spacing in pixels: 2, 4, 8, 16, 32",
            Command::Transformations => {
                "Translate, rotate about a vector by an angle, or scale the selected model"
            }
            Command::Paint => "Open the paint brush to make a texture",
            Command::Undo => "Take back the last edit",
            Command::Redo => "Make the last undone edit again",
            Command::Projection => "Switch between perspective and axonometric projection",
            Command::Shading => "Turn shading (the light) on or off",
            Command::Phong => {
                "Light every pixel from the interpolated normal (Phong, sharp highlights); off, light the vertices and interpolate (Gouraud)"
            }
            Command::AddBumpLayer => {
                "Add a bump layer of the texture named above to the selected model: its brightness becomes a height that tilts the normal"
            }
            Command::Quit => "Leave txtmp (asks first if there are unsaved changes)",
        }
    }

    /// The tooltip with the shortcut, as `ctx.format_shortcut` spells it.
    #[must_use]
    pub fn hint(self, ctx: &eframe::egui::Context) -> String {
        match self.shortcut() {
            Some(s) => format!("{} ({})", self.tooltip(), ctx.format_shortcut(&s)),
            None => self.tooltip().to_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Command;

    #[test]
    fn every_command_has_a_label_tooltip_and_a_shortcut_of_its_own() {
        let mut labels = std::collections::HashSet::new();
        let mut keys = std::collections::HashSet::new();
        for c in Command::ALL {
            assert!(labels.insert(c.label()), "{c:?}: label used twice");
            assert!(c.tooltip().len() > 10, "{c:?}");
            let s = c.shortcut().unwrap_or_else(|| panic!("{c:?}: no shortcut"));
            assert!(
                keys.insert((s.modifiers, s.logical_key)),
                "{c:?}: shortcut used twice"
            );
        }
        assert_eq!(labels.len(), Command::ALL.len());
    }

    #[test]
    fn the_readme_lists_every_command_with_its_shortcut() {
        let readme = include_str!("../../../README.md");
        let app = &readme[readme.find("## The app").expect("an app section")..];
        for c in Command::ALL {
            let s = c.shortcut().unwrap();
            let mut keys = String::new();
            if s.modifiers.command {
                keys.push_str("Ctrl+");
            }
            if s.modifiers.shift {
                keys.push_str("Shift+");
            }
            keys.push_str(s.logical_key.name());
            let row = app
                .lines()
                .find(|l| {
                    l.split('|')
                        .nth(1)
                        .is_some_and(|first| first.contains(c.label().trim_end_matches('…')))
                })
                .unwrap_or_else(|| panic!("README: no row for {}", c.label()));
            assert!(
                row.contains(&keys),
                "README: {} should show {keys}: {row}",
                c.label()
            );
        }
    }
}
