//! Writing result files so that a run killed at any moment leaves either the old file or
//! the new one, never half of one: write beside it, flush to disk, then rename over it.

use anyhow::Context;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Writes `value` as pretty RON (number lists on one line), atomically.
pub fn write_ron_atomic<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = ron_text(path, value, true)?;
    write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// As `write_ron_atomic`, but each string written whole rather than escaped character by
/// character (as a raw string, `r#"…"#`, where it holds a quote or a backslash): for a file
/// holding long strings (a checkpoint, whose search memory may run to megabytes).
pub fn write_ron_atomic_unescaped<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = ron_text(path, value, false)?;
    write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// As `write_ron_atomic`, but a file that already holds exactly this text is not touched:
/// for files that several jobs of a cluster study would write alike. True when written.
pub fn write_ron_if_changed<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<bool> {
    write_if_changed(path, ron_text(path, value, true)?.as_bytes())
}

/// Writes `contents` atomically unless the file already holds exactly them.
pub fn write_if_changed(path: &Path, contents: &[u8]) -> anyhow::Result<bool> {
    if std::fs::read(path).is_ok_and(|held| held == contents) {
        return Ok(false);
    }
    write_atomic(path, contents).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(true)
}

fn ron_text<T: Serialize>(path: &Path, value: &T, escape: bool) -> anyhow::Result<String> {
    let config = ron::ser::PrettyConfig::default()
        .compact_arrays(true)
        .escape_strings(escape);
    ron::ser::to_string_pretty(value, config)
        .with_context(|| format!("cannot encode {}", path.display()))
}

pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    write_all_atomic(&[(path, contents)])
}

/// Writes several files that belong together: every one to a temporary beside it first,
/// then each renamed into place, so that a failure while writing leaves all the old ones.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> std::io::Result<()> {
    // The temporary is hidden beside its file (the same filesystem, so renaming is atomic).
    let tmp = |path: &Path| {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        dir.join(format!(".{name}.tmp-{}", std::process::id()))
    };
    let written = files.iter().try_for_each(|(path, contents)| {
        let mut f = std::fs::File::create(tmp(path))?;
        f.write_all(contents)?;
        f.sync_all()
    });
    let result = written.and_then(|()| {
        files
            .iter()
            .try_for_each(|(path, _)| std::fs::rename(tmp(path), path))
    });
    if result.is_err() {
        for (path, _) in files {
            let _ = std::fs::remove_file(tmp(path));
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn files_that_belong_together_are_written_together_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.gif"), dir.path().join("a.json"));
        write_all_atomic(&[(&a, b"one"), (&b, b"1")]).unwrap();
        // The second cannot be written (its folder is missing): the first keeps its old
        // contents, and no temporary is left behind.
        let missing = dir.path().join("missing").join("a.json");
        assert!(write_all_atomic(&[(&a, b"two"), (&missing, b"2")]).is_err());
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "one");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "1");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[test]
    fn writes_only_what_changed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        assert!(write_if_changed(&path, b"one").unwrap());
        assert!(!write_if_changed(&path, b"one").unwrap());
        assert!(write_if_changed(&path, b"two").unwrap());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
    }
}
