//! The real binary under a virtual X server: the window is drawn and its
//! canvas is not blank. Needs `Xvfb` and ImageMagick's `import`; `.ci/run`
//! installs both and runs this with `--ignored`.

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Kills the process when dropped, so a failing test leaves nothing behind.
struct Reaped(Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn screenshot(display: &str) -> Option<image::RgbImage> {
    let out = Command::new("import")
        .args(["-display", display, "-window", "root", "png:-"])
        .stderr(Stdio::null())
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    image::load_from_memory(&out.stdout)
        .ok()
        .map(|i| i.to_rgb8())
}

/// Distinct colours in the rectangle [x0, x1) × [y0, y1).
fn colours(img: &image::RgbImage, x0: u32, x1: u32, y0: u32, y1: u32) -> usize {
    let mut seen = std::collections::HashSet::new();
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            seen.insert(img.get_pixel(x, y).0);
        }
    }
    seen.len()
}

#[test]
#[ignore = "needs Xvfb and ImageMagick's import; .ci/run installs them and runs it with --ignored"]
fn the_app_draws_its_window_and_canvas_under_xvfb() {
    let display = format!(":{}", 50 + std::process::id() % 200);
    let _xvfb = Reaped(
        Command::new("Xvfb")
            .args([
                display.as_str(),
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb is not installed (apt-get install xvfb)"),
    );
    std::thread::sleep(Duration::from_millis(500));
    let mut app = Reaped(
        Command::new(env!("CARGO_BIN_EXE_txtmp-gui"))
            .env("DISPLAY", &display)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the app starts"),
    );
    // The window opens at 1280×800: the panel on the left, the canvas to
    // its right showing the default scene's wireframe.
    let start = Instant::now();
    let mut last = None;
    while start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(500));
        if let Ok(Some(status)) = app.0.try_wait() {
            panic!("the app exited: {status}");
        }
        let Some(img) = screenshot(&display) else {
            continue;
        };
        let canvas = colours(&img, 400, 1200, 100, 700);
        let panel = colours(&img, 0, 280, 0, 400);
        if canvas > 1 && panel > 1 {
            return;
        }
        last = Some((canvas, panel));
    }
    panic!("no window drawn within 60 s (colours in canvas, panel: {last:?})");
}
