//! Typed reading of TOML with exact error locations, shared by scene and
//! model files.
//!
//! Values keep their byte spans ([`toml::de::DeTable`]), so every error names
//! the file, line, column and dotted field path. A [`Table`] remembers which
//! keys were asked for; [`Table::finish`] rejects any other key, so a typo is
//! an error, never silently ignored.

use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{Error, Location, ParamError, Result};

/// A TOML text and the file it came from.
pub(crate) struct Source<'s> {
    name: PathBuf,
    text: &'s str,
    line_starts: Vec<usize>,
    /// Each key read (and each table in an array), with its offset.
    seen: std::cell::RefCell<Vec<(String, usize)>>,
}

impl<'s> Source<'s> {
    pub(crate) fn new(name: &Path, text: &'s str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self {
            name: name.to_path_buf(),
            text,
            line_starts,
            seen: std::cell::RefCell::default(),
        }
    }

    fn saw(&self, field: &str, offset: usize) {
        self.seen.borrow_mut().push((field.to_owned(), offset));
    }

    /// Every field read so far (keys, and tables in arrays) with its
    /// location: for errors found after reading.
    pub(crate) fn fields(&self) -> Vec<Location> {
        self.seen
            .borrow()
            .iter()
            .map(|(f, offset)| self.location(*offset, Some(f)))
            .collect()
    }

    /// The location of byte `offset`, naming `field`.
    pub(crate) fn location(&self, offset: usize, field: Option<&str>) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset);
        let start = self.line_starts[line - 1];
        let column = self
            .text
            .get(start..offset)
            .map_or(1, |s| s.chars().count() + 1);
        Location {
            file: Some(self.name.clone()),
            line: Some(line),
            column: Some(column),
            field: field.map(str::to_owned),
        }
    }

    /// Parses the whole text.
    pub(crate) fn parse(&self) -> Result<Spanned<DeTable<'s>>> {
        DeTable::parse(self.text).map_err(|e| {
            let offset = e.span().map_or(self.text.len(), |s| s.start);
            let message = e.message().trim().to_owned();
            Error::input(
                self.location(offset, None),
                format!("TOML syntax: {message}"),
            )
        })
    }
}

/// One value with its span and dotted field path.
#[derive(Clone)]
pub(crate) struct Value<'a> {
    src: &'a Source<'a>,
    value: &'a Spanned<DeValue<'a>>,
    field: String,
}

/// Joins a path and a key: `model[0]` + `m` → `model[0].m`.
fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

impl<'a> Value<'a> {
    /// An error located at this value.
    pub(crate) fn error(&self, message: impl Into<String>) -> Error {
        Error::input(
            self.src
                .location(self.value.span().start, Some(&self.field)),
            message,
        )
    }

    /// A parameter error located at this value.
    pub(crate) fn param_error(&self, e: ParamError) -> Error {
        e.at(self
            .src
            .location(self.value.span().start, Some(&self.field)))
    }

    fn type_error(&self, expected: &str) -> Error {
        self.error(format!(
            "expected {expected}, found {}",
            self.value.get_ref().type_str()
        ))
    }

    pub(crate) fn f64(&self) -> Result<f64> {
        let x = match self.value.get_ref() {
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
                .ok()
                .map(|i| i as f64),
            _ => return Err(self.type_error("a number")),
        };
        match x {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(self.error(format!(
                "expected a finite number, found {}",
                self.raw_text()
            ))),
        }
    }

    fn raw_text(&self) -> &str {
        self.src.text.get(self.value.span()).unwrap_or("?")
    }

    pub(crate) fn i64(&self) -> Result<i64> {
        match self.value.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
                .map_err(|_| self.error(format!("integer {} is too large", self.raw_text()))),
            _ => Err(self.type_error("an integer")),
        }
    }

    /// An integer in `lo..=hi`.
    pub(crate) fn u32_in(&self, lo: u32, hi: u32) -> Result<u32> {
        let i = self.i64()?;
        if i < i64::from(lo) || i > i64::from(hi) {
            return Err(self.error(format!("must be from {lo} to {hi}, got {i}")));
        }
        Ok(i as u32)
    }

    pub(crate) fn bool(&self) -> Result<bool> {
        match self.value.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            _ => Err(self.type_error("true or false")),
        }
    }

    pub(crate) fn str(&self) -> Result<&'a str> {
        match self.value.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.type_error("a string")),
        }
    }

    /// One of `names`, returned as its index.
    pub(crate) fn choice(&self, names: &[&str]) -> Result<usize> {
        let s = self.str()?;
        names.iter().position(|n| *n == s).ok_or_else(|| {
            self.error(format!(
                "unknown value \"{s}\"; expected one of: {}",
                names.join(", ")
            ))
        })
    }

    /// The items of an array, each with its indexed path (`field[k]`).
    pub(crate) fn array(&self) -> Result<Vec<Value<'a>>> {
        match self.value.get_ref() {
            DeValue::Array(items) => Ok(items
                .iter()
                .enumerate()
                .map(|(k, item)| {
                    let field = format!("{}[{k}]", self.field);
                    if matches!(item.get_ref(), DeValue::Table(_)) {
                        self.src.saw(&field, item.span().start);
                    }
                    Value {
                        src: self.src,
                        value: item,
                        field,
                    }
                })
                .collect()),
            _ => Err(self.type_error("an array")),
        }
    }

    /// Calls `f` on each item of an array.
    pub(crate) fn map_array<T>(&self, f: impl FnMut(Value<'a>) -> Result<T>) -> Result<Vec<T>> {
        self.array()?.into_iter().map(f).collect()
    }

    /// An array of exactly `N` numbers.
    pub(crate) fn f64s<const N: usize>(&self) -> Result<[f64; N]> {
        let items = self.map_array(|v| v.f64())?;
        items.try_into().map_err(|items: Vec<f64>| {
            self.error(format!("expected {N} numbers, found {}", items.len()))
        })
    }

    pub(crate) fn vec3(&self) -> Result<DVec3> {
        self.f64s::<3>().map(DVec3::from_array)
    }

    pub(crate) fn vec2(&self) -> Result<DVec2> {
        self.f64s::<2>().map(DVec2::from_array)
    }

    /// An array of exactly `N` integers in `lo..=hi`.
    pub(crate) fn u32s<const N: usize>(&self, lo: u32, hi: u32) -> Result<[u32; N]> {
        let items = self.map_array(|v| v.u32_in(lo, hi))?;
        items.try_into().map_err(|items: Vec<u32>| {
            self.error(format!("expected {N} integers, found {}", items.len()))
        })
    }

    /// This value as a table.
    pub(crate) fn table(&self) -> Result<Table<'a>> {
        match self.value.get_ref() {
            DeValue::Table(t) => Ok(Table {
                src: self.src,
                table: t,
                span: self.value.span(),
                path: self.field.clone(),
                asked: Vec::new(),
            }),
            _ => Err(self.type_error("a table")),
        }
    }
}

/// A TOML table being read: asks for keys, then [`Table::finish`].
pub(crate) struct Table<'a> {
    src: &'a Source<'a>,
    table: &'a DeTable<'a>,
    span: Range<usize>,
    path: String,
    asked: Vec<&'static str>,
}

impl<'a> Table<'a> {
    /// The document's root table.
    pub(crate) fn root(src: &'a Source<'a>, doc: &'a Spanned<DeTable<'a>>) -> Self {
        Self {
            src,
            table: doc.get_ref(),
            span: doc.span(),
            path: String::new(),
            asked: Vec::new(),
        }
    }

    /// Runs `f` on the value of `key` if present, with its dotted path.
    pub(crate) fn with<T>(
        &mut self,
        key: &'static str,
        f: impl FnOnce(Value<'a>) -> Result<T>,
    ) -> Result<Option<T>> {
        self.asked.push(key);
        match self.table.get(key) {
            Some(value) => {
                let field = join(&self.path, key);
                self.src.saw(&field, value.span().start);
                f(Value {
                    src: self.src,
                    value,
                    field,
                })
                .map(Some)
            }
            None => Ok(None),
        }
    }

    /// As [`Table::with`], for a key that must be present.
    pub(crate) fn need<T>(
        &mut self,
        key: &'static str,
        f: impl FnOnce(Value<'a>) -> Result<T>,
    ) -> Result<T> {
        self.with(key, f)?
            .ok_or_else(|| self.error(key, format!("missing field `{key}`")))
    }

    /// Whether `key` is present (counts as asked).
    pub(crate) fn has(&mut self, key: &'static str) -> bool {
        self.asked.push(key);
        self.table.contains_key(key)
    }

    /// Where `key`'s value is, or the table if it is absent.
    pub(crate) fn location(&self, key: &str) -> Location {
        let offset = self
            .table
            .get(key)
            .map_or(self.span.start, |v| v.span().start);
        self.src.location(offset, Some(&join(&self.path, key)))
    }

    /// An error at `key`'s value if present, else at the table.
    pub(crate) fn error(&self, key: &str, message: impl Into<String>) -> Error {
        Error::input(self.location(key), message)
    }

    /// A parameter error placed at the field it names.
    pub(crate) fn param_error(&self, e: ParamError) -> Error {
        let at = self.location(e.field);
        e.at(at)
    }

    /// Errors on the first key that was never asked for.
    pub(crate) fn finish(&self) -> Result<()> {
        let unknown = self
            .table
            .iter()
            .filter(|(k, _)| !self.asked.contains(&k.get_ref().as_ref()))
            .min_by_key(|(k, _)| k.span().start);
        match unknown {
            None => Ok(()),
            Some((key, _)) => {
                let mut known = self.asked.clone();
                known.sort_unstable();
                known.dedup();
                Err(Error::input(
                    self.src
                        .location(key.span().start, Some(&join(&self.path, key.get_ref()))),
                    format!("unknown key; expected one of: {}", known.join(", ")),
                ))
            }
        }
    }
}
