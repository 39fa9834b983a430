//! Writing a [`Scene`] as scene-file TOML that reads back to an equal
//! scene: numbers in their shortest exact form, every option spelled out,
//! image paths relative to the scene's folder where they lie under it.

use std::fmt::Write as _;
use std::path::Path;

use super::{Layer, Projection, Scene, TextureSource};
use crate::error::{Error, Location, Result};
use crate::io::model_file::{num, vec3, write_model_keys};

/// A TOML basic string: quoted, with `"`, `\` and control characters
/// escaped.
fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn texture(source: &TextureSource, base_dir: &Path, field: &str) -> Result<String> {
    let path = match source {
        TextureSource::Image(path) => path,
        TextureSource::Cube(dir) => {
            let rel = dir.strip_prefix(base_dir).unwrap_or(dir);
            return rel.to_str().map(|d| format!("cube:{d}")).ok_or_else(|| {
                Error::unsupported(
                    Location::field(field),
                    format!("the path {} is not UTF-8", dir.display()),
                )
            });
        }
        TextureSource::Memory { name, .. } => {
            return Err(Error::unsupported(
                Location::field(field),
                format!("the texture \"{name}\" is only in memory: save it to a file first"),
            ));
        }
        _ => return Ok(source.to_string()),
    };
    let rel = path.strip_prefix(base_dir).unwrap_or(path);
    rel.to_str().map(str::to_owned).ok_or_else(|| {
        Error::unsupported(
            Location::field(field),
            format!("the path {} is not UTF-8", path.display()),
        )
    })
}

fn layer(out: &mut String, l: &Layer, base_dir: &Path, field: &str) -> Result<()> {
    let _ = writeln!(
        out,
        "\n[[model.layer]]\ntexture = {}\nmapping = \"{}\"\ntransparency = {}\nrepeat = [{}, {}]\nwrap = \"{}\"\nflip_v = {}",
        string(&texture(&l.texture, base_dir, field)?),
        l.mapping,
        num(l.transparency),
        num(l.repeat.x),
        num(l.repeat.y),
        l.wrap,
        l.flip_v
    );
    if !l.template.is_default() {
        let parts: Vec<String> = [
            ("centre", l.template.centre),
            ("axis", l.template.axis),
            ("size", l.template.size),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} = {}", vec3(v))))
        .collect();
        let _ = writeln!(out, "template = {{ {} }}", parts.join(", "));
    }
    if l.ray != super::Ray::Normal {
        let _ = writeln!(out, "ray = \"{}\"", l.ray);
    }
    if l.finish != super::Finish::Mirror {
        let _ = writeln!(out, "finish = \"{}\"", l.finish);
    }
    if l.roughness != 0.0 {
        let _ = writeln!(out, "roughness = {}", num(l.roughness));
    }
    if let Some(b) = l.bump {
        let _ = writeln!(out, "bump = {}", num(b));
    }
    Ok(())
}

/// The scene-file text of `scene`; image paths under `base_dir` are written
/// relative to it (read the text back with that folder as its base).
pub(super) fn scene(scene: &Scene, base_dir: &Path) -> Result<String> {
    if scene.models.is_empty() {
        return Err(Error::input(
            Location::field("model"),
            "a scene needs at least one model to be saved",
        ));
    }
    let mut out = String::from("# txtmp scene; format described in docs/scene.md\n");
    let o = &scene.output;
    let [r, g, b] = o.background;
    let _ = writeln!(
        out,
        "[output]\nsize = [{}, {}]\nbackground = [{r}, {g}, {b}]",
        o.size[0], o.size[1]
    );
    let c = &scene.camera;
    let projection = match c.projection {
        Projection::Perspective { fov_y_deg } => {
            format!(
                "projection = \"perspective\"\nfov_y_deg = {}",
                num(fov_y_deg)
            )
        }
        Projection::Axonometric { height } => {
            format!("projection = \"axonometric\"\nheight = {}", num(height))
        }
    };
    let _ = writeln!(
        out,
        "\n[camera]\n{projection}\neye = {}\ntarget = {}\nup = {}",
        vec3(c.eye),
        vec3(c.target),
        vec3(c.up)
    );
    let l = &scene.light;
    let _ = writeln!(
        out,
        "\n[light]\ndirection = {}\nintensity = {}\nambient = {}",
        vec3(l.direction),
        num(l.intensity),
        num(l.ambient)
    );
    for e in &l.extra {
        let _ = writeln!(
            out,
            "[[light.extra]]\ndirection = {}\nintensity = {}",
            vec3(e.direction),
            num(e.intensity)
        );
    }
    let r = &scene.render;
    let _ = writeln!(
        out,
        "\n[render]\nfilter = \"{}\"\nfilter_space = \"{}\"\nshading = \"{}\"\nculling = {}\nhidden = \"{}\"\nmode = \"{}\"\ninterpolation = \"{}\"\ncolormap = \"{}\"\ndither = \"{}\"",
        r.filter,
        r.filter_space,
        r.shading,
        r.culling,
        r.hidden,
        r.mode,
        r.interpolation,
        r.colormap,
        r.dither
    );
    if let Some(limit) = r.memory_limit {
        let _ = writeln!(out, "memory_limit = \"{limit}\"");
    }
    if r.bumps != super::Bumps::default() {
        let _ = writeln!(
            out,
            "bump_height = {}\nbump_width = {}",
            r.bumps.height, r.bumps.width
        );
    }
    for (k, m) in scene.models.iter().enumerate() {
        out.push_str("\n[[model]]\n");
        if let Some(name) = &m.name {
            let _ = writeln!(out, "name = {}", string(name));
        }
        m.model.validate().map_err(|e| {
            let field = format!("model[{k}].{}", e.field);
            e.at(Location::field(field))
        })?;
        write_model_keys(&mut out, &m.model);
        let (mat, d) = (&m.material, super::Material::default());
        if mat.color != d.color {
            let [r, g, b] = mat.color;
            let _ = writeln!(out, "color = [{r}, {g}, {b}]");
        }
        if mat.specular != d.specular || mat.glossiness != d.glossiness {
            let _ = writeln!(
                out,
                "specular = {}\nglossiness = {}",
                num(mat.specular),
                num(mat.glossiness)
            );
        }
        for (i, l) in m.layers.iter().enumerate() {
            layer(
                &mut out,
                l,
                base_dir,
                &format!("model[{k}].layer[{i}].texture"),
            )?;
        }
    }
    Ok(out)
}
