//! How far a frame is from a reference, over the pixels the reference
//! covers: RMSE and PSNR in 8-bit units, the 99th percentile of the
//! absolute error and the mean signed error (a bias: truncation where
//! there should be rounding), all over every channel of every covered
//! pixel.

use super::truth::Reference;

/// Errors of a frame against a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    /// Covered pixels compared.
    pub pixels: usize,
    /// Root mean square error, 8-bit units.
    pub rmse: f64,
    /// 20·log10(255 / RMSE), dB (infinite for a perfect match).
    pub psnr: f64,
    /// 99th percentile of |frame − reference| over all channel values.
    pub p99: f64,
    /// Mean of frame − reference over all channel values: negative for a
    /// frame darker than its reference.
    pub bias: f64,
}

/// Errors of `frame` (RGB8, row-major from the top) against `reference`.
/// `scratch` holds the absolute errors for the percentile; it keeps its
/// capacity between calls.
///
/// # Panics
/// If the frame's length is not the reference's pixel count.
#[must_use]
pub fn compare(frame: &[[u8; 3]], reference: &Reference, scratch: &mut Vec<f64>) -> Errors {
    assert_eq!(
        frame.len(),
        reference.rgb.len(),
        "frame and reference sizes"
    );
    scratch.clear();
    let (mut sq, mut signed) = (0.0, 0.0);
    for ((px, r), &covered) in frame.iter().zip(&reference.rgb).zip(&reference.covered) {
        if covered {
            for c in 0..3 {
                let e = f64::from(px[c]) - r[c];
                sq += e * e;
                signed += e;
                scratch.push(e.abs());
            }
        }
    }
    let pixels = scratch.len() / 3;
    if pixels == 0 {
        return Errors {
            pixels,
            rmse: 0.0,
            psnr: f64::INFINITY,
            p99: 0.0,
            bias: 0.0,
        };
    }
    let rmse = (sq / scratch.len() as f64).sqrt();
    // Nearest-rank percentile.
    let rank = ((0.99 * scratch.len() as f64).ceil() as usize).clamp(1, scratch.len()) - 1;
    let (_, p99, _) = scratch.select_nth_unstable_by(rank, f64::total_cmp);
    Errors {
        pixels,
        rmse,
        psnr: 20.0 * (255.0 / rmse).log10(),
        p99: *p99,
        bias: signed / scratch.len() as f64,
    }
}
