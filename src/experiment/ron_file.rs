//! Reading RON files with errors a person can act on: the file, the line and column, the
//! dotted path of the field, and what is wrong with it.

use serde::de::DeserializeOwned;
use std::fmt;
use std::path::{Path, PathBuf};

/// One thing wrong in a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// 1-based; 0 when the problem has no place in the file (it cannot be read at all).
    pub line: usize,
    pub column: usize,
    /// The dotted path of the field, when there is one.
    pub field: Option<String>,
    pub message: String,
}

/// A file that cannot be used, with everything wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    pub path: PathBuf,
    pub problems: Vec<Problem>,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, p) in self.problems.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "{}", self.path.display())?;
            if p.line > 0 {
                write!(f, ":{}:{}", p.line, p.column)?;
            }
            match &p.field {
                Some(field) => write!(f, ": field `{field}`: {}", p.message)?,
                None => write!(f, ": {}", p.message)?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for FileError {}

impl Problem {
    /// A problem with the field at the dotted `field`, placed where `text` writes it (or
    /// nowhere in particular when it does not).
    pub fn located(text: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        let field = field.into();
        let (line, column) = locate_field(text, &field).unwrap_or((0, 0));
        Problem {
            line,
            column,
            field: Some(field),
            message: message.into(),
        }
    }
}

impl FileError {
    /// `value` when `problems` is empty; else everything wrong with `path`.
    pub fn unless<T>(path: &Path, problems: Vec<Problem>, value: T) -> Result<T, FileError> {
        if problems.is_empty() {
            Ok(value)
        } else {
            Err(FileError {
                path: path.to_path_buf(),
                problems,
            })
        }
    }

    pub fn single(path: &Path, problem: Problem) -> Self {
        FileError {
            path: path.to_path_buf(),
            problems: vec![problem],
        }
    }

    /// A problem with the file as a whole (it cannot be read, say).
    pub fn whole(path: &Path, message: impl Into<String>) -> Self {
        Self::single(
            path,
            Problem {
                line: 0,
                column: 0,
                field: None,
                message: message.into(),
            },
        )
    }
}

/// Reads `path` as RON. Returns the value and the text (to place later problems in it).
pub fn read_ron<T: DeserializeOwned>(path: &Path) -> Result<(T, String), FileError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| FileError::whole(path, format!("cannot read the file: {e}")))?;
    let value = parse_ron(&text).map_err(|p| FileError::single(path, p))?;
    Ok((value, text))
}

/// Reads `path` as RON, or, when it is None, the copy `built_in` built into the binary
/// (shown as `shown`). Returns the value, the text, and the path problems are reported at.
pub fn read_ron_or_built_in<T: DeserializeOwned>(
    path: Option<&Path>,
    built_in: &str,
    shown: &str,
) -> Result<(T, String, PathBuf), FileError> {
    match path {
        Some(p) => {
            let (value, text) = read_ron(p)?;
            Ok((value, text, p.to_path_buf()))
        }
        None => {
            let shown = Path::new(shown);
            let value = parse_ron(built_in).map_err(|p| FileError::single(shown, p))?;
            Ok((value, built_in.to_string(), shown.to_path_buf()))
        }
    }
}

/// The first character of RON text that is not white space or a comment: `[` for a list,
/// `(` for a struct.
pub fn first_token(text: &str) -> Option<char> {
    let mut rest = text;
    loop {
        rest = rest.trim_start();
        if let Some(after) = rest.strip_prefix("//") {
            rest = after.split_once('\n').map_or("", |(_, r)| r);
        } else if let Some(after) = rest.strip_prefix("/*") {
            rest = after.split_once("*/").map_or("", |(_, r)| r);
        } else {
            return rest.chars().next();
        }
    }
}

/// Parses RON text, naming the field where it fails.
pub fn parse_ron<T: DeserializeOwned>(text: &str) -> Result<T, Problem> {
    let spanned = |e: ron::error::SpannedError, field: Option<String>| Problem {
        line: e.span.start.line,
        column: e.span.start.col,
        field,
        message: e.code.to_string(),
    };
    let mut de = ron::Deserializer::from_str(text).map_err(|e| spanned(e, None))?;
    let value = match serde_path_to_error::deserialize(&mut de) {
        Ok(v) => v,
        Err(e) => {
            // Segments serde could not name are shown as `?`: leave them out.
            let path = e.path().to_string();
            let mut segments: Vec<String> = path
                .split('.')
                .filter(|s| !s.is_empty() && *s != "?")
                .map(str::to_string)
                .collect();
            let code = e.into_inner();
            let code = match code {
                ron::Error::MissingStructField { field, .. } => {
                    segments.push(field.to_string());
                    ron::Error::Message("this field is missing (every field must be given)".into())
                }
                other => other,
            };
            let field = (!segments.is_empty()).then(|| segments.join("."));
            return Err(spanned(de.span_error(code), field));
        }
    };
    de.end().map_err(|e| spanned(de.span_error(e), None))?;
    Ok(value)
}

/// Where the field at the dotted `path` (`dogs.radar.range`) is written in RON `text`:
/// each segment is looked for as `name:` after the previous one, outside comments. List
/// indices count items: `perturbations[3].changes[0].change.dogs` is the `dogs:` inside
/// the first item of the `changes` list of the fourth item of `perturbations`. Returns
/// 1-based (line, column), or None when the path is not written out.
pub fn locate_field(text: &str, path: &str) -> Option<(usize, usize)> {
    let code = blank_comments(text);
    let bytes = code.as_bytes();
    let mut from = 0;
    let mut at = None;
    for segment in path.split('.') {
        let (name, indices) = match segment.find('[') {
            Some(k) => (&segment[..k], &segment[k..]),
            None => (segment, ""),
        };
        if !name.is_empty() {
            let start = find_field_name(&code, from, name)?;
            at = Some(start);
            from = start + name.len();
        }
        for index in indices.split('[').filter(|s| !s.is_empty()) {
            let k: usize = index.strip_suffix(']')?.parse().ok()?;
            let open = from + code[from..].find('[')?;
            let start = list_item(bytes, open, k)?;
            at = Some(start);
            from = start;
        }
    }
    let start = at?;
    let line = text[..start].matches('\n').count() + 1;
    let column = start - text[..start].rfind('\n').map_or(0, |n| n + 1) + 1;
    Some((line, column))
}

/// The offset of the first `name:` at or after `from`, as a whole word.
fn find_field_name(code: &str, from: usize, name: &str) -> Option<usize> {
    let bytes = code.as_bytes();
    let mut search = from;
    while let Some(k) = code[search..].find(name) {
        let start = search + k;
        let end = start + name.len();
        let word_start = start == 0 || !is_ident(bytes[start - 1]);
        let rest = code[end..].trim_start();
        if word_start && rest.starts_with(':') && !rest.starts_with("::") {
            return Some(start);
        }
        search = end;
    }
    None
}

/// The offset where item `k` of the list opened at `open` (a `[`) begins, skipping
/// nested brackets and strings; None when the list has fewer items.
fn list_item(bytes: &[u8], open: usize, k: usize) -> Option<usize> {
    let (mut depth, mut item, mut in_str) = (0usize, 0usize, false);
    let mut start = None;
    let mut i = open + 1;
    while i < bytes.len() {
        let b = bytes[i];
        if in_str {
            match b {
                b'\\' => i += 1,
                b'"' => in_str = false,
                _ => {}
            }
        } else {
            match b {
                b'"' => in_str = true,
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' if depth == 0 => return None,
                b')' | b']' | b'}' => depth -= 1,
                b',' if depth == 0 => {
                    item += 1;
                    start = None;
                    i += 1;
                    continue;
                }
                _ => {}
            }
            if item == k && start.is_none() && !b.is_ascii_whitespace() {
                start = Some(i);
                return start;
            }
        }
        i += 1;
    }
    None
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The text with `// …` and `/* … */` comments replaced by spaces, byte for byte, so that
/// offsets stay those of the original. Markers inside strings are left alone.
fn blank_comments(text: &str) -> String {
    #[derive(PartialEq)]
    enum In {
        Code,
        Str,
        Line,
        Block,
    }
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut state = In::Code;
    let mut k = 0;
    while k < b.len() {
        let next = b.get(k + 1).copied();
        match state {
            In::Code if b[k] == b'"' => state = In::Str,
            In::Code if b[k] == b'/' && next == Some(b'/') => state = In::Line,
            In::Code if b[k] == b'/' && next == Some(b'*') => state = In::Block,
            In::Str if b[k] == b'\\' => k += 1,
            In::Str if b[k] == b'"' => state = In::Code,
            In::Line if b[k] == b'\n' => state = In::Code,
            In::Block if b[k] == b'*' && next == Some(b'/') => {
                out[k] = b' ';
                out[k + 1] = b' ';
                k += 2;
                state = In::Code;
                continue;
            }
            _ => {}
        }
        if matches!(state, In::Line | In::Block) && b[k] != b'\n' {
            out[k] = b' ';
        }
        k += 1;
    }
    String::from_utf8(out).expect("only whole comments, ASCII-delimited, were blanked")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_nested_fields_and_skips_comments() {
        let text = "// range: not this one\nS(\n  a: 1,\n  dogs: (\n    // range: nor this\n    range: 3,\n  ),\n)\n";
        assert_eq!(locate_field(text, "dogs.range"), Some((6, 5)));
        assert_eq!(locate_field(text, "a"), Some((3, 3)));
        assert_eq!(locate_field(text, "missing"), None);
    }

    #[test]
    fn locates_items_of_lists_and_fields_inside_them() {
        let text = "S(\n  list: [\n    (a: 1, b: [2, 3]),\n    // (a: 9),\n    (a: \"x,]\", b: [4]),\n  ],\n)";
        assert_eq!(locate_field(text, "list[0].a"), Some((3, 6)));
        assert_eq!(locate_field(text, "list[1].a"), Some((5, 6)));
        assert_eq!(locate_field(text, "list[1].b"), Some((5, 16)));
        assert_eq!(locate_field(text, "list[0].b[1]"), Some((3, 19)));
        assert_eq!(locate_field(text, "list[2]"), None);
        assert_eq!(locate_field(text, "list[1]"), Some((5, 5)));
    }

    #[test]
    fn a_field_name_inside_another_name_is_not_a_match() {
        let text = "S(\n  max_speed: 1,\n  speed: 2,\n)";
        assert_eq!(locate_field(text, "speed"), Some((3, 3)));
    }

    #[test]
    fn comments_with_multibyte_characters_keep_positions() {
        let text = "S(\n  // 30° — é\n  speed: 2,\n)";
        assert_eq!(locate_field(text, "speed"), Some((3, 3)));
    }
}
