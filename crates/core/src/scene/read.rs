//! Reading a scene file into a [`Scene`], checking every value where it is
//! read so that errors point at the right line.

use std::path::Path;

use glam::{DVec2, DVec3};

use super::{
    Bumps, Camera, Colormap, Directional, Dither, Filter, FilterSpace, Finish, Hidden,
    Interpolation, Layer, Level, Light, MAX_BUMP, MAX_EXTRA_LIGHTS, MAX_GLOSSINESS, Mapping,
    Material, Mode, Output, Placement, Projection, Ray, RenderOptions, Scene, SceneModel, Shading,
    TextureSource, Wrap,
};
use crate::error::Result;
use crate::io::model_file::read_model;
use crate::limits::{MAX_CAMERA_COORDINATE, MAX_IMAGE_SIDE, MAX_LAYERS, MAX_MODELS};
use crate::toml_read::{Source, Table, Value};

pub(super) fn scene(text: &str, name: &Path, base_dir: &Path) -> Result<Scene> {
    let src = Source::new(name, text);
    let doc = src.parse()?;
    let mut t = Table::root(&src, &doc);
    let output = t
        .with("output", |v| output(&mut v.table()?))?
        .unwrap_or_default();
    let camera = t.need("camera", |v| camera(&mut v.table()?))?;
    let light = t
        .with("light", |v| light(&mut v.table()?))?
        .unwrap_or_default();
    let render = t
        .with("render", |v| render(&mut v.table()?))?
        .unwrap_or_default();
    let models = t.need("model", |v| v.map_array(|m| model(&m, base_dir)))?;
    if models.is_empty() {
        return Err(t.error("model", "a scene needs at least one [[model]]"));
    }
    if models.len() > MAX_MODELS {
        return Err(t.error("model", format!("the most models is {MAX_MODELS}")));
    }
    t.finish()?;
    Ok(Scene {
        output,
        camera,
        light,
        render,
        models,
        lines: super::FieldLines::new(src.fields()),
    })
}

fn output(t: &mut Table<'_>) -> Result<Output> {
    let d = Output::default();
    let size = t
        .with("size", |v| v.u32s::<2>(1, MAX_IMAGE_SIDE))?
        .unwrap_or(d.size);
    let background = t
        .with("background", |v| v.u32s::<3>(0, 255))?
        .map_or(d.background, |c| c.map(|c| c as u8));
    t.finish()?;
    Ok(Output { size, background })
}

/// A point or direction of the camera within ±[`MAX_CAMERA_COORDINATE`].
fn camera_vec3(v: &Value<'_>) -> Result<DVec3> {
    let p = v.vec3()?;
    if p.abs().max_element() <= MAX_CAMERA_COORDINATE {
        Ok(p)
    } else {
        Err(v.error(format!(
            "coordinates must be within ±{MAX_CAMERA_COORDINATE:e}, got {}",
            shown3(p)
        )))
    }
}

/// `x` as people read it: plain in [10⁻⁴, 10¹⁵), else in e-notation.
fn shown(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A vector as [`shown`] writes each part: `[x, y, z]`.
fn shown3(v: DVec3) -> String {
    format!("[{}, {}, {}]", shown(v.x), shown(v.y), shown(v.z))
}

/// A number in [lo, hi], inclusive, or the default.
fn number_within(t: &mut Table<'_>, key: &'static str, lo: f64, hi: f64) -> Result<Option<f64>> {
    t.with(key, |v| {
        let x = v.f64()?;
        if (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(v.error(format!(
                "must be from {} to {}, got {}",
                shown(lo),
                shown(hi),
                shown(x)
            )))
        }
    })
}

fn camera(t: &mut Table<'_>) -> Result<Camera> {
    let projection = t
        .with("projection", |v| v.choice(&["perspective", "axonometric"]))?
        .unwrap_or(0);
    let projection = if projection == 0 {
        Projection::Perspective {
            fov_y_deg: number_within(t, "fov_y_deg", 0.001, 179.0)?.unwrap_or(45.0),
        }
    } else {
        Projection::Axonometric {
            height: number_within(t, "height", 1e-12, MAX_CAMERA_COORDINATE)?.unwrap_or(2.0),
        }
    };
    let eye = t.need("eye", |v| camera_vec3(&v))?;
    let target = t.need("target", |v| camera_vec3(&v))?;
    let up = t.with("up", |v| camera_vec3(&v))?.unwrap_or(DVec3::Z);
    let sight = target - eye;
    if sight.length_squared() == 0.0 {
        return Err(t.error("target", "must differ from `eye`"));
    }
    if sight.cross(up).length_squared() <= 1e-12 * sight.length_squared() * up.length_squared() {
        return Err(t.error(
            "up",
            "must not be zero or along the line from `eye` to `target`",
        ));
    }
    t.finish()?;
    Ok(Camera {
        projection,
        eye,
        target,
        up,
    })
}

fn light(t: &mut Table<'_>) -> Result<Light> {
    let d = Light::default();
    let Directional {
        direction,
        intensity,
    } = directional(t, d.direction, d.intensity)?;
    let ambient = t
        .with("ambient", |v| unit_or_more(&v, 1.0))?
        .unwrap_or(d.ambient);
    let extra = t
        .with("extra", |v| {
            v.map_array(|l| {
                let mut t = l.table()?;
                let light = directional(&mut t, d.direction, d.intensity)?;
                t.finish()?;
                Ok(light)
            })
        })?
        .unwrap_or_default();
    if extra.len() > MAX_EXTRA_LIGHTS {
        return Err(t.error(
            "extra",
            format!("the most lights beside the first is {MAX_EXTRA_LIGHTS}"),
        ));
    }
    t.finish()?;
    Ok(Light {
        direction,
        intensity,
        ambient,
        extra,
    })
}

/// A light's `direction` (not zero) and `intensity` (≥ 0), or the defaults.
fn directional(t: &mut Table<'_>, direction: DVec3, intensity: f64) -> Result<Directional> {
    let direction = t
        .with("direction", |v| {
            let d = v.vec3()?;
            if d.length_squared() == 0.0 {
                return Err(v.error("must not be zero"));
            }
            Ok(d)
        })?
        .unwrap_or(direction);
    let intensity = t
        .with("intensity", |v| unit_or_more(&v, f64::INFINITY))?
        .unwrap_or(intensity);
    Ok(Directional {
        direction,
        intensity,
    })
}

/// A number in [0, hi].
fn unit_or_more(v: &Value<'_>, hi: f64) -> Result<f64> {
    let x = v.f64()?;
    if (0.0..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(v.error(format!("must be from 0 to {hi}, got {x}")))
    }
}

fn render(t: &mut Table<'_>) -> Result<RenderOptions> {
    let d = RenderOptions::default();
    let filter = t
        .with("filter", |v| {
            Filter::parse(v.str()?).map_err(|m| v.error(m))
        })?
        .unwrap_or(d.filter);
    // The quality knob sets auto's level (thesis ch. 6).
    let filter = match (t.with("quality", |v| unit_or_more(&v, 1.0))?, filter) {
        (Some(q), Filter::Auto(_)) => Filter::Auto(Level::of_quality(q)),
        (Some(_), other) => {
            return Err(t.error(
                "quality",
                format!("applies to filter = \"auto\" only, not to \"{other}\""),
            ));
        }
        (None, f) => f,
    };
    let options = RenderOptions {
        filter,
        filter_space: named(
            t,
            "filter_space",
            FilterSpace::NAMES,
            FilterSpace::from_index,
        )?
        .unwrap_or(d.filter_space),
        shading: named(t, "shading", Shading::NAMES, Shading::from_index)?.unwrap_or(d.shading),
        culling: t.with("culling", |v| v.bool())?.unwrap_or(d.culling),
        hidden: named(t, "hidden", Hidden::NAMES, Hidden::from_index)?.unwrap_or(d.hidden),
        mode: named(t, "mode", Mode::NAMES, Mode::from_index)?.unwrap_or(d.mode),
        interpolation: named(
            t,
            "interpolation",
            Interpolation::NAMES,
            Interpolation::from_index,
        )?
        .unwrap_or(d.interpolation),
        colormap: named(t, "colormap", Colormap::NAMES, Colormap::from_index)?
            .unwrap_or(d.colormap),
        dither: named(t, "dither", Dither::NAMES, Dither::from_index)?.unwrap_or(d.dither),
        memory_limit: t.with("memory_limit", |v| {
            crate::memory::parse_size(v.str()?).map_err(|m| v.error(m))
        })?,
        bumps: Bumps {
            height: t
                .with("bump_height", |v| v.u32_in(1, MAX_BUMP))?
                .unwrap_or(d.bumps.height),
            width: t
                .with("bump_width", |v| v.u32_in(1, MAX_BUMP))?
                .unwrap_or(d.bumps.width),
        },
    };
    t.finish()?;
    Ok(options)
}

fn named<T>(
    t: &mut Table<'_>,
    key: &'static str,
    names: &[&str],
    from_index: fn(usize) -> T,
) -> Result<Option<T>> {
    t.with(key, |v| v.choice(names).map(from_index))
}

fn model(v: &Value<'_>, base_dir: &Path) -> Result<SceneModel> {
    let mut t = v.table()?;
    let name = t.with("name", |v| v.str().map(str::to_owned))?;
    let model = read_model(&mut t, base_dir, 0)?;
    let material = material(&mut t)?;
    let layers = t
        .with("layer", |v| v.map_array(|l| layer(&l, base_dir)))?
        .unwrap_or_default();
    if layers.len() > MAX_LAYERS {
        return Err(t.error(
            "layer",
            format!("the most layers on a model is {MAX_LAYERS}"),
        ));
    }
    t.finish()?;
    Ok(SceneModel {
        name,
        model,
        material,
        layers,
    })
}

/// A model's `color`, `specular` and `glossiness`.
fn material(t: &mut Table<'_>) -> Result<Material> {
    let d = Material::default();
    let color = t
        .with("color", |v| v.u32s::<3>(0, 255))?
        .map_or(d.color, |c| c.map(|c| c as u8));
    let specular = number_within(t, "specular", 0.0, 1.0)?.unwrap_or(d.specular);
    let glossiness = number_within(t, "glossiness", 1.0, MAX_GLOSSINESS)?.unwrap_or(d.glossiness);
    Ok(Material::new(color, specular, glossiness))
}

fn layer(v: &Value<'_>, base_dir: &Path) -> Result<Layer> {
    let mut t = v.table()?;
    let texture = t.need("texture", |v| {
        TextureSource::parse(v.str()?, base_dir).map_err(|m| v.error(m))
    })?;
    let mapping =
        named(&mut t, "mapping", Mapping::NAMES, Mapping::from_index)?.unwrap_or(Mapping::Uv);
    let transparency = t
        .with("transparency", |v| unit_or_more(&v, 1.0))?
        .unwrap_or(0.0);
    let repeat = t
        .with("repeat", |v| {
            let r = v.vec2()?;
            // Past 10⁶ repeats, f32 texture coordinates no longer tell
            // the texels of a large texture apart.
            let ok = |x: f64| x > 0.0 && x <= 1e6;
            if ok(r.x) && ok(r.y) {
                Ok(r)
            } else {
                Err(v.error(format!(
                    "both scales must be in (0, 1e6], got [{}, {}]",
                    r.x, r.y
                )))
            }
        })?
        .unwrap_or(DVec2::ONE);
    let wrap = named(&mut t, "wrap", Wrap::NAMES, Wrap::from_index)?.unwrap_or(Wrap::Repeat);
    let flip_v = t.with("flip_v", |v| v.bool())?.unwrap_or(false);
    let template = t
        .with("template", |v| placement(&mut v.table()?))?
        .unwrap_or_default();
    let ray = named(&mut t, "ray", Ray::NAMES, Ray::from_index)?.unwrap_or(Ray::Normal);
    let finish =
        named(&mut t, "finish", Finish::NAMES, Finish::from_index)?.unwrap_or(Finish::Mirror);
    let roughness = t
        .with("roughness", |v| {
            let r = v.f64()?;
            if (0.0..=std::f64::consts::FRAC_PI_2).contains(&r) {
                Ok(r)
            } else {
                Err(v.error(format!("must be in [0, π/2] radians, got {}", shown(r))))
            }
        })?
        .unwrap_or(0.0);
    let bump = t.with("bump", |v| {
        let b = v.f64()?;
        if b.is_finite() && b.abs() <= MAX_BUMP_STRENGTH {
            Ok(b)
        } else {
            Err(v.error(format!(
                "must be from {} to {} (world units), got {}",
                shown(-MAX_BUMP_STRENGTH),
                shown(MAX_BUMP_STRENGTH),
                shown(b)
            )))
        }
    })?;
    if bump.is_some() {
        bump_layer_keys(&t, mapping, &texture, transparency)?;
    }
    let templates =
        "the template mappings (normal-plane, normal-cylinder, normal-sphere, normal-box)";
    for (key, set, applies, to) in [
        (
            "template",
            !template.is_default(),
            mapping.reads_template(),
            format!("{templates} and solid"),
        ),
        (
            "ray",
            ray != Ray::Normal,
            mapping.reads_ray(),
            templates.to_string(),
        ),
        (
            "finish",
            finish != Finish::Mirror,
            mapping.reads_finish(),
            "environment".into(),
        ),
        (
            "roughness",
            roughness != 0.0,
            mapping.reads_finish(),
            "environment".into(),
        ),
    ] {
        if set && !applies {
            return Err(t.error(key, format!("applies to {to} only, not to \"{mapping}\"")));
        }
    }
    if roughness != 0.0 && finish != Finish::Glossy {
        return Err(t.error(
            "roughness",
            format!("applies to finish = \"glossy\" only, not to \"{finish}\""),
        ));
    }
    if let Some(needed) = texture.required_mapping()
        && needed != mapping
    {
        let what = match texture {
            TextureSource::Cube(_) => "a cube map",
            _ => "a solid texture",
        };
        return Err(t.error(
            "texture",
            format!("{texture} is {what}: it needs mapping = \"{needed}\", not \"{mapping}\""),
        ));
    }
    t.finish()?;
    Ok(Layer {
        texture,
        mapping,
        transparency,
        repeat,
        wrap,
        flip_v,
        template,
        ray,
        finish,
        roughness,
        bump,
    })
}

/// The largest `bump` strength, in world units.
const MAX_BUMP_STRENGTH: f64 = MAX_CAMERA_COORDINATE;

/// Refuses the keys a bump layer (one with `bump`) does not read: it
/// colours nothing (no `transparency`) and needs a point of the surface
/// (no `environment` mapping, hence no cube map).
fn bump_layer_keys(
    t: &Table<'_>,
    mapping: Mapping,
    texture: &TextureSource,
    transparency: f64,
) -> Result<()> {
    if mapping == Mapping::Environment || matches!(texture, TextureSource::Cube(_)) {
        return Err(t.error(
            "bump",
            "a bump layer needs a height on the surface: not mapping = \"environment\" or a cube map",
        ));
    }
    if transparency != 0.0 {
        return Err(t.error(
            "transparency",
            "a bump layer colours nothing: it takes no transparency",
        ));
    }
    Ok(())
}

/// A layer's `template = { centre, axis, size }`.
fn placement(t: &mut Table<'_>) -> Result<Placement> {
    let centre = t.with("centre", |v| camera_vec3(&v))?;
    let axis = t.with("axis", |v| {
        let a = camera_vec3(&v)?;
        if a.length_squared() > 0.0 {
            Ok(a)
        } else {
            Err(v.error("must not be zero"))
        }
    })?;
    let size = t.with("size", |v| {
        let s = camera_vec3(&v)?;
        if s.min_element() > 0.0 {
            Ok(s)
        } else {
            Err(v.error(format!("every extent must be positive, got {}", shown3(s))))
        }
    })?;
    t.finish()?;
    Ok(Placement { centre, axis, size })
}
