//! `txtmp-gui`: the desktop app. Until the panel, canvas and paint brush of
//! thesis Appendix A are built, it opens on the default scene and shows it
//! rendered, with its models' sizes. `txtmp-gui SCENE.toml` opens another
//! scene.

use eframe::egui;
use txtmp_core::{Control, Renderer, Scene};

struct App {
    /// Scene name, or why the default scene is shown instead.
    status: String,
    /// One line per model.
    models: Vec<String>,
    /// The rendered frame, or the error that prevented it.
    frame: Result<egui::ColorImage, String>,
    texture: Option<egui::TextureHandle>,
}

impl App {
    fn new(path: Option<std::path::PathBuf>) -> Self {
        let (scene, status) = match path {
            None => (Scene::default_scene(), "the default scene".to_owned()),
            Some(p) => match Scene::from_file(&p) {
                Ok(s) => (s, p.display().to_string()),
                Err(e) => (Scene::default_scene(), format!("the default scene ({e})")),
            },
        };
        let models = scene
            .models
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let name = m.name.clone().unwrap_or_else(|| format!("model {k}"));
                format!("{name}: {}", m.model.geometry.kind())
            })
            .collect();
        Self {
            status,
            models,
            frame: render(&scene),
            texture: None,
        }
    }
}

fn render(scene: &Scene) -> Result<egui::ColorImage, String> {
    let renderer = Renderer::new(0);
    let prepared = renderer.prepare(scene).map_err(|e| e.to_string())?;
    let mut target = prepared.new_target().map_err(|e| e.to_string())?;
    renderer
        .render(&prepared, &mut target, &Control::default())
        .map_err(|e| e.to_string())?;
    let size = [target.width() as usize, target.height() as usize];
    Ok(egui::ColorImage::from_rgb(size, target.rgb_bytes()))
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::top("header").show(ui, |ui| {
            ui.heading("txtmp");
            ui.label(
                "Texture mapping on geometrical models. The full app (panel, canvas, paint \
                 brush) is under construction; this is a render of:",
            );
            ui.label(&self.status);
            for line in &self.models {
                ui.label(line);
            }
        });
        egui::CentralPanel::default().show(ui, |ui| match &self.frame {
            Ok(image) => {
                let texture = self.texture.get_or_insert_with(|| {
                    ui.ctx()
                        .load_texture("frame", image.clone(), egui::TextureOptions::NEAREST)
                });
                ui.image((texture.id(), texture.size_vec2()));
            }
            Err(e) => {
                ui.colored_label(egui::Color32::LIGHT_RED, e);
            }
        });
    }
}

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("txtmp")
            .with_inner_size([900.0, 700.0]),
        ..Default::default()
    };
    let path = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    eframe::run_native(
        "txtmp",
        options,
        Box::new(|_cc| Ok(Box::new(App::new(path)))),
    )
}
