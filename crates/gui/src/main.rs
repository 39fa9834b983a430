//! `txtmp-gui`: the desktop app. Until the panel, canvas and paint brush of
//! thesis Appendix A are built, it opens on the default scene and shows its
//! models as an isometric wireframe with their sizes. `txtmp-gui SCENE.toml`
//! opens another scene.

use eframe::egui;
use txtmp_core::{Mesh, Scene};

struct App {
    models: Vec<(String, Mesh)>,
    status: String,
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
            .filter_map(|(k, m)| {
                let name = m.name.clone().unwrap_or_else(|| format!("model {k}"));
                m.model.world_mesh().ok().map(|mesh| (name, mesh))
            })
            .collect();
        Self { models, status }
    }
}

/// Isometric view of a world point (z up), in units of the model.
fn isometric(p: txtmp_core::glam::Vec3) -> egui::Vec2 {
    let (c, s) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
    egui::vec2((p.x - p.y) * c, -(p.z + (p.x + p.y) * s))
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::top("header").show(ui, |ui| {
            ui.heading("txtmp");
            ui.label(
                "Texture mapping on geometrical models. The full app (panel, canvas, paint \
                 brush) is under construction; this is the geometry of:",
            );
            ui.label(&self.status);
            for (name, mesh) in &self.models {
                ui.label(format!(
                    "{name}: {} vertices, {} triangles",
                    mesh.vertices.len(),
                    mesh.triangle_count()
                ));
            }
        });
        egui::CentralPanel::default().show(ui, |ui| {
            let rect = ui.available_rect_before_wrap();
            let painter = ui.painter_at(rect);
            // Fit the isometric bounds of every vertex into the panel.
            let projected = self
                .models
                .iter()
                .flat_map(|(_, m)| m.vertices.iter().map(|v| isometric(v.position).to_pos2()));
            let bounds = egui::Rect::from_points(&projected.collect::<Vec<_>>());
            let scale = 0.9 * (rect.width() / bounds.width()).min(rect.height() / bounds.height());
            let scale = if scale.is_finite() { scale } else { 1.0 };
            let offset = rect.center() - bounds.center().to_vec2() * scale;
            let stroke = egui::Stroke::new(1.0, egui::Color32::from_gray(200));
            for (_, mesh) in &self.models {
                let at = |i: u32| offset + isometric(mesh.vertices[i as usize].position) * scale;
                for &[a, b, c] in &mesh.triangles {
                    painter.line_segment([at(a), at(b)], stroke);
                    painter.line_segment([at(b), at(c)], stroke);
                }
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
