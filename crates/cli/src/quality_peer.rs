//! The peer in the quality report: Mesa's llvmpipe rendering the same
//! scene (`shared/peers/llvmpipe/peer_bench.py`), timed by its own script
//! in the same run, its saved frames measured against txtmp's references.

use std::path::{Path, PathBuf};
use std::process::Command;

use txtmp_core::{Error, Location};

/// One peer run: which of txtmp's scenes it draws, its mode, its time
/// and the frame it saved.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRun {
    /// txtmp's scene name: `peer_{scene}_{texture}`.
    pub scene: String,
    /// The peer's filter mode (`trilinear`, `trilinear_aniso16`, …).
    pub mode: String,
    pub ms: f64,
    pub ns_per_pixel: f64,
    pub image: PathBuf,
}

/// Runs the peer's benchmark (`bench --save`) with `python`, writing its
/// results and frames to `out`; `threads` sets llvmpipe's thread count
/// (0 leaves its default).
///
/// # Errors
/// The script cannot be started, fails, or writes results that do not
/// parse.
pub fn run_llvmpipe(
    python: &Path,
    script: &Path,
    out: &Path,
    threads: usize,
) -> txtmp_core::Result<Vec<PeerRun>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, "create the peer folder", e))?;
    let json = out.join("run.json");
    let mut cmd = Command::new(python);
    cmd.arg(script)
        .args(["bench", "--save", "--out"])
        .arg(&json)
        .env("PEER_OUT", out);
    if threads > 0 {
        cmd.env("LP_NUM_THREADS", threads.to_string());
    }
    let status = cmd
        .status()
        .map_err(|e| Error::io(python, "start the peer benchmark", e))?;
    if !status.success() {
        return Err(Error::input(
            Location::file(script),
            format!("the peer benchmark failed ({status})"),
        ));
    }
    let text = std::fs::read_to_string(&json).map_err(|e| Error::io(&json, "read", e))?;
    parse_runs(&text, out).map_err(|why| Error::input(Location::file(&json), why))
}

/// The peer's runs with, for each scene and mode, the faster of its two
/// timings (`first` before txtmp's frames, `again` after): a slow spell
/// of the machine during one of them does not count against the peer.
/// Frames stay `first`'s; a run missing from `again` keeps its time.
#[must_use]
pub fn faster(first: &[PeerRun], again: &[PeerRun]) -> Vec<PeerRun> {
    first
        .iter()
        .map(|f| {
            let mut out = f.clone();
            if let Some(a) = again
                .iter()
                .find(|a| a.scene == f.scene && a.mode == f.mode)
                && a.ms < f.ms
            {
                (out.ms, out.ns_per_pixel) = (a.ms, a.ns_per_pixel);
            }
            out
        })
        .collect()
}

/// The textured runs of the peer's `run.json`, frames expected in `dir`.
///
/// # Errors
/// Text that is not the peer's result format, naming what is missing.
pub fn parse_runs(text: &str, dir: &Path) -> Result<Vec<PeerRun>, String> {
    let doc: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let runs = doc
        .get("runs")
        .and_then(serde_json::Value::as_array)
        .ok_or("no \"runs\" list")?;
    let mut out = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        let text = |key: &str| {
            run.get(key)
                .and_then(serde_json::Value::as_str)
                .ok_or_else(|| format!("runs[{k}].{key}: missing or not a string"))
        };
        let number = |key: &str| {
            run.get(key)
                .and_then(serde_json::Value::as_f64)
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| format!("runs[{k}].{key}: missing or not a number ≥ 0"))
        };
        let (scene, texture, mode) = (text("scene")?, text("texture")?, text("mode")?);
        if mode == "untextured" {
            continue;
        }
        out.push(PeerRun {
            scene: format!("peer_{scene}_{texture}"),
            mode: mode.to_owned(),
            ms: number("ms_median")?,
            ns_per_pixel: number("ns_per_px")?,
            image: dir.join(format!("{scene}_{texture}_{mode}.png")),
        });
    }
    Ok(out)
}

/// A saved peer frame as RGB8 rows from the top.
///
/// # Errors
/// The file cannot be read or decoded, or is not `size`.
pub fn load_frame(path: &Path, size: [u32; 2]) -> txtmp_core::Result<Vec<[u8; 3]>> {
    let img = image::open(path)
        .map_err(|e| Error::input(Location::file(path), format!("cannot decode: {e}")))?
        .to_rgb8();
    if [img.width(), img.height()] != size {
        return Err(Error::input(
            Location::file(path),
            format!(
                "{}×{} frame for a {}×{} scene",
                img.width(),
                img.height(),
                size[0],
                size[1]
            ),
        ));
    }
    Ok(img.pixels().map(|p| p.0).collect())
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::{PeerRun, faster, parse_runs};

    #[test]
    fn runs_parse_and_bad_results_are_named() {
        let text = r#"{"runs": [
            {"scene": "base", "texture": "checker", "mode": "untextured", "ms_median": 4.5, "ns_per_px": 8.2},
            {"scene": "tiled8", "texture": "photo", "mode": "trilinear", "ms_median": 7.5, "ns_per_px": 13.8}
        ]}"#;
        let runs = parse_runs(text, Path::new("/out")).unwrap();
        assert_eq!(runs.len(), 1);
        assert_eq!(runs[0].scene, "peer_tiled8_photo");
        assert_eq!(runs[0].mode, "trilinear");
        assert_eq!((runs[0].ms, runs[0].ns_per_pixel), (7.5, 13.8));
        assert_eq!(runs[0].image, Path::new("/out/tiled8_photo_trilinear.png"));
        let bad = r#"{"runs": [{"scene": "base", "texture": "photo", "mode": "linear", "ms_median": "x"}]}"#;
        assert!(
            parse_runs(bad, Path::new("."))
                .unwrap_err()
                .contains("runs[0].ms_median")
        );
        assert!(
            parse_runs("{}", Path::new("."))
                .unwrap_err()
                .contains("runs")
        );
        assert!(
            parse_runs("nope", Path::new("."))
                .unwrap_err()
                .contains("not JSON")
        );
    }

    #[test]
    fn the_faster_of_two_timings_counts_and_the_first_frames_stay() {
        let run = |scene: &str, mode: &str, ms: f64, image: &str| PeerRun {
            scene: scene.to_owned(),
            mode: mode.to_owned(),
            ms,
            ns_per_pixel: ms * 2.0,
            image: image.into(),
        };
        let first = [
            run("peer_a", "nearest", 9.0, "a1.png"),
            run("peer_a", "trilinear", 10.0, "b1.png"),
            run("peer_b", "nearest", 5.0, "c1.png"),
        ];
        let again = [
            run("peer_a", "nearest", 6.0, "a2.png"),
            run("peer_a", "trilinear", 12.0, "b2.png"),
        ];
        let got = faster(&first, &again);
        assert_eq!(
            got,
            [
                run("peer_a", "nearest", 6.0, "a1.png"),
                run("peer_a", "trilinear", 10.0, "b1.png"),
                run("peer_b", "nearest", 5.0, "c1.png"),
            ]
        );
    }
}
