//! What every file's checks share: a problem found is a dotted field and a message, a
//! number in a message is shown as written, and `located` places the problems in the
//! file's text as a `FileError`.

use super::ron_file::{FileError, Problem};
use std::path::Path;

/// A problem found: the dotted field it is in ("" for the file as a whole) and what is wrong.
pub type Found = (String, String);

/// At most this many problems are reported of one file; the rest are counted.
pub const REPORTED: usize = 25;

/// The problems as a `FileError` of `path`, each placed where `text` writes its field.
pub fn located<T>(path: &Path, text: &str, found: Vec<Found>, value: T) -> Result<T, FileError> {
    let total = found.len();
    let mut problems: Vec<Problem> = found
        .into_iter()
        .take(REPORTED)
        .map(|(field, message)| {
            if field.is_empty() {
                Problem {
                    line: 0,
                    column: 0,
                    field: None,
                    message,
                }
            } else {
                Problem::located(text, field, message)
            }
        })
        .collect();
    if total > REPORTED {
        problems.push(Problem {
            line: 0,
            column: 0,
            field: None,
            message: format!("… and {} more problems", total - REPORTED),
        });
    }
    FileError::unless(path, problems, value)
}

/// A number as a message shows it: as written, unless so large or small that it would run
/// to hundreds of digits (1e300 is shown so, not in full).
pub fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-6..1e15).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// The dotted field `name` inside `prefix` (an index such as `[3]` follows it directly).
pub fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else if name.starts_with('[') {
        format!("{prefix}{name}")
    } else {
        format!("{prefix}.{name}")
    }
}
