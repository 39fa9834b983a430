//! `txtmp quantize` and `txtmp convert`: images to and from the 8-bit
//! display of the thesis (a 256-entry CLUT and an index per pixel).

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use txtmp_core::colormap::{
    Indexed8, from_png, psnr_and_delta_e, quantize, read_indexed, to_png, write_indexed,
};
use txtmp_core::io::raster::decode_rgb8;
use txtmp_core::io::{read_bytes, write_atomic};
use txtmp_core::limits::MAX_IMAGE_SIDE;
use txtmp_core::scene::{Colormap, Dither};
use txtmp_core::{Error, Location};

/// Map an image to at most 256 colours: indexed PNG or the thesis's
/// format (`.txi`) by the output's extension.
#[derive(Args)]
pub struct QuantizeArgs {
    /// Input image (.png, .jpg, .txi).
    input: PathBuf,
    /// Output (.png: indexed PNG; .txi: the thesis's format).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Palette size, 1–256 (the uniform cube always has 256).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u16).range(1..=256))]
    colors: u16,
    /// How the palette is chosen.
    #[arg(long, default_value = "adaptive", value_parser = ["fill", "uniform", "adaptive"])]
    strategy: String,
    /// Dithering.
    #[arg(long, default_value = "none", value_parser = ["none", "ordered", "fs"])]
    dither: String,
    /// Print PSNR, mean CIEDE2000 and the time taken.
    #[arg(long)]
    report: bool,
}

/// Convert between PNG/JPEG and the thesis's format (`.txi`); an image of
/// more than 256 colours is quantized adaptively on the way in.
#[derive(Args)]
pub struct ConvertArgs {
    /// Input image (.png, .jpg, .txi).
    input: PathBuf,
    /// Output image (.png or .txi).
    output: PathBuf,
}

/// An input image: already indexed, or true colour.
enum Image {
    Indexed(Box<Indexed8>),
    Rgb(u32, u32, Vec<[u8; 3]>),
}

fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

fn load(path: &Path) -> txtmp_core::Result<Image> {
    match extension(path).as_str() {
        "txi" => return read_indexed(path).map(|i| Image::Indexed(Box::new(i))),
        "png" => {
            let bytes = read_bytes(path)?;
            if let Some(img) = from_png(&bytes).map_err(|e| e.in_file(path))? {
                return Ok(Image::Indexed(Box::new(img)));
            }
        }
        _ => {}
    }
    let bytes = read_bytes(path)?;
    let (w, h, rgb) = decode_rgb8(&bytes, MAX_IMAGE_SIDE, "image").map_err(|e| e.in_file(path))?;
    Ok(Image::Rgb(w, h, rgb))
}

fn save(path: &Path, img: &Indexed8) -> txtmp_core::Result<()> {
    check_output(path)?;
    if extension(path) == "txi" {
        write_indexed(path, img)
    } else {
        write_atomic(path, &to_png(img)?)
    }
}

/// Checks the output's extension before any work.
fn check_output(path: &Path) -> txtmp_core::Result<()> {
    match extension(path).as_str() {
        "txi" | "png" => Ok(()),
        other => Err(Error::unsupported(
            Location::file(path),
            format!("output format \".{other}\"; write .png (indexed) or .txi"),
        )),
    }
}

pub fn run_quantize(args: &QuantizeArgs) -> txtmp_core::Result<()> {
    check_output(&args.output)?;
    crate::args::not_an_input(&args.output, [args.input.as_path()])?;
    let (w, h, rgb) = match load(&args.input)? {
        Image::Indexed(img) => (img.width(), img.height(), img.to_rgb()),
        Image::Rgb(w, h, rgb) => (w, h, rgb),
    };
    let strategy = Colormap::from_name(&args.strategy).expect("clap checked the name");
    let dither = Dither::from_name(&args.dither).expect("clap checked the name");
    let run = || quantize(w, h, &rgb, strategy, dither, usize::from(args.colors));
    let img = run();
    save(&args.output, &img)?;
    if args.report {
        // The time: median of five more runs (the first warms the caches;
        // every run gives the same indices).
        let mut times: Vec<f64> = (0..5)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(run());
                t.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let elapsed = times[2];
        let (psnr, de) = psnr_and_delta_e(&rgb, &img.to_rgb());
        let mp = f64::from(w) * f64::from(h) / 1e6;
        println!(
            "{} {}×{}: {} colours, {} dither: PSNR {psnr:.2} dB, mean ΔE00 {de:.3}, {:.1} ms ({:.1} ms/MP, median of 5)",
            args.input.display(),
            w,
            h,
            args.colors,
            args.dither,
            elapsed * 1e3,
            elapsed * 1e3 / mp
        );
    }
    Ok(())
}

pub fn run_convert(args: &ConvertArgs) -> txtmp_core::Result<()> {
    check_output(&args.output)?;
    crate::args::not_an_input(&args.output, [args.input.as_path()])?;
    let img = match load(&args.input)? {
        Image::Indexed(img) => *img,
        Image::Rgb(w, h, rgb) => quantize(w, h, &rgb, Colormap::Adaptive, Dither::None, 256),
    };
    save(&args.output, &img)
}
