//! The one error type of `txtmp-core`, sorted by who is at fault.
//!
//! Every error that bad input can cause names where it is: the file, the
//! line and column, and the field (a dotted path such as `model[0].segments`).
//! No panic is reachable from user input; functions that read user data
//! return [`Result`].

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in the user's input an error was found. Every part is optional:
/// an error from the library API has a field but no file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// The file that was read, if any.
    pub file: Option<PathBuf>,
    /// 1-based line number in `file`.
    pub line: Option<usize>,
    /// 1-based column (in characters) in `file`.
    pub column: Option<usize>,
    /// Dotted path of the field, e.g. `model[0].layer[1].transparency`.
    pub field: Option<String>,
}

impl Location {
    /// A location that names only a field (for errors from the library API).
    #[must_use]
    pub fn field(field: impl Into<String>) -> Self {
        Self {
            field: Some(field.into()),
            ..Self::default()
        }
    }

    /// A location that names only a file.
    #[must_use]
    pub fn file(path: &Path) -> Self {
        Self {
            file: Some(path.to_path_buf()),
            ..Self::default()
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut wrote = false;
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
                if let Some(col) = self.column {
                    write!(f, ":{col}")?;
                }
            }
            wrote = true;
        } else if let Some(line) = self.line {
            write!(f, "line {line}")?;
            wrote = true;
        }
        if let Some(field) = &self.field {
            if wrote {
                f.write_str(": ")?;
            }
            f.write_str(field)?;
            wrote = true;
        }
        if !wrote {
            f.write_str("input")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong in `txtmp-core`.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The input is wrong: a missing or mistyped field, a value out of range,
    /// a malformed file.
    Input {
        /// Where.
        at: Location,
        /// What is wrong, in words a user can act on.
        message: String,
    },
    /// The input is well formed but exceeds a documented limit (see
    /// [`crate::limits`]).
    Limit {
        /// Where.
        at: Location,
        /// Which limit, and the value that broke it.
        message: String,
    },
    /// The input asks for something txtmp does not do.
    Unsupported {
        /// Where.
        at: Location,
        /// What is not supported.
        message: String,
    },
    /// Reading or writing a file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done: "read", "write", "rename", …
        action: &'static str,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Bad input at `at`.
    #[must_use]
    pub fn input(at: Location, message: impl Into<String>) -> Self {
        Self::Input {
            at,
            message: message.into(),
        }
    }

    /// A documented limit exceeded at `at`.
    #[must_use]
    pub fn limit(at: Location, message: impl Into<String>) -> Self {
        Self::Limit {
            at,
            message: message.into(),
        }
    }

    /// Something unsupported asked for at `at`.
    #[must_use]
    pub fn unsupported(at: Location, message: impl Into<String>) -> Self {
        Self::Unsupported {
            at,
            message: message.into(),
        }
    }

    /// An I/O failure on `path`.
    #[must_use]
    pub fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }

    /// The location of an input, limit or unsupported error.
    #[must_use]
    pub fn location(&self) -> Option<&Location> {
        match self {
            Self::Input { at, .. } | Self::Limit { at, .. } | Self::Unsupported { at, .. } => {
                Some(at)
            }
            Self::Io { .. } => None,
        }
    }

    /// The same error at `at`, its message passed through `message`; an
    /// I/O error is returned as it is.
    #[must_use]
    pub fn relocated(self, at: Location, message: impl FnOnce(String) -> String) -> Self {
        match self {
            Self::Input { message: m, .. } => Self::input(at, message(m)),
            Self::Limit { message: m, .. } => Self::limit(at, message(m)),
            Self::Unsupported { message: m, .. } => Self::unsupported(at, message(m)),
            io @ Self::Io { .. } => io,
        }
    }

    /// Fills in the file of a location that has none (used when an error
    /// from parsing a string is reported for the file it came from).
    #[must_use]
    pub fn in_file(mut self, path: &Path) -> Self {
        if let Self::Input { at, .. } | Self::Limit { at, .. } | Self::Unsupported { at, .. } =
            &mut self
            && at.file.is_none()
        {
            at.file = Some(path.to_path_buf());
        }
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input { at, message } => write!(f, "{at}: {message}"),
            Self::Limit { at, message } => write!(f, "{at}: limit exceeded: {message}"),
            Self::Unsupported { at, message } => write!(f, "{at}: not supported: {message}"),
            Self::Io {
                path,
                action,
                source,
            } => write!(f, "{}: cannot {action}: {source}", path.display()),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A parameter that failed validation: the field (as spelled in scene and
/// model files) and what is wrong. Readers turn it into an [`Error`] that
/// also names the file and line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// The field, e.g. `segments` or `control_points`.
    pub field: &'static str,
    /// What is wrong with it.
    pub message: String,
    /// Whether the value exceeds a documented limit rather than being invalid.
    pub is_limit: bool,
}

impl ParamError {
    /// An invalid value.
    #[must_use]
    pub fn new(field: &'static str, message: impl Into<String>) -> Self {
        Self {
            field,
            message: message.into(),
            is_limit: false,
        }
    }

    /// A value beyond a documented limit.
    #[must_use]
    pub fn limit(field: &'static str, message: impl Into<String>) -> Self {
        Self {
            field,
            message: message.into(),
            is_limit: true,
        }
    }

    /// This error at a location.
    #[must_use]
    pub fn at(self, at: Location) -> Error {
        if self.is_limit {
            Error::limit(at, self.message)
        } else {
            Error::input(at, self.message)
        }
    }
}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        let field = e.field;
        e.at(Location::field(field))
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}
