//! PyO3 bindings of monorail: conversion, GIL release and error mapping only. All physics
//! lives in the core crates.

mod batch;
mod eval;

use monorail_beam::{Direction, Section, SectionOptions, Span, Spectrum, Theory};
use monorail_integrate::Method;
use monorail_sim::SimError;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    monorail,
    SimulationError,
    PyRuntimeError,
    "A simulation failed numerically (diverged, or an implicit step did not converge)."
);

/// The single conversion point from core errors to Python exceptions: input errors become
/// `ValueError`, numerical failures `monorail.SimulationError`.
struct PySimError(SimError);

impl<E: Into<SimError>> From<E> for PySimError {
    fn from(e: E) -> Self {
        Self(e.into())
    }
}

impl From<PySimError> for PyErr {
    fn from(e: PySimError) -> PyErr {
        let message = one_line(&e.0.to_string());
        if e.0.is_input_error() {
            PyValueError::new_err(message)
        } else {
            SimulationError::new_err(message)
        }
    }
}

/// A message on one line of at most 1000 characters, long numbers (1e-300 prints 300
/// digits) in scientific notation.
pub(crate) fn one_line(message: &str) -> String {
    let mut line = String::with_capacity(message.len().min(1200));
    let mut token = String::new();
    let flush = |token: &mut String, line: &mut String| {
        match token.parse::<f64>() {
            Ok(x) if token.len() > 12 && format!("{x:e}").len() < token.len() => {
                line.push_str(&format!("{x:e}"));
            }
            _ => line.push_str(token),
        }
        token.clear();
    };
    for c in message.chars() {
        if c.is_ascii_digit() || c == '.' || c == '-' || (c == 'e' && !token.is_empty()) {
            token.push(c);
        } else {
            flush(&mut token, &mut line);
            line.push(if c.is_control() { ' ' } else { c });
        }
    }
    flush(&mut token, &mut line);
    if line.chars().count() <= 1000 {
        line
    } else {
        format!("{}...", line.chars().take(997).collect::<String>())
    }
}

/// Run `f`, turning a panic of the core into `monorail.SimulationError` (a bug, reported in
/// one line) instead of letting it cross into Python.
fn no_panic<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let what = monorail_sim::error::panic_message(payload.as_ref());
        Err(SimulationError::new_err(one_line(&format!(
            "internal error (please report it with the scenario): {what}"
        ))))
    })
}

/// A cancel hook for the core's long loops: checks for Ctrl-C (and other signals) with the
/// GIL re-attached; the first exception is kept in `pending` and every later call cancels.
fn signal_hook(pending: &mut Option<PyErr>) -> impl FnMut() -> bool + '_ {
    move || {
        if pending.is_some() {
            return true;
        }
        Python::attach(|py| match py.check_signals() {
            Ok(()) => false,
            Err(e) => {
                *pending = Some(e);
                true
            }
        })
    }
}

fn parse<T: std::str::FromStr<Err = monorail_beam::BeamError>>(s: &str) -> Result<T, PySimError> {
    s.parse::<T>().map_err(PySimError::from)
}

/// Material and cross-section of a track beam (SI units).
#[pyclass(
    frozen,
    skip_from_py_object,
    name = "Section",
    module = "monorail._native"
)]
#[derive(Clone)]
struct PySection {
    inner: Section,
}

#[pymethods]
impl PySection {
    #[new]
    #[pyo3(signature = (youngs_modulus, shear_modulus, density, area, inertia_vertical,
        inertia_lateral, torsion_constant, warping_constant=0.0, polar_inertia=None,
        shear_coefficient=5.0/6.0, damping_ratio=0.0, shear_centre_offset=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        youngs_modulus: f64,
        shear_modulus: f64,
        density: f64,
        area: f64,
        inertia_vertical: f64,
        inertia_lateral: f64,
        torsion_constant: f64,
        warping_constant: f64,
        polar_inertia: Option<f64>,
        shear_coefficient: f64,
        damping_ratio: f64,
        shear_centre_offset: f64,
    ) -> PyResult<Self> {
        let inner = Section::new(
            youngs_modulus,
            shear_modulus,
            density,
            area,
            inertia_vertical,
            inertia_lateral,
            torsion_constant,
            SectionOptions {
                warping_constant,
                polar_inertia,
                shear_coefficient,
                damping_ratio,
                shear_centre_offset,
            },
        )
        .map_err(PySimError::from)?;
        Ok(Self { inner })
    }

    #[staticmethod]
    #[pyo3(signature = (width, height, youngs_modulus, poisson, density, damping_ratio=0.0))]
    fn rectangle(
        width: f64,
        height: f64,
        youngs_modulus: f64,
        poisson: f64,
        density: f64,
        damping_ratio: f64,
    ) -> PyResult<Self> {
        let inner = Section::rectangle(
            width,
            height,
            youngs_modulus,
            poisson,
            density,
            damping_ratio,
        )
        .map_err(PySimError::from)?;
        Ok(Self { inner })
    }

    #[getter]
    fn youngs_modulus(&self) -> f64 {
        self.inner.youngs_modulus
    }
    #[getter]
    fn shear_modulus(&self) -> f64 {
        self.inner.shear_modulus
    }
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density
    }
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area
    }
    #[getter]
    fn inertia_vertical(&self) -> f64 {
        self.inner.inertia_vertical
    }
    #[getter]
    fn inertia_lateral(&self) -> f64 {
        self.inner.inertia_lateral
    }
    #[getter]
    fn torsion_constant(&self) -> f64 {
        self.inner.torsion_constant
    }
    #[getter]
    fn warping_constant(&self) -> f64 {
        self.inner.warping_constant
    }
    #[getter]
    fn polar_inertia(&self) -> f64 {
        self.inner.polar_inertia
    }
    #[getter]
    fn shear_coefficient(&self) -> f64 {
        self.inner.shear_coefficient
    }
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.inner.damping_ratio
    }
    #[getter]
    fn shear_centre_offset(&self) -> f64 {
        self.inner.shear_centre_offset
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Section(youngs_modulus={}, shear_modulus={}, density={}, area={}, \
             inertia_vertical={}, inertia_lateral={}, torsion_constant={}, warping_constant={}, \
             polar_inertia={}, shear_coefficient={}, damping_ratio={}, shear_centre_offset={})",
            s.youngs_modulus,
            s.shear_modulus,
            s.density,
            s.area,
            s.inertia_vertical,
            s.inertia_lateral,
            s.torsion_constant,
            s.warping_constant,
            s.polar_inertia,
            s.shear_coefficient,
            s.damping_ratio,
            s.shear_centre_offset
        )
    }
}

/// A simply supported span solved by modal superposition.
#[pyclass(frozen, name = "Span", module = "monorail._native")]
struct PySpan {
    inner: Span,
    section: PySection,
}

#[pymethods]
impl PySpan {
    #[new]
    #[pyo3(signature = (length, section, theory="timoshenko", n_modes=10))]
    fn new(
        length: f64,
        section: PyRef<'_, PySection>,
        theory: &str,
        n_modes: i64,
    ) -> PyResult<Self> {
        let theory: Theory = parse(theory)?;
        let n = usize::try_from(n_modes).map_err(|_| {
            PySimError(SimError::InvalidParameter {
                field: "n_modes".into(),
                allowed: format!("an integer in [1, {}]", Span::MAX_MODES),
                got: n_modes.to_string(),
            })
        })?;
        let inner = Span::new(length, section.inner, theory, n).map_err(PySimError::from)?;
        Ok(Self {
            inner,
            section: section.clone(),
        })
    }

    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }
    #[getter]
    fn section(&self) -> PySection {
        self.section.clone()
    }
    #[getter]
    fn theory(&self) -> &'static str {
        match self.inner.theory() {
            Theory::Timoshenko => "timoshenko",
            Theory::EulerBernoulli => "euler",
        }
    }
    #[getter]
    fn n_modes(&self) -> usize {
        self.inner.n_modes()
    }
    #[getter]
    fn n_dof(&self) -> usize {
        self.inner.n_dof()
    }

    #[pyo3(signature = (direction, spectrum="bending"))]
    fn frequencies<'py>(
        &self,
        py: Python<'py>,
        direction: &str,
        spectrum: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d: Direction = parse(direction)?;
        let s: Spectrum = parse(spectrum)?;
        let f = self.inner.frequencies(d, s).map_err(PySimError::from)?;
        Ok(f.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Span(length={}, theory={:?}, n_modes={})",
            self.inner.length(),
            self.theory(),
            self.inner.n_modes()
        )
    }
}

fn method(name: &str) -> Result<Method, PySimError> {
    Method::from_name(name).map_err(PySimError::from)
}

fn arrays<'py>(py: Python<'py>, items: Vec<(&str, Vec<f64>)>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v.into_pyarray(py))?;
    }
    Ok(d)
}

/// Moving constant force over a span; returns a dict of NumPy arrays.
#[pyfunction]
#[pyo3(signature = (span, force, speed, dt, integrator="zhai", t_end=None, direction="vertical"))]
#[allow(clippy::too_many_arguments)]
fn moving_force<'py>(
    py: Python<'py>,
    span: PyRef<'py, PySpan>,
    force: f64,
    speed: f64,
    dt: f64,
    integrator: &str,
    t_end: Option<f64>,
    direction: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let m = method(integrator)?;
    let d: Direction = parse(direction)?;
    let s = span.inner.clone();
    let rec = no_panic(|| {
        Ok(py
            .detach(move || monorail_sim::moving_force(&s, d, force, speed, dt, m, t_end))
            .map_err(PySimError::from)?)
    })?;
    arrays(
        py,
        vec![
            ("t", rec.t),
            ("load_position", rec.load_position),
            ("midspan_deflection", rec.midspan_deflection),
            ("midspan_acceleration", rec.midspan_acceleration),
        ],
    )
}

/// Moving sprung mass over a span; returns a dict of NumPy arrays.
#[pyfunction]
#[pyo3(signature = (span, mass, stiffness, speed, dt, damping=0.0, integrator="zhai", gravity=9.81))]
#[allow(clippy::too_many_arguments)]
fn moving_sprung_mass<'py>(
    py: Python<'py>,
    span: PyRef<'py, PySpan>,
    mass: f64,
    stiffness: f64,
    speed: f64,
    dt: f64,
    damping: f64,
    integrator: &str,
    gravity: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = method(integrator)?;
    let s = span.inner.clone();
    let rec = no_panic(|| {
        Ok(py
            .detach(move || {
                monorail_sim::moving_sprung_mass(
                    &s, mass, stiffness, speed, dt, damping, m, gravity,
                )
            })
            .map_err(PySimError::from)?)
    })?;
    arrays(
        py,
        vec![
            ("t", rec.t),
            ("midspan_deflection", rec.midspan_deflection),
            ("mass_displacement", rec.mass_displacement),
            ("mass_acceleration", rec.mass_acceleration),
        ],
    )
}

/// Zhai's explicit stability limit `omega h` for a mode of damping ratio `xi`.
#[pyfunction]
#[pyo3(signature = (damping_ratio, psi=0.5, phi=0.5))]
fn zhai_critical_omega_h(damping_ratio: f64, psi: f64, phi: f64) -> PyResult<f64> {
    let p = monorail_integrate::ZhaiParams::new(psi, phi).map_err(PySimError::from)?;
    if !(damping_ratio.is_finite() && (0.0..1.0).contains(&damping_ratio)) {
        return Err(PyValueError::new_err(format!(
            "damping_ratio: must be in [0, 1), got {damping_ratio}"
        )));
    }
    Ok(monorail_integrate::zhai::critical_omega_h(p, damping_ratio))
}

fn scenario_from_json(text: &str) -> PyResult<monorail_sim::Scenario> {
    no_panic(|| Ok(monorail_sim::Scenario::from_json(text).map_err(PySimError::from)?))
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
        Ok(monorail_sim::Scenario::from_toml(text)
            .map_err(PySimError::from)?
            .to_json())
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
    let (plan, profile) =
        no_panic(|| Ok(scenario.plan_and_profile().map_err(PySimError::from)?))?;
    Ok(PyAlignment { plan, profile })
}

/// A JSON scenario as TOML.
#[pyfunction]
fn scenario_to_toml(text: &str) -> PyResult<String> {
    Ok(scenario_from_json(text)?.to_toml())
}

/// Run a JSON scenario with the GIL released; returns the record as a dict.
#[pyfunction]
#[pyo3(signature = (text, progress=None))]
fn simulate<'py>(
    py: Python<'py>,
    text: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    no_panic(|| simulate_inner(py, text, progress))
}

fn simulate_inner<'py>(
    py: Python<'py>,
    text: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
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
    let rec = rec.map_err(PySimError::from)?;
    let n = rec.n_samples();
    let d = PyDict::new(py);
    let n_ch = rec.channels.len();
    let data = numpy::PyArray1::from_vec(py, rec.data);
    d.set_item("data", data.reshape([n_ch, n])?)?;
    d.set_item("t", rec.t.into_pyarray(py))?;
    d.set_item("channels", rec.channels)?;
    d.set_item("units", rec.units)?;
    let events: Vec<(f64, String, bool)> = rec
        .events
        .into_iter()
        .map(|e| (e.t, e.tire, e.lost))
        .collect();
    d.set_item("events", events)?;
    let statics = PyDict::new(py);
    for (name, f) in rec.static_tire_forces {
        statics.set_item(name, f)?;
    }
    d.set_item("static_tire_forces", statics)?;
    let cars = PyDict::new(py);
    for (name, x) in rec.car_offsets {
        cars.set_item(name, x)?;
    }
    d.set_item("car_offsets", cars)?;
    d.set_item("front_station", rec.front_station)?;
    d.set_item("tire_offsets", rec.tire_offsets)?;
    d.set_item("speed", rec.speed)?;
    d.set_item("sample_rate", rec.sample_rate)?;
    d.set_item("step", rec.step)?;
    d.set_item("deck_band", rec.deck_band.clone())?;
    Ok(d)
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
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .to_owned()),
        "beam" => Ok(monorail_sim::BeamPreset::embedded_text(name, "name")
            .map_err(PySimError::from)?
            .to_owned()),
        other => Err(PyValueError::new_err(format!(
            "kind: must be one of \"train\", \"beam\", got {other:?}"
        ))),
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
    let train = monorail_vehicle::Train::new(scenario.cars().map_err(PySimError::from)?)
        .map_err(PySimError::from)?;
    let modes = monorail_vehicle::rigid_track_modes(&train, scenario.solver.gravity)
        .map_err(|e| PyValueError::new_err(one_line(&e.to_string())))?;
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

fn track_err(e: monorail_track::TrackError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A one-sided PSD of a beam-surface irregularity, SI: m^2/(rad/m) over Omega in rad/m.
#[pyclass(frozen, skip_from_py_object, name = "Psd", module = "monorail._native")]
#[derive(Clone)]
struct PyPsd {
    inner: monorail_track::Psd,
    name: String,
}

#[pymethods]
impl PyPsd {
    /// A preset by name, with its band (wavelengths, m), unit reading and sidedness.
    #[staticmethod]
    #[pyo3(signature = (name, wavelength_min=0.5, wavelength_max=100.0, unit="cm2", two_sided=false))]
    fn preset(
        name: &str,
        wavelength_min: f64,
        wavelength_max: f64,
        unit: &str,
        two_sided: bool,
    ) -> PyResult<Self> {
        monorail_track::Psd::preset(name).map_err(track_err)?;
        Ok(Self {
            inner: monorail_track::Psd::preset_with(
                name,
                wavelength_min,
                wavelength_max,
                unit,
                two_sided,
            )
            .map_err(track_err)?,
            name: name.to_owned(),
        })
    }

    /// A user table (Omega in rad/m, G in m^2/(rad/m)), interpolated log-log.
    #[staticmethod]
    fn table(omega: Vec<f64>, psd: Vec<f64>) -> PyResult<Self> {
        Ok(Self {
            inner: monorail_track::Psd::table(omega, psd).map_err(track_err)?,
            name: "table".into(),
        })
    }

    /// The band (Omega_l, Omega_u) in rad/m.
    #[getter]
    fn band(&self) -> (f64, f64) {
        self.inner.band()
    }

    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// G(Omega) for an array of Omega (rad/m); 0 outside the band.
    fn evaluate<'py>(&self, py: Python<'py>, omega: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        omega
            .iter()
            .map(|&w| self.inner.eval(w))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        let (lo, hi) = self.inner.band();
        format!("Psd({:?}, band=({lo:.4}, {hi:.4}) rad/m)", self.name)
    }
}

/// Two NumPy arrays, e.g. stations and values.
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Synthesize a profile; returns (s, r) in metres.
#[pyfunction]
#[pyo3(signature = (psd, length, dx, seed, harmonics=2000, jitter=true, scale=1.0))]
#[allow(clippy::too_many_arguments)]
fn irregularity<'py>(
    py: Python<'py>,
    psd: PyRef<'py, PyPsd>,
    length: f64,
    dx: f64,
    seed: u64,
    harmonics: i64,
    jitter: bool,
    scale: f64,
) -> PyResult<ArrayPair<'py>> {
    let p = psd.inner.clone();
    let settings = monorail_track::Synthesis {
        harmonics: usize::try_from(harmonics).unwrap_or(0),
        jitter,
        scale,
    };
    let mut pending: Option<PyErr> = None;
    let prof = no_panic(|| {
        py.detach(|| {
            monorail_track::synthesize_cancellable(
                &p,
                0.0,
                length,
                dx,
                seed,
                settings,
                &mut signal_hook(&mut pending),
            )
        })
        .map_err(track_err)
    })?;
    if let Some(e) = pending {
        return Err(e);
    }
    let Some(prof) = prof else {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "irregularity synthesis cancelled",
        ));
    };
    let s: Vec<f64> = (0..prof.values.len())
        .map(|i| prof.start + i as f64 * prof.dx)
        .collect();
    Ok((s.into_pyarray(py), prof.values.into_pyarray(py)))
}

/// A spatial alignment: plan (curvature, cant) and profile (elevation, grade).
#[pyclass(frozen, name = "Alignment", module = "monorail._native")]
struct PyAlignment {
    plan: monorail_track::HorizontalAlignment,
    profile: monorail_track::VerticalProfile,
}

#[pymethods]
impl PyAlignment {
    /// The paper's compound case (see monorail.track.Alignment.compound).
    #[staticmethod]
    #[pyo3(signature = (radius, transition_length, arc_length, lead_tangent, exit_tangent,
        grade_before, grade_after, offset_d, vertical_radius, allow_sharp, cant, design_speed,
        smooth_cant_ramp, gravity))]
    #[allow(clippy::too_many_arguments)]
    fn compound(
        radius: f64,
        transition_length: f64,
        arc_length: f64,
        lead_tangent: f64,
        exit_tangent: f64,
        grade_before: f64,
        grade_after: f64,
        offset_d: f64,
        vertical_radius: Option<f64>,
        allow_sharp: bool,
        cant: Option<f64>,
        design_speed: f64,
        smooth_cant_ramp: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        let spec = monorail_track::CompoundSpec {
            radius,
            transition_length,
            arc_length,
            lead_tangent,
            exit_tangent,
            grade_before,
            grade_after,
            offset_d,
            vertical_radius,
            allow_sharp,
            cant,
            design_speed,
            cant_ramp: if smooth_cant_ramp {
                monorail_track::CantRamp::Smooth
            } else {
                monorail_track::CantRamp::Linear
            },
            gravity,
        };
        let (plan, profile) = monorail_track::compound(&spec).map_err(track_err)?;
        Ok(Self { plan, profile })
    }

    fn curvature<'py>(&self, py: Python<'py>, s: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        s.iter()
            .map(|&x| self.plan.curvature(x))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    fn cant<'py>(&self, py: Python<'py>, s: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        s.iter()
            .map(|&x| self.plan.cant(x))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    fn elevation<'py>(&self, py: Python<'py>, s: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        s.iter()
            .map(|&x| self.profile.elevation(x))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    fn grade<'py>(&self, py: Python<'py>, s: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        s.iter()
            .map(|&x| self.profile.grade(x))
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    /// Plan coordinates (x, y, heading) at stations s.
    fn plan<'py>(&self, py: Python<'py>, s: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = s
            .iter()
            .flat_map(|&x| {
                let p = self.plan.point(x);
                [p.x, p.y, p.heading]
            })
            .collect();
        v.into_pyarray(py)
    }
    /// Named stations: ZH, HY, YH, HZ, SCP (m).
    fn points(&self) -> std::collections::BTreeMap<String, f64> {
        let mut m = self.plan.points().clone();
        m.extend(self.profile.points().iter().map(|(k, v)| (k.clone(), *v)));
        m
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySection>()?;
    m.add_class::<PySpan>()?;
    m.add(
        "DEFAULT_STEP",
        monorail_sim::scenario::SolverSection::DEFAULT_STEP,
    )?;
    m.add_function(wrap_pyfunction!(moving_force, m)?)?;
    m.add_function(wrap_pyfunction!(moving_sprung_mass, m)?)?;
    m.add_function(wrap_pyfunction!(zhai_critical_omega_h, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_default, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_validate, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_alignment, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset_text, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_modes, m)?)?;
    m.add_class::<PyPsd>()?;
    m.add_class::<PyAlignment>()?;
    m.add_function(wrap_pyfunction!(irregularity, m)?)?;
    eval::register(m)?;
    batch::register(m)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
