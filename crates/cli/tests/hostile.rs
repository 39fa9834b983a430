//! The `txtmp` binary against hostile requests: outputs that are inputs,
//! wrong extensions, a writer killed mid-write, memory limits, sizes its
//! readers refuse, and errors found after reading that still name a line.

use std::process::Command;

mod support;
use support::{assert_ok, scratch, txtmp, workspace};

fn stderr(run: &std::process::Output) -> String {
    String::from_utf8_lossy(&run.stderr).into_owned()
}

#[test]
fn no_command_writes_over_its_input() {
    let dir = scratch("hostile_inputs");
    let scene = dir.join("s.toml");
    let texture = dir.join("t.png");
    std::fs::write(
        &scene,
        "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"t.png\"\n",
    )
    .unwrap();
    let png = std::fs::read(workspace("docs/app.png")).unwrap();
    std::fs::write(&texture, &png).unwrap();
    let model = dir.join("m.txm");
    std::fs::copy(workspace("examples/models/pillow.txm"), &model).unwrap();
    let (s, t, m) = (
        scene.to_str().unwrap(),
        texture.to_str().unwrap(),
        model.to_str().unwrap(),
    );
    let other_name = format!(
        "{}/../{}/t.png",
        dir.display(),
        dir.file_name().unwrap().to_str().unwrap()
    );
    let cases: [&[&str]; 7] = [
        &["render", s, "-o", t],
        &["render", s, "-o", &other_name],
        &["mesh", m, "-o", m],
        &["mesh", s, "-o", s],
        &["quantize", t, "-o", t],
        &["convert", t, t],
        &["mesh", s, "-o", &format!("{}/out.ply", dir.display())],
    ];
    for args in cases {
        let run = txtmp(args);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("is an input of this command") || err.contains("must end in .obj"),
            "{args:?}: {err}"
        );
    }
    assert_eq!(
        std::fs::read(&texture).unwrap(),
        png,
        "the texture survived"
    );
    assert!(
        std::fs::read_to_string(&scene)
            .unwrap()
            .starts_with("[camera]")
    );
    assert!(
        std::fs::read_to_string(&model)
            .unwrap()
            .contains("txtmp-model")
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        3,
        "nothing else written"
    );
}

#[test]
fn mesh_writes_a_model_file_that_reads_back() {
    let dir = scratch("hostile_mesh_txm");
    let out = dir.join("all.txm");
    let scene = workspace("examples/scenes/mesh_files.toml");
    assert_ok(&txtmp(&[
        "mesh",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    let obj = dir.join("all.obj");
    assert_ok(&txtmp(&[
        "mesh",
        scene.to_str().unwrap(),
        "-o",
        obj.to_str().unwrap(),
    ]));
    let model = txtmp_core::io::model_file::read_model_file(&out).unwrap();
    let from_txm = model.world_mesh().unwrap();
    let from_obj = txtmp_core::io::obj::read_obj(&obj).unwrap();
    assert_eq!(from_txm.triangle_count(), from_obj.triangles.len());
    // And the model file tessellates back to the same positions.
    let back = dir.join("again.obj");
    assert_ok(&txtmp(&[
        "mesh",
        out.to_str().unwrap(),
        "-o",
        back.to_str().unwrap(),
    ]));
    assert_eq!(
        txtmp_core::io::obj::read_obj(&back)
            .unwrap()
            .positions
            .len(),
        from_obj.positions.len()
    );
}

/// A render killed by SIGXFSZ while it writes (the file-size limit is one
/// block) leaves nothing in the folder: the bytes went to an anonymous
/// file that was never linked in.
#[cfg(target_os = "linux")]
#[test]
fn a_writer_killed_mid_write_leaves_nothing() {
    use std::os::unix::process::ExitStatusExt;
    let dir = scratch("hostile_killed");
    let out = dir.join("big.png");
    let scene = workspace("examples/scenes/fig3_3_superellipsoid.toml");
    let run = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f 1; exec '{}' render '{}' -o '{}' --size 1024x1024",
            env!("CARGO_BIN_EXE_txtmp"),
            scene.display(),
            out.display()
        ))
        .output()
        .expect("sh runs");
    assert_eq!(
        run.status.signal(),
        Some(libc_sigxfsz()),
        "the writer should die of SIGXFSZ: {:?} {}",
        run.status,
        stderr(&run)
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[cfg(target_os = "linux")]
fn libc_sigxfsz() -> i32 {
    25 // SIGXFSZ on Linux (x86, ARM and RISC-V alike)
}

#[test]
fn the_memory_limit_flag_is_blamed_with_the_sizes() {
    let dir = scratch("hostile_memory");
    let scene = dir.join("s.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[render]\nfilter = \"sat\"\n[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"checker:2048:8\"\n",
    )
    .unwrap();
    let out = dir.join("o.png");
    let (s, o) = (scene.to_str().unwrap(), out.to_str().unwrap());
    let run = txtmp(&["render", s, "-o", o, "--memory-limit", "64MiB"]);
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(1), "{err}");
    for words in [
        "--memory-limit",
        "needs about",
        "MB",
        "67.1 MB",
        "checker:2048:8",
    ] {
        assert!(err.contains(words), "want {words:?} in {err}");
    }
    assert!(
        !err.contains("s.toml"),
        "the flag, not the scene, is to blame: {err}"
    );
    assert!(!out.exists());
    assert_ok(&txtmp(&[
        "render",
        s,
        "-o",
        o,
        "--memory-limit",
        "1GiB",
        "--size",
        "32x32",
    ]));
    let run = txtmp(&["render", s, "-o", o, "--memory-limit", "lots"]);
    assert!(stderr(&run).contains("--memory-limit"), "{}", stderr(&run));
}

#[test]
fn an_error_found_after_reading_names_its_line() {
    let dir = scratch("hostile_lines");
    let scene = dir.join("s.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n\n[[model]]\nkind = \"superellipsoid\"\n\n[[model]]\nkind = \"supertoroid\"\nk = 2\ntransform = [{ scale = 1e20 }, { scale = 1e20 }]\n",
    )
    .unwrap();
    let out = dir.join("o.png");
    let run = txtmp(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&run);
    assert!(err.contains("s.toml:11:13: model[1].transform"), "{err}");
    assert!(err.contains("step 1 (scale)"), "{err}");
    let run = txtmp(&[
        "mesh",
        scene.to_str().unwrap(),
        "-o",
        dir.join("o.obj").to_str().unwrap(),
    ]);
    assert!(
        stderr(&run).contains("model[1].transform"),
        "{}",
        stderr(&run)
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

#[test]
fn images_too_wide_for_the_readers_are_not_written() {
    let dir = scratch("hostile_wide");
    let wide = dir.join("wide.png");
    image::RgbImage::new(65536, 1).save(&wide).unwrap();
    for (cmd, out) in [("quantize", "q.txi"), ("convert", "c.png")] {
        let out = dir.join(out);
        let args: Vec<&str> = if cmd == "quantize" {
            vec![cmd, wide.to_str().unwrap(), "-o", out.to_str().unwrap()]
        } else {
            vec![cmd, wide.to_str().unwrap(), out.to_str().unwrap()]
        };
        let run = txtmp(&args);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(1), "{err}");
        assert!(err.contains("65536×1") && err.contains("16384"), "{err}");
        assert!(!out.exists());
    }
}
