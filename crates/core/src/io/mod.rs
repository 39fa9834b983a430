//! Files: model files (the thesis's SAVE/LOAD), OBJ import and export, and
//! the two helpers every reader and writer uses — bounded reading and
//! atomic writing ([`write_atomic`]: a failed or killed save never leaves a
//! partial file or clobbers the old one).

mod atomic;
pub mod model_file;
pub mod obj;
pub mod raster;

use std::path::Path;

use crate::error::{Error, Location, Result};
use crate::limits::MAX_FILE_BYTES;

/// Reads a regular file of at most [`MAX_FILE_BYTES`] (see
/// [`read_bytes_at_most`]).
///
/// # Errors
/// As [`read_bytes_at_most`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_bytes_at_most(path, MAX_FILE_BYTES)
}

/// Reads a regular file of at most `max` bytes: the cap holds
/// whatever length the file reports (one that grows while it is read is
/// cut off and refused), and folders, FIFOs and devices (`/dev/zero`) are
/// refused before they are opened, so nothing blocks or reads forever.
///
/// # Errors
/// I/O failure, not a regular file, or a file over the limit.
pub fn read_bytes_at_most(path: &Path, max: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let meta = regular_file(path)?;
    let over = |len: u64| {
        Error::limit(
            Location::file(path),
            format!(
                "{len} bytes; the most read is {max} ({})",
                crate::memory::format_bytes(max)
            ),
        )
    };
    if meta.len() > max {
        return Err(over(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, "read", e))?;
    // The reported length is a hint: the take() is the cap.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, "read", e))?;
    if bytes.len() as u64 > max {
        return Err(over(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Refuses to write `path` when `read_back`, the reader's verdict on
/// the bytes about to be written, is an error: writers never write what
/// their readers refuse.
///
/// # Errors
/// The reader's error, as a refusal to write.
pub fn refuse_unreadable<T>(path: &Path, read_back: Result<T>) -> Result<()> {
    read_back.map(drop).map_err(|e| {
        Error::limit(
            Location::file(path),
            format!("not written: txtmp could not read it back ({e})"),
        )
    })
}

/// Whether `a` and `b` name the same existing file (under any name: links
/// and relative paths are followed).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        ma.dev() == mb.dev() && ma.ino() == mb.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (ma, mb);
        matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
    }
}

/// The metadata of `path` if it is a regular file (links followed).
///
/// # Errors
/// I/O failure, a folder, or a FIFO, socket or device.
pub fn regular_file(path: &Path) -> Result<std::fs::Metadata> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, "read", e))?;
    if meta.is_dir() {
        return Err(Error::input(
            Location::file(path),
            "is a folder, not a file",
        ));
    }
    if !meta.is_file() {
        return Err(Error::input(
            Location::file(path),
            "is not a regular file (a FIFO, socket or device); txtmp reads only files",
        ));
    }
    Ok(meta)
}

/// Reads a UTF-8 text file of at most [`MAX_FILE_BYTES`].
///
/// # Errors
/// I/O failure, a file over the limit, or text that is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    read_text_at_most(path, MAX_FILE_BYTES)
}

/// Reads a UTF-8 text file of at most `max` bytes.
///
/// # Errors
/// As [`read_text`].
pub fn read_text_at_most(path: &Path, max: u64) -> Result<String> {
    let bytes = read_bytes_at_most(path, max)?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        Error::input(
            Location {
                line: Some(line),
                ..Location::file(path)
            },
            "not UTF-8 text",
        )
    })
}

pub use atomic::write_atomic;
