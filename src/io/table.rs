//! CSV tables with a header, read with messages that name the file, line and column.
//!
//! Lines starting with `#` are comments (files written by surfbreak put units and provenance
//! there). Column names are matched trimmed and case-insensitively.

use std::path::{Path, PathBuf};

/// A malformed or unreadable CSV table.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
pub struct TableError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line number, when known.
    pub line: Option<usize>,
    /// What was wrong and what was expected.
    pub message: String,
    /// Whether the file could not be read at all for a reason other than its content
    /// (permission, I/O), which is not the user's input.
    pub io: bool,
}

impl crate::ErrorClass for TableError {
    fn is_bad_input(&self) -> bool {
        !self.io
    }
}

/// A CSV table held as text, with the 1-based line number of every record.
#[derive(Debug, Clone)]
pub struct Table {
    path: PathBuf,
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
    lines: Vec<usize>,
}

impl Table {
    /// Read a whole CSV file with a header row.
    pub fn read(path: &Path) -> Result<Self, TableError> {
        let err = |line: Option<usize>, message: String, io: bool| TableError {
            path: path.to_path_buf(),
            line,
            message,
            io,
        };
        let bytes = std::fs::read(path).map_err(|e| {
            let io = e.kind() != std::io::ErrorKind::NotFound;
            err(None, format!("cannot open: {e}"), io)
        })?;
        // The csv crate's line numbers skip comment lines but count blank ones, so blank out
        // comments here (keeping their newlines) to report true file lines.
        let mut text = Vec::with_capacity(bytes.len());
        for line in bytes.split_inclusive(|b| *b == b'\n') {
            if line.trim_ascii_start().starts_with(b"#") {
                if line.ends_with(b"\n") {
                    text.push(b'\n');
                }
            } else {
                text.extend_from_slice(line);
            }
        }
        let newlines: Vec<usize> = text
            .iter()
            .enumerate()
            .filter_map(|(i, b)| (*b == b'\n').then_some(i))
            .collect();
        // A record's position can point at blank lines skipped before it: step over them.
        let line_of = |byte: u64| {
            let mut b = byte as usize;
            while b < text.len() && (text[b] == b'\n' || text[b] == b'\r') {
                b += 1;
            }
            newlines.partition_point(|&n| n < b) + 1
        };
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(text.as_slice());
        let headers: Vec<String> = rdr
            .headers()
            .map_err(|e| err(None, format!("cannot read the header: {e}"), false))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        if headers.iter().all(|h| h.is_empty()) {
            return Err(err(
                Some(1),
                "empty file or header: expected a header row".into(),
                false,
            ));
        }
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| line_of(p.byte()));
                err(line, format!("malformed CSV: {e}"), false)
            })?;
            let line = rec.position().map(|p| line_of(p.byte())).unwrap_or(0);
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            if rec.len() != headers.len() {
                return Err(err(
                    Some(line),
                    format!(
                        "{} fields, but the header has {} columns",
                        rec.len(),
                        headers.len()
                    ),
                    false,
                ));
            }
            rows.push(rec.iter().map(str::to_string).collect());
            lines.push(line);
        }
        Ok(Self {
            path: path.to_path_buf(),
            headers,
            rows,
            lines,
        })
    }

    /// The file this table came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The header's column names.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Number of data records.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no data records.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// 1-based file line of record `row`.
    pub fn line(&self, row: usize) -> usize {
        self.lines[row]
    }

    /// Index of a column, matched trimmed and case-insensitively.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.headers
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name.trim()))
    }

    /// Index of the first of several accepted names for one column (e.g. `["x", "x_m"]`),
    /// or an error naming them all.
    pub fn require(&self, names: &[&str]) -> Result<usize, TableError> {
        names
            .iter()
            .find_map(|n| self.column(n))
            .ok_or_else(|| TableError {
                path: self.path.clone(),
                line: Some(1),
                message: format!(
                    "missing column {}; the header has {:?}",
                    names
                        .iter()
                        .map(|n| format!("{n:?}"))
                        .collect::<Vec<_>>()
                        .join(" or "),
                    self.headers
                ),
                io: false,
            })
    }

    /// The raw text of a cell.
    pub fn text(&self, row: usize, col: usize) -> &str {
        &self.rows[row][col]
    }

    /// A cell as a finite f64; the error names the file, line, column and value.
    pub fn f64(&self, row: usize, col: usize) -> Result<f64, TableError> {
        let t = self.text(row, col);
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error_at(
                row,
                format!(
                    "column {:?}: expected a finite number, got {t:?}",
                    self.headers[col]
                ),
            )),
        }
    }

    /// A cell as an optional finite f64: empty text is `None`.
    pub fn opt_f64(&self, row: usize, col: usize) -> Result<Option<f64>, TableError> {
        if self.text(row, col).is_empty() {
            Ok(None)
        } else {
            self.f64(row, col).map(Some)
        }
    }

    /// A whole column as finite f64 values.
    pub fn f64_column(&self, col: usize) -> Result<Vec<f64>, TableError> {
        (0..self.len()).map(|r| self.f64(r, col)).collect()
    }

    /// An error located at record `row`.
    pub fn error_at(&self, row: usize, message: impl Into<String>) -> TableError {
        TableError {
            path: self.path.clone(),
            line: Some(self.line(row)),
            message: message.into(),
            io: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_file_line_and_column() {
        let p = std::env::temp_dir().join(format!("surfbreak-table-{}.csv", std::process::id()));
        std::fs::write(&p, "# a comment\nx, y ,depth\n1,2,3\n\n4,5,NaN\n").unwrap();
        let t = Table::read(&p).unwrap();
        assert_eq!(t.len(), 2);
        let c = t.require(&["elevation", "depth"]).unwrap();
        assert_eq!(t.f64(0, c).unwrap(), 3.0);
        let e = t.f64(1, c).unwrap_err().to_string();
        assert!(
            e.contains("line 5") && e.contains("\"depth\"") && e.contains("NaN"),
            "{e}"
        );
        let e = t.require(&["z"]).unwrap_err().to_string();
        assert!(e.contains("missing column \"z\""), "{e}");
        std::fs::remove_file(&p).unwrap();
    }
}
