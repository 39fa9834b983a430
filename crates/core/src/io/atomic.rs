//! Atomic writes. On Linux the bytes go to an anonymous file in the
//! target's folder (`O_TMPFILE`), are flushed to disk, then linked in —
//! straight to the target's name when it is new, else to a temporary name
//! renamed over it at once — so a writer killed while writing (SIGKILL,
//! SIGXFSZ) leaves nothing behind. Elsewhere, or on a file system without
//! `O_TMPFILE`, a hidden `.NAME.PID.tmp` beside the target is written and
//! renamed; a failed write removes it, a killed one cannot — so on Linux
//! each successful write also sweeps away the `.NAME.PID.tmp` files of
//! processes that no longer exist.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A temporary name beside `path`: `.NAME.PID.tmp`.
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `bytes` to `path` atomically (see the module above). On failure
/// nothing is left behind and an existing `path` is untouched.
///
/// # Errors
/// I/O failure (a missing folder, no permission, a full disk).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |e| Error::io(path, "write", e);
    #[cfg(target_os = "linux")]
    if let Some(file) = linux::anonymous(path) {
        let mut file = file.map_err(fail)?;
        file.write_all(bytes).map_err(fail)?;
        file.sync_all().map_err(fail)?;
        linux::link(&file, path, &temp_path(path)).map_err(fail)?;
        linux::sweep(path);
        return Ok(());
    }
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(fail)
}

#[cfg(target_os = "linux")]
mod linux {
    use std::ffi::CString;
    use std::fs::{File, OpenOptions};
    use std::io;
    use std::os::fd::AsRawFd;
    use std::os::unix::ffi::OsStrExt;
    use std::os::unix::fs::OpenOptionsExt;
    use std::path::Path;

    /// An unnamed file in `path`'s folder; `None` where the file system
    /// (or the kernel) has no `O_TMPFILE`, so the caller falls back.
    pub(super) fn anonymous(path: &Path) -> Option<io::Result<File>> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let opened = OpenOptions::new()
            .write(true)
            .mode(0o666)
            .custom_flags(libc::O_TMPFILE)
            .open(dir);
        match opened {
            Err(e)
                if matches!(
                    e.raw_os_error(),
                    Some(libc::EOPNOTSUPP | libc::EISDIR | libc::EINVAL)
                ) =>
            {
                None
            }
            other => Some(other),
        }
    }

    fn c_path(p: &Path) -> io::Result<CString> {
        CString::new(p.as_os_str().as_bytes()).map_err(|_| io::ErrorKind::InvalidInput.into())
    }

    fn linkat(file: &File, to: &CString) -> io::Result<()> {
        let from = c_path(Path::new(&format!("/proc/self/fd/{}", file.as_raw_fd())))?;
        // SAFETY: both paths are NUL-terminated strings that outlive the call.
        let rc = unsafe {
            libc::linkat(
                libc::AT_FDCWD,
                from.as_ptr(),
                libc::AT_FDCWD,
                to.as_ptr(),
                libc::AT_SYMLINK_FOLLOW,
            )
        };
        if rc == 0 {
            Ok(())
        } else {
            Err(io::Error::last_os_error())
        }
    }

    /// Removes the `.NAME.PID.tmp` files beside `path` (NAME its file
    /// name) whose PID is no longer a running process: what writers killed
    /// on the fallback path (or by older txtmp versions) left. Best effort.
    pub(super) fn sweep(path: &Path) {
        let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
            return;
        };
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        let prefix = format!(".{}.", name.to_string_lossy());
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let file = entry.file_name();
            let file = file.to_string_lossy();
            let pid = file
                .strip_prefix(&prefix)
                .and_then(|rest| rest.strip_suffix(".tmp"))
                .and_then(|pid| pid.parse::<u32>().ok());
            if let Some(pid) = pid
                && !Path::new(&format!("/proc/{pid}")).exists()
            {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }

    /// Gives the written `file` the name `path`: directly if `path` is
    /// free, else under `tmp` and renamed over `path`.
    pub(super) fn link(file: &File, path: &Path, tmp: &Path) -> io::Result<()> {
        match linkat(file, &c_path(path)?) {
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                let _ = std::fs::remove_file(tmp);
                linkat(file, &c_path(tmp)?)?;
                std::fs::rename(tmp, path).inspect_err(|_| {
                    let _ = std::fs::remove_file(tmp);
                })
            }
            other => other,
        }
    }
}
