//! The quality report's pictures: error against time per scene with the
//! Pareto frontier (plotters), and an error heat map per run.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use txtmp_core::Error;
use txtmp_core::io::write_atomic;
use txtmp_core::quality::{Reference, frontier};

/// DejaVu Sans cut to ASCII (licence beside it in `assets/`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");
const FONT_NAME: &str = "txtmp-sans";

/// Heat maps saturate at this absolute error (8-bit units).
pub const HEAT_MAX: f64 = 64.0;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is ours and checked by the tests: it parses.
        let _ = plotters::style::register_font(FONT_NAME, FontStyle::Normal, FONT);
    });
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(path, "draw the plot", std::io::Error::other(e.to_string()))
}

/// Writes a PNG of `rgb` (row-major RGB8) atomically.
fn write_png(path: &Path, width: u32, height: u32, rgb: Vec<u8>) -> txtmp_core::Result<()> {
    let img = image::RgbImage::from_raw(width, height, rgb)
        .ok_or_else(|| plot_error(path, "image buffer of the wrong size"))?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| plot_error(path, e))?;
    write_atomic(path, &bytes)
}

/// One run's point on the plot.
pub struct Point<'a> {
    pub label: &'a str,
    pub ms: f64,
    pub rmse: f64,
}

/// Height of a label's box in pixels (15-pixel type).
const LABEL_HEIGHT: i32 = 17;

/// A label's width in pixels, generously (8 a character at 15 pixels).
fn label_width(label: &str) -> i32 {
    8 * label.chars().count() as i32
}

/// Where each point's label goes, as an offset from its point: above
/// right, else the first of below right, above and below again (further
/// out), or left, whose box overlaps no label placed before (the last
/// choice if all do). Points that coincide (`auto` levels running the
/// code of a fixed filter) get their labels stacked, not drawn over one
/// another.
fn place_labels(anchors: &[(i32, i32)], widths: &[i32]) -> Vec<(i32, i32)> {
    let h = LABEL_HEIGHT;
    let mut placed: Vec<[i32; 4]> = Vec::new();
    anchors
        .iter()
        .zip(widths)
        .map(|(&(x, y), &w)| {
            let tries = [
                (7, -h),
                (7, 2),
                (7, -2 * h),
                (7, 2 + h),
                (7, -3 * h),
                (7, 2 + 2 * h),
                (-7 - w, -h),
                (-7 - w, 2),
            ];
            let boxed = |(dx, dy): (i32, i32)| [x + dx, y + dy, x + dx + w, y + dy + h];
            let free = |b: &[i32; 4]| {
                placed
                    .iter()
                    .all(|p| b[2] <= p[0] || p[2] <= b[0] || b[3] <= p[1] || p[3] <= b[1])
            };
            let at = tries
                .into_iter()
                .find(|&t| free(&boxed(t)))
                .unwrap_or(tries[0]);
            placed.push(boxed(at));
            at
        })
        .collect()
}

/// The time axis for runs from `lo` to `hi` ms: a margin each side
/// (more on the right, for labels), and at least a decade wide so that
/// the log scale has a labelled tick.
fn time_range(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = (lo.max(1e-3) / 1.5, hi.max(lo).max(1e-3) * 2.5);
    let short = (10.0 * lo / hi).max(1.0);
    (lo / short.sqrt(), hi * short.sqrt())
}

/// RMSE against ms per frame (log scale) for one scene's runs, the Pareto
/// frontier drawn through the runs no other beats on both.
pub fn error_vs_time(path: &Path, title: &str, points: &[Point]) -> txtmp_core::Result<()> {
    register_font();
    let (w, h) = (900u32, 600u32);
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.ms, p.rmse)).collect();
        let (mut x0, mut x1) = (f64::INFINITY, 0.0f64);
        let mut y1 = 0.0f64;
        for &(x, y) in &pairs {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        let (x0, x1) = time_range(x0, x1);
        let y1 = (y1 * 1.1).max(1e-3);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT_NAME, 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d((x0..x1).log_scale(), 0.0..y1)
            .map_err(|e| plot_error(path, e))?;
        chart
            .configure_mesh()
            .x_desc("ms per frame (log scale)")
            .y_desc("RMSE, 8-bit units")
            .label_style((FONT_NAME, 15))
            .axis_desc_style((FONT_NAME, 17))
            .draw()
            .map_err(|e| plot_error(path, e))?;
        let front: Vec<(f64, f64)> = frontier(&pairs).iter().map(|&i| pairs[i]).collect();
        let red = RGBColor(200, 40, 40);
        chart
            .draw_series(LineSeries::new(front, red.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?
            .label("Pareto frontier")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(2)));
        // Fixed filters blue, auto green, the peer orange.
        let colour = |label: &str| {
            if label.starts_with("auto") {
                RGBColor(20, 140, 60)
            } else if label.starts_with("llvmpipe") {
                RGBColor(230, 120, 0)
            } else {
                RGBColor(30, 70, 180)
            }
        };
        let anchors: Vec<(i32, i32)> = pairs.iter().map(|p| chart.backend_coord(p)).collect();
        let widths: Vec<i32> = points.iter().map(|p| label_width(p.label)).collect();
        let offsets = place_labels(&anchors, &widths);
        chart
            .draw_series(points.iter().zip(offsets).map(|(p, at)| {
                let c = colour(p.label);
                EmptyElement::at((p.ms, p.rmse))
                    + Circle::new((0, 0), 5, c.filled())
                    + Text::new(
                        p.label.to_owned(),
                        at,
                        (FONT_NAME, 15).into_font().color(&c),
                    )
            }))
            .map_err(|e| plot_error(path, e))?;
        chart
            .configure_series_labels()
            .label_font((FONT_NAME, 15))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    write_png(path, w, h, buf)
}

/// The colour of an absolute error: black at 0 through blue, red and
/// yellow to white at [`HEAT_MAX`] and beyond.
fn heat(e: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 200.0],
        [220.0, 0.0, 0.0],
        [255.0, 220.0, 0.0],
        [255.0, 255.0, 255.0],
    ];
    let x = (e / HEAT_MAX).clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    [0, 1, 2].map(|c| (STOPS[k][c] + (STOPS[k + 1][c] - STOPS[k][c]) * f).round() as u8)
}

/// The heat map of |frame − reference| (mean over channels); pixels the
/// reference does not cover are dark grey.
pub fn heat_map(path: &Path, frame: &[[u8; 3]], reference: &Reference) -> txtmp_core::Result<()> {
    let [w, h] = reference.size;
    let mut rgb = Vec::with_capacity(frame.len() * 3);
    for ((px, r), &covered) in frame.iter().zip(&reference.rgb).zip(&reference.covered) {
        let c = if covered {
            let e = (0..3).map(|c| (f64::from(px[c]) - r[c]).abs()).sum::<f64>() / 3.0;
            heat(e)
        } else {
            [40, 40, 40]
        };
        rgb.extend_from_slice(&c);
    }
    write_png(path, w, h, rgb)
}

#[cfg(test)]
mod tests {
    use super::{FONT, HEAT_MAX, LABEL_HEIGHT, heat, place_labels, time_range};

    #[test]
    fn the_time_axis_spans_a_decade_and_every_run() {
        for (lo, hi) in [(2.0, 3.0), (1.0, 1.0), (0.5, 900.0), (7.9, 8.3), (0.0, 0.0)] {
            let (a, b) = time_range(lo, hi);
            assert!(b / a >= 10.0 * (1.0 - 1e-12), "{lo} {hi}: {a} {b}");
            assert!(a < lo.max(1e-3) && b > hi, "{lo} {hi}: {a} {b}");
        }
        // Wide enough already: just the margins.
        assert_eq!(time_range(1.0, 100.0), (1.0 / 1.5, 250.0));
    }

    #[test]
    fn labels_of_coinciding_points_do_not_overlap() {
        // Three runs at one spot and one nearby, as bilinear and auto:0.
        let anchors = [(100, 100), (100, 100), (100, 100), (104, 103), (400, 300)];
        let widths = [64, 48, 72, 56, 40];
        let at = place_labels(&anchors, &widths);
        let boxes: Vec<[i32; 4]> = anchors
            .iter()
            .zip(&widths)
            .zip(&at)
            .map(|((&(x, y), &w), &(dx, dy))| [x + dx, y + dy, x + dx + w, y + dy + LABEL_HEIGHT])
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[..i] {
                let apart = a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
                assert!(apart, "{a:?} overlaps {b:?}");
            }
        }
        // A lone point keeps the usual place, above right.
        assert_eq!(at[4], (7, -LABEL_HEIGHT));
    }

    #[test]
    fn heat_ramp_runs_from_black_to_white() {
        assert_eq!(heat(0.0), [0, 0, 0]);
        assert_eq!(heat(HEAT_MAX), [255, 255, 255]);
        assert_eq!(heat(10.0 * HEAT_MAX), [255, 255, 255]);
        assert_eq!(heat(HEAT_MAX / 4.0), [0, 0, 200]);
        // Brightness grows along the ramp.
        let luma = |c: [u8; 3]| u32::from(c[0]) * 3 + u32::from(c[1]) * 6 + u32::from(c[2]);
        let mut last = 0;
        for k in 1..=64 {
            let l = luma(heat(f64::from(k)));
            assert!(l + 40 >= last, "{k}");
            last = l;
        }
    }

    #[test]
    fn the_embedded_font_parses() {
        assert!(
            plotters::style::register_font("t", plotters::style::FontStyle::Normal, FONT).is_ok()
        );
    }
}
