//! The `txtmp` binary, run as a user would.

use std::path::Path;
use std::process::Output;

use txtmp_core::Scene;
use txtmp_core::io::obj::parse_obj;

mod support;
use support::{assert_ok, scratch, txtmp, workspace};

#[test]
fn mesh_writes_every_model_of_a_scene_as_obj() {
    let dir = scratch("cli_mesh");
    let scene_path = workspace("examples/scenes/mesh_files.toml");
    let out = dir.join("out.obj");
    let run = txtmp(&[
        "mesh",
        scene_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_ok(&run);
    let text = std::fs::read_to_string(&out).unwrap();
    // One group per model, named as in the scene, with the library's meshes.
    let groups: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("o ")).collect();
    assert_eq!(groups, ["tetrahedron", "pillow"]);
    let scene = Scene::from_file(&scene_path).unwrap();
    let meshes: Vec<_> = scene
        .models
        .iter()
        .map(|m| m.model.world_mesh().unwrap())
        .collect();
    let back = parse_obj(&text).unwrap();
    let triangles: usize = meshes.iter().map(|m| m.triangle_count()).sum();
    assert_eq!(back.triangles.len(), triangles);
    let first = meshes[0].vertices[0].position;
    assert!(text.contains(&format!("v {} {} {}", first.x, first.y, first.z)));
    for key in ["vt ", "vn "] {
        let count = text.lines().filter(|l| l.starts_with(key)).count();
        assert_eq!(
            count,
            meshes.iter().map(|m| m.vertices.len()).sum::<usize>(),
            "{key}"
        );
    }
}

#[test]
fn mesh_reads_model_files_too() {
    let dir = scratch("cli_model");
    let out = dir.join("pillow.obj");
    let input = workspace("examples/models/pillow.txm");
    let run = txtmp(&[
        "mesh",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-v",
    ]);
    assert_ok(&run);
    assert!(String::from_utf8_lossy(&run.stderr).contains("triangles"));
    assert!(parse_obj(&std::fs::read_to_string(&out).unwrap()).is_ok());
}

#[test]
fn bad_scenes_fail_clearly_and_leave_no_file() {
    let dir = scratch("cli_bad");
    let scene = dir.join("bad.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [0, -5, 2]\ntarget = [0, 0, 0]\n\n[[model]]\nkind = \"superellipsoid\"\nsegments = [10, -3]\n",
    )
    .unwrap();
    let out = dir.join("out.obj");
    let run = txtmp(&["mesh", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("bad.toml:7:") && err.contains("model[0].segments[1]"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "stray files left"
    );
}

#[test]
fn an_output_in_a_missing_folder_is_an_error() {
    let dir = scratch("cli_missing");
    let out = dir.join("no/such/folder/out.obj");
    let scene = workspace("examples/scenes/fig3_3_superellipsoid.toml");
    let run = txtmp(&["mesh", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("out.obj") && err.contains("cannot write"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn a_failed_export_keeps_the_old_file() {
    let dir = scratch("cli_keep");
    let out = dir.join("out.obj");
    std::fs::write(&out, "old").unwrap();
    let missing = dir.join("missing.toml");
    let run = txtmp(&[
        "mesh",
        missing.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("missing.toml"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
}

#[test]
fn help_explains_the_mesh_command() {
    let run = txtmp(&["mesh", "--help"]);
    assert_ok(&run);
    let help = String::from_utf8_lossy(&run.stdout);
    for word in ["OBJ", "--output", "vt", "vn", "atomically"] {
        assert!(help.contains(word), "no {word} in:\n{help}");
    }
    let run = txtmp(&["frobnicate"]);
    assert_eq!(run.status.code(), Some(2), "usage errors exit 2");
}

/// Each kind of bad input, as a scene and as a model file: exit status 1,
/// a message naming file, line and field, no panic, no output.
#[test]
fn every_kind_of_bad_input_exits_1_with_its_place() {
    const CAMERA: &str = "[camera]\neye = [0, -5, 2]\ntarget = [0, 0, 0]\n[[model]]\n";
    const MODEL: &str = "format = \"txtmp-model\"\nversion = 1\n";
    let cases = [
        ("missing field", "kind = \"supertoroid\"\n", "k"),
        (
            "wrong type",
            "kind = \"superellipsoid\"\nm = \"round\"\n",
            "m",
        ),
        ("NaN", "kind = \"superellipsoid\"\nn = nan\n", "n"),
        (
            "negative segments",
            "kind = \"superellipsoid\"\nsegments = [-8, 4]\n",
            "segments[0]",
        ),
        (
            "order above points",
            "kind = \"bspline\"\ncontrol_points = [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]\norder = [2, 3]\n",
            "order",
        ),
        ("truncated", "kind = \"superellipsoid\"\na = [1.0, 2", ""),
    ];
    let dir = scratch("cli_bad_table");
    for (what, body, field) in cases {
        for (ext, head, prefix) in [("toml", CAMERA, "model[0]."), ("txm", MODEL, "")] {
            let input = dir.join(format!("in.{ext}"));
            let text = format!("{head}{body}");
            std::fs::write(&input, &text).unwrap();
            let out = dir.join("out.obj");
            let run = txtmp(&["mesh", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
            let err = String::from_utf8_lossy(&run.stderr);
            assert_eq!(run.status.code(), Some(1), "{what} ({ext}): {err}");
            assert!(!err.contains("panicked"), "{what} ({ext}): {err}");
            assert!(!out.exists(), "{what} ({ext}) left an output");
            // The line is the last one, where each case puts its fault; a
            // missing field is reported at the table that lacks it.
            let line = match (what, ext) {
                ("missing field", "toml") => 4,
                ("missing field", _) => 1,
                _ => text.lines().count(),
            };
            assert!(
                err.contains(&format!("in.{ext}:{line}:")),
                "{what} ({ext}): {err}"
            );
            if !field.is_empty() {
                assert!(
                    err.contains(&format!(": {prefix}{field}: ")),
                    "{what} ({ext}): {err}"
                );
            }
        }
    }
}

#[test]
fn render_writes_the_frame_the_library_draws() {
    let dir = scratch("cli_render");
    let scene_path = workspace("examples/scenes/fig3_5_supertoroid.toml");
    let out = dir.join("torus.png");
    let run = txtmp(&[
        "render",
        scene_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "96x64",
        "--threads",
        "3",
        "--verbose",
    ]);
    assert_ok(&run);
    assert!(String::from_utf8_lossy(&run.stderr).contains("pixels shaded"));
    let png = image::open(&out).unwrap().to_rgb8();
    let mut scene = Scene::from_file(&scene_path).unwrap();
    scene.output.size = [96, 64];
    let r = txtmp_core::Renderer::new(1);
    let p = r.prepare(&scene).unwrap();
    let mut t = p.new_target().unwrap();
    r.render(&p, &mut t, &txtmp_core::Control::default())
        .unwrap();
    assert_eq!(png.as_raw().as_slice(), t.rgb_bytes());
    // Filter and space overridden, on a textured scene: the library's
    // frame in linear light, which differs from the RGB one.
    let checkers = workspace("examples/scenes/mesh_hand.toml");
    let lin = dir.join("checkers_linear.png");
    let run = txtmp(&[
        "render",
        checkers.to_str().unwrap(),
        "-o",
        lin.to_str().unwrap(),
        "--size",
        "64x48",
        "--filter",
        "sat",
        "--filter-space",
        "linear",
    ]);
    assert_ok(&run);
    let png = image::open(&lin).unwrap().to_rgb8();
    let mut scene = Scene::from_file(&checkers).unwrap();
    scene.output.size = [64, 48];
    scene.render.filter = txtmp_core::scene::Filter::SAT;
    let frame = |scene: &Scene| {
        let p = r.prepare(scene).unwrap();
        let mut t = p.new_target().unwrap();
        r.render(&p, &mut t, &txtmp_core::Control::default())
            .unwrap();
        t.rgb_bytes().to_vec()
    };
    let rgb = frame(&scene);
    scene.render.filter_space = txtmp_core::scene::FilterSpace::Linear;
    assert!(png.as_raw() == &frame(&scene), "not the library's frame");
    assert!(png.as_raw() != &rgb, "the same as in RGB");
    // EXR too, with the filter overridden.
    let exr = dir.join("torus.exr");
    let run = txtmp(&[
        "render",
        scene_path.to_str().unwrap(),
        "-o",
        exr.to_str().unwrap(),
        "--filter",
        "point",
    ]);
    assert_ok(&run);
    assert!(
        std::fs::read(&exr)
            .unwrap()
            .starts_with(&[0x76, 0x2f, 0x31, 0x01]),
        "EXR magic"
    );
}

#[test]
fn render_rejects_bad_requests_and_leaves_no_file() {
    let dir = scratch("cli_render_bad");
    let scene = workspace("examples/scenes/fig3_3_superellipsoid.toml");
    let scene = scene.to_str().unwrap();
    let out = dir.join("out.png");
    let out_s = out.to_str().unwrap();
    let missing = dir.join("no/folder/out.png");
    let cases: [(&[&str], &str); 11] = [
        (&["--size", "0x10"], "--size <WxH>"),
        (&["--size", "0x0"], "from 1 to 16384"),
        (&["--threads", "100000"], "the most is 256"),
        (&["--threads", "18446744073709551615"], "--threads"),
        (&["--size", "20000x10"], "16384"),
        (&["--size", "12"], "WIDTHxHEIGHT"),
        (&["--filter", "gaussian"], "unknown filter"),
        (&["--filter", "ri5"], "unknown filter"),
        (&["--filter-space", "hsv"], "unknown filter space"),
        (&["-o", missing.to_str().unwrap()], "cannot write"),
        (&["-o", "out.bmp"], ".png or .exr"),
    ];
    for (extra, words) in cases {
        let mut args = vec!["render", scene];
        if !extra.contains(&"-o") {
            args.extend(["-o", out_s]);
        }
        args.extend(extra);
        let run = txtmp(&args);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_ne!(run.status.code(), Some(0), "{extra:?}");
        assert!(err.contains(words), "{extra:?}: want \"{words}\" in {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "{extra:?} left a file"
        );
    }
}

#[test]
fn a_missing_texture_names_the_layer() {
    let dir = scratch("cli_texture");
    let scene = dir.join("s.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [0, -5, 2]\ntarget = [0, 0, 0]\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"nope.png\"\n",
    )
    .unwrap();
    let out = dir.join("out.png");
    let run = txtmp(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("s.toml")
            && err.contains("model[0].layer[0].texture")
            && err.contains("nope.png"),
        "{err}"
    );
    assert!(!out.exists());
}

/// `txtmp quality` on `scenes` with `filters`, one timed frame, a dense
/// reference of `dense`² samples, and `extra` arguments.
fn quality(scenes: &Path, report: &Path, filters: &str, dense: u32, extra: &[&str]) -> Output {
    let dense = dense.to_string();
    let mut args = vec![
        "quality",
        "--scenes",
        scenes.to_str().unwrap(),
        "--filters",
        filters,
        "--frames",
        "1",
        "--dense",
        &dense,
        "-o",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    txtmp(&args)
}

#[test]
fn quality_measures_every_filter_on_every_scene() {
    let dir = scratch("cli_quality");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    // The checker plane to the horizon, small, and a curved scene.
    for (name, size) in [
        ("checker_horizon", "[96, 64]"),
        ("checker_superellipsoid", "[48, 48]"),
    ] {
        let text = std::fs::read_to_string(workspace(&format!("examples/quality/{name}.toml")))
            .unwrap()
            .replacen("size = [", &format!("size = {size} # was ["), 1);
        std::fs::write(scenes.join(format!("{name}.toml")), text).unwrap();
    }
    // A scene whose image is missing is skipped, and the report says so.
    let photo = std::fs::read_to_string(workspace("examples/quality/photo_plane.toml")).unwrap();
    let photo = photo.replace("data/astronaut256.png", "no_such_image.png");
    std::fs::write(scenes.join("photo_plane.toml"), photo).unwrap();
    let report = dir.join("report");
    let run = quality(&scenes, &report, "point,sat,super:4", 4, &[]);
    assert_ok(&run);
    let csv = std::fs::read_to_string(report.join("results.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 6, "{csv}");
    let rmse = |scene: &str, filter: &str| -> f64 {
        let r = rows
            .iter()
            .find(|r| r[0] == scene && r[2] == filter)
            .unwrap();
        r[5].parse().unwrap()
    };
    assert!(rows.iter().all(|r| r[1]
        == if r[0] == "checker_horizon" {
            "exact"
        } else {
            "dense"
        }));
    // Point sampling aliases the minified checker; the area filters don't.
    for scene in ["checker_horizon", "checker_superellipsoid"] {
        assert!(rmse(scene, "sat") < rmse(scene, "point"), "{csv}");
        assert!(rmse(scene, "super:4") < rmse(scene, "point"), "{csv}");
    }
    let md = std::fs::read_to_string(report.join("results.md")).unwrap();
    assert!(md.contains("## checker_horizon (exact reference"), "{md}");
    assert!(md.contains("dense reference 4² against 8²"), "{md}");
    assert!(md.contains("photo_plane: skipped, its texture"), "{md}");
    // A plot per scene; a heat map per run, grey exactly where the
    // reference does not cover.
    for scene in ["checker_horizon", "checker_superellipsoid"] {
        let plot = image::open(report.join(format!("{scene}.png"))).unwrap();
        assert_eq!((plot.width(), plot.height()), (900, 600));
        assert!(
            md.contains(&format!("![{scene}: RMSE against time]({scene}.png)")),
            "{md}"
        );
        for filter in ["point", "sat", "super:4"] {
            let name = format!("heatmaps/{scene}_{}.png", filter.replace(':', "-"));
            assert!(md.contains(&name), "{md}");
            let heat = image::open(report.join(&name)).unwrap().to_rgb8();
            let covered = heat.pixels().filter(|p| p.0 != [40, 40, 40]).count();
            let row = rows
                .iter()
                .find(|r| r[0] == scene && r[2] == filter)
                .unwrap();
            assert_eq!(covered.to_string(), row[9], "{name}");
        }
    }
}

#[test]
fn quality_measures_the_peer_in_the_same_run() {
    // A stand-in peer: a shell script that "times" one mode and saves, as
    // its frame, txtmp's own trilinear render of the scene, so that its
    // row must show exactly txtmp's trilinear error.
    let dir = scratch("cli_quality_peer");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    let scene = scenes.join("peer_base_checker.toml");
    let text = std::fs::read_to_string(workspace("examples/quality/peer_base_checker.toml"))
        .unwrap()
        .replacen("size = [", "size = [64, 64] # was [", 1);
    std::fs::write(&scene, text).unwrap();
    let frame = dir.join("frame.png");
    let s = scene.to_str().unwrap();
    let run = txtmp(&[
        "render",
        s,
        "-o",
        frame.to_str().unwrap(),
        "--filter",
        "trilinear",
    ]);
    assert_ok(&run);
    let script = dir.join("fake_peer.sh");
    std::fs::write(
        &script,
        format!(
            "# called as: fake_peer.sh bench --save --out JSON\n\
             cp '{}' \"$PEER_OUT/base_checker_trilinear.png\"\n\
             echo '{{\"runs\": [{{\"scene\": \"base\", \"texture\": \"checker\", \"mode\": \"trilinear\", \
             \"ms_median\": 7.25, \"ns_per_px\": 13.5}}]}}' > \"$4\"\n",
            frame.display()
        ),
    )
    .unwrap();
    let report = dir.join("report");
    let peer = [
        "--peer",
        "llvmpipe",
        "--peer-python",
        "/bin/sh",
        "--peer-script",
    ];
    let peer_args = [&peer[..], &[script.to_str().unwrap()]].concat();
    let run = quality(&scenes, &report, "trilinear,sat", 4, &peer_args);
    assert_ok(&run);
    let csv = std::fs::read_to_string(report.join("results.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let row = |filter: &str| {
        rows.iter()
            .find(|r| r[2] == filter)
            .unwrap_or_else(|| panic!("{csv}"))
    };
    let (ours, peer) = (row("trilinear"), row("llvmpipe trilinear"));
    assert_eq!(peer[0], "peer_base_checker");
    assert_eq!((peer[3], peer[4]), ("7.2500", "13.50"));
    assert_eq!(peer[5..], ours[5..], "same frame, same error: {csv}");
    assert!(
        report
            .join("heatmaps/peer_base_checker_llvmpipe-trilinear.png")
            .exists()
    );
    // A peer that fails is an error naming its script.
    std::fs::write(&script, "exit 3\n").unwrap();
    let run = quality(&scenes, &report, "sat", 2, &peer_args);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("fake_peer.sh") && err.contains("peer benchmark failed"),
        "{err}"
    );
}

#[test]
fn quantize_writes_indexed_png_and_the_thesis_format_and_reports() {
    let dir = scratch("cli_quantize");
    // A true-colour input: a frame txtmp renders.
    let src = dir.join("frame.png");
    let scene = workspace("examples/quality/zoneplate_plane.toml");
    let run = txtmp(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        src.to_str().unwrap(),
        "--size",
        "96x64",
    ]);
    assert_ok(&run);
    let original = image::open(&src).unwrap().to_rgb8();
    for (strategy, dither) in [("adaptive", "none"), ("uniform", "fs"), ("fill", "ordered")] {
        let png = dir.join(format!("{strategy}_{dither}.png"));
        let txi = dir.join(format!("{strategy}_{dither}.txi"));
        for out in [&png, &txi] {
            let run = txtmp(&[
                "quantize",
                src.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--strategy",
                strategy,
                "--dither",
                dither,
                "--report",
            ]);
            assert_ok(&run);
            let report = String::from_utf8_lossy(&run.stdout);
            assert!(
                report.contains("PSNR") && report.contains("ΔE00"),
                "{report}"
            );
        }
        // The PNG is indexed and shows what the .txi holds.
        let bytes = std::fs::read(&png).unwrap();
        let indexed = txtmp_core::colormap::from_png(&bytes)
            .unwrap()
            .expect("an indexed PNG");
        let thesis = txtmp_core::colormap::read_indexed(&txi).unwrap();
        assert_eq!(indexed, thesis);
        assert_eq!((indexed.width(), indexed.height()), original.dimensions());
    }
    // The zone plate is grey: at most 256 colours, so adaptive is lossless
    // and convert round-trips through the thesis's format.
    let txi = dir.join("grey.txi");
    let back = dir.join("back.png");
    assert!(
        txtmp(&["convert", src.to_str().unwrap(), txi.to_str().unwrap()])
            .status
            .success()
    );
    assert!(
        txtmp(&["convert", txi.to_str().unwrap(), back.to_str().unwrap()])
            .status
            .success()
    );
    assert_eq!(image::open(&back).unwrap().to_rgb8(), original);
    // Bad input: a corrupt .txi names the file; an unknown output format
    // is refused before any work.
    let bad = dir.join("bad.txi");
    std::fs::write(&bad, b"TXMP8\x1a\n\0\x01").unwrap();
    let run = txtmp(&["convert", bad.to_str().unwrap(), back.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success() && err.contains("bad.txi") && err.contains("truncated"),
        "{err}"
    );
    let run = txtmp(&[
        "quantize",
        src.to_str().unwrap(),
        "-o",
        dir.join("x.gif").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && err.contains(".gif"), "{err}");
}

#[test]
fn render_shows_the_frame_through_the_colormap() {
    let dir = scratch("cli_render_colormap");
    let scene = workspace("examples/quality/photo_plane.toml");
    let (full, eight) = (dir.join("full.png"), dir.join("eight.png"));
    let s = scene.to_str().unwrap();
    assert!(
        txtmp(&["render", s, "-o", full.to_str().unwrap(), "--size", "80x60"])
            .status
            .success()
    );
    let run = txtmp(&[
        "render",
        s,
        "-o",
        eight.to_str().unwrap(),
        "--size",
        "80x60",
        "--colormap",
        "uniform",
        "--dither",
        "fs",
    ]);
    assert_ok(&run);
    let indexed = txtmp_core::colormap::from_png(&std::fs::read(&eight).unwrap())
        .unwrap()
        .unwrap();
    assert_eq!(indexed.clut, txtmp_core::colormap::uniform_palette());
    // The same frame, quantized by the library, gives the same indices.
    let frame: Vec<[u8; 3]> = image::open(&full)
        .unwrap()
        .to_rgb8()
        .pixels()
        .map(|p| p.0)
        .collect();
    let want = txtmp_core::colormap::quantize(
        80,
        60,
        &frame,
        txtmp_core::scene::Colormap::Uniform,
        txtmp_core::scene::Dither::Fs,
        256,
    );
    assert_eq!(indexed.index(), want.index());
    // The adaptive palette and its indices do not depend on the threads.
    let files: Vec<Vec<u8>> = ["1", "2", "3"]
        .iter()
        .map(|threads| {
            let out = dir.join(format!("adaptive{threads}.png"));
            let o = out.to_str().unwrap();
            let args = [
                "render",
                s,
                "-o",
                o,
                "--size",
                "80x60",
                "--threads",
                threads,
            ];
            let run = txtmp(
                &[
                    &args[..],
                    &["--colormap", "adaptive", "--dither", "ordered"],
                ]
                .concat(),
            );
            assert_ok(&run);
            std::fs::read(&out).unwrap()
        })
        .collect();
    assert!(
        files.iter().all(|f| *f == files[0]),
        "the same bytes for 1, 2 and 3 threads"
    );
}
