//! Bad input: every error names the file, the line and the field.

use std::path::Path;

use txtmp_core::io::model_file::read_model_file;
use txtmp_core::io::obj::read_obj;
use txtmp_core::{Error, Scene};

use crate::files::tempdir;

const HEAD: &str = "[camera]\neye = [0, -5, 2]\ntarget = [0, 0, 0]\n\n";

/// Loads `text` as a file `name` and returns the error's text.
fn error_of(name: &str, text: &str) -> (Error, String) {
    let dir = tempdir(&format!("bad_{}", name.replace('.', "_")));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let err = match Path::new(name).extension().and_then(|e| e.to_str()) {
        Some("toml") => Scene::from_file(&path).map(|_| ()),
        Some("txm") => read_model_file(&path).map(|_| ()),
        _ => read_obj(&path).map(|_| ()),
    }
    .expect_err("bad input was accepted");
    let shown = err.to_string().replace(&format!("{}/", dir.display()), "");
    (err, shown)
}

/// Asserts that loading gives an input error at `place` ("file:line") that
/// mentions `words`.
fn check(name: &str, text: &str, place: &str, field: &str, words: &str) {
    let (err, shown) = error_of(name, text);
    assert!(
        matches!(err, Error::Input { .. } | Error::Limit { .. }),
        "{shown}"
    );
    assert!(
        shown.starts_with(&format!("{place}:")),
        "want {place}: got {shown}"
    );
    assert!(shown.contains(field), "want field {field}: got {shown}");
    assert!(shown.contains(words), "want \"{words}\": got {shown}");
}

#[test]
fn scene_missing_field() {
    check(
        "s.toml",
        "[camera]\neye = [0, -5, 2]\n\n[[model]]\nkind = \"superellipsoid\"\n",
        "s.toml:1",
        "camera.target",
        "missing field",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nm = 1\n"),
        "s.toml:5",
        "model[0].kind",
        "missing field",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"supertoroid\"\n"),
        "s.toml:5",
        "model[0].k",
        "missing field",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"bezier\"\n"),
        "s.toml:5",
        "model[0].control_points",
        "missing field",
    );
    check(
        "s.toml",
        "[output]\nsize = [10, 10]\n",
        "s.toml:1",
        "camera",
        "missing field",
    );
}

#[test]
fn scene_wrong_type() {
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nm = \"round\"\n"),
        "s.toml:7",
        "model[0].m",
        "expected a number, found string",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = 3\n"),
        "s.toml:6",
        "model[0].kind",
        "expected a string",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nsegments = [10.5, 4]\n"),
        "s.toml:7",
        "model[0].segments[0]",
        "expected an integer",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\na = [1, 2]\n"),
        "s.toml:7",
        "model[0].a",
        "expected 3 numbers, found 2",
    );
    check(
        "s.toml",
        &format!("{HEAD}[render]\nculling = \"yes\"\n[[model]]\nkind = \"mesh\"\n"),
        "s.toml:6",
        "render.culling",
        "expected true or false",
    );
}

#[test]
fn scene_nan_and_infinity() {
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"supertoroid\"\nk = 2\nn = nan\n"),
        "s.toml:8",
        "model[0].n",
        "finite",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\na = [1, inf, 1]\n"),
        "s.toml:7",
        "model[0].a[1]",
        "finite",
    );
    check(
        "s.toml",
        "[camera]\neye = [0, -nan, 2]\ntarget = [0, 0, 0]\n",
        "s.toml:2",
        "camera.eye[1]",
        "finite",
    );
}

#[test]
fn scene_negative_segment_count() {
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nsegments = [10, -3]\n"),
        "s.toml:7",
        "model[0].segments[1]",
        "got -3",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nsegments = [2, 4]\n"),
        "s.toml:7",
        "model[0].segments",
        "at least 3",
    );
    let (err, shown) = error_of(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nsegments = [4096, 4096]\n"),
    );
    assert!(matches!(err, Error::Limit { .. }), "{shown}");
    assert!(shown.starts_with("s.toml:7:"), "{shown}");
}

#[test]
fn scene_bspline_order_beyond_its_points() {
    let text = format!(
        "{HEAD}[[model]]\nkind = \"bspline\"\norder = [5, 2]\ncontrol_points = [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]\n"
    );
    check("s.toml", &text, "s.toml:7", "model[0].order", "got 5");
    let ragged = format!(
        "{HEAD}[[model]]\nkind = \"bezier\"\ncontrol_points = [[[0,0,0],[1,0,0]],[[0,1,0]]]\n"
    );
    check(
        "s.toml",
        &ragged,
        "s.toml:7",
        "model[0].control_points",
        "row 1 has 1 points",
    );
}

#[test]
fn scene_truncated_file() {
    let full = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/scenes/fig3_1_bezier.toml"
    ))
    .unwrap();
    // Cut inside the control-point array: a syntax error at the end.
    let cut = &full[..full.find("[0.5, 0.5, 1.5]").unwrap()];
    let line = cut.lines().count();
    let (_, shown) = error_of("cut.toml", cut);
    assert!(shown.starts_with(&format!("cut.toml:{line}:")), "{shown}");
    assert!(shown.contains("TOML syntax"), "{shown}");
    // Cut just before the model: a missing table.
    let cut = &full[..full.find("[[model]]").unwrap()];
    check("cut.toml", cut, "cut.toml:1", "model", "missing field");
}

#[test]
fn scene_unknown_keys_and_values() {
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\nk = 2\n"),
        "s.toml:7",
        "model[0].k",
        "unknown key",
    );
    check(
        "s.toml",
        &format!("{HEAD}[render]\nfilter = \"gaussian\"\n[[model]]\nkind = \"superellipsoid\"\n"),
        "s.toml:6",
        "render.filter",
        "unknown filter",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"cube\"\n"),
        "s.toml:6",
        "model[0].kind",
        "expected one of",
    );
    check(
        "s.toml",
        &format!(
            "{HEAD}[[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"checker:8:9\"\n"
        ),
        "s.toml:8",
        "model[0].layer[0].texture",
        "checker:SIZE:CHECKS",
    );
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"superellipsoid\"\ntransform = [{{ spin = 3 }}]\n"),
        "s.toml:7",
        "model[0].transform[0].spin",
        "unknown key",
    );
    check(
        "s.toml",
        &format!(
            "{HEAD}[[model]]\nkind = \"superellipsoid\"\ntransform = [{{ scale = [1, 0, 1] }}]\n"
        ),
        "s.toml:7",
        "model[0].transform[0].scale",
        "non-zero",
    );
    check(
        "s.toml",
        "[camera]\neye = [0, 0, 0]\ntarget = [0, 0, 0]\n[[model]]\nkind = \"superellipsoid\"\n",
        "s.toml:3",
        "camera.target",
        "must differ",
    );
    check(
        "s.toml",
        "[output]\nsize = [0, 10]\n",
        "s.toml:2",
        "output.size[0]",
        "from 1 to 16384",
    );
}

#[test]
fn model_file_errors() {
    check(
        "m.txm",
        "format = \"txtmp-model\"\nversion = 1\nkind = \"superellipsoid\"\nm = -1\n",
        "m.txm:4",
        "m",
        "between 0.01 and 10",
    );
    check(
        "m.txm",
        "version = 1\nkind = \"superellipsoid\"\n",
        "m.txm:1",
        "format",
        "missing field",
    );
    check(
        "m.txm",
        "format = \"png\"\nversion = 1\n",
        "m.txm:1",
        "format",
        "expected \"txtmp-model\"",
    );
    check(
        "m.txm",
        "format = \"txtmp-model\"\nversion = 1\nkind = \"mesh\"\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\ntriangles = [[0, 1, 3]]\n",
        "m.txm:5",
        "triangles",
        "uses vertex 3",
    );
    check(
        "m.txm",
        "format = \"txtmp-model\"\nversion = 1\nkind = \"supertoroid\"\nk = 3\nsegments = [8, ",
        "m.txm:5",
        "",
        "TOML syntax",
    );
    let (err, shown) = error_of(
        "m.txm",
        "format = \"txtmp-model\"\nversion = 2\nkind = \"superellipsoid\"\n",
    );
    assert!(
        matches!(err, Error::Unsupported { .. }) && shown.starts_with("m.txm:2:"),
        "{shown}"
    );
}

#[test]
fn obj_errors() {
    check(
        "o.obj",
        "v 0 0 0\nv 1 0 x\n",
        "o.obj:2",
        "v",
        "\"x\" is not a number",
    );
    check(
        "o.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
        "o.obj:4",
        "f",
        "vertex index 4 is out of range",
    );
    check(
        "o.obj",
        "v 0 0 0\nv 1 0 0\nf 1 2\n",
        "o.obj:3",
        "f",
        "needs 3 corners",
    );
    check(
        "o.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3\n",
        "o.obj:5",
        "f",
        "some corners but not all",
    );
    check(
        "o.obj",
        "v 0 0 0\nv nan 0 0\n",
        "o.obj:2",
        "v",
        "not finite",
    );
    let (_, shown) = error_of("o.obj", "v 0 0 0\n");
    assert!(
        shown.contains("o.obj") && shown.contains("no faces"),
        "{shown}"
    );
}

#[test]
fn a_missing_mesh_file_is_reported_where_the_scene_names_it() {
    check(
        "s.toml",
        &format!("{HEAD}[[model]]\nkind = \"mesh\"\npath = \"nothere.obj\"\n"),
        "s.toml:7",
        "model[0].path",
        "cannot read",
    );
    // An error inside the referenced file names that file.
    let dir = tempdir("nested_mesh");
    std::fs::write(dir.join("broken.obj"), "v 0 0 0\nf 1 1 9\n").unwrap();
    std::fs::write(
        dir.join("s.toml"),
        format!("{HEAD}[[model]]\nkind = \"mesh\"\npath = \"broken.obj\"\n"),
    )
    .unwrap();
    let shown = Scene::from_file(&dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(shown.contains("broken.obj:2"), "{shown}");
}

#[test]
fn scene_light_material_and_bumps() {
    let model = "[[model]]\nkind = \"superellipsoid\"\n";
    check(
        "s.toml",
        &format!("{HEAD}[render]\nshading = \"flat\"\n{model}"),
        "s.toml:6",
        "render.shading",
        "expected one of: gouraud, none, phong",
    );
    check(
        "s.toml",
        &format!("{HEAD}[render]\nbump_height = 0\n{model}"),
        "s.toml:6",
        "render.bump_height",
        "must be from 1 to 256, got 0",
    );
    check(
        "s.toml",
        &format!("{HEAD}[render]\nbump_width = 300\n{model}"),
        "s.toml:6",
        "render.bump_width",
        "must be from 1 to 256, got 300",
    );
    check(
        "s.toml",
        &format!("{HEAD}{model}color = [300, 0, 0]\n"),
        "s.toml:7",
        "model[0].color[0]",
        "must be from 0 to 255",
    );
    check(
        "s.toml",
        &format!("{HEAD}{model}specular = 1.5\n"),
        "s.toml:7",
        "model[0].specular",
        "must be from 0 to 1, got 1.5",
    );
    check(
        "s.toml",
        &format!("{HEAD}{model}glossiness = 0.5\n"),
        "s.toml:7",
        "model[0].glossiness",
        "must be from 1 to 10000",
    );
    check(
        "s.toml",
        &format!("{HEAD}[light]\n[[light.extra]]\ndirection = [0, 0, 0]\n{model}"),
        "s.toml:7",
        "light.extra[0].direction",
        "must not be zero",
    );
    check(
        "s.toml",
        &format!("{HEAD}[light]\n{}{model}", "[[light.extra]]\n".repeat(8)),
        "s.toml:6",
        "light.extra",
        "the most lights beside the first is 7",
    );
    let layer = "[[model.layer]]\ntexture = \"sky:64\"\n";
    check(
        "s.toml",
        &format!("{HEAD}{model}{layer}mapping = \"environment\"\nbump = 0.1\n"),
        "s.toml:10",
        "model[0].layer[0].bump",
        "a bump layer needs a height on the surface",
    );
    check(
        "s.toml",
        &format!("{HEAD}{model}{layer}transparency = 0.5\nbump = 0.1\n"),
        "s.toml:9",
        "model[0].layer[0].transparency",
        "a bump layer colours nothing",
    );
    check(
        "s.toml",
        &format!("{HEAD}{model}{layer}bump = 1e300\n"),
        "s.toml:9",
        "model[0].layer[0].bump",
        "must be from",
    );
}
