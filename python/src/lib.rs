//! The Python extension `sheepdog._sheepdog`: the simulator as an evaluation function, the
//! tool's algorithms through the ask–tell loop, outside searches recorded as runs, and run
//! files as the command line reads them. The Python package `sheepdog` (python/sheepdog)
//! wraps it: array coercion, data frames, documentation.

mod errors;
mod evaluate;
mod evolution;
mod files;
mod run;
mod run_state;
mod scene;

use pyo3::prelude::*;

#[pymodule]
mod _sheepdog {
    #[pymodule_export]
    use crate::evaluate::evaluate;
    #[pymodule_export]
    use crate::evolution::PyEvolution;
    #[pymodule_export]
    use crate::files::export_csv;
    #[pymodule_export]
    use crate::run::PyRun;
    #[pymodule_export]
    use crate::scene::Scene;
    use numpy::{IntoPyArray, PyArray1};
    use pyo3::prelude::*;

    /// The controller `sheepdog bench` drives every dog with, as 110 weights.
    #[pyfunction]
    fn benchmark_weights(py: Python<'_>) -> Bound<'_, PyArray1<f64>> {
        sheepdog::evo::throughput::benchmark_weights()
            .to_vec()
            .into_pyarray(py)
    }

    /// Every search the tool can run, in the study's order: (name, what it is).
    #[pyfunction]
    fn algorithms() -> Vec<(&'static str, &'static str)> {
        sheepdog::evo::Algorithm::all()
            .into_iter()
            .map(|a| (a.name(), a.search().about()))
            .collect()
    }

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("GENES", sheepdog::sim::network::GENES)?;
        m.add("SIMULATION_VERSION", sheepdog::sim::SIMULATION_VERSION)?;
        Ok(())
    }
}
