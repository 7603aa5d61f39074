//! Bindings of the scenario: parsing and validation into a native validated scenario (the
//! Python `Scenario` holds one, so a run validates nothing again), its alignment, the run,
//! the presets, the train's rigid-track modes and the table of fields.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use monorail_sim::ValidScenario;

use crate::errors::{OrRaise, invalid, no_panic};
use crate::record::PyRecord;
use crate::track::PyAlignment;

/// Parse and validate a JSON scenario, its NetCDF profile files read by the Python package.
pub(crate) fn scenario_from_json(text: &str) -> PyResult<ValidScenario> {
    no_panic(|| {
        Python::attach(|py| {
            ValidScenario::from_json_reading(text, &mut crate::track::netcdf_reader(py)).or_raise()
        })
    })
}

/// A validated scenario: the scenario as written and what validation built from it.
#[pyclass(frozen, name = "ValidScenario", module = "monorail._native")]
pub(crate) struct PyValidScenario(pub(crate) ValidScenario);

#[pymethods]
impl PyValidScenario {
    /// Parse and validate a JSON scenario.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        scenario_from_json(text).map(Self)
    }

    /// Parse and validate a TOML scenario; relative profile files are joined to
    /// `base_dir` (the scenario file's directory) when given.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir=None))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        base_dir: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        no_panic(|| {
            ValidScenario::from_toml_reading(
                text,
                base_dir.as_deref(),
                &mut crate::track::netcdf_reader(py),
            )
            .or_raise()
        })
        .map(Self)
    }

    /// The scenario as JSON, every default filled in.
    fn to_json(&self) -> String {
        self.0.scenario().to_json()
    }

    /// The scenario as TOML.
    fn to_toml(&self) -> String {
        self.0.scenario().to_toml()
    }

    /// The alignment (plan and profile) the scenario describes.
    fn alignment(&self) -> PyAlignment {
        let (plan, profile) = self.0.plan_and_profile();
        PyAlignment {
            plan: plan.clone(),
            profile: profile.clone(),
        }
    }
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

/// How many times a scenario has been validated on this thread (tests count them per run).
#[pyfunction(name = "_validations")]
fn validations() -> u64 {
    monorail_sim::scenario::validations_on_this_thread()
}

/// Every row of the scenario's field table: `path`, `section`, `name`, `unit`, `allowed`,
/// `doc` and `default` (the default as the documentation shows it).
#[pyfunction]
fn field_docs<'py>(py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    monorail_sim::scenario::field_docs()
        .iter()
        .map(|f| {
            let d = PyDict::new(py);
            d.set_item("path", f.path)?;
            d.set_item("section", f.section())?;
            d.set_item("name", f.name())?;
            d.set_item("unit", f.unit)?;
            d.set_item("allowed", f.allowed_text())?;
            d.set_item("doc", f.doc)?;
            d.set_item("default", f.default_text())?;
            Ok(d)
        })
        .collect()
}

/// The Markdown table of one section of the field table, as docs/scenario.md shows it.
#[pyfunction]
fn field_table(section: &str) -> PyResult<String> {
    if !monorail_sim::scenario::fields::SECTIONS.contains(&section) {
        return Err(invalid(
            "section",
            &format!("one of {:?}", monorail_sim::scenario::fields::SECTIONS),
            format!("{section:?}"),
        ));
    }
    Ok(monorail_sim::scenario::fields::markdown_table(section))
}

/// Run a validated scenario with the GIL released; returns its native record.
#[pyfunction]
#[pyo3(signature = (scenario, progress=None))]
fn simulate(
    py: Python<'_>,
    scenario: &PyValidScenario,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRecord> {
    no_panic(|| simulate_inner(py, &scenario.0, progress))
}

fn simulate_inner(
    py: Python<'_>,
    scenario: &ValidScenario,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyRecord> {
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
        monorail_sim::simulate_with_progress(scenario, &mut hook)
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
    d.set_item("train", monorail_sim::vehicle::TrainPreset::names())?;
    d.set_item("beam", monorail_sim::BeamPreset::names())?;
    Ok(d)
}

/// The TOML text of an embedded preset (with its source tags).
#[pyfunction]
fn preset_text(kind: &str, name: &str) -> PyResult<String> {
    match kind {
        "train" => monorail_sim::vehicle::TrainPreset::embedded_text(name)
            .map(str::to_owned)
            .or_raise(),
        "beam" => monorail_sim::BeamPreset::embedded_text(name, "name")
            .map(str::to_owned)
            .or_raise(),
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
fn vehicle_modes<'py>(py: Python<'py>, scenario: &PyValidScenario) -> PyResult<Bound<'py, PyDict>> {
    no_panic(|| vehicle_modes_inner(py, &scenario.0))
}

fn vehicle_modes_inner<'py>(
    py: Python<'py>,
    scenario: &ValidScenario,
) -> PyResult<Bound<'py, PyDict>> {
    let modes = monorail_sim::vehicle_modes(scenario).or_raise()?;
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
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset_text, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_modes, m)?)?;
    m.add_function(wrap_pyfunction!(validations, m)?)?;
    m.add_function(wrap_pyfunction!(field_docs, m)?)?;
    m.add_function(wrap_pyfunction!(field_table, m)?)?;
    m.add_class::<PyValidScenario>()?;
    Ok(())
}
