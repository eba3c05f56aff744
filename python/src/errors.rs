//! Every refusal crosses into Python as a `ValueError` that names the argument at fault.

use pyo3::PyErr;
use pyo3::exceptions::PyValueError;
use std::fmt::Display;

/// `argument: problem`, as a ValueError.
pub fn bad(argument: &str, problem: impl Display) -> PyErr {
    PyValueError::new_err(format!("{argument}: {problem}"))
}

/// A refusal of the tool's (a file that is damaged, a name it does not know), whole
/// chain of causes included, as a ValueError naming the argument.
pub fn refused(argument: &str, error: impl Into<anyhow::Error>) -> PyErr {
    bad(argument, format!("{:#}", error.into()))
}
