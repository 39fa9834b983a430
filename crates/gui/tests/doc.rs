//! The document without a window: undo and redo, the dirty flag, the
//! surface parameters, loading and saving, the mesh built by hand.

use std::path::{Path, PathBuf};

use txtmp_core::Scene;
use txtmp_core::glam::DVec3;
use txtmp_core::mesh::{Geometry, Shape, Transform};
use txtmp_gui::doc::{Document, Kind};

fn tempdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bits(doc: &Document) -> Vec<[u32; 8]> {
    let m = doc.selected().unwrap().model.world_mesh().unwrap();
    m.vertices
        .iter()
        .map(|v| {
            let [a, b, c] = v.position.to_array().map(f32::to_bits);
            let [d, e, f] = v.normal.to_array().map(f32::to_bits);
            let [g, h] = v.uv.to_array().map(f32::to_bits);
            [a, b, c, d, e, f, g, h]
        })
        .collect()
}

#[test]
fn undo_after_a_transformation_restores_the_vertices_bit_for_bit() {
    let mut doc = Document::new(Scene::default_scene());
    let before = bits(&doc);
    assert!(!doc.is_dirty());
    doc.transform(Transform::Rotate {
        axis: DVec3::new(1.0, 2.0, 3.0),
        angle_deg: 33.3,
    })
    .unwrap();
    doc.transform(Transform::Scale(DVec3::new(1.5, 0.7, 2.0)))
        .unwrap();
    assert_ne!(bits(&doc), before);
    assert!(doc.is_dirty());
    assert_eq!(doc.undo_label(), Some("Transformation"));
    assert!(doc.undo() && doc.undo());
    assert_eq!(bits(&doc), before);
    // Back where it was saved (here: loaded): not dirty.
    assert!(!doc.is_dirty());
    assert!(!doc.undo());
    // Redo makes both steps again, to the bit.
    assert!(doc.redo() && doc.redo());
    assert_eq!(doc.selected().unwrap().model.transform.len(), 2);
    // A bad step is refused and leaves no undo step.
    let err = doc
        .transform(Transform::Scale(DVec3::new(1.0, 0.0, 1.0)))
        .unwrap_err();
    assert!(err.contains("scale"), "{err}");
    assert_eq!(doc.selected().unwrap().model.transform.len(), 2);
}

#[test]
fn a_drag_is_one_undo_step() {
    let mut doc = Document::new(Scene::default_scene());
    let eye = doc.scene().camera.eye;
    for k in 1..=10 {
        doc.set_depth(f64::from(k) * 0.1);
    }
    doc.end_live();
    let forward = (doc.scene().camera.target - doc.scene().camera.eye).normalize();
    assert!((doc.scene().camera.eye - (eye + forward)).length() < 1e-12);
    assert!(doc.undo());
    assert_eq!(doc.scene().camera.eye, eye);
    assert_eq!(doc.state().depth, 0.0);
}

#[test]
fn surface_parameters_apply_to_the_selected_model_and_bad_ones_are_refused() {
    let mut doc = Document::new(Scene::default_scene());
    let mut p = doc.state().params.clone();
    p.m = 0.25;
    p.n = 3.0;
    p.generated = [20, 10];
    doc.apply_params(p.clone()).unwrap();
    let Geometry::Superquadric(q) = &doc.selected().unwrap().model.geometry else {
        panic!("not a superquadric");
    };
    assert_eq!((q.m, q.n, q.segments), (0.25, 3.0, [20, 10]));
    let good = doc.state().clone();
    for (field, bad) in [
        ("m", {
            let mut b = p.clone();
            b.m = 11.0;
            b
        }),
        ("a", {
            let mut b = p.clone();
            b.a[1] = -1.0;
            b
        }),
        ("k", {
            let mut b = p.clone();
            b.k = 0.5;
            b
        }),
        ("segments", {
            let mut b = p.clone();
            b.generated = [2, 10];
            b
        }),
    ] {
        let e = doc.apply_params(bad).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert_eq!(doc.state(), &good, "{field}: the document changed");
    }
    // For a B-spline, orders above the control points are refused.
    doc.set_kind(Kind::BSpline);
    let mut b = doc.state().params.clone();
    b.order = [5, 3];
    assert_eq!(doc.apply_params(b).unwrap_err().field, "order");
}

#[test]
fn control_points_make_a_surface_facing_the_viewer() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut doc = Document::new(scene);
    doc.set_kind(Kind::Bezier);
    let eye = doc.scene().camera.eye;
    let mut made = false;
    for j in 0..4 {
        for i in 0..4 {
            // Rows advance down the screen: seen from the eye this winds
            // clockwise, so the document turns the rows round.
            made = doc.add_control_point(DVec3::new(f64::from(i), 0.0, -f64::from(j)), eye);
        }
    }
    assert!(made && doc.state().pending.is_empty());
    let m = doc.selected().unwrap();
    assert_eq!(m.model.geometry.kind(), "bezier");
    let mesh = m.model.world_mesh().unwrap();
    let n = mesh.face_normal(0).as_dvec3();
    let p = mesh.triangle_positions(0)[0].as_dvec3();
    assert!(n.dot(eye - p) > 0.0, "the surface turns its back: {n}");
}

#[test]
fn a_hand_built_mesh_attaches_removes_and_empties() {
    let mut scene = Scene::default_scene();
    scene.models.clear();
    let mut doc = Document::new(scene);
    doc.set_kind(Kind::Mesh);
    let eye = DVec3::new(0.0, 0.0, 10.0);
    assert_eq!(doc.add_corner(DVec3::ZERO, eye), 1);
    assert_eq!(doc.add_corner(DVec3::new(0.0, 1.0, 0.0), eye), 2);
    assert_eq!(doc.add_corner(DVec3::X, eye), 0);
    let mesh = doc.attachable_mesh().unwrap().clone();
    assert_eq!(mesh.triangles.len(), 1);
    // Wound to face the eye, whatever the click order.
    let m = doc.selected().unwrap().model.world_mesh().unwrap();
    assert!(m.face_normal(0).z > 0.99);
    let p = DVec3::new(1.0, 1.0, 0.0);
    let edge = mesh.nearest_edge(p).unwrap();
    assert!(doc.attach(p));
    let after = doc.attachable_mesh().unwrap();
    let t = after.triangles[1];
    assert!(t.contains(&edge[0]) && t.contains(&edge[1]));
    assert_eq!(after.positions[t[2] as usize], p);
    // Middle button twice: an empty mesh, which renders and saves as no
    // model at all.
    assert!(doc.remove_last_triangle() && doc.remove_last_triangle());
    assert!(!doc.remove_last_triangle());
    assert_eq!(doc.scene().models.len(), 1);
    assert!(doc.render_scene().models.is_empty());
    let renderer = txtmp_core::Renderer::new(1);
    let prepared = renderer.prepare(&doc.render_scene()).unwrap();
    let mut target = prepared.new_target().unwrap();
    let stats = renderer
        .render(&prepared, &mut target, &txtmp_core::Control::default())
        .unwrap();
    assert_eq!(stats.triangles_in, 0);
    // The next three clicks rebuild it in place.
    for p in [DVec3::ZERO, DVec3::X, DVec3::Y] {
        doc.add_corner(p, eye);
    }
    assert_eq!(doc.scene().models.len(), 1);
    assert_eq!(doc.attachable_mesh().unwrap().triangles.len(), 1);
}

#[test]
fn save_then_load_restores_the_scene_and_a_failed_load_changes_nothing() {
    let dir = tempdir("doc_files");
    let mut doc = Document::new(Scene::default_scene());
    doc.set_superquadric(Shape::Supertoroid { k: 0.0 }).unwrap();
    doc.transform(Transform::Translate(DVec3::new(0.1, 0.2, 0.3)))
        .unwrap();
    doc.set_texture("zoneplate:128").unwrap();
    let scene_path = dir.join("s.toml");
    doc.save(&scene_path).unwrap();
    assert!(!doc.is_dirty());
    let saved = doc.scene().clone();
    // The model alone, too.
    let model_path = dir.join("m.txm");
    doc.save(&model_path).unwrap();
    doc.clear();
    assert!(doc.is_dirty() && doc.scene().models.is_empty());
    doc.load(&scene_path).unwrap();
    assert_eq!(doc.scene(), &saved);
    assert!(!doc.is_dirty());
    doc.load(&model_path).unwrap();
    assert_eq!(doc.scene().models[0].model, saved.models[0].model);
    // Bad files: the error names the file and line; nothing changes.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\n[[model]]\nkind = \"supertoroid\"\nk = 0.5\n").unwrap();
    let before = doc.state().clone();
    let err = doc.load(&bad).unwrap_err().to_string();
    assert!(
        err.contains("bad.toml:7:") && err.contains("model[0].k"),
        "{err}"
    );
    let err = doc.load(&dir.join("missing.txm")).unwrap_err().to_string();
    assert!(err.contains("missing.txm"), "{err}");
    assert_eq!(doc.state(), &before);
    // A texture that does not load is refused and changes nothing.
    let err = doc
        .set_texture(&dir.join("none.png").display().to_string())
        .unwrap_err();
    assert!(err.contains("none.png"), "{err}");
    assert_eq!(doc.state(), &before);
}
