//! The race against the peer: each txtmp filter's frame time as a ratio
//! to its llvmpipe counterpart's, and its PSNR margin, per peer scene.

use std::fmt::Write as _;

/// One measured run of a scene: its filter label, ms per frame, PSNR.
pub struct Run<'a> {
    pub scene: &'a str,
    pub filter: &'a str,
    pub ms: f64,
    pub psnr: f64,
}

/// txtmp's filter, the llvmpipe mode it races, and the target ratio of
/// their frame times (issue 25).
pub const PAIRS: &[(&str, &str, f64)] = &[
    ("point", "nearest", 0.8),
    ("bilinear", "linear", 0.8),
    ("trilinear", "trilinear", 0.8),
    ("sat", "trilinear", 1.0),
    ("ewa", "trilinear_aniso16", 0.5),
    ("auto:0.5", "trilinear", 1.0),
];

/// The race table (markdown) over the scenes that have peer runs
/// (labelled `llvmpipe MODE`); empty if none has.
pub fn table(runs: &[Run]) -> String {
    let mut lines = String::new();
    let mut scenes: Vec<&str> = runs
        .iter()
        .filter(|r| r.filter.starts_with("llvmpipe "))
        .map(|r| r.scene)
        .collect();
    scenes.dedup();
    for scene in scenes {
        let find = |label: &str| runs.iter().find(|r| r.scene == scene && r.filter == label);
        for &(ours, theirs, target) in PAIRS {
            let peer = format!("llvmpipe {theirs}");
            let (Some(a), Some(b)) = (find(ours), find(&peer)) else {
                continue;
            };
            let ratio = a.ms / b.ms;
            let _ = writeln!(
                lines,
                "| {scene} | {ours} | {theirs} | {:.2} | {:.2} | {ratio:.2}× | ≤ {target:.1}× {} | {:+.2} |",
                a.ms,
                b.ms,
                if ratio <= target { "met" } else { "not met" },
                a.psnr - b.psnr
            );
        }
    }
    if lines.is_empty() {
        return lines;
    }
    format!(
        "\n## The race against llvmpipe\n\nEach txtmp filter's median frame time over its llvmpipe \
         counterpart's, both timed in this run on the same threads (llvmpipe's the faster of \
         two timings, one before txtmp's frames and one after), and its PSNR margin \
         (txtmp − llvmpipe) against the same reference.\n\n\
         | scene | txtmp | llvmpipe | txtmp ms | llvmpipe ms | ratio | target | PSNR margin dB |\n\
         |---|---|---|---:|---:|---:|---|---:|\n{lines}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_each_filter_with_its_counterpart_and_judges_the_ratio() {
        let run = |scene, filter, ms, psnr| Run {
            scene,
            filter,
            ms,
            psnr,
        };
        let runs = [
            run("peer_a", "point", 4.0, 30.0),
            run("peer_a", "trilinear", 12.0, 33.0),
            run("peer_a", "llvmpipe nearest", 6.0, 29.5),
            run("peer_a", "llvmpipe trilinear", 10.0, 32.0),
            run("other", "point", 1.0, 40.0),
        ];
        let t = table(&runs);
        assert!(
            t.contains("| peer_a | point | nearest | 4.00 | 6.00 | 0.67× | ≤ 0.8× met | +0.50 |"),
            "{t}"
        );
        assert!(
            t.contains("| peer_a | trilinear | trilinear | 12.00 | 10.00 | 1.20× | ≤ 0.8× not met | +1.00 |"),
            "{t}"
        );
        // No sat run, no peer run of "other": no rows for them.
        assert!(!t.contains("| sat |") && !t.contains("other"), "{t}");
        assert_eq!(table(&runs[4..]), "");
    }
}
