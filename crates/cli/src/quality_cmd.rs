//! `txtmp quality`: every scene with every filter, timed and measured
//! against a ground truth; writes `results.csv` and `results.md`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use txtmp_core::io::write_atomic;
use txtmp_core::quality::{Errors, Reference, compare, dense, exact, slowdown};
use txtmp_core::scene::{Filter, TextureSource};
use txtmp_core::{Control, Error, Renderer, Scene};

use crate::{quality_peer, quality_plot, quality_race};

/// Render every quality scene with every filter; time each and measure
/// its error against a ground truth (exact for planar scenes, 32×32
/// stratified samples per pixel otherwise).
#[derive(Args)]
pub struct QualityArgs {
    /// Folder of scene files (.toml), each one harness scene.
    #[arg(long, default_value = "examples/quality")]
    scenes: PathBuf,
    /// Filters to compare, comma-separated (default: all of them).
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = Filter::parse)]
    filters: Option<Vec<Filter>>,
    /// Threads to render on (0 = all cores; at most 256).
    #[arg(long, default_value_t = 0, value_parser = crate::args::parse_threads)]
    threads: usize,
    /// Timed frames per filter (each right after an untimed one); the
    /// median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    frames: u32,
    /// Samples per pixel side of the dense reference.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u32).range(2..=256))]
    dense: u32,
    /// Also measure a peer renderer on its scenes in the same run: only
    /// `llvmpipe` (Mesa's CPU OpenGL, `shared/peers/llvmpipe/`), whose
    /// frames are compared against txtmp's references for `peer_*` scenes.
    #[arg(long, value_name = "NAME", value_parser = ["llvmpipe"])]
    peer: Option<String>,
    /// Python with the peer's packages (see its README).
    #[arg(long, value_name = "PATH", default_value = "python3")]
    peer_python: PathBuf,
    /// The peer's benchmark script.
    #[arg(
        long,
        value_name = "PATH",
        default_value = "../shared/peers/llvmpipe/peer_bench.py"
    )]
    peer_script: PathBuf,
    /// Report folder (created if missing).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
}

/// The five quality levels of `auto`, measured beside the fixed filters.
const AUTO_LEVELS: &[&str] = &["auto:0", "auto:0.25", "auto:0.5", "auto:0.75", "auto:1"];

/// One filter on one scene.
struct Row {
    scene: String,
    reference: &'static str,
    filter: String,
    ms: f64,
    ns_per_pixel: f64,
    errors: Errors,
}

pub fn run(args: &QualityArgs) -> txtmp_core::Result<()> {
    let filters: Vec<Filter> = match &args.filters {
        Some(f) => f.clone(),
        None => Filter::EACH_KIND
            .iter()
            .chain(AUTO_LEVELS)
            .map(|f| Filter::parse(f).expect("default filters parse"))
            .collect(),
    };
    let scenes = scene_files(&args.scenes)?;
    std::fs::create_dir_all(&args.output)
        .map_err(|e| Error::io(&args.output, "create the report folder", e))?;
    let heat_dir = args.output.join("heatmaps");
    std::fs::create_dir_all(&heat_dir)
        .map_err(|e| Error::io(&heat_dir, "create the heat-map folder", e))?;
    let renderer = Renderer::new(args.threads);
    // The peer first and again after txtmp's frames (below), so that its
    // timings come from this run too and bracket txtmp's.
    let peer = match &args.peer {
        Some(_) => {
            eprintln!("running the llvmpipe peer (a few minutes)…");
            quality_peer::run_llvmpipe(
                &args.peer_python,
                &args.peer_script,
                &args.output.join("peer"),
                renderer.threads(),
            )?
        }
        None => Vec::new(),
    };
    let total = scenes.len() * filters.len();
    let mut rows = Vec::with_capacity(total);
    let mut notes = Vec::new();
    let mut scratch = Vec::new();
    // Each scene's name and reference kind, for its plot.
    let mut plotted = Vec::new();
    for (k, path) in scenes.iter().enumerate() {
        let name = path
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let scene = Scene::from_file(path)?;
        if let Some(missing) = missing_texture(&scene) {
            notes.push(format!(
                "{name}: skipped, its texture {} is missing",
                missing.display()
            ));
            continue;
        }
        progress(k * filters.len(), total, &format!("{name}: reference"));
        let base = renderer.prepare(&scene)?;
        let (reference, kind) = match exact(&base) {
            Ok(r) => (r, "exact"),
            Err(_) => {
                let r = dense(&renderer, &base, args.dense, 0x7e57)?;
                let finer = dense(&renderer, &base, 2 * args.dense, 0x7e58)?;
                let own = self_error(&r, &finer, &mut scratch);
                notes.push(format!(
                    "{name}: dense reference {n}² against {m}²: RMSE {:.3}, PSNR {:.1} dB, p99 {:.2}",
                    own.rmse,
                    own.psnr,
                    own.p99,
                    n = args.dense,
                    m = 2 * args.dense
                ));
                (r, "dense")
            }
        };
        drop(base);
        // Every filter prepared and warmed up, then timed in interleaved
        // rounds, so that the machine's drift touches all alike: in each
        // round a filter renders twice and the second frame is timed (the
        // first brings its tables back into cache after the others ran:
        // otherwise a filter's time depends on which ran before it); each
        // round starts one filter further on, so no filter always follows
        // the same one. The median of each filter's timed frames counts.
        let mut runs = Vec::with_capacity(filters.len());
        for filter in &filters {
            let mut s = scene.clone();
            s.render.filter = *filter;
            let prepared = renderer.prepare(&s)?;
            let mut target = prepared.new_target()?;
            let stats = renderer.render(&prepared, &mut target, &Control::default())?;
            runs.push((
                prepared,
                target,
                stats,
                Vec::with_capacity(args.frames as usize),
            ));
        }
        for round in 0..args.frames as usize {
            let done = k * filters.len() + round * filters.len() / args.frames as usize;
            progress(done, total, &format!("{name}: timing round {}", round + 1));
            let n = runs.len();
            for j in 0..n {
                let (prepared, target, _, times) = &mut runs[(j + round) % n];
                renderer.render(prepared, target, &Control::default())?;
                let t = Instant::now();
                renderer.render(prepared, target, &Control::default())?;
                times.push(t.elapsed().as_secs_f64());
            }
        }
        for (filter, (_, target, stats, mut times)) in filters.iter().zip(runs) {
            times.sort_by(f64::total_cmp);
            let median = times[times.len() / 2];
            let errors = compare(target.color(), &reference, &mut scratch);
            let heat = heat_dir.join(format!("{name}_{}.png", file_name(&filter.to_string())));
            quality_plot::heat_map(&heat, target.color(), &reference)?;
            rows.push(Row {
                scene: name.clone(),
                reference: kind,
                filter: filter.to_string(),
                ms: median * 1e3,
                ns_per_pixel: median * 1e9 / stats.pixels_shaded.max(1) as f64,
                errors,
            });
        }
        for run in peer.iter().filter(|r| r.scene == name) {
            let frame = quality_peer::load_frame(&run.image, reference.size)?;
            let label = format!("llvmpipe {}", run.mode);
            let heat = heat_dir.join(format!("{name}_{}.png", file_name(&label)));
            quality_plot::heat_map(&heat, &frame, &reference)?;
            rows.push(Row {
                scene: name.clone(),
                reference: kind,
                filter: label,
                ms: run.ms,
                ns_per_pixel: run.ns_per_pixel,
                errors: compare(&frame, &reference, &mut scratch),
            });
        }
        notes.extend(auto_verdicts(&name, &rows));
        plotted.push((name, kind));
    }
    progress(total, total, "done");
    eprintln!();
    if !peer.is_empty() {
        eprintln!("running the llvmpipe peer again, after txtmp's frames…");
        let again = quality_peer::run_llvmpipe(
            &args.peer_python,
            &args.peer_script,
            &args.output.join("peer").join("again"),
            renderer.threads(),
        )?;
        let faster = quality_peer::faster(&peer, &again);
        for r in &mut rows {
            let Some(mode) = r.filter.strip_prefix("llvmpipe ") else {
                continue;
            };
            if let Some(f) = faster.iter().find(|f| f.scene == r.scene && f.mode == mode) {
                (r.ms, r.ns_per_pixel) = (f.ms, f.ns_per_pixel);
            }
        }
    }
    for (name, kind) in &plotted {
        let points: Vec<quality_plot::Point> = rows
            .iter()
            .filter(|r| r.scene == *name)
            .map(|r| quality_plot::Point {
                label: &r.filter,
                ms: r.ms,
                rmse: r.errors.rmse,
            })
            .collect();
        let title = format!("{name}: error against time ({kind} reference)");
        quality_plot::error_vs_time(&args.output.join(format!("{name}.png")), &title, &points)?;
    }
    let csv = csv(&rows);
    let md = markdown(&rows, &notes, renderer.threads(), args.frames);
    write_atomic(&args.output.join("results.csv"), csv.as_bytes())?;
    write_atomic(&args.output.join("results.md"), md.as_bytes())?;
    print!("{md}");
    Ok(())
}

/// A texture file the scene names that does not exist (scenes may read
/// images from outside the checkout, such as `../shared/data/`).
fn missing_texture(scene: &Scene) -> Option<PathBuf> {
    scene
        .models
        .iter()
        .flat_map(|m| &m.layers)
        .find_map(|l| match &l.texture {
            TextureSource::Image(path) if !path.exists() => Some(path.clone()),
            _ => None,
        })
}

/// The scene files of a folder, sorted by name.
fn scene_files(dir: &Path) -> txtmp_core::Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, "read the scene folder", e))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry
            .map_err(|e| Error::io(dir, "read the scene folder", e))?
            .path();
        if path.extension().is_some_and(|e| e == "toml") {
            files.push(path);
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(Error::input(
            txtmp_core::Location::file(dir),
            "no scene files (.toml) in the folder",
        ));
    }
    Ok(files)
}

/// The coarser dense reference against the finer, where both cover.
fn self_error(coarse: &Reference, fine: &Reference, scratch: &mut Vec<f64>) -> Errors {
    let frame: Vec<[u8; 3]> = coarse
        .rgb
        .iter()
        .map(|c| c.map(|v| v.round().clamp(0.0, 255.0) as u8))
        .collect();
    let both = Reference {
        covered: coarse
            .covered
            .iter()
            .zip(&fine.covered)
            .map(|(a, b)| *a && *b)
            .collect(),
        ..fine.clone()
    };
    compare(&frame, &both, scratch)
}

/// How each `auto` run of a scene stands against the time–error frontier
/// of the scene's fixed filters (not `auto`, not the peer): on it (or
/// beyond), within 10 % of its time at equal or lower error, or not.
fn auto_verdicts(scene: &str, rows: &[Row]) -> Vec<String> {
    let rows: Vec<&Row> = rows.iter().filter(|r| r.scene == scene).collect();
    let fixed: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| !r.filter.starts_with("auto") && !r.filter.starts_with("llvmpipe"))
        .collect();
    let points: Vec<(f64, f64)> = fixed.iter().map(|r| (r.ms, r.errors.rmse)).collect();
    rows.iter()
        .filter(|r| r.filter.starts_with("auto"))
        .map(|r| {
            let ratio = slowdown(r.ms, r.errors.rmse, &points);
            let rival = fixed
                .iter()
                .filter(|f| f.errors.rmse <= r.errors.rmse)
                .min_by(|a, b| a.ms.total_cmp(&b.ms))
                .map_or("none", |f| f.filter.as_str());
            let verdict = if ratio <= 1.0 {
                "on the frontier".to_owned()
            } else if ratio <= 1.1 {
                format!("within 10 % ({ratio:.2}× {rival})")
            } else {
                format!("OFF the frontier: {ratio:.2}× the time of {rival} at equal or lower error")
            };
            format!(
                "{scene}: {} ({:.2} ms, RMSE {:.3}): {verdict}",
                r.filter, r.ms, r.errors.rmse
            )
        })
        .collect()
}

/// A filter's name as part of a file name (`super:4` → `super-4`).
fn file_name(filter: &str) -> String {
    filter.replace([':', ' '], "-")
}

/// A one-line progress bar on standard error.
fn progress(done: usize, total: usize, what: &str) {
    const WIDTH: usize = 30;
    let filled = (done * WIDTH)
        .checked_div(total)
        .unwrap_or(WIDTH)
        .min(WIDTH);
    let mut err = std::io::stderr().lock();
    let _ = write!(
        err,
        "\r[{}{}] {done}/{total} {what:<40.40}",
        "#".repeat(filled),
        " ".repeat(WIDTH - filled)
    );
    let _ = err.flush();
}

fn csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "scene,reference,filter,ms_per_frame,ns_per_pixel,rmse,psnr_db,p99,bias,pixels\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{:.4},{:.2},{:.4},{:.3},{:.3},{:.4},{}",
            r.scene,
            r.reference,
            r.filter,
            r.ms,
            r.ns_per_pixel,
            r.errors.rmse,
            r.errors.psnr,
            r.errors.p99,
            r.errors.bias,
            r.errors.pixels
        );
    }
    out
}

/// A report column: its value, whether higher is better, its decimals.
type Column<'a> = (&'a dyn Fn(&Row) -> f64, bool, usize);

fn markdown(rows: &[Row], notes: &[String], threads: usize, frames: u32) -> String {
    let machine = crate::machine::describe();
    let mut out = format!(
        "# txtmp quality report\n\nMedian of {frames} timed frames, each right after an untimed \
         one of the same filter, in rounds across the filters (each round starting one filter \
         further on), {threads} threads, on {machine}. \
         Errors in 8-bit units over the pixels the reference covers; the best \
         value of each column is in bold; bias is the mean signed error (frame − reference).\n"
    );
    let mut start = 0;
    while start < rows.len() {
        let scene = &rows[start].scene;
        let end = start
            + rows[start..]
                .iter()
                .take_while(|r| &r.scene == scene)
                .count();
        let group = &rows[start..end];
        let _ = write!(
            out,
            "\n## {scene} ({} reference, {} pixels)\n\n",
            group[0].reference, group[0].errors.pixels
        );
        let _ = write!(
            out,
            "![{scene}: RMSE against time]({scene}.png)\n\nHeat maps of |error| (black 0, white ≥ {} in 8-bit units): {}.\n\n",
            quality_plot::HEAT_MAX,
            group
                .iter()
                .map(|r| format!(
                    "[{}](heatmaps/{scene}_{}.png)",
                    r.filter,
                    file_name(&r.filter)
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        out.push_str(
            "| filter | ms/frame | ns/pixel | RMSE | PSNR dB | p99 | bias |\n|---|---:|---:|---:|---:|---:|---:|\n",
        );
        let best = |key: &dyn Fn(&Row) -> f64, high: bool| {
            let pick = |a: f64, b: f64| if high { a.max(b) } else { a.min(b) };
            group.iter().map(key).fold(
                if high {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                },
                pick,
            )
        };
        let cols: [Column; 5] = [
            (&|r| r.ms, false, 2),
            (&|r| r.ns_per_pixel, false, 1),
            (&|r| r.errors.rmse, false, 3),
            (&|r| r.errors.psnr, true, 2),
            (&|r| r.errors.p99, false, 2),
        ];
        let bests: Vec<f64> = cols.iter().map(|(k, high, _)| best(*k, *high)).collect();
        for r in group {
            let _ = write!(out, "| {} |", r.filter);
            for ((key, _, digits), b) in cols.iter().zip(&bests) {
                let v = key(r);
                let text = format!("{v:.digits$}");
                if v == *b {
                    let _ = write!(out, " **{text}** |");
                } else {
                    let _ = write!(out, " {text} |");
                }
            }
            let _ = writeln!(out, " {:+.3} |", r.errors.bias);
        }
        start = end;
    }
    let runs: Vec<quality_race::Run> = rows
        .iter()
        .map(|r| quality_race::Run {
            scene: &r.scene,
            filter: &r.filter,
            ms: r.ms,
            psnr: r.errors.psnr,
        })
        .collect();
    out.push_str(&quality_race::table(&runs));
    if !notes.is_empty() {
        out.push_str("\n## Notes\n\n");
        for n in notes {
            let _ = writeln!(out, "- {n}");
        }
    }
    out
}
