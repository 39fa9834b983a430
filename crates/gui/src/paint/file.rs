//! The paint brush's files: the thesis's `.txi` and indexed PNG, both
//! lossless; true-colour PNG, JPEG and EXR load through the adaptive
//! quantizer, with the PSNR it reached. Saves are atomic.

use std::path::Path;

use txtmp_core::colormap::{
    Indexed8, from_png, psnr_and_delta_e, quantize, read_indexed, to_png, write_indexed,
};
use txtmp_core::io::{read_bytes, write_atomic};
use txtmp_core::scene::{Colormap, Dither};
use txtmp_core::texture::Texture;

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

/// Saves `img` as `.txi` or indexed `.png`.
///
/// # Errors
/// Another extension, or the write failing (the old file is kept).
pub fn save(path: &Path, img: &Indexed8) -> Result<(), String> {
    match extension(path).as_str() {
        "txi" => write_indexed(path, img).map_err(|e| e.to_string()),
        "png" => {
            let bytes = to_png(img).map_err(|e| e.to_string())?;
            write_atomic(path, &bytes).map_err(|e| e.to_string())
        }
        other => Err(format!(
            "{}: the paint brush saves .txi or .png, not \".{other}\"",
            path.display()
        )),
    }
}

/// A loaded image and, for a true-colour file, the PSNR (dB) of its
/// quantized colours against the file's.
#[derive(Debug)]
pub struct Loaded {
    /// The indexed image.
    pub image: Indexed8,
    /// PSNR of the quantization, if there was one.
    pub psnr: Option<f64>,
}

/// Loads `path`: `.txi` and indexed PNG as they are; other PNG, JPEG and
/// EXR quantized adaptively with `dither`.
///
/// # Errors
/// The core's message, naming the file.
pub fn load(path: &Path, dither: Dither) -> Result<Loaded, String> {
    let ext = extension(path);
    if ext == "txi" {
        let image = read_indexed(path).map_err(|e| e.to_string())?;
        return Ok(Loaded { image, psnr: None });
    }
    if ext == "png" {
        let bytes = read_bytes(path).map_err(|e| e.to_string())?;
        if let Some(image) = from_png(&bytes).map_err(|e| format!("{}: {e}", path.display()))? {
            return Ok(Loaded { image, psnr: None });
        }
    }
    let t = Texture::load(path).map_err(|e| e.to_string())?;
    let (w, h) = (t.width(), t.height());
    let rgb: Vec<[u8; 3]> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, h - 1 - y)))
        .map(|(x, k)| t.texel(x, k))
        .collect();
    let image = quantize(w, h, &rgb, Colormap::Adaptive, dither, 256);
    let (psnr, _) = psnr_and_delta_e(&rgb, &image.to_rgb());
    Ok(Loaded {
        image,
        psnr: Some(psnr),
    })
}
