//! Every CSV file the tool writes or reads goes through here, and through the `csv` crate
//! with serde: one row type per file, its field names the header, quoting as every other
//! tool quotes. A row that does not parse, or that its file's check refuses, is named by
//! file, line and column.

use super::atomic::write_atomic;
use super::ron_file::{FileError, Problem};
use anyhow::{Context, Result};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

/// The bytes of a CSV file of these rows, with a header from the row type's fields.
pub fn csv_bytes<R: Serialize>(rows: &[R]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).context("cannot write a CSV row")?;
    }
    w.into_inner()
        .map_err(|e| anyhow::anyhow!("cannot write CSV: {e}"))
}

/// The bytes of a CSV file with this header, then these rows, each flattened into as many
/// columns as the header has (for rows whose columns a struct cannot name, such as a genome
/// of many weights).
pub fn csv_bytes_with_header<R: Serialize>(header: &[String], rows: &[R]) -> Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(header)
        .context("cannot write a CSV header")?;
    for r in rows {
        w.serialize(r).context("cannot write a CSV row")?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("cannot write CSV: {e}"))?;
    Ok(bytes)
}

/// Writes every row to `path`, atomically.
pub fn write_rows<R: Serialize>(path: &Path, rows: &[R]) -> Result<()> {
    let bytes = csv_bytes(rows).with_context(|| format!("cannot write {}", path.display()))?;
    write_atomic(path, &bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// The rows of a CSV file whose header must be exactly `header`, when given (else the
/// header must name the row type's fields, in any order). Each row is refused,
/// naming its line (and column, where one is to blame), when it does not parse or when
/// `check` finds a problem with it.
pub fn read_rows_checked<R: DeserializeOwned>(
    path: &Path,
    header: Option<&[&str]>,
    check: impl Fn(&R) -> Option<String>,
) -> Result<Vec<R>, FileError> {
    let bytes = std::fs::read(path)
        .map_err(|e| FileError::whole(path, format!("cannot read the file: {e}")))?;
    parse_rows(path, &bytes, header, check)
}

/// As `read_rows_checked`, from bytes already read (`path` names them in errors).
pub fn parse_rows<R: DeserializeOwned>(
    path: &Path,
    bytes: &[u8],
    header: Option<&[&str]>,
    check: impl Fn(&R) -> Option<String>,
) -> Result<Vec<R>, FileError> {
    let problem = |line: usize, column: usize, message: String| {
        FileError::single(
            path,
            Problem {
                line,
                column,
                field: None,
                message,
            },
        )
    };
    let mut reader = csv::Reader::from_reader(bytes);
    let found = reader
        .headers()
        .map_err(|e| problem(1, 1, format!("cannot read the header: {e}")))?
        .clone();
    if let Some(header) = header
        && found.iter().map(str::trim).ne(header.iter().copied())
    {
        return Err(problem(
            1,
            1,
            format!(
                "the header must be `{}`, not `{}`",
                header.join(","),
                found.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    let mut problems = Vec::new();
    let at = |line: usize, column: usize, message: String| Problem {
        line,
        column,
        field: None,
        message,
    };
    for record in reader.records() {
        let record = match record {
            Ok(r) => r,
            Err(e) => {
                let line = e.position().map_or(0, |p| p.line() as usize);
                problems.push(at(line, 1, format!("not a row: {e}")));
                // A row the reader cannot split leaves it nowhere sure to go on from.
                break;
            }
        };
        let line = record.position().map_or(0, |p| p.line() as usize);
        match record.deserialize::<R>(Some(&found)) {
            Ok(row) => {
                if let Some(message) = check(&row) {
                    problems.push(at(line, 1, message));
                }
                rows.push(row);
            }
            Err(e) => problems.push(match e.kind() {
                csv::ErrorKind::Deserialize { err, .. } => {
                    let k = err.field().map(|k| k as usize);
                    let column = k.map_or(1, |k| k + 1);
                    let name = k
                        .and_then(|k| found.get(k))
                        .map_or(String::new(), |h| format!("column `{h}`: "));
                    let value = k
                        .and_then(|k| record.get(k))
                        .map_or(String::new(), |v| format!("`{v}` "));
                    at(line, column, format!("{name}{value}{}", cannot_be(err)))
                }
                _ => at(line, 1, format!("not a row: {e}")),
            }),
        }
        if problems.len() >= MAX_PROBLEMS {
            problems.push(at(0, 0, "… and possibly more problems after these".into()));
            break;
        }
    }
    FileError::unless(path, problems, rows)
}

/// Problems reported of one file before the rest are left unread.
const MAX_PROBLEMS: usize = 25;

/// Why a value did not deserialize, in words.
fn cannot_be(err: &csv::DeserializeError) -> String {
    match err.kind() {
        csv::DeserializeErrorKind::ParseFloat(_) | csv::DeserializeErrorKind::ParseInt(_) => {
            "is not a number".into()
        }
        kind => format!("cannot be read: {kind}"),
    }
}
