//! Flag values shared by the commands, checked where clap reads them so
//! that a bad value is blamed on its flag, and the guard that keeps a
//! command from writing over one of its own inputs.

use std::path::Path;

use txtmp_core::limits::{MAX_IMAGE_SIDE, MAX_THREADS};
use txtmp_core::{Error, Location};

/// `--threads`: 0 (all cores) to [`MAX_THREADS`].
pub fn parse_threads(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("\"{s}\": expected a whole number of threads, 0 for all cores"))?;
    if n > MAX_THREADS {
        return Err(format!(
            "{n} threads; the most is {MAX_THREADS} (each is an OS thread with its own stack, \
             and past the core count they only add switching)"
        ));
    }
    Ok(n)
}

/// `--size WxH`, each side 1 to [`MAX_IMAGE_SIDE`].
pub fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let bad = || format!("\"{s}\": expected WIDTHxHEIGHT, e.g. 640x480");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |t: &str| -> Result<u32, String> {
        let v: u64 = t.trim().parse().map_err(|_| bad())?;
        if (1..=u64::from(MAX_IMAGE_SIDE)).contains(&v) {
            Ok(v as u32)
        } else {
            Err(format!(
                "\"{s}\": each side must be from 1 to {MAX_IMAGE_SIDE} pixels"
            ))
        }
    };
    Ok([side(w)?, side(h)?])
}

/// Refuses to write `output` if it is one of `inputs` (the same file,
/// under any name).
pub fn not_an_input<'a>(
    output: &Path,
    inputs: impl IntoIterator<Item = &'a Path>,
) -> txtmp_core::Result<()> {
    for input in inputs {
        if txtmp_core::io::same_file(output, input) {
            return Err(Error::input(
                Location::file(output),
                format!(
                    "is an input of this command ({}); write the output elsewhere",
                    input.display()
                ),
            ));
        }
    }
    Ok(())
}
