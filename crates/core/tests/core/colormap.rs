//! The 8-bit colormap: nearest entries against a scan of every entry,
//! the thesis's file against corrupt input, the strategies' guarantees.

use txtmp_core::colormap::{
    Indexed8, MAGIC, Nearest, from_bytes, quantize, read_indexed, to_bytes, uniform_palette,
    write_indexed,
};
use txtmp_core::scene::{Colormap, Dither};

fn fill(w: u32, h: u32, rgb: &[[u8; 3]]) -> Indexed8 {
    quantize(w, h, rgb, Colormap::Fill, Dither::None, 256)
}

fn uniform(w: u32, h: u32, rgb: &[[u8; 3]]) -> Indexed8 {
    quantize(w, h, rgb, Colormap::Uniform, Dither::None, 256)
}

use crate::support::Rng;

/// The nearest of the first `used` entries by the definition: least
/// squared distance, then least index.
fn brute(clut: &[[u8; 3]; 256], used: usize, c: [u8; 3]) -> u8 {
    (0..used)
        .min_by_key(|&k| {
            let d: i64 = (0..3)
                .map(|ch| (i64::from(c[ch]) - i64::from(clut[k][ch])).pow(2))
                .sum();
            (d, k)
        })
        .unwrap() as u8
}

fn palettes(rng: &mut Rng) -> Vec<([[u8; 3]; 256], usize)> {
    let mut byte = || rng.range(0.0, 256.0) as u8;
    let random: [[u8; 3]; 256] = std::array::from_fn(|_| [byte(), byte(), byte()]);
    // Every entry twice (ties everywhere), a corner cluster (long lists),
    // one colour everywhere, a few entries in use.
    let doubled: [[u8; 3]; 256] = std::array::from_fn(|k| random[k / 2]);
    let cluster: [[u8; 3]; 256] =
        std::array::from_fn(|k| [(k % 7) as u8, (k / 7 % 6) as u8, (k / 42) as u8]);
    let same = [[200, 10, 99]; 256];
    vec![
        (uniform_palette(), 256),
        (random, 256),
        (doubled, 256),
        (cluster, 256),
        (same, 256),
        (random, 1),
        (random, 17),
    ]
}

#[test]
fn nearest_entries_are_those_of_a_full_scan() {
    let mut rng = Rng::new(0xc1a7);
    for (clut, used) in palettes(&mut rng) {
        let mut colours: Vec<[u8; 3]> = (0..60_000)
            .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
            .collect();
        // A lattice through the whole cube, cell corners included.
        for r in (0..=255).step_by(15) {
            for g in (0..=255).step_by(17) {
                for b in (3..=255).step_by(36) {
                    colours.push([r as u8, g as u8, b as u8]);
                }
            }
        }
        // Next to the entries, where ties and near-ties are.
        for e in &clut[..used] {
            for d in [-1i16, 0, 1] {
                colours.push(e.map(|v| (i16::from(v) + d).clamp(0, 255) as u8));
            }
        }
        let want: Vec<u8> = colours.iter().map(|&c| brute(&clut, used, c)).collect();
        // Every cell prepared; then only those of a few colours, so that
        // most lookups fall in cells not prepared.
        let few: Vec<[u8; 3]> = colours[..50].to_vec();
        for n in [
            Nearest::new(&clut, used),
            Nearest::for_colours(&clut, used, few.iter().copied(), false),
            Nearest::for_colours(&clut, used, few.iter().copied(), true),
        ] {
            let mut batch = vec![0u8; colours.len()];
            n.find_into(&colours, &mut batch);
            for ((&c, &w), &got) in colours.iter().zip(&want).zip(&batch) {
                assert_eq!(n.find(c), w, "{c:?} with {used} entries");
                assert_eq!(got, w, "{c:?} with {used} entries, batched");
                assert_eq!(n.find_by_scan(c), w);
            }
        }
    }
}

/// A tie at the far corner of a cell: (7, 7, 7) is 147 from both (0, 0, 0)
/// (inside the cell of 0..=7, whose greatest distance from it bounds the
/// cell's list at 147) and (14, 14, 14) (outside, least distance to the
/// cell exactly 147). The lower index must win, so the entry outside must
/// be on the list although it is only just within the bound.
#[test]
fn a_tie_at_a_cells_corner_goes_to_the_lower_index() {
    let mut clut = [[255u8; 3]; 256];
    clut[0] = [14, 14, 14];
    clut[1] = [0, 0, 0];
    let c = [7u8; 3];
    for used in [2, 256] {
        let n = Nearest::new(&clut, used);
        assert_eq!(brute(&clut, used, c), 0);
        assert_eq!(n.find(c), 0, "{used} entries");
        let mut out = [9u8; 1];
        n.find_into(&[c], &mut out);
        assert_eq!(out[0], 0, "{used} entries, batched");
        let sparse = Nearest::for_colours(&clut, used, [c], false);
        assert_eq!(sparse.find(c), 0, "{used} entries, sparse");
    }
}

#[test]
#[ignore = "every one of the 2^24 colours; run with --ignored (about a minute)"]
fn nearest_entries_for_every_colour() {
    let mut rng = Rng::new(5);
    for (clut, used) in palettes(&mut rng).into_iter().take(4) {
        let n = Nearest::new(&clut, used);
        let mut row = vec![[0u8; 3]; 256];
        let mut got = vec![0u8; 256];
        for key in 0u32..1 << 16 {
            for (b, c) in row.iter_mut().enumerate() {
                *c = [(key >> 8) as u8, key as u8, b as u8];
            }
            n.find_into(&row, &mut got);
            for (c, &k) in row.iter().zip(&got) {
                assert_eq!(n.find(*c), n.find_by_scan(*c), "{c:?}");
                assert_eq!(k, n.find_by_scan(*c), "{c:?} batched");
            }
        }
    }
}

fn random_indexed(rng: &mut Rng, w: u32, h: u32) -> Indexed8 {
    let clut: [[u8; 3]; 256] =
        std::array::from_fn(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8));
    let index = (0..w * h).map(|_| rng.range(0.0, 256.0) as u8).collect();
    Indexed8::new(w, h, clut, index).unwrap()
}

#[test]
fn the_thesis_file_round_trips() {
    let mut rng = Rng::new(17);
    let dir = std::env::temp_dir().join(format!("txtmp_colormap_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (w, h) in [(1, 1), (37, 5), (64, 64)] {
        let img = random_indexed(&mut rng, w, h);
        let bytes = to_bytes(&img);
        assert_eq!(&bytes[..8], &MAGIC);
        assert_eq!(bytes.len(), 788 + (w * h) as usize);
        assert_eq!(from_bytes(&bytes).unwrap(), img);
        let path = dir.join(format!("{w}x{h}.txi"));
        write_indexed(&path, &img).unwrap();
        assert_eq!(read_indexed(&path).unwrap(), img);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn corrupt_thesis_files_are_clear_errors() {
    let mut rng = Rng::new(23);
    let good = to_bytes(&random_indexed(&mut rng, 9, 4));
    let with = |at: usize, patch: &[u8]| {
        let mut b = good.clone();
        b[at..at + patch.len()].copy_from_slice(patch);
        b
    };
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (Vec::new(), "wrong magic"),
        (good[..7].to_vec(), "wrong magic"),
        (with(0, b"GIF89a"), "wrong magic"),
        (good[..8].to_vec(), "truncated"),
        (good[..787].to_vec(), "truncated"),
        (
            good[..good.len() - 1].to_vec(),
            "shorter than the header says",
        ),
        ([&good[..], &[0]].concat(), "longer than the header says"),
        (with(8, &2u16.to_le_bytes()), "version 2"),
        (
            with(12, &0u32.to_le_bytes()),
            "width: limit exceeded: must be from 1 to 16384, got 0",
        ),
        (
            with(16, &16385u32.to_le_bytes()),
            "height: limit exceeded: must be from 1 to 16384, got 16385",
        ),
        // Sizes whose product overflows 32 bits: refused before anything
        // is allocated.
        (with(12, &u32::MAX.to_le_bytes()), "got 4294967295"),
    ];
    for (bytes, want) in cases {
        let e = from_bytes(&bytes).unwrap_err().to_string();
        assert!(e.contains(want), "{want:?} not in {e:?}");
    }
    // A 16384×16384 header on a short file names the sizes it expected.
    let big = [
        &with(12, &16384u32.to_le_bytes())[..16],
        &16384u32.to_le_bytes(),
        &[0u8; 768],
    ]
    .concat();
    let e = from_bytes(&big).unwrap_err().to_string();
    assert!(e.contains("16384×16384 = 268435456 bytes, found 0"), "{e}");
    // A failed read names the file.
    let path = std::env::temp_dir().join(format!("txtmp_bad_{}.txi", std::process::id()));
    std::fs::write(&path, b"nonsense").unwrap();
    let e = read_indexed(&path).unwrap_err().to_string();
    assert!(
        e.contains(&path.display().to_string()) && e.contains("wrong magic"),
        "{e}"
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn fill_takes_entries_in_scan_order_and_is_lossless_up_to_256_colours() {
    let mut rng = Rng::new(29);
    // 256 distinct colours, each repeated, shuffled.
    let colours: Vec<[u8; 3]> = (0..256u32)
        .map(|k| [k as u8, (k * 7) as u8, (255 - k) as u8])
        .collect();
    let rgb: Vec<[u8; 3]> = (0..4096)
        .map(|_| colours[rng.range(0.0, 256.0) as usize])
        .collect();
    let img = fill(64, 64, &rgb);
    assert_eq!(img.to_rgb(), rgb, "at most 256 colours: lossless");
    // Entries in order of first appearance.
    let mut first: Vec<[u8; 3]> = Vec::new();
    for c in &rgb {
        if !first.contains(c) {
            first.push(*c);
        }
    }
    assert_eq!(&img.clut[..first.len()], &first[..]);
    // Past 256 colours: the first 256 keep their entries, later ones take
    // their nearest entry.
    let many: Vec<[u8; 3]> = (0..3000)
        .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
        .collect();
    let img = fill(100, 30, &many);
    let mut seen: Vec<[u8; 3]> = Vec::new();
    for (c, &i) in many.iter().zip(img.index()) {
        if seen.len() < 256 && !seen.contains(c) {
            seen.push(*c);
        }
        if seen.contains(c) {
            assert_eq!(img.clut[usize::from(i)], *c);
        } else {
            assert_eq!(i, brute(&img.clut, 256, *c), "{c:?}");
        }
    }
}

#[test]
fn uniform_maps_every_colour_within_half_a_level() {
    let clut = uniform_palette();
    let mut sorted = clut.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), 256, "256 distinct entries");
    assert!(clut.contains(&[0; 3]) && clut.contains(&[255; 3]));
    let mut rng = Rng::new(31);
    let rgb: Vec<[u8; 3]> = (0..20_000)
        .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
        .collect();
    let img = uniform(200, 100, &rgb);
    for (c, m) in rgb.iter().zip(img.to_rgb()) {
        // Half a step: 25.5 for 6 levels, 21.25 for 7 (the nearest entry
        // in 3-D is at most as far as the per-channel rounding).
        let d2: i32 = (0..3)
            .map(|ch| (i32::from(c[ch]) - i32::from(m[ch])).pow(2))
            .sum();
        assert!(
            d2 as f64 <= 25.5f64.powi(2) * 2.0 + 21.25f64.powi(2),
            "{c:?} -> {m:?}"
        );
    }
}

fn psnr(a: &[[u8; 3]], b: &[[u8; 3]]) -> f64 {
    let se: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| {
            (0..3)
                .map(|c| (f64::from(x[c]) - f64::from(y[c])).powi(2))
                .sum::<f64>()
        })
        .sum();
    10.0 * (255.0f64.powi(2) * (a.len() * 3) as f64 / se).log10()
}

/// A smooth image of many colours: two hue ramps and a shading, 128×96.
fn gradient() -> Vec<[u8; 3]> {
    (0..96u32)
        .flat_map(|y| {
            (0..128u32).map(move |x| {
                [
                    (x * 2) as u8,
                    (y * 255 / 95) as u8,
                    ((x + y) * 255 / 222) as u8 / 2 + 60,
                ]
            })
        })
        .collect()
}

#[test]
fn adaptive_is_lossless_up_to_256_colours_beats_uniform_and_repeats_itself() {
    let mut rng = Rng::new(37);
    let colours: Vec<[u8; 3]> = (0..200)
        .map(|_| [0; 3].map(|_: u8| rng.range(0.0, 256.0) as u8))
        .collect();
    let few: Vec<[u8; 3]> = (0..5000)
        .map(|_| colours[rng.range(0.0, 200.0) as usize])
        .collect();
    let img = quantize(100, 50, &few, Colormap::Adaptive, Dither::None, 256);
    assert_eq!(img.to_rgb(), few);
    let rgb = gradient();
    let adaptive = quantize(128, 96, &rgb, Colormap::Adaptive, Dither::None, 256);
    let flat = uniform(128, 96, &rgb);
    let (pa, pu) = (psnr(&rgb, &adaptive.to_rgb()), psnr(&rgb, &flat.to_rgb()));
    assert!(pa > pu + 6.0, "adaptive {pa:.2} dB, uniform {pu:.2} dB");
    // Fewer colours cost quality, never more.
    let sixteen = quantize(128, 96, &rgb, Colormap::Adaptive, Dither::None, 16);
    assert!(sixteen.index().iter().all(|&i| i < 16));
    assert!(psnr(&rgb, &sixteen.to_rgb()) < pa);
    assert_eq!(
        quantize(128, 96, &rgb, Colormap::Adaptive, Dither::None, 256),
        adaptive
    );
}

#[test]
fn dithering_keeps_the_mean_of_a_flat_colour_between_entries() {
    // A flat colour between two entries of a 2-colour palette: mapped
    // plainly it takes one entry; dithered, the mix of both averages to
    // about the colour.
    let mut rgb = vec![[0u8; 3]; 64 * 64];
    rgb[0] = [60, 60, 60];
    rgb[1] = [100, 100, 100];
    for c in &mut rgb[2..] {
        *c = [84, 84, 84];
    }
    let mean = |img: &Indexed8| {
        img.to_rgb()[2..]
            .iter()
            .map(|c| f64::from(c[0]))
            .sum::<f64>()
            / (rgb.len() - 2) as f64
    };
    let plain = quantize(64, 64, &rgb, Colormap::Fill, Dither::None, 2);
    assert_eq!(&plain.clut[..2], &[[60; 3], [100; 3]]);
    assert_eq!(mean(&plain), 100.0);
    let fs = quantize(64, 64, &rgb, Colormap::Fill, Dither::Fs, 2);
    assert!((mean(&fs) - 84.0).abs() < 0.5, "fs mean {}", mean(&fs));
    let ordered = quantize(64, 64, &rgb, Colormap::Fill, Dither::Ordered, 2);
    let m = mean(&ordered);
    assert!(m > 60.0 && m < 100.0, "ordered mean {m}");
    // Both use both entries, and repeat themselves exactly.
    for (img, d) in [(&fs, Dither::Fs), (&ordered, Dither::Ordered)] {
        assert!(img.index()[2..].contains(&0) && img.index()[2..].contains(&1));
        assert_eq!(&quantize(64, 64, &rgb, Colormap::Fill, d, 2), img);
    }
    // On a photo-like image, error diffusion lowers the error of the
    // local mean: blur both and compare.
    let grad = gradient();
    let q = |d| quantize(128, 96, &grad, Colormap::Uniform, d, 256).to_rgb();
    let blur = |img: &[[u8; 3]]| -> Vec<f64> {
        (1..95)
            .flat_map(|y| (1..127).map(move |x| (y, x)))
            .map(|(y, x)| {
                let mut s = 0.0;
                for dy in 0..3 {
                    for dx in 0..3 {
                        s += f64::from(img[(y + dy - 1) * 128 + x + dx - 1][1]);
                    }
                }
                s / 9.0
            })
            .collect()
    };
    let truth = blur(&grad);
    let err = |img: &[[u8; 3]]| {
        blur(img)
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
    };
    assert!(err(&q(Dither::Fs)) < 0.5 * err(&q(Dither::None)));
    assert!(err(&q(Dither::Ordered)) < err(&q(Dither::None)));
}

#[test]
fn indexed_pngs_of_every_bit_depth_read_back() {
    // Written by the png crate directly at 1, 2, 4 and 8 bits per index,
    // rows of an odd width so that the last byte of a row is partial.
    let (w, h) = (13u32, 5u32);
    for bits in [1u8, 2, 4, 8] {
        let colours = 1usize << bits;
        let index: Vec<u8> = (0..w * h)
            .map(|i| ((i * 7 + i / w) as usize % colours) as u8)
            .collect();
        let palette: Vec<u8> = (0..colours)
            .flat_map(|k| [k as u8, 255 - k as u8, 17])
            .collect();
        // Pack the indices, most significant bits first.
        let per_byte = 8 / usize::from(bits);
        let mut data = Vec::new();
        for row in index.chunks(w as usize) {
            for group in row.chunks(per_byte) {
                let mut byte = 0u8;
                for (k, &i) in group.iter().enumerate() {
                    byte |= i << (8 - usize::from(bits) * (k + 1));
                }
                data.push(byte);
            }
        }
        let mut bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut bytes, w, h);
            enc.set_color(png::ColorType::Indexed);
            enc.set_depth(png::BitDepth::from_u8(bits).unwrap());
            enc.set_palette(palette.clone());
            enc.write_header().unwrap().write_image_data(&data).unwrap();
        }
        let img = txtmp_core::colormap::from_png(&bytes)
            .unwrap()
            .expect("indexed");
        assert_eq!(img.index(), &index[..], "{bits} bits");
        for k in 0..colours {
            assert_eq!(img.clut[k], [k as u8, 255 - k as u8, 17]);
        }
        assert!(
            img.clut[colours..].iter().all(|e| *e == [0; 3]),
            "unused entries are black"
        );
        // Written back by txtmp and read again: the same image.
        let again = txtmp_core::colormap::to_png(&img).unwrap();
        assert_eq!(
            txtmp_core::colormap::from_png(&again).unwrap().unwrap(),
            img
        );
    }
    // An RGB PNG is not indexed; garbage is an error.
    let mut rgb = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut rgb, 2, 2);
        enc.set_color(png::ColorType::Rgb);
        enc.write_header()
            .unwrap()
            .write_image_data(&[9; 12])
            .unwrap();
    }
    assert!(txtmp_core::colormap::from_png(&rgb).unwrap().is_none());
    let e = txtmp_core::colormap::from_png(b"\x89PNG nonsense")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot decode"), "{e}");
}
