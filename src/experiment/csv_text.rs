//! The one rule for a cell of the CSV files the project writes: quoted
//! (RFC 4180) when it holds a comma, a quote or a line break; and the one
//! reader of a CSV as a table of text ([`CsvTable`]).

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// `s` as a CSV cell.
pub(crate) fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number's cell in the studies' tables: empty for NaN (no value), else
/// Rust's shortest round-trip text. (`summary.csv` and `trace.csv` keep
/// their own rule: they print NaN.)
pub(crate) fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        v.to_string()
    }
}

/// [`num`] of a value that may be missing (empty then).
pub(crate) fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

/// A CSV as header + rows of strings, read by column name: the committed
/// tables of the studies (`report`), pycma's `runs.csv` and `curves.csv`
/// (the adoption's context rows).
pub(crate) struct CsvTable {
    /// The file it was read from (for the messages).
    pub path: PathBuf,
    /// The column names.
    pub header: Vec<String>,
    /// The rows, as text.
    pub rows: Vec<Vec<String>>,
}

impl CsvTable {
    /// Read `path`.
    pub(crate) fn load(path: &Path) -> Result<Self> {
        let mut rdr =
            csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
        let header = rdr.headers()?.iter().map(String::from).collect();
        let mut rows = Vec::new();
        for (i, r) in rdr.records().enumerate() {
            let r = r.with_context(|| format!("{}: row {}", path.display(), i + 2))?;
            rows.push(r.iter().map(String::from).collect());
        }
        Ok(CsvTable {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }
    /// The index of column `name`.
    pub(crate) fn col(&self, name: &str) -> Result<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{}: no column `{name}`", self.path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::field;

    #[test]
    fn only_cells_with_a_comma_a_quote_or_a_line_break_are_quoted() {
        assert_eq!(field("plain"), "plain");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("a \"b\""), "\"a \"\"b\"\"\"");
        assert_eq!(field("two\nlines"), "\"two\nlines\"");
    }
}
