//! Archives and populations as `sheepdog export --csv` writes them, for the package's
//! `read_archive` and `read_population` to read into data frames.

use crate::errors::{bad, refused};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use sheepdog::experiment::export::Exported;
use std::path::PathBuf;

/// The CSV of an archive (`kind` "archive") or a population ("population") file, every
/// file checked as `export` checks it.
#[pyfunction]
pub fn export_csv<'py>(
    py: Python<'py>,
    path: PathBuf,
    kind: &str,
) -> PyResult<Bound<'py, PyBytes>> {
    let exported = Exported::load(&path).map_err(|e| refused("path", e))?;
    let found = match exported {
        Exported::Archive(_) => "archive",
        Exported::Population(_) => "population",
    };
    if found != kind {
        let article = |k: &str| if k == "archive" { "an" } else { "a" };
        return Err(bad(
            "path",
            format!(
                "{} holds {} {found}, not {} {kind}: read it with read_{found}",
                path.display(),
                article(found),
                article(kind)
            ),
        ));
    }
    let bytes = exported.csv().map_err(|e| refused("path", e))?;
    Ok(PyBytes::new(py, &bytes))
}
