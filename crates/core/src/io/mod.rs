//! Files: model files (the thesis's SAVE/LOAD), OBJ import and export, and
//! the two helpers every reader and writer uses — bounded reading and
//! atomic writing (a temporary file, then a rename, so a failed save never
//! leaves a partial file or clobbers the old one).

pub mod model_file;
pub mod obj;

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Location, Result};
use crate::limits::MAX_FILE_BYTES;

/// Reads a file of at most [`MAX_FILE_BYTES`].
///
/// # Errors
/// I/O failure or a file over the limit.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, "read", e))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(Error::limit(
            Location::file(path),
            format!("{} bytes; the most read is {MAX_FILE_BYTES}", meta.len()),
        ));
    }
    std::fs::read(path).map_err(|e| Error::io(path, "read", e))
}

/// Reads a UTF-8 text file of at most [`MAX_FILE_BYTES`].
///
/// # Errors
/// I/O failure, a file over the limit, or text that is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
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

/// The temporary file beside `path` that [`write_atomic`] writes first.
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. On failure nothing is
/// left behind and an existing `path` is untouched.
///
/// # Errors
/// I/O failure (a missing folder, no permission, a full disk).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(path, "write", e))?;
        f.write_all(bytes)
            .map_err(|e| Error::io(path, "write", e))?;
        f.sync_all().map_err(|e| Error::io(path, "write", e))?;
        std::fs::rename(&tmp, path).map_err(|e| Error::io(path, "write", e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
