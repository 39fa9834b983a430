//! Every mapping of §4 against a ray cast written here in f64: the scene
//! is a flat square (exact as a mesh) or a finely tessellated sphere, the
//! texture an index image whose texel (i, j) has colour (4i, 4j, 128), so
//! a point-sampled frame says which texel each pixel took; the ray cast
//! computes, from the camera, the surface and the mapping's own formulas
//! (DESIGN.md's parameterizations, not the library's code), which texel it
//! should be.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::Arc;

use txtmp_core::Scene;
use txtmp_core::glam::{DVec2, DVec3};
use txtmp_core::scene::TextureSource;
use txtmp_core::texture::Texture;

use super::support::{Camera, render, scene};

/// Side of the index texture in texels.
const N: u32 = 64;

/// The index texture: texel (i, j), j the row from the top, is (4i, 4j, 128).
fn index_texture() -> Texture {
    let rows: Vec<[u8; 3]> = (0..N * N)
        .map(|k| [(4 * (k % N)) as u8, (4 * (k / N)) as u8, 128])
        .collect();
    Texture::from_top_rows(N, N, &rows).unwrap()
}

/// The texel (i, j) a colour of the index texture names.
fn decode(c: [u8; 3]) -> Option<(i64, i64)> {
    (c[2] == 128 && c[0].is_multiple_of(4) && c[1].is_multiple_of(4))
        .then(|| (i64::from(c[0] / 4), i64::from(c[1] / 4)))
}

/// The texel point sampling takes at (s, t), repeated: column ⌊s·N⌋, row
/// from the top N − 1 − ⌊t·N⌋.
fn texel_of(st: DVec2) -> (i64, i64) {
    let n = f64::from(N);
    let i = (st.x.rem_euclid(1.0) * n).floor() as i64 % i64::from(N);
    let k = (st.y.rem_euclid(1.0) * n).floor() as i64 % i64::from(N);
    (i, i64::from(N) - 1 - k)
}

/// The sphere's (s, t) of `q` relative to its centre (DESIGN.md).
fn sphere_st(q: DVec3) -> DVec2 {
    DVec2::new(
        (q.y.atan2(q.x) + PI) / TAU,
        ((q.z / q.length()).asin() + FRAC_PI_2) / PI,
    )
}

/// Reflects `v` about the unit normal `n`.
fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    v - 2.0 * v.dot(n) * n
}

/// How a frame agreed with the ray cast.
#[derive(Debug)]
struct Agreement {
    /// Pixels both the frame and the ray cast cover.
    both: usize,
    /// Of those, the same texel.
    exact: usize,
    /// The largest texel distance of the rest (s wrapping).
    worst: i64,
    /// Pixels the ray cast textures but the frame shows as background or
    /// a miss, and the other way round.
    disputed: usize,
}

impl Agreement {
    fn check(&self, what: &str) {
        assert!(self.both > 2000, "{what}: {self:?}");
        let share = self.exact as f64 / self.both as f64;
        assert!(share >= 0.995, "{what}: {share:.4} exact, {self:?}");
        assert!(self.worst <= 1, "{what}: {self:?}");
        // Coverage differs only along the square's edges.
        assert!(self.disputed * 50 < self.both, "{what}: {self:?}");
    }
}

/// Renders `scene` (its one layer's texture replaced by the index
/// texture, point-sampled) and compares each pixel with `cast`'s (s, t)
/// for the ray through it (`None`: no texture there).
fn agree(mut s: Scene, cam: &Camera, cast: impl Fn(DVec3, DVec3) -> Option<DVec2>) -> Agreement {
    s.models[0].layers[0].texture = TextureSource::Memory {
        name: "index".into(),
        texture: Arc::new(index_texture()),
    };
    let (t, _) = render(&s, 2);
    let [w, h] = cam.size;
    let mut a = Agreement {
        both: 0,
        exact: 0,
        worst: 0,
        disputed: 0,
    };
    for y in 0..h {
        for x in 0..w {
            let got = decode(t.color()[(y * w + x) as usize]);
            let (o, d) = cam.ray(x, y);
            let want = cast(o, d).map(texel_of);
            match (got, want) {
                (Some(g), Some(e)) => {
                    a.both += 1;
                    if g == e {
                        a.exact += 1;
                    } else {
                        let di = (g.0 - e.0).rem_euclid(i64::from(N));
                        let di = di.min(i64::from(N) - di);
                        a.worst = a.worst.max(di.max((g.1 - e.1).abs()));
                    }
                }
                (None, None) => {}
                _ => a.disputed += 1,
            }
        }
    }
    a
}

const SIZE: [u32; 2] = [200, 150];

fn oblique() -> Camera {
    Camera::new(
        DVec3::new(0.3, -2.2, 1.6),
        DVec3::ZERO,
        Some(50.0),
        0.0,
        SIZE,
    )
}

/// The square [−1, 1]² in z = 0 (normal +z), with `transform` and one
/// layer of `layer`, seen by `cam`.
fn square_scene(cam: &Camera, transform: &str, layer: &str) -> Scene {
    scene(&format!(
        "[output]\nsize = [{}, {}]\nbackground = [0, 0, 0]\n[camera]\n{}\n[render]\nfilter = \"point\"\nshading = \"none\"\nculling = false\n\
         [[model]]\nkind = \"mesh\"\nvertices = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]\ntriangles = [[0, 1, 2], [0, 2, 3]]\n{transform}\n\
         [[model.layer]]\ntexture = \"checker:8:2\"\n{layer}\n",
        cam.size[0],
        cam.size[1],
        cam.toml()
    ))
}

/// Where the ray (o, d) meets the square z = 0, |x|, |y| ≤ 1.
fn on_square(o: DVec3, d: DVec3) -> Option<DVec3> {
    let l = -o.z / d.z;
    let p = o + d * l;
    (l > 0.0 && p.x.abs() <= 1.0 && p.y.abs() <= 1.0).then_some(p)
}

#[test]
fn normal_plane_by_default_lies_across_the_square() {
    let cam = oblique();
    let a = agree(
        square_scene(&cam, "", "mapping = \"normal-plane\""),
        &cam,
        |o, d| on_square(o, d).map(|p| DVec2::new(p.x / 2.0 + 0.5, p.y / 2.0 + 0.5)),
    );
    a.check("normal-plane");
}

#[test]
fn normal_sphere_meets_the_sphere_above_each_point() {
    let cam = oblique();
    let layer = "mapping = \"normal-sphere\"\ntemplate = { centre = [0, 0, -0.5], axis = [0, 0, 1], size = [3, 3, 3] }";
    // The normal is +z: the vertical line through (x, y) meets the sphere
    // of radius 1.5 about (0, 0, −0.5) nearest the point at its top.
    let cast = |o, d| {
        let p = on_square(o, d)?;
        let z = -0.5 + (2.25 - p.x * p.x - p.y * p.y).sqrt();
        Some(sphere_st(DVec3::new(p.x, p.y, z + 0.5)))
    };
    agree(square_scene(&cam, "", layer), &cam, cast).check("normal-sphere");
}

#[test]
fn normal_cylinder_about_x_meets_it_above_each_point() {
    let cam = oblique();
    let layer = "mapping = \"normal-cylinder\"\ntemplate = { centre = [0, 0, -1], axis = [1, 0, 0], size = [3, 3, 4] }";
    // The frame about x: its x is world y (x made perpendicular to x is
    // nothing, so y), its y = z × x = world z. The vertical line meets the
    // cylinder of radius 1.5 about the line y = 0, z = −1 at its top.
    let cast = |o, d| {
        let p = on_square(o, d)?;
        let up = (2.25 - p.y * p.y).sqrt();
        let (qx, qy, qz) = (p.y, up, p.x);
        Some(DVec2::new((qy.atan2(qx) + PI) / TAU, qz / 4.0 + 0.5))
    };
    agree(square_scene(&cam, "", layer), &cam, cast).check("normal-cylinder");
}

#[test]
fn normal_box_meets_its_nearer_face() {
    let cam = oblique();
    let layer = "mapping = \"normal-box\"\ntemplate = { centre = [0, 0, 0.2], axis = [0, 0, 1], size = [3, 3, 1] }";
    // Faces at z = 0.7 and z = −0.3: the lower is nearer; it maps as the
    // plane across z, s = x/3 + ½, t = y/3 + ½.
    let cast = |o, d| on_square(o, d).map(|p| DVec2::new(p.x / 3.0 + 0.5, p.y / 3.0 + 0.5));
    agree(square_scene(&cam, "", layer), &cam, cast).check("normal-box");
}

#[test]
fn the_centroid_ray_runs_out_from_the_centre() {
    let cam = oblique();
    let layer = "mapping = \"normal-sphere\"\nray = \"centroid\"\ntemplate = { centre = [0, 0, 1], axis = [0, 0, 1], size = [4, 4, 4] }";
    // From the centroid (the origin) through (x, y, 0): the horizontal
    // line meets the sphere of radius 2 about (0, 0, 1) at distance √3
    // from the axis, nearest the point on its own side.
    let cast = |o, d| {
        let p = on_square(o, d)?;
        let r = p.truncate().length();
        if r < 1e-9 {
            return None;
        }
        let h = p * (3f64.sqrt() / r);
        Some(sphere_st(h - DVec3::Z))
    };
    let a = agree(square_scene(&cam, "", layer), &cam, cast);
    a.check("centroid");
}

#[test]
fn the_reflected_ray_meets_the_sphere_ahead() {
    let cam = oblique();
    let layer = "mapping = \"normal-sphere\"\nray = \"reflection\"\ntemplate = { centre = [0, 0, 0], axis = [0, 0, 1], size = [8, 8, 8] }";
    let cast = |o, d| {
        let p = on_square(o, d)?;
        let r = reflect(d, DVec3::Z);
        // |p + λr|² = 16, the root ahead.
        let (b, c) = (p.dot(r), p.dot(p) - 16.0);
        let l = -b + (b * b - c).sqrt();
        Some(sphere_st(p + r * l))
    };
    agree(square_scene(&cam, "", layer), &cam, cast).check("reflection");
}

#[test]
fn an_environment_on_a_mirror_floor_is_the_reflected_sky() {
    let cam = oblique();
    let cast = |o, d| {
        on_square(o, d)?;
        let r = reflect(d, DVec3::Z);
        Some(sphere_st(r))
    };
    agree(
        square_scene(&cam, "", "mapping = \"environment\""),
        &cam,
        cast,
    )
    .check("environment");
}

#[test]
fn templates_and_extrusions_move_with_their_model() {
    let cam = oblique();
    // Turned 40° about z, then moved: the template stays in the model's
    // own frame.
    let transform = "transform = [{ rotate = { axis = [0, 0, 1], angle_deg = 40 } }, { translate = [0.3, 0.1, 0] }]";
    let (sin, cos) = 40f64.to_radians().sin_cos();
    let object = move |p: DVec3| {
        let q = p - DVec3::new(0.3, 0.1, 0.0);
        DVec3::new(cos * q.x + sin * q.y, -sin * q.x + cos * q.y, q.z)
    };
    let on_moved = move |o: DVec3, d: DVec3| {
        let l = -o.z / d.z;
        let p = object(o + d * l);
        (l > 0.0 && p.x.abs() <= 1.0 && p.y.abs() <= 1.0).then_some(p)
    };
    let sphere = "mapping = \"normal-sphere\"\ntemplate = { centre = [0, 0, -0.5], axis = [0, 0, 1], size = [3, 3, 3] }";
    let cast = |o, d| {
        let p = on_moved(o, d)?;
        let z = -0.5 + (2.25 - p.x * p.x - p.y * p.y).sqrt();
        Some(sphere_st(DVec3::new(p.x, p.y, z + 0.5)))
    };
    agree(square_scene(&cam, transform, sphere), &cam, cast).check("moved normal-sphere");
    // `solid` with an image: the image swept along the template's axis
    // (z, the square's shortest side), s = x/2 + ½, t = y/2 + ½ in the
    // model's frame.
    let cast = |o, d| on_moved(o, d).map(|p| DVec2::new(p.x / 2.0 + 0.5, p.y / 2.0 + 0.5));
    agree(
        square_scene(&cam, transform, "mapping = \"solid\""),
        &cam,
        cast,
    )
    .check("extruded");
}

/// A finely tessellated unit sphere seen head-on along +y by a parallel
/// camera 2.2 high, its one layer an environment, point-sampled.
fn mirror_sphere() -> (Camera, Scene) {
    let cam = Camera::new(
        DVec3::new(0.0, -5.0, 0.0),
        DVec3::ZERO,
        None,
        2.2,
        [160, 160],
    );
    let s = scene(&format!(
        "[output]\nsize = [160, 160]\nbackground = [0, 0, 0]\n[camera]\n{}\n[render]\nfilter = \"point\"\nshading = \"none\"\n\
         [[model]]\nkind = \"superellipsoid\"\nsegments = [512, 256]\n\
         [[model.layer]]\ntexture = \"checker:8:2\"\nmapping = \"environment\"\n",
        cam.toml()
    ));
    (cam, s)
}

#[test]
fn a_mirror_sphere_head_on_shows_the_environment_at_the_reflections() {
    // Parallel projection along +y: every view ray is (0, 1, 0); it meets
    // the unit sphere at n = (x, −√(1 − x² − z²), z), and reflects to
    // v − 2(v·n)n.
    let (cam, s) = mirror_sphere();
    let cast = |o: DVec3, d: DVec3| {
        let r2 = o.x * o.x + o.z * o.z;
        // Away from the rim, where the reflection turns fastest.
        if r2 > 0.97 {
            return None;
        }
        let n = DVec3::new(o.x, -(1.0 - r2).sqrt(), o.z);
        Some(sphere_st(reflect(d, n)))
    };
    let a = agree(s, &cam, cast);
    // The rim (left out of the cast) is all the frame covers beyond it.
    assert!(a.both > 12_000, "{a:?}");
    let share = a.exact as f64 / a.both as f64;
    assert!(share >= 0.995, "{share:.4} exact, {a:?}");
    assert!(a.worst <= 1, "{a:?}");
}

#[test]
fn a_solid_texture_is_seamless_across_a_cubes_edges() {
    use txtmp_core::mapping::solid::{Solid, SolidTexture};
    // The cube [−1, 1]³ from a corner: its three visible faces meet at
    // shared edges. Each pixel's colour must be the noise at the point
    // the ray cast meets (in the texture's units, the cube's side is 1),
    // on whichever face — so nothing changes at an edge but the point.
    let cam = Camera::new(
        DVec3::new(3.0, -4.0, 2.5),
        DVec3::ZERO,
        Some(40.0),
        0.0,
        [160, 120],
    );
    let s = scene(&format!(
        "[output]\nsize = [160, 120]\nbackground = [0, 0, 0]\n[camera]\n{}\n[render]\nfilter = \"point\"\nshading = \"none\"\n\
         [[model]]\nkind = \"mesh\"\nvertices = [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]]\n\
         triangles = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]\n\
         [[model.layer]]\ntexture = \"noise:3:5\"\nmapping = \"solid\"\n",
        cam.toml()
    ));
    let (t, stats) = render(&s, 2);
    assert!(stats.noise_octaves > 0);
    let noise = SolidTexture::new(Solid::parse("noise:3:5").unwrap().unwrap());
    let (mut both, mut close, mut edge) = (0, 0, 0);
    let mut face_of = vec![None; 160 * 120];
    for y in 0..120u32 {
        for x in 0..160u32 {
            let (o, d) = cam.ray(x, y);
            // Slabs: the entry point of the box.
            let (mut near, mut face) = (f64::NEG_INFINITY, 0);
            let mut far = f64::INFINITY;
            for k in 0..3 {
                let (a, b) = ((-1.0 - o[k]) / d[k], (1.0 - o[k]) / d[k]);
                let (lo, hi) = (a.min(b), a.max(b));
                if lo > near {
                    (near, face) = (lo, k);
                }
                far = far.min(hi);
            }
            let c = t.color()[(y * 160 + x) as usize];
            if near > far || c == [0, 0, 0] {
                continue;
            }
            face_of[(y * 160 + x) as usize] = Some(face);
            let want = noise.color((o + d * near) / 2.0, 0.0, &mut 0);
            both += 1;
            let off = (0..3)
                .map(|k| (i32::from(c[k]) - i32::from(want[k])).abs())
                .max();
            close += usize::from(off <= Some(1));
        }
    }
    // Pixels whose neighbour lies on another face: the edges.
    for y in 0..119usize {
        for x in 0..159usize {
            let (a, r, b) = (
                face_of[y * 160 + x],
                face_of[y * 160 + x + 1],
                face_of[y * 160 + x + 160],
            );
            edge +=
                usize::from(a.is_some() && ((r.is_some() && r != a) || (b.is_some() && b != a)));
        }
    }
    assert!(both > 5000 && edge > 150, "{both} pixels, {edge} on edges");
    assert!(
        close as f64 >= 0.995 * both as f64,
        "{close} of {both} within 1"
    );
}

#[test]
fn a_mirror_sphere_head_on_shows_a_cube_map_at_the_reflections() {
    use txtmp_core::mapping::cube::{cube_from_world, face_of};
    // The cube as a horizontal cross of 16² faces (5.6° a texel, as the
    // lat-long test's): face f's texel (i, j), j from the face's top, is
    // (4i, 4j, 20 + 30f).
    let n = 16u32;
    let cells = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];
    let mut rows = vec![[0u8; 3]; (4 * n * 3 * n) as usize];
    for (f, &(c, r)) in cells.iter().enumerate() {
        for j in 0..n {
            for i in 0..n {
                rows[((r * n + j) * 4 * n + c * n + i) as usize] =
                    [(4 * i) as u8, (4 * j) as u8, (20 + 30 * f) as u8];
            }
        }
    }
    let cross = Texture::from_top_rows(4 * n, 3 * n, &rows).unwrap();
    let (cam, mut s) = mirror_sphere();
    s.models[0].layers[0].texture = TextureSource::Memory {
        name: "cross".into(),
        texture: Arc::new(cross),
    };
    let (t, _) = render(&s, 2);
    let (mut both, mut exact, mut worst) = (0, 0, 0i64);
    for y in 0..160u32 {
        for x in 0..160u32 {
            let (o, d) = cam.ray(x, y);
            let r2 = o.x * o.x + o.z * o.z;
            let c = t.color()[(y * 160 + x) as usize];
            if r2 > 0.97 || c == [0, 0, 0] {
                continue;
            }
            let nrm = DVec3::new(o.x, -(1.0 - r2).sqrt(), o.z);
            let (f, st) = face_of(cube_from_world(reflect(d, nrm)));
            let want = (f as i64, (st.x * 16.0) as i64, (st.y * 16.0) as i64);
            let got = (
                (i64::from(c[2]) - 20) / 30,
                i64::from(c[0] / 4),
                i64::from(c[1] / 4),
            );
            both += 1;
            if got == want {
                exact += 1;
            } else if got.0 == want.0 {
                worst = worst.max((got.1 - want.1).abs().max((got.2 - want.2).abs()));
            } else {
                // Across a face edge: one texel on each side.
                worst = worst.max(1);
            }
        }
    }
    assert!(both > 12_000, "{both}");
    assert!(exact as f64 >= 0.995 * both as f64, "{exact} of {both}");
    assert!(worst <= 1, "{worst}");
}
