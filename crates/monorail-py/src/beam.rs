//! Bindings of a single span (its section, its modal model and the moving-load benchmarks)
//! and of a continuous girder's modes.

use monorail_sim::beam::{
    Bearings, Direction, Girder, LENGTH_M, Section, SectionOptions, Span, Spectrum, Theory,
};
use monorail_sim::beam_benchmarks::{FORCE_N, SPEED_M_S};
use monorail_sim::integrate::{Method, ZhaiParams, checked_critical_omega_h};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

use crate::errors::{OrRaise, count, invalid, no_panic, parse};

fn method(name: &str) -> PyResult<Method> {
    Method::from_name(name).or_raise()
}

fn arrays<'py>(py: Python<'py>, items: Vec<(&str, Vec<f64>)>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v.into_pyarray(py))?;
    }
    Ok(d)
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
        .or_raise()?;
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
        .or_raise()?;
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
    /// Largest number of modes per direction.
    #[classattr]
    const MAX_MODES: usize = Span::MAX_MODES;

    #[new]
    #[pyo3(signature = (length, section, theory="timoshenko", n_modes=10))]
    fn new(
        length: f64,
        section: PyRef<'_, PySection>,
        theory: &str,
        n_modes: i64,
    ) -> PyResult<Self> {
        let theory: Theory = parse(theory)?;
        let n = count(
            "n_modes",
            n_modes,
            &format!("an integer in [1, {}]", Span::MAX_MODES),
        )?;
        let inner = Span::new(length, section.inner, theory, n).or_raise()?;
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
        self.inner.theory().name()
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
        let f = self.inner.frequencies(d, s).or_raise()?;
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

/// The bearings' fields by name, in the order Python documents them.
const BEARING_FIELDS: [&str; 8] = [
    "vertical_stiffness",
    "vertical_damping",
    "lateral_stiffness",
    "lateral_damping",
    "longitudinal_stiffness",
    "longitudinal_damping",
    "torsional_stiffness",
    "torsional_damping",
];

fn bearing_field<'a>(b: &'a mut Bearings, name: &str) -> Option<&'a mut f64> {
    Some(match name {
        "vertical_stiffness" => &mut b.vertical_stiffness,
        "vertical_damping" => &mut b.vertical_damping,
        "lateral_stiffness" => &mut b.lateral_stiffness,
        "lateral_damping" => &mut b.lateral_damping,
        "longitudinal_stiffness" => &mut b.longitudinal_stiffness,
        "longitudinal_damping" => &mut b.longitudinal_damping,
        "torsional_stiffness" => &mut b.torsional_stiffness,
        "torsional_damping" => &mut b.torsional_damping,
        _ => return None,
    })
}

/// A girder continuous over its inner supports, on bearings, its modes by finite elements.
#[pyclass(frozen, name = "Girder", module = "monorail._native")]
struct PyGirder {
    inner: Girder,
    section: PySection,
}

#[pymethods]
impl PyGirder {
    /// Largest number of modes per direction.
    #[classattr]
    const MAX_MODES: usize = Girder::MAX_MODES;
    /// Largest number of spans.
    #[classattr]
    const MAX_SPANS: usize = Girder::MAX_SPANS;

    /// `bearings`: the fields by name (missing: rigid, undamped).
    #[new]
    #[pyo3(signature = (spans, section, theory="timoshenko", n_modes=10, bearings=None))]
    fn new(
        spans: Vec<f64>,
        section: PyRef<'_, PySection>,
        theory: &str,
        n_modes: i64,
        bearings: Option<HashMap<String, f64>>,
    ) -> PyResult<Self> {
        let theory: Theory = parse(theory)?;
        let n = count(
            "n_modes",
            n_modes,
            &format!("an integer in [1, {}]", Girder::MAX_MODES),
        )?;
        let mut b = Bearings::default();
        for (name, value) in bearings.unwrap_or_default() {
            let field = bearing_field(&mut b, &name).ok_or_else(|| {
                invalid(
                    "bearings",
                    &format!("keys among {}", BEARING_FIELDS.join(", ")),
                    format!("{name:?}"),
                )
            })?;
            *field = value;
        }
        let inner = Girder::new(&spans, section.inner, theory, n, b).or_raise()?;
        Ok(Self {
            inner,
            section: section.clone(),
        })
    }

    #[getter]
    fn spans(&self) -> Vec<f64> {
        self.inner.spans().to_vec()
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
        self.inner.theory().name()
    }
    #[getter]
    fn n_modes(&self) -> usize {
        self.inner.n_modes()
    }
    #[getter]
    fn n_dof(&self) -> usize {
        self.inner.n_dof()
    }
    #[getter]
    fn n_elements(&self) -> usize {
        self.inner.n_elements()
    }
    /// The bearings, every field by name.
    #[getter]
    fn bearings(&self) -> HashMap<String, f64> {
        let mut b = *self.inner.bearings();
        BEARING_FIELDS
            .iter()
            .map(|&name| {
                let value = bearing_field(&mut b, name).map_or(f64::NAN, |v| *v);
                (name.to_owned(), value)
            })
            .collect()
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
        let f = self.inner.frequencies(d, s).or_raise()?;
        Ok(f.into_pyarray(py))
    }

    /// Mass-normalised shape of mode `mode` (1-based) of `direction` at the stations `x`.
    fn mode_shape<'py>(
        &self,
        py: Python<'py>,
        direction: &str,
        mode: i64,
        x: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d: Direction = parse(direction)?;
        let m = count("mode", mode, "an integer >= 1")?;
        let shape = self.inner.mode_shape(d, m, &x).or_raise()?;
        Ok(shape.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Girder(spans={:?}, theory={:?}, n_modes={})",
            self.inner.spans(),
            self.theory(),
            self.inner.n_modes()
        )
    }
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
        py.detach(move || monorail_sim::moving_force(&s, d, force, speed, dt, m, t_end))
            .or_raise()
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
        py.detach(move || {
            monorail_sim::moving_sprung_mass(&s, mass, stiffness, speed, dt, damping, m, gravity)
        })
        .or_raise()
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
    let p = ZhaiParams::new(psi, phi).or_raise()?;
    checked_critical_omega_h(p, damping_ratio).or_raise()
}

/// `value` checked against the core's range of the beam argument `name` (`"length"` of a
/// span, `"force"` and `"speed"` of the moving force), with the core's message: for the
/// closed-form references, which take the same arguments but compute outside the core.
#[pyfunction]
fn check_beam_argument(name: &str, value: f64) -> PyResult<f64> {
    let range = match name {
        "length" => LENGTH_M,
        "force" => FORCE_N,
        "speed" => SPEED_M_S,
        other => {
            return Err(invalid(
                "name",
                "one of \"length\", \"force\", \"speed\"",
                format!("{other:?}"),
            ));
        }
    };
    range.check(name, value).or_raise()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySection>()?;
    m.add_class::<PySpan>()?;
    m.add_class::<PyGirder>()?;
    m.add_function(wrap_pyfunction!(moving_force, m)?)?;
    m.add_function(wrap_pyfunction!(moving_sprung_mass, m)?)?;
    m.add_function(wrap_pyfunction!(zhai_critical_omega_h, m)?)?;
    m.add_function(wrap_pyfunction!(check_beam_argument, m)?)?;
    Ok(())
}
