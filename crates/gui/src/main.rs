//! `txtmp-gui [SCENE.toml]`: opens the app on a scene, or on the default
//! scene (a checker-mapped superellipsoid).

use eframe::egui;

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("txtmp")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([1024.0, 640.0]),
        ..Default::default()
    };
    let path = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    eframe::run_native(
        "txtmp",
        options,
        Box::new(|_cc| Ok(Box::new(txtmp_gui::App::open(path)))),
    )
}
