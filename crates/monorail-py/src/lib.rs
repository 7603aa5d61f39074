//! PyO3 bindings of monorail: conversion, GIL release and error mapping only. All physics
//! lives in the core crates.
//!
//! One module per domain of the Python package: `beam` (section, span, moving loads),
//! `track` (irregularity spectra, alignments), `scenario` (scenario text, the run, presets,
//! vehicle modes), `record` (a run's native record, its indices and tire stations, the
//! channel catalog), `evaluation` (the evaluation kernels), `study` (the Monte Carlo
//! batch); `errors` is the one way a core error becomes a Python exception.

mod beam;
mod errors;
mod evaluation;
mod record;
mod scenario;
mod study;
mod track;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add(
        "DEFAULT_STEP",
        monorail_sim::scenario::SolverSection::DEFAULT_STEP,
    )?;
    beam::register(m)?;
    scenario::register(m)?;
    record::register(m)?;
    track::register(m)?;
    evaluation::register(m)?;
    study::register(m)?;
    m.add(
        "SimulationError",
        m.py().get_type::<errors::SimulationError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
