//! Writing result files so that a run killed at any moment leaves either the old file or
//! the new one, never half of one: write beside it, flush to disk, then rename over it.

use anyhow::Context;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Writes `value` as pretty RON (number lists on one line), atomically.
pub fn write_ron_atomic<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = ron_text(path, value)?;
    write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// As `write_ron_atomic`, but a file that already holds exactly this text is not touched:
/// for files that several jobs of a cluster study would write alike. True when written.
pub fn write_ron_if_changed<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<bool> {
    write_if_changed(path, ron_text(path, value)?.as_bytes())
}

/// Writes `contents` atomically unless the file already holds exactly them.
pub fn write_if_changed(path: &Path, contents: &[u8]) -> anyhow::Result<bool> {
    if std::fs::read(path).is_ok_and(|held| held == contents) {
        return Ok(false);
    }
    write_atomic(path, contents).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(true)
}

fn ron_text<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<String> {
    let config = ron::ser::PrettyConfig::default().compact_arrays(true);
    ron::ser::to_string_pretty(value, config)
        .with_context(|| format!("cannot encode {}", path.display()))
}

pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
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
    fn writes_only_what_changed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        assert!(write_if_changed(&path, b"one").unwrap());
        assert!(!write_if_changed(&path, b"one").unwrap());
        assert!(write_if_changed(&path, b"two").unwrap());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
    }
}
