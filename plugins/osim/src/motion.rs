//! Motions: OpenSim `.mot`/`.sto` (version-1 header up to `endheader`, `inDegrees=yes|no`,
//! tab-separated columns named by coordinate name or `/jointset/<joint>/<coord>/value`) and plain
//! CSV (a header row of coordinate names, `time` optional). Values are converted to SI: radians
//! for rotational coordinates, metres for translational ones.
//!
//! Writing: [`storage_text`] / [`write_sto`] give an OpenSim storage (`version=1`, `nRows`,
//! `nColumns`, `inDegrees=no`, `endheader`, a tab-separated table with a `time` column) for any
//! named columns (the `motion` and `moment-arms` results), and [`read_storage_str`] reads such a
//! table back without a model.

use std::path::Path;

use paleomech_engine::geometry::unterminated_last_line;
use paleomech_engine::model::{CoordinateKind, Model};

/// A motion: sample times (s) and, per sample, the values of `coordinates` (rad or m).
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Sample times, s (0, 1, 2, … when the file has no time column).
    pub time: Vec<f64>,
    /// Names of the model coordinates the columns give, in column order.
    pub coordinates: Vec<String>,
    /// `values[row][col]`, SI units.
    pub values: Vec<Vec<f64>>,
    /// Columns of the file that are not model coordinates (skipped).
    pub skipped_columns: Vec<String>,
}

impl Motion {
    /// Full coordinate vectors (model order) for every row: coordinates the motion does not give
    /// keep their default values.
    pub fn poses(&self, model: &Model) -> Vec<Vec<f64>> {
        let idx: Vec<Option<usize>> = self
            .coordinates
            .iter()
            .map(|c| model.coordinate_index(c))
            .collect();
        self.values
            .iter()
            .map(|row| {
                let mut q = model.default_coordinates();
                for (v, i) in row.iter().zip(&idx) {
                    if let Some(i) = i {
                        q[*i] = *v;
                    }
                }
                q
            })
            .collect()
    }

    /// [`Motion::poses`] with every locked coordinate at its default value, as OpenSim plays a
    /// motion (a locked coordinate ignores the motion's column).
    pub fn poses_with_locks(&self, model: &Model) -> Vec<Vec<f64>> {
        let mut poses = self.poses(model);
        for q in &mut poses {
            for (k, c) in model.coordinates.iter().enumerate() {
                if c.locked {
                    q[k] = c.default;
                }
            }
        }
        poses
    }
}

/// Why a motion could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    /// The file could not be read or written.
    #[error("{file}: cannot read or write the motion: {source}")]
    Io {
        /// The path.
        file: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid motion (header, column names or numbers), or the table to write
    /// is malformed.
    #[error("{file}:{line}: {message}")]
    Format {
        /// The file (or name) of the motion.
        file: String,
        /// 1-based line of the problem (0 for a table that cannot be written).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// The model coordinate a column name stands for: the name itself, or the coordinate of a
/// `/jointset/<joint>/<coord>/value` path.
fn column_coordinate(model: &Model, column: &str) -> Option<usize> {
    let c = column.trim();
    if let Some(i) = model.coordinate_index(c) {
        return Some(i);
    }
    let parts: Vec<&str> = c.split('/').filter(|p| !p.is_empty()).collect();
    if parts.len() >= 2 && parts[parts.len() - 1] == "value" {
        return model.coordinate_index(parts[parts.len() - 2]);
    }
    None
}

/// Reads a `.mot`, `.sto` or `.csv` motion for `model` (chosen by the file's content: an
/// `endheader` line means OpenSim storage, otherwise CSV).
pub fn read_motion(path: &Path, model: &Model) -> Result<Motion, MotionError> {
    let text = std::fs::read_to_string(path).map_err(|source| MotionError::Io {
        file: path.display().to_string(),
        source,
    })?;
    read_motion_str(&text, &path.display().to_string(), model)
}

/// The index of the `endheader` line and the header's `inDegrees` (false when absent), or `None`
/// when there is no `endheader` line.
fn storage_header(lines: &[&str]) -> Option<(usize, bool)> {
    let end = lines
        .iter()
        .position(|l| l.trim().eq_ignore_ascii_case("endheader"))?;
    let in_degrees = lines[..end].iter().any(|l| {
        l.trim()
            .strip_prefix("inDegrees=")
            .is_some_and(|v| v.trim().eq_ignore_ascii_case("yes"))
    });
    Some((end, in_degrees))
}

/// The `nRows=N` of a storage header (the lines before `endheader`): `Ok(None)` when absent, an
/// error naming the line when it is not a count.
fn declared_rows(
    header: &[&str],
    err: &dyn Fn(usize, String) -> MotionError,
) -> Result<Option<usize>, MotionError> {
    for (i, l) in header.iter().enumerate() {
        if let Some(v) = l.trim().strip_prefix("nRows=") {
            return v
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| err(i + 1, format!("nRows='{}' is not a row count", v.trim())));
        }
    }
    Ok(None)
}

/// Refuses a table that looks truncated. With a declared `nRows` (OpenSim storage), the number of
/// data rows read must equal it (OpenSim's own files often end without a final line break, so
/// the count is the test); without one (CSV, or a storage without `nRows`), the text must not end
/// in the middle of a line, since a last row cut inside its last number would read as a
/// different value. `lines` are the lines of `text`; `header` the lines before `endheader`.
fn check_complete(
    text: &str,
    lines: &[&str],
    header: &[&str],
    rows: usize,
    err: &dyn Fn(usize, String) -> MotionError,
) -> Result<(), MotionError> {
    match declared_rows(header, err)? {
        Some(n) if n != rows => Err(err(
            lines.len().max(1),
            format!(
                "the header declares nRows={n} but the table has {rows} rows: the file looks \
                 truncated (copy or export it again), or correct nRows if the table is complete"
            ),
        )),
        Some(_) => Ok(()),
        None => match unterminated_last_line(text.as_bytes(), None) {
            Some(line) => Err(err(
                line,
                format!(
                    "the motion ends in the middle of line {line} (no line break after it): it \
                     looks truncated, so its last row may be cut short; copy or export it again, \
                     or end the line with a line break if it is complete"
                ),
            )),
            None => Ok(()),
        },
    }
}

/// Reads motion text; `file` names it in messages.
pub fn read_motion_str(text: &str, file: &str, model: &Model) -> Result<Motion, MotionError> {
    let fmt_err = |line: usize, message: String| MotionError::Format {
        file: file.to_string(),
        line,
        message,
    };
    let lines: Vec<&str> = text.lines().collect();
    let mut storage_end = 0; // lines before `endheader` (none for CSV)
    let (in_degrees, header_line, sep): (bool, usize, Option<char>) = match storage_header(&lines) {
        Some((e, deg)) => {
            storage_end = e;
            let h = (e + 1..lines.len())
                .find(|&i| !lines[i].trim().is_empty())
                .ok_or_else(|| fmt_err(e + 1, "no column header after endheader".into()))?;
            (deg, h, None)
        }
        None => {
            let h = lines
                .iter()
                .position(|l| !l.trim().is_empty())
                .ok_or_else(|| fmt_err(1, "empty motion file".into()))?;
            (false, h, Some(','))
        }
    };
    let split = |l: &str| -> Vec<String> {
        match sep {
            Some(c) => l.split(c).map(|s| s.trim().to_string()).collect(),
            None => {
                let l = l.trim();
                if l.contains('\t') {
                    l.split('\t').map(|s| s.trim().to_string()).collect()
                } else {
                    l.split_whitespace().map(str::to_string).collect()
                }
            }
        }
    };
    let header = split(lines[header_line]);
    let time_col = header.iter().position(|h| h.eq_ignore_ascii_case("time"));
    let mut cols: Vec<(usize, usize)> = Vec::new(); // (file column, model coordinate)
    let mut skipped = Vec::new();
    for (j, h) in header.iter().enumerate() {
        if Some(j) == time_col {
            continue;
        }
        match column_coordinate(model, h) {
            Some(k) => {
                if cols.iter().any(|(_, c)| *c == k) {
                    return Err(fmt_err(
                        header_line + 1,
                        format!(
                            "coordinate '{}' appears in two columns",
                            model.coordinates[k].name
                        ),
                    ));
                }
                cols.push((j, k));
            }
            None => skipped.push(h.clone()),
        }
    }
    if cols.is_empty() {
        return Err(fmt_err(
            header_line + 1,
            format!(
                "no column names a coordinate of model '{}' (columns: {})",
                model.name,
                header.join(", ")
            ),
        ));
    }
    let mut time = Vec::new();
    let mut values = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(header_line + 1) {
        if l.trim().is_empty() {
            continue;
        }
        let f = split(l);
        if f.len() != header.len() {
            return Err(fmt_err(
                i + 1,
                format!(
                    "row has {} values, the header has {} columns",
                    f.len(),
                    header.len()
                ),
            ));
        }
        let num = |j: usize| -> Result<f64, MotionError> {
            let v: f64 = f[j].parse().map_err(|_| {
                fmt_err(
                    i + 1,
                    format!("'{}' in column '{}' is not a number", f[j], header[j]),
                )
            })?;
            if !v.is_finite() {
                return Err(fmt_err(
                    i + 1,
                    format!(
                        "'{}' in column '{}' is not a finite number",
                        f[j], header[j]
                    ),
                ));
            }
            Ok(v)
        };
        time.push(match time_col {
            Some(t) => num(t)?,
            None => values.len() as f64,
        });
        let mut row = Vec::with_capacity(cols.len());
        for (j, k) in &cols {
            let mut v = num(*j)?;
            if in_degrees && model.coordinates[*k].kind == CoordinateKind::Rotational {
                v = v.to_radians();
            }
            row.push(v);
        }
        values.push(row);
    }
    check_complete(text, &lines, &lines[..storage_end], values.len(), &fmt_err)?;
    Ok(Motion {
        time,
        coordinates: cols
            .iter()
            .map(|(_, k)| model.coordinates[*k].name.clone())
            .collect(),
        values,
        skipped_columns: skipped,
    })
}

/// Formats an OpenSim storage (`.sto`/`.mot`, version 1, `inDegrees=no`): the `name` line,
/// `version=1`, `nRows`, `nColumns` (time included), `inDegrees=no`, `endheader`, then a
/// tab-separated table whose first column is `time`. `rows[i]` holds the values of `columns` at
/// `time[i]` (SI units: s, m, rad). Numbers use the shortest form that reads back exactly.
///
/// Errors (naming the table row) when a row's length differs from `columns`, the number of times
/// differs from the number of rows, a value is not finite, or a name holds a tab or line break.
pub fn storage_text(
    name: &str,
    time: &[f64],
    columns: &[String],
    rows: &[Vec<f64>],
) -> Result<String, String> {
    if time.len() != rows.len() {
        return Err(format!("{} times for {} rows", time.len(), rows.len()));
    }
    for c in columns.iter().map(String::as_str).chain([name]) {
        if c.contains(['\t', '\n', '\r']) || c.trim().is_empty() {
            return Err(format!(
                "column or table name {c:?} is empty or holds a tab or line break"
            ));
        }
    }
    for (i, (t, r)) in time.iter().zip(rows).enumerate() {
        if r.len() != columns.len() {
            return Err(format!(
                "row {} has {} values for {} columns",
                i + 1,
                r.len(),
                columns.len()
            ));
        }
        if let Some(j) = std::iter::once(t).chain(r).position(|v| !v.is_finite()) {
            let col = if j == 0 {
                "time"
            } else {
                columns[j - 1].as_str()
            };
            return Err(format!(
                "row {}: column '{col}' is not a finite number",
                i + 1
            ));
        }
    }
    Ok(format_sto(name, time, columns, rows))
}

/// Formats an OpenSim storage without checking it (see [`storage_text`], which checks).
pub fn format_sto(name: &str, time: &[f64], columns: &[String], rows: &[Vec<f64>]) -> String {
    let mut s = String::new();
    s.push_str(name);
    s.push('\n');
    s.push_str("version=1\n");
    s.push_str(&format!("nRows={}\n", time.len()));
    s.push_str(&format!("nColumns={}\n", columns.len() + 1));
    s.push_str("inDegrees=no\n");
    s.push_str("endheader\n");
    s.push_str("time");
    for c in columns {
        s.push('\t');
        s.push_str(c);
    }
    s.push('\n');
    for (t, row) in time.iter().zip(rows) {
        s.push_str(&format!("{t:?}"));
        for v in row {
            s.push_str(&format!("\t{v:?}"));
        }
        s.push('\n');
    }
    s
}

/// Writes [`storage_text`] to `path` through a temporary file renamed into place (so a failed
/// write leaves no partial file).
pub fn write_sto(
    path: &Path,
    name: &str,
    time: &[f64],
    columns: &[String],
    rows: &[Vec<f64>],
) -> Result<(), MotionError> {
    let text = storage_text(name, time, columns, rows).map_err(|message| MotionError::Format {
        file: path.display().to_string(),
        line: 0,
        message,
    })?;
    let io = |source| MotionError::Io {
        file: path.display().to_string(),
        source,
    };
    let tmp = path.with_extension("sto.tmp");
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// An OpenSim storage table read without a model: every column by name, values as written
/// (no unit conversion).
#[derive(Debug, Clone, PartialEq)]
pub struct StorageTable {
    /// The header's `inDegrees` (false when absent).
    pub in_degrees: bool,
    /// Column names after `time`, in file order.
    pub columns: Vec<String>,
    /// The `time` column, s.
    pub time: Vec<f64>,
    /// `rows[i][j]`: column j at `time[i]`.
    pub rows: Vec<Vec<f64>>,
}

impl StorageTable {
    /// The values of column `name`, or `None` when there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// Reads OpenSim storage text (header up to `endheader`, then a tab-separated table whose first
/// column is `time`) without a model; `file` names it in messages.
pub fn read_storage_str(text: &str, file: &str) -> Result<StorageTable, MotionError> {
    let fmt_err = |line: usize, message: String| MotionError::Format {
        file: file.to_string(),
        line,
        message,
    };
    let lines: Vec<&str> = text.lines().collect();
    let (end, in_degrees) = storage_header(&lines)
        .ok_or_else(|| fmt_err(1, "no `endheader` line: not an OpenSim storage file".into()))?;
    let h = (end + 1..lines.len())
        .find(|&i| !lines[i].trim().is_empty())
        .ok_or_else(|| fmt_err(end + 1, "no column header after endheader".into()))?;
    let header: Vec<String> = lines[h].split('\t').map(|c| c.trim().to_string()).collect();
    if !header[0].eq_ignore_ascii_case("time") {
        return Err(fmt_err(
            h + 1,
            format!("the first column is '{}', not 'time'", header[0]),
        ));
    }
    let mut time = Vec::new();
    let mut rows = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(h + 1) {
        if l.trim().is_empty() {
            continue;
        }
        let mut values = Vec::with_capacity(header.len());
        for (j, f) in l.trim().split('\t').enumerate() {
            let v: f64 = f.trim().parse().map_err(|_| {
                fmt_err(
                    i + 1,
                    format!(
                        "'{}' in column '{}' is not a number",
                        f.trim(),
                        header.get(j).map_or("?", String::as_str)
                    ),
                )
            })?;
            if !v.is_finite() {
                return Err(fmt_err(
                    i + 1,
                    format!(
                        "'{}' in column '{}' is not a finite number",
                        f.trim(),
                        header.get(j).map_or("?", String::as_str)
                    ),
                ));
            }
            values.push(v);
        }
        if values.len() != header.len() {
            return Err(fmt_err(
                i + 1,
                format!(
                    "row has {} values, the header has {} columns",
                    values.len(),
                    header.len()
                ),
            ));
        }
        time.push(values[0]);
        rows.push(values[1..].to_vec());
    }
    check_complete(text, &lines, &lines[..end], rows.len(), &fmt_err)?;
    Ok(StorageTable {
        in_degrees,
        columns: header[1..].to_vec(),
        time,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> (Vec<f64>, Vec<String>, Vec<Vec<f64>>) {
        (
            vec![0.0, 0.01, 0.02],
            vec![
                "BRA/r_elbow_flex/length".into(),
                "BRA/r_elbow_flex/moment_arm".into(),
            ],
            vec![
                vec![0.147, 0.0152],
                vec![0.1 / 3.0, -1e-300],
                vec![1.0e10, 2.5],
            ],
        )
    }

    #[test]
    fn storage_round_trips_through_the_reader_exactly() {
        let (time, columns, rows) = table();
        let text = storage_text("moment_arms_arm26", &time, &columns, &rows).unwrap();
        let mut lines = text.lines();
        for expected in [
            "moment_arms_arm26",
            "version=1",
            "nRows=3",
            "nColumns=3",
            "inDegrees=no",
            "endheader",
            "time\tBRA/r_elbow_flex/length\tBRA/r_elbow_flex/moment_arm",
        ] {
            assert_eq!(lines.next(), Some(expected));
        }
        let t = read_storage_str(&text, "x.sto").unwrap();
        assert!(!t.in_degrees);
        assert_eq!(t.time, time);
        assert_eq!(t.columns, columns);
        assert_eq!(t.rows, rows);
        assert_eq!(t.column("BRA/r_elbow_flex/moment_arm").unwrap()[1], -1e-300);
        assert_eq!(t.column("nope"), None);
    }

    #[test]
    fn bad_tables_are_refused_before_writing() {
        let (time, columns, mut rows) = table();
        rows[1][0] = f64::NAN;
        let e = storage_text("x", &time, &columns, &rows).unwrap_err();
        assert_eq!(
            e,
            "row 2: column 'BRA/r_elbow_flex/length' is not a finite number"
        );
        let e = storage_text("x", &time, &["a\tb".to_string()], &vec![vec![1.0]; 3]).unwrap_err();
        assert!(e.contains("holds a tab"), "{e}");
        let e = storage_text("x", &time[..2], &columns, &table().2).unwrap_err();
        assert_eq!(e, "2 times for 3 rows");
        let dir = std::env::temp_dir().join(format!("paleomech-sto-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("bad.sto");
        assert!(write_sto(&p, "x", &time, &columns, &rows).is_err());
        assert!(!p.exists(), "nothing written for a bad table");
        let (time, columns, rows) = table();
        write_sto(&p, "x", &time, &columns, &rows).unwrap();
        let back = read_storage_str(&std::fs::read_to_string(&p).unwrap(), "bad.sto").unwrap();
        assert_eq!(back.rows, rows);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_storage_without_time_first_names_the_line() {
        let e = read_storage_str("x\nendheader\nq\ttime\n1\t2\n", "a.sto")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "a.sto:3: the first column is 'q', not 'time'");
    }
}
