//! From true colour to indices: a strategy's palette, then each pixel to
//! its nearest entry — directly, through a Bayer 8×8 ordered dither, or by
//! Floyd–Steinberg error diffusion on serpentine rows. Integer arithmetic
//! only: the same indices on every run and machine.

use super::{Indexed8, Nearest, adaptive_palette, fill_palette, uniform_palette};
use crate::render::Target;
use crate::scene::{Colormap, Dither};

/// Bayer's 8×8 threshold matrix, values 0–63.
const BAYER: [[i32; 8]; 8] = {
    let mut m = [[0i32; 8]; 8];
    let mut y = 0;
    while y < 8 {
        let mut x = 0;
        while x < 8 {
            // Bit-reversed interleave of x ^ y and y.
            let (a, b) = (x ^ y, y);
            m[y][x] = (((a & 1) << 5)
                | ((b & 1) << 4)
                | ((a & 2) << 2)
                | ((b & 2) << 1)
                | ((a & 4) >> 1)
                | ((b & 4) >> 2)) as i32;
            x += 1;
        }
        y += 1;
    }
    m
};

/// The ordered dither's amplitude: offsets span ±AMPLITUDE/2 per channel
/// (about the spacing of 256 colours spread evenly, 255/∛256 ≈ 40).
pub const AMPLITUDE: i32 = 32;

/// `rgb` (rows from the top) as an indexed image: the `strategy`'s
/// palette of at most `colors` entries (uniform always has 256), mapped
/// with `dither`.
///
/// # Panics
/// If `strategy` is `None`, or `rgb` is not `width × height` pixels.
#[must_use]
pub fn quantize(
    width: u32,
    height: u32,
    rgb: &[[u8; 3]],
    strategy: Colormap,
    dither: Dither,
    colors: usize,
) -> Indexed8 {
    assert_eq!(rgb.len() as u64, u64::from(width) * u64::from(height));
    let (clut, used) = match strategy {
        Colormap::Fill => fill_palette(rgb, colors),
        Colormap::Uniform => (uniform_palette(), 256),
        Colormap::Adaptive => adaptive_palette(rgb, colors),
        Colormap::None => panic!("quantize needs a colormap strategy"),
    };
    // Dithered colours stray from the image's: prepare the cells around.
    let nearest = Nearest::for_colours(&clut, used, rgb.iter().copied(), dither != Dither::None);
    let index = match dither {
        Dither::None => {
            let mut index = vec![0; rgb.len()];
            nearest.find_into(rgb, &mut index);
            index
        }
        Dither::Ordered => ordered(width, rgb, &nearest),
        Dither::Fs => floyd_steinberg(width, rgb, &nearest, &clut),
    };
    Indexed8::new(width, height, clut, index).expect("one index per pixel")
}

/// A rendered frame as the 8-bit display shows it: the scene's colormap
/// strategy and dither over the target's colours, or `None` for a scene
/// without a colormap (`render.colormap = "none"`).
#[must_use]
pub fn display(target: &Target, strategy: Colormap, dither: Dither) -> Option<Indexed8> {
    (strategy != Colormap::None).then(|| {
        quantize(
            target.width(),
            target.height(),
            &target.color,
            strategy,
            dither,
            256,
        )
    })
}

fn ordered(width: u32, rgb: &[[u8; 3]], nearest: &Nearest) -> Vec<u8> {
    let w = width as usize;
    let mut index = vec![0; rgb.len()];
    let mut row = vec![[0u8; 3]; w];
    for (y, (src, out)) in rgb.chunks(w).zip(index.chunks_mut(w)).enumerate() {
        for (x, (d, c)) in row.iter_mut().zip(src).enumerate() {
            let t = BAYER[y % 8][x % 8];
            // (2t − 63)/128 · AMPLITUDE, rounded: in (−A/2, A/2).
            let off = ((2 * t - 63) * AMPLITUDE + 64).div_euclid(128);
            *d = c.map(|v| (i32::from(v) + off).clamp(0, 255) as u8);
        }
        nearest.find_into(&row, out);
    }
    index
}

/// Floyd–Steinberg, its lookups compiled for AVX2 when the CPU has it.
fn floyd_steinberg(
    width: u32,
    rgb: &[[u8; 3]],
    nearest: &Nearest,
    clut: &[[u8; 3]; 256],
) -> Vec<u8> {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fs_avx2(width: u32, rgb: &[[u8; 3]], n: &Nearest, clut: &[[u8; 3]; 256]) -> Vec<u8> {
        fs(width, rgb, n, clut)
    }
    if super::nearest::avx2() {
        // SAFETY: the CPU has AVX2.
        #[cfg(target_arch = "x86_64")]
        return unsafe { fs_avx2(width, rgb, nearest, clut) };
    }
    fs(width, rgb, nearest, clut)
}

#[inline(always)]
fn fs(width: u32, rgb: &[[u8; 3]], nearest: &Nearest, clut: &[[u8; 3]; 256]) -> Vec<u8> {
    let w = width as usize;
    let mut index = vec![0u8; rgb.len()];
    // Errors in 1/16 units for this row and the next, with a pixel of
    // margin on each side.
    let mut this = vec![[0i32; 3]; w + 2];
    let mut next = vec![[0i32; 3]; w + 2];
    for (y, row) in rgb.chunks(w).enumerate() {
        let forward = y % 2 == 0;
        for step in 0..w {
            let x = if forward { step } else { w - 1 - step };
            let e = this[x + 1];
            let want = [0, 1, 2]
                .map(|c| (i32::from(row[x][c]) + (e[c] + 8 * e[c].signum()) / 16).clamp(0, 255));
            let k = nearest.find(want.map(|v| v as u8));
            index[y * w + x] = k;
            let got = clut[usize::from(k)];
            let err = [0, 1, 2].map(|c| want[c] - i32::from(got[c]));
            // 7/16 ahead, 3/16 behind below, 5/16 below, 1/16 ahead below.
            let (ahead, behind) = if forward { (x + 2, x) } else { (x, x + 2) };
            for c in 0..3 {
                this[ahead][c] += 7 * err[c];
                next[behind][c] += 3 * err[c];
                next[x + 1][c] += 5 * err[c];
                next[ahead][c] += err[c];
            }
        }
        std::mem::swap(&mut this, &mut next);
        next.fill([0; 3]);
    }
    index
}

#[cfg(test)]
mod tests {
    use super::BAYER;

    #[test]
    fn bayer_holds_each_threshold_once() {
        let mut seen = [false; 64];
        for row in BAYER {
            for t in row {
                assert!(!seen[t as usize]);
                seen[t as usize] = true;
            }
        }
        // The classic matrix's first row.
        assert_eq!(BAYER[0], [0, 32, 8, 40, 2, 34, 10, 42]);
        assert_eq!(BAYER[1][0], 48);
    }
}
