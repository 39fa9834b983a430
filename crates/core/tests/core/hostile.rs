//! Hostile input beyond the corpus: what the memory budget weighs against
//! what is built, reads that cannot block or run away, thread counts, and
//! writers that only write what their readers take back.

use std::path::Path;

use txtmp_core::colormap::{Indexed8, from_png, read_indexed, to_png, write_indexed};
use txtmp_core::glam::{DVec2, DVec3, Vec2, Vec3};
use txtmp_core::io::model_file::{read_model_file, write_model_file};
use txtmp_core::io::obj::{read_obj, write_obj};
use txtmp_core::io::{read_bytes, write_atomic};
use txtmp_core::mesh::{Shape, Superquadric, Transform};
use txtmp_core::sample::{Tables, Wrap};
use txtmp_core::scene::{Filter, FilterSpace};
use txtmp_core::texture::Texture;
use txtmp_core::{Geometry, Mesh, Model, Renderer, Scene, Vertex};

use crate::files::tempdir;
use crate::support::Rng;

#[test]
fn the_budget_estimate_covers_what_is_built() {
    let mut rng = Rng::new(5);
    for (w, h) in [(1, 1), (2, 1), (37, 5), (64, 64), (451, 300), (1024, 3)] {
        let texels: Vec<[u8; 3]> = (0..w * h)
            .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
            .collect();
        let texture = Texture::from_top_rows(w, h, &texels).unwrap();
        for name in Filter::EACH_KIND
            .iter()
            .chain(&["ri1", "auto:0.5", "auto:1"])
        {
            let filter = Filter::parse(name).unwrap();
            for space in [FilterSpace::Rgb, FilterSpace::Linear, FilterSpace::Uvw] {
                for wraps in [
                    &[Wrap::Repeat][..],
                    &[Wrap::Repeat, Wrap::Mirror, Wrap::Clamp],
                ] {
                    let built = Tables::for_layers(texture.clone(), filter, space, wraps);
                    let held = built.heap_bytes();
                    let estimate = Tables::estimate_bytes(w, h, filter, space, wraps.len());
                    let what = format!("{w}×{h} {name} {space:?} {} wraps", wraps.len());
                    assert!(
                        estimate >= held,
                        "{what}: estimate {estimate} < built {held}"
                    );
                    assert!(
                        estimate <= held * 2 + (64 << 10),
                        "{what}: estimate {estimate} far above built {held}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_scene_over_its_budget_is_refused_before_anything_is_built() {
    let text = |limit: &str, filter: &str| {
        format!(
            "[camera]\neye = [3, -4, 2]\ntarget = [0, 0, 0]\n[render]\nfilter = \"{filter}\"\nmemory_limit = \"{limit}\"\n\
             [[model]]\nkind = \"superellipsoid\"\n[[model.layer]]\ntexture = \"checker:4096:8\"\n"
        )
    };
    let scene = |limit, filter| {
        Scene::from_toml(&text(limit, filter), Path::new("b.toml"), Path::new(".")).unwrap()
    };
    let r = Renderer::new(1);
    // 4096² with a summed-area table: 64 MiB of texels and over 500 MB of table.
    let Err(err) = r.prepare(&scene("256MiB", "sat")) else {
        panic!("a 4096² sat under 256 MiB was accepted")
    };
    let err = err.to_string();
    for words in [
        "render.memory_limit",
        "needs about",
        "268.4 MB",
        "model[0].layer[0].texture",
    ] {
        assert!(err.contains(words), "want {words:?} in {err}");
    }
    // The same texture point-sampled fits, and so does sat under 1 GiB.
    r.prepare(&scene("256MiB", "point")).unwrap();
    r.prepare(&scene("1GiB", "sat")).unwrap();
    // Thousands of big models are weighed too, from their parameters.
    let mut many = scene("1GiB", "point");
    let model = many.models[0].clone();
    many.models = vec![model; 64];
    for m in &mut many.models {
        if let Geometry::Superquadric(q) = &mut m.model.geometry {
            q.segments = [2048, 1024];
        }
    }
    let Err(err) = r.prepare(&many) else {
        panic!("64 models of 2M cells under 1 GiB were accepted")
    };
    let err = err.to_string();
    assert!(err.contains("meshes") && err.contains("model["), "{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn reads_never_block_or_run_away() {
    let dir = tempdir("hostile_reads");
    let fifo = dir.join("pipe.png");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo");
    // Opening a FIFO with no writer would block: it is refused unopened.
    for path in [fifo.as_path(), Path::new("/dev/zero")] {
        let err = read_bytes(path).unwrap_err().to_string();
        assert!(err.contains("not a regular file"), "{err}");
        let err = Texture::load(path).unwrap_err().to_string();
        assert!(err.contains("not a regular file"), "{err}");
    }
    let err = read_bytes(&dir).unwrap_err().to_string();
    assert!(err.contains("is a folder"), "{err}");
}

#[test]
fn thread_counts_are_capped() {
    assert_eq!(
        Renderer::new(100_000).threads(),
        txtmp_core::limits::MAX_THREADS
    );
    assert_eq!(
        Renderer::new(usize::MAX).threads(),
        txtmp_core::limits::MAX_THREADS
    );
}

/// A hostile number: usually ordinary, sometimes huge, tiny, infinite or
/// NaN.
fn hostile(rng: &mut Rng) -> f64 {
    match (rng.next_f64() * 10.0) as u32 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => 1e39,
        3 => -3.4e38,
        4 => 1e-320,
        _ => rng.range(-10.0, 10.0),
    }
}

#[test]
fn obj_files_written_read_back_or_are_refused() {
    let dir = tempdir("hostile_obj");
    let mut rng = Rng::new(7);
    let (mut written, mut refused) = (0, 0);
    for case in 0..200 {
        let n = 3 + (rng.next_f64() * 5.0) as u32;
        let f = |rng: &mut Rng| {
            if rng.next_f64() < 0.1 {
                hostile(rng) as f32
            } else {
                rng.range(-5.0, 5.0) as f32
            }
        };
        let vertices = (0..n)
            .map(|_| Vertex {
                position: Vec3::new(f(&mut rng), f(&mut rng), f(&mut rng)),
                normal: Vec3::Z,
                uv: Vec2::new(f(&mut rng), f(&mut rng)),
            })
            .collect();
        let k = if rng.next_f64() < 0.1 { n + 1 } else { n };
        let triangles = (0..1 + (rng.next_f64() * 4.0) as u32)
            .map(|_| [0; 3].map(|_: u32| (rng.next_f64() * f64::from(k)) as u32))
            .collect();
        let mesh = Mesh {
            vertices,
            triangles,
        };
        let name = if case % 3 == 0 {
            "two\nlines f 1 2 3"
        } else {
            "m"
        };
        let path = dir.join(format!("{case}.obj"));
        match write_obj(&path, &[(name, &mesh)]) {
            Ok(()) => {
                written += 1;
                let back = read_obj(&path).unwrap_or_else(|e| panic!("case {case}: {e}"));
                // The reader numbers vertices by first use: compare corners.
                assert_eq!(back.triangles.len(), mesh.triangles.len(), "case {case}");
                let uvs = back.uvs.as_ref().expect("uvs written");
                for (b, t) in back.triangles.iter().zip(&mesh.triangles) {
                    for (&i, &j) in b.iter().zip(t) {
                        let v = mesh.vertices[j as usize];
                        assert_eq!(
                            back.positions[i as usize].as_vec3(),
                            v.position,
                            "case {case}"
                        );
                        assert_eq!(uvs[i as usize].as_vec2(), v.uv, "case {case}");
                    }
                }
            }
            Err(_) => {
                refused += 1;
                assert!(!path.exists(), "case {case}: a refused write left a file");
            }
        }
    }
    assert!(
        written > 20 && refused > 20,
        "{written} written, {refused} refused"
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        written,
        "no temporary left"
    );
}

#[test]
fn model_and_scene_files_written_read_back_or_are_refused() {
    let dir = tempdir("hostile_txm");
    let mut rng = Rng::new(11);
    let (mut written, mut refused) = (0, 0);
    for case in 0..200 {
        let g = |rng: &mut Rng| {
            if rng.next_f64() < 0.15 {
                hostile(rng)
            } else {
                rng.range(0.1, 5.0)
            }
        };
        let q = Superquadric {
            shape: Shape::Superellipsoid,
            m: g(&mut rng),
            n: g(&mut rng),
            a: [g(&mut rng), g(&mut rng), g(&mut rng)],
            segments: [
                3 + (rng.next_f64() * 9000.0) as u32,
                2 + (rng.next_f64() * 40.0) as u32,
            ],
        };
        let mut model = Model::new(Geometry::Superquadric(q));
        model
            .transform
            .push(Transform::Scale(DVec3::splat(g(&mut rng))));
        model
            .transform
            .push(Transform::Translate(DVec3::new(g(&mut rng), 0.0, 0.0)));
        let path = dir.join(format!("{case}.txm"));
        match write_model_file(&path, &model) {
            Ok(()) => {
                written += 1;
                assert_eq!(read_model_file(&path).unwrap(), model, "case {case}");
            }
            Err(_) => {
                refused += 1;
                assert!(!path.exists(), "case {case}");
            }
        }
        // The same model in a scene with a hostile camera and layer.
        let mut scene = Scene::default_scene();
        scene.models[0].model = model;
        scene.camera.eye = DVec3::new(g(&mut rng) * 1e14, 1.0, 2.0);
        if let txtmp_core::scene::Projection::Perspective { fov_y_deg } =
            &mut scene.camera.projection
        {
            *fov_y_deg = g(&mut rng) * 40.0;
        }
        if let Some(layer) = scene.models[0].layers.first_mut() {
            layer.repeat = DVec2::new(g(&mut rng) * 3e5, 1.0);
        }
        let path = dir.join(format!("{case}.toml"));
        match scene.write_file(&path) {
            Ok(()) => assert_eq!(Scene::from_file(&path).unwrap(), scene, "case {case}"),
            Err(_) => assert!(!path.exists(), "case {case}"),
        }
    }
    assert!(
        written > 20 && refused > 20,
        "{written} written, {refused} refused"
    );
}

#[test]
fn indexed_images_written_read_back_or_are_refused() {
    let dir = tempdir("hostile_txi");
    for (w, h) in [
        (1, 1),
        (16384, 1),
        (1, 16384),
        (16385, 1),
        (65536, 1),
        (0, 0),
        (3, 65536),
    ] {
        let img = Indexed8::new(w, h, [[7, 8, 9]; 256], vec![5; (w * h) as usize]).unwrap();
        let path = dir.join(format!("{w}x{h}.txi"));
        let fits = w >= 1 && h >= 1 && w <= 16384 && h <= 16384;
        match write_indexed(&path, &img) {
            Ok(()) => assert_eq!(read_indexed(&path).unwrap().index(), img.index()),
            Err(e) => {
                assert!(!fits, "{w}×{h}: {e}");
                assert!(e.to_string().contains("16384"), "{e}");
                assert!(!path.exists());
            }
        }
        match to_png(&img) {
            Ok(png) => assert_eq!(from_png(&png).unwrap().unwrap().index(), img.index()),
            Err(e) => assert!(!fits, "{w}×{h}: {e}"),
        }
    }
}

#[test]
fn atomic_writes_leave_only_the_file() {
    let dir = tempdir("hostile_atomic");
    let path = dir.join("out.bin");
    write_atomic(&path, b"first").unwrap();
    write_atomic(&path, b"second").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"second");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["out.bin"], "{names:?}");
    // A dead writer's leftover (`.NAME.PID.tmp`, PID not running) is
    // swept by the next write; a live process's and another name's stay.
    #[cfg(target_os = "linux")]
    {
        let dead = dir.join(".out.bin.4294967295.tmp");
        let live = dir.join(".out.bin.1.tmp"); // PID 1 always runs
        let other = dir.join(".other.bin.4294967295.tmp");
        for p in [&dead, &live, &other] {
            std::fs::write(p, b"left").unwrap();
        }
        write_atomic(&path, b"third").unwrap();
        assert!(!dead.exists(), "the dead writer's temporary was kept");
        assert!(live.exists() && other.exists());
        for p in [&live, &other] {
            std::fs::remove_file(p).unwrap();
        }
    }
    // Into a missing folder: an error naming the file, nothing made.
    let err = write_atomic(&dir.join("no/such/out.bin"), b"x")
        .unwrap_err()
        .to_string();
    assert!(err.contains("no/such/out.bin"), "{err}");
    assert!(!dir.join("no").exists());
}

/// A true-colour PNG at the documented largest side decodes: the decoder's
/// own default allocation limit (512 MiB) used to refuse it.
#[test]
fn a_true_colour_png_of_the_largest_side_decodes() {
    use image::ImageEncoder;
    let side = txtmp_core::limits::MAX_IMAGE_SIDE;
    let pixels = vec![0u8; side as usize * side as usize * 3];
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut png,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::NoFilter,
    )
    .write_image(&pixels, side, side, image::ExtendedColorType::Rgb8)
    .unwrap();
    drop(pixels);
    let (w, h, texels) = txtmp_core::io::raster::decode_rgb8(&png, side, "image").unwrap();
    assert_eq!((w, h, texels.len()), (side, side, (side * side) as usize));
    // One more side is refused from the header, with the size and limit.
    let err = txtmp_core::io::raster::decode_rgb8(&png, side - 1, "image").unwrap_err();
    assert!(
        err.to_string()
            .contains("16384×16384 pixels; sides must be 1 to 16383"),
        "{err}"
    );
}

/// Files past their limit are refused from their length (sparse files:
/// no disk used): scene and model files at 64 MiB, whose TOML tree takes
/// about 35 bytes of memory a byte of text, everything else at 1 GiB.
#[test]
fn oversized_files_are_refused_by_length() {
    let dir = tempdir("hostile_sizes");
    let toml_max = txtmp_core::limits::MAX_TOML_BYTES;
    let scene = dir.join("big.toml");
    std::fs::File::create(&scene)
        .unwrap()
        .set_len(toml_max + 1)
        .unwrap();
    let err = Scene::from_file(&scene).unwrap_err().to_string();
    assert!(
        err.contains(&format!("the most read is {toml_max}")),
        "{err}"
    );
    let model = dir.join("big.txm");
    std::fs::File::create(&model)
        .unwrap()
        .set_len(toml_max + 1)
        .unwrap();
    assert!(
        read_model_file(&model)
            .unwrap_err()
            .to_string()
            .contains("the most read")
    );
    let obj = dir.join("big.obj");
    std::fs::File::create(&obj)
        .unwrap()
        .set_len(txtmp_core::limits::MAX_FILE_BYTES + 1)
        .unwrap();
    let err = read_obj(&obj).unwrap_err().to_string();
    assert!(
        err.contains("the most read is 1073741824 (1.1 GB)"),
        "{err}"
    );
}
