//! Bindings of the scenario: parsing and validation, its alignment, the run, the presets and
//! the train's rigid-track modes.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{OrRaise, invalid, no_panic};
use crate::record::PyRecord;
use crate::track::PyAlignment;

pub(crate) fn scenario_from_json(text: &str) -> PyResult<monorail_sim::Scenario> {
    no_panic(|| monorail_sim::Scenario::from_json(text).or_raise())
}

/// The default scenario as JSON.
#[pyfunction]
fn scenario_default() -> String {
    monorail_sim::Scenario::default().to_json()
}

/// Parse and validate a TOML scenario; returns it as JSON with every default filled in.
#[pyfunction]
fn scenario_from_toml(text: &str) -> PyResult<String> {
    no_panic(|| {
        monorail_sim::Scenario::from_toml(text)
            .or_raise()
            .map(|s| s.to_json())
    })
}

/// Validate a JSON scenario; returns it as JSON with every default filled in.
#[pyfunction]
fn scenario_validate(text: &str) -> PyResult<String> {
    Ok(scenario_from_json(text)?.to_json())
}

/// The alignment (plan and profile) a JSON scenario describes.
#[pyfunction]
fn scenario_alignment(text: &str) -> PyResult<PyAlignment> {
    let scenario = scenario_from_json(text)?;
    let (plan, profile) = no_panic(|| scenario.plan_and_profile().or_raise())?;
    Ok(PyAlignment { plan, profile })
}

/// A JSON scenario as TOML.
#[pyfunction]
fn scenario_to_toml(text: &str) -> PyResult<String> {
    Ok(scenario_from_json(text)?.to_toml())
}

/// Run a JSON scenario with the GIL released; returns its native record.
#[pyfunction]
#[pyo3(signature = (text, progress=None))]
fn simulate<'py>(py: Python<'py>, text: &str, progress: Option<Py<PyAny>>) -> PyResult<PyRecord> {
    no_panic(|| simulate_inner(py, text, progress))
}

fn simulate_inner<'py>(
    py: Python<'py>,
    text: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRecord> {
    let scenario = scenario_from_json(text)?;
    // The hook re-attaches to call `progress(fraction)` and to check for Ctrl-C; an
    // exception from either stops the run and is raised here (and every later call stops).
    let mut pending: Option<PyErr> = None;
    let rec = py.detach(|| {
        let mut hook = |fraction: f64| -> bool {
            if pending.is_some() {
                return false;
            }
            Python::attach(|py| {
                let result = py.check_signals().and_then(|_| match &progress {
                    Some(cb) => cb.call1(py, (fraction,)).map(|_| ()),
                    None => Ok(()),
                });
                match result {
                    Ok(()) => true,
                    Err(e) => {
                        pending = Some(e);
                        false
                    }
                }
            })
        };
        monorail_sim::simulate_with_progress(&scenario, &mut hook)
    });
    if let Some(e) = pending {
        return Err(e);
    }
    PyRecord::new(py, rec.or_raise()?)
}

/// Names of the embedded presets by kind.
#[pyfunction]
fn presets<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("train", monorail_vehicle::TrainPreset::names())?;
    d.set_item("beam", monorail_sim::BeamPreset::names())?;
    Ok(d)
}

/// The TOML text of an embedded preset (with its source tags).
#[pyfunction]
fn preset_text(kind: &str, name: &str) -> PyResult<String> {
    match kind {
        "train" => Ok(monorail_vehicle::TrainPreset::embedded_text(name)
            .or_raise()?
            .to_owned()),
        "beam" => Ok(monorail_sim::BeamPreset::embedded_text(name, "name")
            .or_raise()?
            .to_owned()),
        other => Err(invalid(
            "kind",
            "one of \"train\", \"beam\"",
            format!("{other:?}"),
        )),
    }
}

/// Natural modes of the scenario's train on rigid track: frequencies (Hz), labels, dominant
/// coordinates and their kinetic-energy shares.
#[pyfunction]
fn vehicle_modes<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    no_panic(|| vehicle_modes_inner(py, text))
}

fn vehicle_modes_inner<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    // Validated whole; only the train is built (no beam, no irregularity synthesis).
    let scenario = scenario_from_json(text)?;
    let train = monorail_vehicle::Train::new(scenario.cars().or_raise()?).or_raise()?;
    let modes = monorail_vehicle::rigid_track_modes(&train, scenario.solver.gravity).or_raise()?;
    let d = PyDict::new(py);
    d.set_item(
        "frequency",
        modes
            .iter()
            .map(|m| m.frequency)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "label",
        modes.iter().map(|m| m.label.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "dominant",
        modes.iter().map(|m| m.dominant.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "share",
        modes
            .iter()
            .map(|m| m.share)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "damping_ratio",
        modes
            .iter()
            .map(|m| m.damping_ratio)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(scenario_default, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_validate, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_alignment, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset_text, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_modes, m)?)?;
    Ok(())
}
