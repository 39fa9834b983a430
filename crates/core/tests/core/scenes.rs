//! Scene files: the examples, the default scene, and what the schema means.

use std::path::{Path, PathBuf};

use glam::{DMat4, DVec2, DVec3};
use txtmp_core::mesh::{Transform, world_from_object};
use txtmp_core::sample::{Level, Samples};
use txtmp_core::scene::{Filter, Hidden, Mapping, Mode, Projection, Shading, TextureSource, Wrap};
use txtmp_core::{Geometry, Scene};

fn examples() -> Vec<PathBuf> {
    let root = Path::new(crate::support::WORKSPACE);
    let mut files: Vec<PathBuf> = ["examples/scenes", "examples/quality"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_scene_loads_and_tessellates() {
    let files = examples();
    assert!(files.len() >= 7, "{files:?}");
    let mut kinds = std::collections::BTreeSet::new();
    for path in &files {
        let scene = Scene::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        for m in &scene.models {
            kinds.insert(m.model.geometry.kind());
            let mesh = m.model.world_mesh().unwrap();
            assert!(
                mesh.is_finite() && mesh.triangle_count() > 0,
                "{}",
                path.display()
            );
        }
    }
    let all = [
        "bezier",
        "bspline",
        "mesh",
        "superellipsoid",
        "superhyperboloid",
        "supertoroid",
    ];
    assert_eq!(kinds.into_iter().collect::<Vec<_>>(), all);
}

#[test]
fn the_default_scene_is_a_checker_superellipsoid() {
    let scene = Scene::default_scene();
    assert_eq!(scene.models.len(), 1);
    assert_eq!(scene.models[0].model.geometry.kind(), "superellipsoid");
    assert_eq!(
        scene.models[0].layers[0].texture,
        TextureSource::Checker {
            size: 256,
            checks: 8
        }
    );
}

#[test]
fn every_key_of_the_schema_is_read() {
    let text = r#"
[output]
size = [320, 200]
background = [1, 2, 3]

[camera]
projection = "axonometric"
height = 5.5
eye = [1, 2, 3]
target = [0, 0, 0]
up = [0, 1, 0]

[light]
direction = [0, 0, 1]
intensity = 0.5
ambient = 0.25

[[light.extra]]
direction = [1, 2, 3]
intensity = 0.75

[render]
filter = "super:4"
shading = "none"
culling = false
hidden = "depth-sort"
mode = "wireframe"
interpolation = "affine"
colormap = "adaptive"
dither = "fs"
bump_height = 4
bump_width = 12

[[model]]
name = "first"
kind = "superhyperboloid"
m = 0.5
n = 2
a = [1, 2, 3]
v_max = 0.75
segments = [8, 4]
transform = [{ translate = [1, 0, 0] }, { scale = 2 }]
color = [9, 8, 7]
specular = 0.75
glossiness = 64

[[model.layer]]
texture = "pictures/brick.png"
mapping = "normal-sphere"
template = { centre = [0.5, 0, -1e-3], axis = [1, 1, 0], size = [2, 2, 3] }
ray = "centroid"
transparency = 0.5
repeat = [2, 3]
wrap = "mirror"
flip_v = true

[[model.layer]]
texture = "pictures/height.png"
bump = 0.05
"#;
    let scene = Scene::from_toml(text, Path::new("s.toml"), Path::new("/base")).unwrap();
    assert_eq!(scene.output.size, [320, 200]);
    assert_eq!(scene.output.background, [1, 2, 3]);
    assert_eq!(
        scene.camera.projection,
        Projection::Axonometric { height: 5.5 }
    );
    assert_eq!(scene.camera.up, DVec3::Y);
    assert_eq!(scene.light.intensity, 0.5);
    assert_eq!(
        scene.light.extra,
        vec![txtmp_core::scene::Directional {
            direction: DVec3::new(1.0, 2.0, 3.0),
            intensity: 0.75
        }]
    );
    assert_eq!(scene.render.filter, Filter::Super(Samples::new(4).unwrap()));
    assert_eq!(scene.render.shading, Shading::None);
    assert!(!scene.render.culling);
    assert_eq!(scene.render.hidden, Hidden::DepthSort);
    assert_eq!(scene.render.mode, Mode::Wireframe);
    let m = &scene.models[0];
    assert_eq!(m.name.as_deref(), Some("first"));
    let Geometry::Superquadric(q) = &m.model.geometry else {
        panic!()
    };
    assert_eq!(
        (q.m, q.n, q.a, q.segments),
        (0.5, 2.0, [1.0, 2.0, 3.0], [8, 4])
    );
    assert_eq!(
        m.model.transform,
        vec![
            Transform::Translate(DVec3::X),
            Transform::Scale(DVec3::splat(2.0))
        ]
    );
    let l = &m.layers[0];
    assert_eq!(
        l.texture,
        TextureSource::Image(PathBuf::from("/base/pictures/brick.png"))
    );
    assert_eq!(l.mapping, Mapping::NormalSphere);
    assert_eq!(
        (l.transparency, l.repeat, l.wrap, l.flip_v),
        (0.5, DVec2::new(2.0, 3.0), Wrap::Mirror, true)
    );
    assert_eq!(l.bump, None);
    assert_eq!(m.layers[1].bump, Some(0.05));
    assert_eq!(
        (scene.render.bumps.height, scene.render.bumps.width),
        (4, 12)
    );
    assert_eq!(
        m.material,
        txtmp_core::scene::Material::new([9, 8, 7], 0.75, 64.0)
    );
}

#[test]
fn every_filter_name_parses_and_prints_back() {
    for name in [
        "point",
        "bilinear",
        "trilinear",
        "sat",
        "sat-adaptive",
        "ri2",
        "ri3",
        "ri4",
        "ewa",
        "super:1",
        "jitter:16",
    ] {
        assert_eq!(Filter::parse(name).unwrap().to_string(), name);
    }
    assert_eq!(Filter::parse("ri1").unwrap(), Filter::parse("sat").unwrap());
    for bad in ["Bilinear", "super:0", "super:17", "jitter:x", "ri5", ""] {
        assert!(Filter::parse(bad).is_err(), "{bad}");
    }
}

#[test]
fn the_quality_knob_sets_the_auto_level() {
    let scene = |render: &str| {
        let text = format!(
            "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[render]\n{render}\n[[model]]\nkind = \"superellipsoid\"\n"
        );
        Scene::from_toml(&text, Path::new("q.toml"), Path::new("."))
    };
    // No filter named: auto at quality 0.5, in a file and in the app's
    // default scene alike.
    let auto = Filter::Auto(Level::new(2).unwrap());
    assert_eq!(scene("").unwrap().render.filter, auto);
    assert_eq!(Scene::default_scene().render.filter, auto);
    for (q, level) in [(0.0, 0), (0.2, 1), (0.5, 2), (0.75, 3), (1.0, 4)] {
        let s = scene(&format!("filter = \"auto\"\nquality = {q}")).unwrap();
        assert_eq!(
            s.render.filter,
            Filter::Auto(Level::new(level).unwrap()),
            "quality {q}"
        );
    }
    assert_eq!(
        scene("filter = \"auto\"").unwrap().render.filter,
        Filter::Auto(Level::new(2).unwrap())
    );
    for (name, level) in [
        ("auto:0", 0),
        ("auto:0.25", 1),
        ("auto:0.75", 3),
        ("auto:1", 4),
    ] {
        let f = Filter::parse(name).unwrap();
        assert_eq!(f, Filter::Auto(Level::new(level).unwrap()));
        assert_eq!(f.to_string(), name);
    }
    for bad in ["auto:x", "auto:1.5", "auto:-0.1", "auto:"] {
        assert!(
            Filter::parse(bad)
                .unwrap_err()
                .contains("quality from 0 to 1"),
            "{bad}"
        );
    }
    let e = scene("filter = \"sat\"\nquality = 0.5")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("render.quality") && e.contains("filter = \"auto\" only"),
        "{e}"
    );
    let e = scene("filter = \"auto\"\nquality = 2")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("render.quality") && e.contains("from 0 to 1"),
        "{e}"
    );
}

#[test]
fn transform_steps_apply_in_the_order_listed() {
    let steps = [
        Transform::Rotate {
            axis: DVec3::Z,
            angle_deg: 90.0,
        },
        Transform::Translate(DVec3::X),
    ];
    let m = world_from_object(&steps);
    // Rotate first: +x goes to +y, then moves by +x.
    let p = m.transform_point3(DVec3::X);
    assert!((p - DVec3::new(1.0, 1.0, 0.0)).length() < 1e-12, "{p:?}");
    // A rotation about an arbitrary axis keeps the axis fixed and turns
    // perpendicular vectors by the angle.
    let axis = DVec3::new(1.0, 1.0, 1.0);
    let r = Transform::Rotate {
        axis,
        angle_deg: 120.0,
    }
    .matrix();
    assert!((r.transform_vector3(axis) - axis).length() < 1e-12);
    let q = r.transform_point3(DVec3::X);
    assert!((q - DVec3::Y).length() < 1e-12, "{q:?}"); // 120° about (1,1,1) cycles the axes
    assert_eq!(world_from_object(&[]), DMat4::IDENTITY);
}

#[test]
fn mirroring_keeps_normals_outward() {
    let text = r#"
[camera]
eye = [0, -5, 0]
target = [0, 0, 0]
[[model]]
kind = "superellipsoid"
transform = [{ scale = [-1, 1, 1] }]
"#;
    let scene = Scene::from_toml(text, Path::new("s.toml"), Path::new(".")).unwrap();
    let mesh = scene.models[0].model.world_mesh().unwrap();
    for t in 0..mesh.triangle_count() {
        let c: glam::Vec3 = mesh.triangle_positions(t).iter().sum::<glam::Vec3>() / 3.0;
        assert!(mesh.face_normal(t).dot(c) > 0.0);
    }
    for v in &mesh.vertices {
        assert!(v.normal.dot(v.position) > 0.0, "{v:?}");
    }
}

#[test]
fn mesh_paths_resolve_against_the_scene_folder() {
    let path = Path::new(crate::support::WORKSPACE).join("examples/scenes/mesh_files.toml");
    let scene = Scene::from_file(&path).unwrap();
    // The model file's own rotation comes before the scene's translation.
    let pillow = &scene.models[1].model;
    assert_eq!(pillow.transform.len(), 2);
    assert!(matches!(pillow.transform[0], Transform::Rotate { .. }));
    assert_eq!(
        pillow.transform[1],
        Transform::Translate(DVec3::new(1.8, 0.0, 0.0))
    );
}

#[test]
fn written_scenes_read_back_equal() {
    // Every example, the default scene, and one scene holding a model of
    // every kind with awkward numbers, a name to escape and every option
    // away from its default.
    let mut scenes: Vec<(Scene, PathBuf)> = examples()
        .iter()
        .map(|p| {
            let base = p.parent().unwrap().to_path_buf();
            (Scene::from_file(p).unwrap(), base)
        })
        .collect();
    scenes.push((Scene::default_scene(), PathBuf::from(".")));
    let text = r#"
[output]
size = [320, 200]
background = [1, 2, 3]
[camera]
projection = "axonometric"
height = 5.5
eye = [0.1, 0.2, 0.30000000000000004]
target = [0, 0, 1e-300]
up = [0, 1, 0]
[light]
direction = [0, 0, 1]
intensity = 0.5
ambient = 0.25
[[light.extra]]
direction = [1, 0, 0.5]
intensity = 0.125
[[light.extra]]
direction = [0, -1, 0]
[render]
filter = "auto:0.75"
filter_space = "uvw"
shading = "none"
culling = false
hidden = "depth-sort"
mode = "wireframe"
interpolation = "affine"
colormap = "adaptive"
dither = "fs"
memory_limit = "1.5GiB"
bump_height = 3
bump_width = 17
[[model]]
name = "a \"quoted\" \\ name\twith a tab"
kind = "supertoroid"
k = 3
color = [10, 20, 30]
specular = 0.25
glossiness = 7.5
[[model.layer]]
texture = "pictures/brick.png"
mapping = "normal-sphere"
template = { centre = [0.5, 0, -1e-3], axis = [1, 1, 0], size = [2, 2, 3] }
ray = "centroid"
transparency = 0.5
repeat = [2, 3]
wrap = "mirror"
flip_v = true
[[model.layer]]
texture = "/elsewhere/wood.jpg"
[[model.layer]]
texture = "zoneplate:64"
[[model.layer]]
texture = "noise:3"
mapping = "solid"
bump = -0.125
"#;
    let base = PathBuf::from("/base");
    let mut rich = Scene::from_toml(text, Path::new("rich.toml"), &base).unwrap();
    for model in crate::files::every_kind() {
        rich.models.push(txtmp_core::scene::SceneModel {
            name: None,
            model,
            material: txtmp_core::scene::Material::default(),
            layers: Vec::new(),
        });
    }
    scenes.push((rich, base.clone()));
    for (scene, base) in &scenes {
        let text = scene.to_toml(base).unwrap();
        let back = Scene::from_toml(&text, Path::new("written.toml"), base)
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(&back, scene, "{text}");
    }
    // The image under the base is written relative to it; the other stays
    // absolute.
    let text = scenes.last().unwrap().0.to_toml(&base).unwrap();
    assert!(text.contains("texture = \"pictures/brick.png\""), "{text}");
    assert!(text.contains("texture = \"/elsewhere/wood.jpg\""), "{text}");
    // Through a file: atomic, and a scene that cannot be written leaves the
    // old file as it was.
    let dir = crate::files::tempdir("scene_write");
    let path = dir.join("s.toml");
    scenes[0].0.write_file(&path).unwrap();
    assert_eq!(Scene::from_file(&path).unwrap(), scenes[0].0);
    let mut empty = scenes[0].0.clone();
    empty.models.clear();
    let err = empty.write_file(&path).unwrap_err().to_string();
    assert!(err.contains("model"), "{err}");
    assert_eq!(Scene::from_file(&path).unwrap(), scenes[0].0);
}
