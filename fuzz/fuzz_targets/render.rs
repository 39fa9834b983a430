//! Structure-aware: scenes built from `arbitrary` values (as scene text,
//! so the reader's checks apply), rendered at 16×16 with every filter on
//! one and on two threads. No panic; every frame's depth is a number, and
//! both thread counts give the same frame.
#![no_main]

use std::fmt::Write as _;
use std::path::Path;

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use txtmp_core::scene::Filter;
use txtmp_core::{Control, Renderer, Scene};

/// A number biased towards the ones scenes use, with any f64 possible.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Small(i8),
    Frac(i16),
    Any(f64),
}

impl Num {
    fn get(self) -> f64 {
        match self {
            Self::Small(i) => f64::from(i),
            Self::Frac(i) => f64::from(i) / 64.0,
            Self::Any(x) => x,
        }
    }
}

fn num(x: Num) -> String {
    let x = x.get();
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

fn vec3(v: [Num; 3]) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

#[derive(Arbitrary, Debug)]
struct Layer {
    procedural: bool,
    size: u8,
    checks: u8,
    transparency: Num,
    repeat: [Num; 2],
    wrap: u8,
    flip_v: bool,
    /// Which mapping of §4 (with its options), by index into MAPPINGS.
    mapping: u8,
    /// A template's centre and size (each used when set).
    centre: Option<[Num; 3]>,
    size3: Option<[Num; 3]>,
    /// A bump layer's height (it then takes no transparency).
    bump: Option<Num>,
}

/// Every mapping with its options, as layer keys (a texture key where the
/// mapping names its own).
const MAPPINGS: &[&str] = &[
    "mapping = \"uv\"",
    "mapping = \"normal-plane\"",
    "mapping = \"normal-cylinder\"\nray = \"centroid\"",
    "mapping = \"normal-sphere\"\nray = \"reflection\"",
    "mapping = \"normal-box\"",
    "mapping = \"environment\"",
    "mapping = \"environment\"\nfinish = \"glossy\"\nroughness = 0.3",
    "mapping = \"environment\"\nfinish = \"diffuse\"",
    "mapping = \"solid\"",
    "mapping = \"solid\"\ntexture = \"marble:3:1\"",
    "mapping = \"solid\"\ntexture = \"checker3d:4\"",
];

#[derive(Arbitrary, Debug)]
enum Step {
    Translate([Num; 3]),
    Scale([Num; 3]),
    Rotate([Num; 3], Num),
}

#[derive(Arbitrary, Debug)]
struct Model {
    kind: u8,
    m: Num,
    n: Num,
    a: [Num; 3],
    k: Num,
    v_max: Num,
    segments: [u8; 2],
    rows: u8,
    cols: u8,
    points: Vec<[Num; 3]>,
    order: [u8; 2],
    triangles: Vec<[u8; 3]>,
    uvs: Option<Vec<[Num; 2]>>,
    steps: Vec<Step>,
    layers: Vec<Layer>,
    /// Specular weight and glossiness.
    highlight: Option<(Num, Num)>,
}

#[derive(Arbitrary, Debug)]
struct Input {
    axonometric: bool,
    fov_or_height: Num,
    eye: [Num; 3],
    target: [Num; 3],
    up: [Num; 3],
    space: u8,
    shading: u8,
    /// BUMP-HEIGHT and BUMP-WIDTH.
    bumps: Option<(u8, u8)>,
    culling: bool,
    depth_sort: bool,
    wireframe: bool,
    affine: bool,
    colormap: u8,
    dither: u8,
    models: Vec<Model>,
}

fn model_text(out: &mut String, m: &Model) {
    const KINDS: [&str; 6] = [
        "superellipsoid",
        "superhyperboloid",
        "supertoroid",
        "bezier",
        "bspline",
        "mesh",
    ];
    let kind = KINDS[usize::from(m.kind) % KINDS.len()];
    let _ = writeln!(out, "\n[[model]]\nkind = \"{kind}\"");
    let seg = |s: u8| u32::from(s % 32);
    let _ = writeln!(
        out,
        "segments = [{}, {}]",
        seg(m.segments[0]),
        seg(m.segments[1])
    );
    match kind {
        "bezier" | "bspline" => {
            let (rows, cols) = (usize::from(m.rows % 5), usize::from(m.cols % 5));
            let mut points = m.points.iter().cycle();
            let _ = write!(out, "control_points = [");
            for _ in 0..rows {
                let row: Vec<String> = (0..cols)
                    .filter_map(|_| points.next().map(|p| vec3(*p)))
                    .collect();
                let _ = write!(out, "[{}],", row.join(", "));
            }
            let _ = writeln!(out, "]");
            if kind == "bspline" {
                let _ = writeln!(out, "order = [{}, {}]", m.order[0] % 6, m.order[1] % 6);
            }
        }
        "mesh" => {
            let vs: Vec<String> = m.points.iter().take(64).map(|p| vec3(*p)).collect();
            let ts: Vec<String> = m
                .triangles
                .iter()
                .take(64)
                .map(|t| format!("[{}, {}, {}]", t[0] % 70, t[1] % 70, t[2] % 70))
                .collect();
            let _ = writeln!(
                out,
                "vertices = [{}]\ntriangles = [{}]",
                vs.join(", "),
                ts.join(", ")
            );
            if let Some(uvs) = &m.uvs {
                let uv: Vec<String> = uvs
                    .iter()
                    .take(64)
                    .map(|u| format!("[{}, {}]", num(u[0]), num(u[1])))
                    .collect();
                let _ = writeln!(out, "uvs = [{}]", uv.join(", "));
            }
        }
        _ => {
            let _ = writeln!(out, "m = {}\nn = {}\na = {}", num(m.m), num(m.n), vec3(m.a));
            match kind {
                "supertoroid" => {
                    let _ = writeln!(out, "k = {}", num(m.k));
                }
                "superhyperboloid" => {
                    let _ = writeln!(out, "v_max = {}", num(m.v_max));
                }
                _ => {}
            }
        }
    }
    if !m.steps.is_empty() {
        let steps: Vec<String> = m
            .steps
            .iter()
            .take(8)
            .map(|s| match s {
                Step::Translate(v) => format!("{{ translate = {} }}", vec3(*v)),
                Step::Scale(v) => format!("{{ scale = {} }}", vec3(*v)),
                Step::Rotate(axis, angle) => format!(
                    "{{ rotate = {{ axis = {}, angle_deg = {} }} }}",
                    vec3(*axis),
                    num(*angle)
                ),
            })
            .collect();
        let _ = writeln!(out, "transform = [{}]", steps.join(", "));
    }
    if let Some((specular, glossiness)) = m.highlight {
        let _ = writeln!(
            out,
            "specular = {}\nglossiness = {}",
            num(specular),
            num(glossiness)
        );
    }
    for l in m.layers.iter().take(4) {
        let size = u32::from(l.size % 64) + 1;
        let texture = if l.procedural {
            format!("zoneplate:{}", size + 1)
        } else {
            format!("checker:{size}:{}", u32::from(l.checks) % size + 1)
        };
        let wrap = ["repeat", "clamp", "mirror"][usize::from(l.wrap % 3)];
        let mapping = MAPPINGS[usize::from(l.mapping) % MAPPINGS.len()];
        // A mapping that names its texture replaces the layer's.
        let texture = if mapping.contains("texture") {
            String::new()
        } else {
            format!("texture = \"{texture}\"\n")
        };
        let blend = match l.bump {
            Some(b) => format!("bump = {}", num(b)),
            None => format!("transparency = {}", num(l.transparency)),
        };
        let _ = writeln!(
            out,
            "[[model.layer]]\n{texture}{mapping}\n{blend}\nrepeat = [{}, {}]\nwrap = \"{wrap}\"\nflip_v = {}",
            num(l.repeat[0]),
            num(l.repeat[1]),
            l.flip_v
        );
        if mapping.contains("normal-") || mapping.contains("solid") {
            let mut parts = Vec::new();
            if let Some(c) = l.centre {
                parts.push(format!("centre = {}", vec3(c)));
            }
            if let Some(s) = l.size3 {
                parts.push(format!("size = {}", vec3(s)));
            }
            if !parts.is_empty() {
                let _ = writeln!(out, "template = {{ {} }}", parts.join(", "));
            }
        }
    }
}

fn scene_text(input: &Input) -> String {
    let mut out = String::from("[output]\nsize = [16, 16]\n[camera]\n");
    if input.axonometric {
        let _ = writeln!(
            out,
            "projection = \"axonometric\"\nheight = {}",
            num(input.fov_or_height)
        );
    } else {
        let _ = writeln!(out, "fov_y_deg = {}", num(input.fov_or_height));
    }
    let _ = writeln!(
        out,
        "eye = {}\ntarget = {}\nup = {}",
        vec3(input.eye),
        vec3(input.target),
        vec3(input.up)
    );
    let pick = |names: &[&'static str], k: u8| names[usize::from(k) % names.len()];
    let _ = writeln!(
        out,
        "[render]\nfilter_space = \"{}\"\nshading = \"{}\"\nculling = {}\nhidden = \"{}\"\nmode = \"{}\"\ninterpolation = \"{}\"\ncolormap = \"{}\"\ndither = \"{}\"\nmemory_limit = \"256MiB\"",
        pick(&["rgb", "linear", "uvw"], input.space),
        pick(&["gouraud", "none", "phong"], input.shading),
        input.culling,
        if input.depth_sort {
            "depth-sort"
        } else {
            "zbuffer"
        },
        if input.wireframe {
            "wireframe"
        } else {
            "textured"
        },
        if input.affine {
            "affine"
        } else {
            "perspective"
        },
        pick(&["none", "fill", "uniform", "adaptive"], input.colormap),
        pick(&["none", "ordered", "fs"], input.dither),
    );
    if let Some((h, w)) = input.bumps {
        let _ = writeln!(out, "bump_height = {}\nbump_width = {}", h % 20, w % 40);
    }
    for m in input.models.iter().take(3) {
        model_text(&mut out, m);
    }
    out
}

fuzz_target!(|input: Input| {
    let text = scene_text(&input);
    let Ok(mut scene) = Scene::from_toml(&text, Path::new("fuzz.toml"), Path::new(".")) else {
        return;
    };
    let (one, two) = (Renderer::new(1), Renderer::new(2));
    for name in Filter::EACH_KIND
        .iter()
        .chain(&["trilinear", "auto:0.5", "ri1"])
    {
        scene.render.filter = Filter::parse(name).expect("a known filter");
        let Ok(prepared) = one.prepare(&scene) else {
            continue;
        };
        let mut a = prepared.new_target().expect("16×16");
        let mut b = prepared.new_target().expect("16×16");
        one.render(&prepared, &mut a, &Control::default())
            .expect("renders");
        two.render(&prepared, &mut b, &Control::default())
            .expect("renders");
        assert!(
            a.depth().iter().all(|d| !d.is_nan()),
            "{name}: NaN depth\n{text}"
        );
        assert!(
            a.color() == b.color(),
            "{name}: 1 and 2 threads differ\n{text}"
        );
        assert!(
            a.depth()
                .iter()
                .zip(b.depth())
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}: depths differ between 1 and 2 threads\n{text}"
        );
    }
});
