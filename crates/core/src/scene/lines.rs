//! Where each field of a scene stood in its file, so that an error found
//! after reading — by `prepare`, say `model[2].transform` overflowing —
//! still names the file, line and column.

use crate::error::{Error, Location};

/// The fields a scene file held, each with its location. Equal to any
/// other: where a value was written is not part of the scene's value.
#[derive(Clone, Debug, Default)]
pub struct FieldLines {
    fields: Vec<Location>,
}

impl PartialEq for FieldLines {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl FieldLines {
    pub(crate) fn new(fields: Vec<Location>) -> Self {
        Self { fields }
    }

    /// `e` with the file, line and column of the field it names (or of
    /// the nearest enclosing field the file has), where it has none.
    #[must_use]
    pub fn locate(&self, mut e: Error) -> Error {
        let (Error::Input { at, .. } | Error::Limit { at, .. } | Error::Unsupported { at, .. }) =
            &mut e
        else {
            return e;
        };
        let Some(field) = at.field.clone() else {
            return e;
        };
        if at.line.is_some() {
            return e;
        }
        let encloses = |name: &str| {
            field == name
                || field
                    .strip_prefix(name)
                    .is_some_and(|rest| rest.starts_with(['.', '[']))
        };
        let best = self
            .fields
            .iter()
            .filter(|l| l.field.as_deref().is_some_and(encloses))
            .max_by_key(|l| l.field.as_ref().map_or(0, String::len));
        if let Some(l) = best {
            if at.file.is_none() {
                at.file.clone_from(&l.file);
            }
            at.line = l.line;
            at.column = l.column;
        }
        e
    }
}
