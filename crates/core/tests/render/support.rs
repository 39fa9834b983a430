//! Building scenes and rendering them in tests.

/// The workspace root, where `examples/` lives.
pub const WORKSPACE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

use std::path::{Path, PathBuf};

use txtmp_core::glam::DVec3;
use txtmp_core::{Control, RenderStats, Renderer, Scene, Target};

/// A scene from TOML text (paths relative to the workspace).
pub fn scene(text: &str) -> Scene {
    Scene::from_toml(text, Path::new("test.toml"), Path::new(WORKSPACE))
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// A one-model scene: `model` is the body of a `[[model]]` table, `camera`
/// of `[camera]`, `render` of `[render]`.
pub fn one_model(size: [u32; 2], camera: &str, render: &str, model: &str) -> Scene {
    scene(&format!(
        "[output]\nsize = [{}, {}]\nbackground = [20, 30, 40]\n[camera]\n{camera}\n[render]\n{render}\n[[model]]\n{model}\n",
        size[0], size[1]
    ))
}

/// Renders `scene` on `threads` threads.
pub fn render(scene: &Scene, threads: usize) -> (Target, RenderStats) {
    let r = Renderer::new(threads);
    let p = r.prepare(scene).unwrap_or_else(|e| panic!("{e}"));
    let mut t = p.new_target().unwrap();
    let stats = r.render(&p, &mut t, &Control::default()).unwrap();
    (t, stats)
}

/// Where a failed comparison writes its actual image.
pub fn output_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/output");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Asserts what every buffer of a rendered target guarantees: colour and
/// depth hold one value a pixel, every depth is finite and in [0, 1] (1 at
/// the near plane, 0 where nothing was drawn), and the coverage counts are
/// empty or one a pixel. (Colours are bytes: always in range.)
pub fn assert_finite(t: &Target, what: &str) {
    let n = t.width() as usize * t.height() as usize;
    assert_eq!(t.color().len(), n, "{what}: colour buffer size");
    assert_eq!(t.depth().len(), n, "{what}: depth buffer size");
    assert!(
        t.coverage().is_empty() || t.coverage().len() == n,
        "{what}: coverage buffer size {}",
        t.coverage().len()
    );
    if let Some((i, d)) = t
        .depth()
        .iter()
        .enumerate()
        .find(|(_, d)| !(0.0..=1.0).contains(*d))
    {
        panic!("{what}: depth {d} at pixel {i}, outside [0, 1] or not finite");
    }
}

pub const PERSPECTIVE: &str = "eye = [3.0, -4.0, 2.5]\ntarget = [0, 0, 0]\nfov_y_deg = 40";
pub const AXONOMETRIC: &str =
    "projection = \"axonometric\"\nheight = 3.2\neye = [3.0, -4.0, 2.5]\ntarget = [0, 0, 0]";

/// A pinhole camera as the scene file describes it: eye, target, world
/// z up, vertical field of view; or a parallel one of a world height.
pub struct Camera {
    pub eye: DVec3,
    pub forward: DVec3,
    pub right: DVec3,
    pub up: DVec3,
    /// tan(fov/2) for a pinhole; `None` with the parallel height.
    pub tan_half: Option<f64>,
    pub height: f64,
    pub size: [u32; 2],
}

impl Camera {
    pub fn new(
        eye: DVec3,
        target: DVec3,
        fov_deg: Option<f64>,
        height: f64,
        size: [u32; 2],
    ) -> Self {
        let forward = (target - eye).normalize();
        let right = forward.cross(DVec3::Z).normalize();
        Self {
            eye,
            forward,
            right,
            up: right.cross(forward),
            tan_half: fov_deg.map(|f| (f.to_radians() / 2.0).tan()),
            height,
            size,
        }
    }

    pub fn toml(&self) -> String {
        let v = |d: DVec3| format!("[{}, {}, {}]", d.x, d.y, d.z);
        let target = self.eye + self.forward;
        match self.tan_half {
            Some(t) => format!(
                "eye = {}\ntarget = {}\nfov_y_deg = {}",
                v(self.eye),
                v(target),
                (t.atan() * 2.0).to_degrees()
            ),
            None => format!(
                "projection = \"axonometric\"\nheight = {}\neye = {}\ntarget = {}",
                self.height,
                v(self.eye),
                v(target)
            ),
        }
    }

    /// The ray through the centre of pixel (x, y): origin and unit direction.
    pub fn ray(&self, x: u32, y: u32) -> (DVec3, DVec3) {
        let [w, h] = self.size.map(f64::from);
        let nx = (f64::from(x) + 0.5) / w * 2.0 - 1.0;
        let ny = 1.0 - (f64::from(y) + 0.5) / h * 2.0;
        let aspect = w / h;
        match self.tan_half {
            Some(t) => {
                let d = self.forward + self.right * (nx * t * aspect) + self.up * (ny * t);
                (self.eye, d.normalize())
            }
            None => {
                let half = self.height / 2.0;
                let o = self.eye + self.right * (nx * half * aspect) + self.up * (ny * half);
                (o, self.forward)
            }
        }
    }
}
