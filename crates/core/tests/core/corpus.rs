//! The hostile-input corpus (`tests/corpus/`, see its README): every file
//! through its reader, and every scene that reads through `prepare` and a
//! 16×16 render with every filter, against the expectation it carries.

use std::path::{Path, PathBuf};

use txtmp_core::colormap::{from_bytes, from_png};
use txtmp_core::io::model_file::read_model_file;
use txtmp_core::io::obj::read_obj;
use txtmp_core::io::raster::decode_rgb8;
use txtmp_core::limits::MAX_IMAGE_SIDE;
use txtmp_core::scene::Filter;
use txtmp_core::{Control, Renderer, Scene};

fn corpus(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus")
        .join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_none_or(|e| e != "expect"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no files in {}", dir.display());
    files
}

/// The expectation: `None` for "renders", else the parts the error must
/// contain.
fn expectation(path: &Path) -> Option<Vec<String>> {
    let text = match std::fs::read_to_string(path.with_extension(format!(
        "{}.expect",
        path.extension().unwrap().to_str().unwrap()
    ))) {
        Ok(t) => t,
        Err(_) => std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: no expectation", path.display()))
            .to_owned(),
    };
    let text = text.trim();
    (text != "renders").then(|| text.split('|').map(str::to_owned).collect())
}

fn check(path: &Path, result: Result<(), String>) {
    let name = path.display();
    match (expectation(path), result) {
        (None, Ok(())) => {}
        (None, Err(e)) => panic!("{name}: should render, but: {e}"),
        (Some(parts), Ok(())) => panic!("{name}: accepted, but should fail with {parts:?}"),
        (Some(parts), Err(e)) => {
            for p in &parts {
                assert!(e.contains(p.as_str()), "{name}: want \"{p}\" in: {e}");
            }
        }
    }
}

/// Reads, prepares and renders `scene` with every filter at 16×16, on
/// one and two threads (the same frame), within a memory budget of 1 GiB
/// unless the scene sets its own.
fn render_every_filter(scene: &mut Scene) -> Result<(), String> {
    scene.output.size = [16, 16];
    scene.render.memory_limit.get_or_insert(1 << 30);
    let (one, two) = (Renderer::new(1), Renderer::new(2));
    for name in Filter::EACH_KIND.iter().chain(&["ri1", "auto:0.5"]) {
        scene.render.filter = Filter::parse(name).unwrap();
        let prepared = one.prepare(scene).map_err(|e| e.to_string())?;
        let mut a = prepared.new_target().unwrap();
        let mut b = prepared.new_target().unwrap();
        one.render(&prepared, &mut a, &Control::default()).unwrap();
        two.render(&prepared, &mut b, &Control::default()).unwrap();
        assert!(
            a.depth().iter().all(|d| (0.0..=1.0).contains(d)),
            "{name}: depth"
        );
        assert!(a.color() == b.color(), "{name}: 1 and 2 threads differ");
    }
    Ok(())
}

#[test]
fn hostile_scenes() {
    for path in corpus("scene")
        .into_iter()
        .filter(|p| p.extension().unwrap() == "toml")
    {
        let result = Scene::from_file(&path)
            .map_err(|e| e.to_string())
            .and_then(|mut s| render_every_filter(&mut s));
        check(&path, result);
    }
}

#[test]
fn hostile_meshes_and_models() {
    for path in corpus("obj") {
        let result = read_obj(&path).map_err(|e| e.to_string()).and_then(|_| {
            let text = format!(
                "[camera]\neye = [0.3, 0.3, 3]\ntarget = [0.3, 0.3, 0]\nup = [0, 1, 0]\n[[model]]\nkind = \"mesh\"\npath = {:?}\n[[model.layer]]\ntexture = \"checker:16:4\"\n",
                path.to_str().unwrap()
            );
            let mut scene = Scene::from_toml(&text, Path::new("obj.toml"), Path::new(".")).map_err(|e| e.to_string())?;
            render_every_filter(&mut scene)
        });
        check(&path, result);
    }
    for path in corpus("txm") {
        let result = read_model_file(&path)
            .map_err(|e| e.to_string())
            .and_then(|m| m.world_mesh().map(drop).map_err(|e| e.to_string()));
        check(&path, result);
    }
}

#[test]
fn hostile_images() {
    for path in corpus("txi") {
        let bytes = std::fs::read(&path).unwrap();
        check(
            &path,
            from_bytes(&bytes).map(drop).map_err(|e| e.to_string()),
        );
    }
    for path in corpus("png") {
        let bytes = std::fs::read(&path).unwrap();
        // As `txtmp quantize` reads it: indexed, else true colour.
        let result = match from_png(&bytes) {
            Ok(Some(_)) => Ok(()),
            Ok(None) => decode_rgb8(&bytes, MAX_IMAGE_SIDE, "image").map(drop),
            Err(e) => Err(e),
        };
        check(&path, result.map_err(|e| e.to_string()));
    }
}
