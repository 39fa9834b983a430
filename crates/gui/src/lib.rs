//! `txtmp-gui`: the desktop app — the thesis's panel (A.1) and canvas
//! (A.2) in egui. The state lives outside egui: [`doc`] is the scene with
//! undo, [`commands`] every action once; the views are [`panel`],
//! [`canvas`] and [`dialogs`]; [`render_job`] runs T-MAP in the background
//! and [`wire`] draws the editing wireframe.

pub mod app;
pub mod canvas;
pub mod commands;
pub mod dialogs;
pub mod doc;
pub mod paint;
pub mod panel;
pub mod params;
pub mod pick;
pub mod render_job;
pub mod screen;
pub mod wire;

pub use app::App;
