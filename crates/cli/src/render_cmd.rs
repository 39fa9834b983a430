//! `txtmp render`: draw a scene to PNG or EXR.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use txtmp_core::colormap::{display, to_png};
use txtmp_core::io::write_atomic;
use txtmp_core::render::write::{FrameFormat, write_frame};
use txtmp_core::scene::{Colormap, Dither, Filter, FilterSpace, TextureSource};
use txtmp_core::{Control, Error, Location, Renderer, Scene};

/// Render a scene file to an image.
///
/// The output format follows the extension: `.png` (8-bit RGB) or `.exr`
/// (linear float RGB plus depth Z, the distance along the line of sight).
/// The file is written atomically: on any error no file is left behind.
#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (.toml).
    scene: PathBuf,
    /// Output image (.png or .exr).
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Output size, overriding the scene's `output.size`.
    #[arg(long, value_name = "WxH", value_parser = crate::args::parse_size)]
    size: Option<[u32; 2]>,
    /// Texture filter, overriding the scene's `render.filter`.
    #[arg(long, value_name = "NAME", value_parser = Filter::parse)]
    filter: Option<Filter>,
    /// Colour space the filter averages in (rgb, linear, uvw), overriding
    /// the scene's `render.filter_space`.
    #[arg(long, value_name = "SPACE", value_parser = parse_space)]
    filter_space: Option<FilterSpace>,
    /// Show the frame as the 8-bit display would (fill, uniform,
    /// adaptive), overriding the scene's `render.colormap`; a PNG is then
    /// written indexed.
    #[arg(long, value_name = "STRATEGY", value_parser = ["none", "fill", "uniform", "adaptive"])]
    colormap: Option<String>,
    /// Dithering with the colormap (none, ordered, fs), overriding the
    /// scene's `render.dither`.
    #[arg(long, value_name = "DITHER", value_parser = ["none", "ordered", "fs"])]
    dither: Option<String>,
    /// Threads to render on (0 = all cores; at most 256).
    #[arg(long, default_value_t = 0, value_parser = crate::args::parse_threads)]
    threads: usize,
    /// Memory budget (e.g. 8GiB, 512MB), overriding the scene's
    /// `render.memory_limit` (default: half of physical memory).
    #[arg(long, value_name = "SIZE", value_parser = txtmp_core::memory::parse_size)]
    memory_limit: Option<u64>,
    /// Print timings and render statistics.
    #[arg(short, long)]
    verbose: bool,
}

fn parse_space(s: &str) -> Result<FilterSpace, String> {
    FilterSpace::from_name(s).ok_or_else(|| {
        format!(
            "unknown filter space \"{s}\"; expected one of: {}",
            FilterSpace::NAMES.join(", ")
        )
    })
}

pub fn run(args: &RenderArgs) -> txtmp_core::Result<()> {
    FrameFormat::of(&args.output)?;
    let t0 = Instant::now();
    let mut scene = Scene::from_file(&args.scene)?;
    if let Some(size) = args.size {
        scene.output.size = size;
    }
    if let Some(filter) = args.filter {
        scene.render.filter = filter;
    }
    if let Some(space) = args.filter_space {
        scene.render.filter_space = space;
    }
    if let Some(c) = &args.colormap {
        scene.render.colormap = Colormap::from_name(c).expect("clap checked the name");
    }
    if let Some(d) = &args.dither {
        scene.render.dither = Dither::from_name(d).expect("clap checked the name");
    }
    if let Some(limit) = args.memory_limit {
        scene.render.memory_limit = Some(limit);
    }
    let textures = scene
        .models
        .iter()
        .flat_map(|m| &m.layers)
        .filter_map(|l| match &l.texture {
            TextureSource::Image(path) => Some(path.as_path()),
            _ => None,
        });
    crate::args::not_an_input(
        &args.output,
        std::iter::once(args.scene.as_path()).chain(textures),
    )?;
    let renderer = Renderer::new(args.threads);
    let prepared = renderer.prepare(&scene).map_err(|e| match e {
        // The limit came from the flag: blame the flag, not the scene.
        Error::Limit { at, message }
            if args.memory_limit.is_some()
                && at.field.as_deref() == Some("render.memory_limit") =>
        {
            Error::limit(
                Location::field("--memory-limit"),
                message.replace("(render.memory_limit)", "(--memory-limit)"),
            )
        }
        other => in_scene(scene.lines.locate(other), &args.scene),
    })?;
    let mut target = prepared.new_target()?;
    let t1 = Instant::now();
    let stats = renderer.render(&prepared, &mut target, &Control::default())?;
    let t2 = Instant::now();
    match display(&target, scene.render.colormap, scene.render.dither) {
        // The 8-bit display: an indexed PNG, or the colours it shows.
        Some(img) if FrameFormat::of(&args.output)? == FrameFormat::Png => {
            write_atomic(&args.output, &to_png(&img)?)?;
        }
        Some(img) => {
            target.color_mut().copy_from_slice(&img.to_rgb());
            write_frame(&args.output, &target, prepared.view())?;
        }
        None => write_frame(&args.output, &target, prepared.view())?,
    }
    if args.verbose {
        let [w, h] = scene.output.size;
        eprintln!(
            "{w}×{h} on {} threads: load+prepare {:.1} ms, render {:.1} ms",
            renderer.threads(),
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3
        );
        eprintln!(
            "triangles: {} in, {} outside, {} culled, {} clipped, {} too small, {} drawn; {} pixels shaded",
            stats.triangles_in,
            stats.outside,
            stats.culled,
            stats.clipped,
            stats.empty,
            stats.drawn,
            stats.pixels_shaded
        );
        let built = prepared.stats();
        eprintln!(
            "built: {} textures, {} summed-area tables, {} mip pyramids, {} repeated-integration tables; \
             {} vertices lit, {} samples ({} magnified, no table), {} blends",
            built.textures,
            built.sat_tables,
            built.mip_pyramids,
            built.repeated_tables,
            stats.vertices_lit,
            stats.samples,
            stats.samples_magnified,
            stats.blends
        );
        let mapped =
            stats.template_hits + stats.reflections + stats.noise_octaves + stats.irradiance;
        if mapped > 0 {
            eprintln!(
                "mappings: {} template intersections, {} reflection lookups, {} noise octaves, \
                 {} irradiance lookups",
                stats.template_hits, stats.reflections, stats.noise_octaves, stats.irradiance
            );
        }
        if stats.pixel_normals + stats.bump_lookups > 0 {
            eprintln!(
                "per pixel: {} normals interpolated, {} bump lookups",
                stats.pixel_normals, stats.bump_lookups
            );
        }
    }
    Ok(())
}

/// Names the scene file in errors that came without one.
fn in_scene(e: Error, scene: &std::path::Path) -> Error {
    match e {
        Error::Io { .. } => e,
        other => {
            if other
                .location()
                .is_some_and(|l: &Location| l.file.is_none())
            {
                other.in_file(scene)
            } else {
                other
            }
        }
    }
}
