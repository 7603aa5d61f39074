//! Bindings of `monorail-track`: irregularity spectra and their synthesis, alignments.

use std::path::{Path, PathBuf};

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use monorail_sim::track;
use monorail_sim::track::measured::{Column, MeasuredProfile, ProfileError};

use crate::errors::{OrRaise, count, no_panic, signal_hook};
use crate::scenario::PyValidScenario;

/// A one-sided PSD of a beam-surface irregularity, SI: m^2/(rad/m) over Omega in rad/m.
#[pyclass(frozen, skip_from_py_object, name = "Psd", module = "monorail._native")]
#[derive(Clone)]
struct PyPsd {
    inner: track::Psd,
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
        track::Psd::preset(name).or_raise()?;
        Ok(Self {
            inner: track::Psd::preset_with(name, wavelength_min, wavelength_max, unit, two_sided)
                .or_raise()?,
            name: name.to_owned(),
        })
    }

    /// A user table (Omega in rad/m, G in m^2/(rad/m)), interpolated log-log.
    #[staticmethod]
    fn table(omega: Vec<f64>, psd: Vec<f64>) -> PyResult<Self> {
        Ok(Self {
            inner: track::Psd::table(omega, psd).or_raise()?,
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
pub(crate) type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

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
    let settings = track::Synthesis {
        // The core's range; a negative count is below it, not 0.
        harmonics: count("harmonics", harmonics, &track::harmonics_allowed())?,
        jitter,
        scale,
    };
    let mut pending: Option<PyErr> = None;
    let prof = no_panic(|| {
        py.detach(|| {
            track::synthesize_cancellable(
                &p,
                0.0,
                length,
                dx,
                seed,
                settings,
                &mut signal_hook(&mut pending),
            )
        })
        .or_raise()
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
pub(crate) struct PyAlignment {
    pub(crate) plan: track::HorizontalAlignment,
    pub(crate) profile: track::VerticalProfile,
}

#[pymethods]
impl PyAlignment {
    /// The paper's compound case (see monorail.track.Alignment.compound); the design speed
    /// in km/h, as the user gives it.
    #[staticmethod]
    #[pyo3(signature = (radius, transition_length, arc_length, lead_tangent, exit_tangent,
        grade_before, grade_after, offset_d, vertical_radius, allow_sharp, cant, design_speed_kmh,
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
        design_speed_kmh: f64,
        smooth_cant_ramp: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        let spec = track::CompoundSpec {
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
            design_speed: track::design_speed_of_kmh(design_speed_kmh).or_raise()?,
            cant_ramp: if smooth_cant_ramp {
                track::CantRamp::Smooth
            } else {
                track::CantRamp::Linear
            },
            gravity,
        };
        let (plan, profile) = track::compound(&spec).or_raise()?;
        Ok(Self { plan, profile })
    }

    fn curvature<'py>(&self, py: Python<'py>, s: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        track::check_stations("s", &s).or_raise()?;
        Ok(s.iter()
            .map(|&x| self.plan.curvature(x))
            .collect::<Vec<_>>()
            .into_pyarray(py))
    }
    fn cant<'py>(&self, py: Python<'py>, s: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        track::check_stations("s", &s).or_raise()?;
        Ok(s.iter()
            .map(|&x| self.plan.cant(x))
            .collect::<Vec<_>>()
            .into_pyarray(py))
    }
    fn elevation<'py>(&self, py: Python<'py>, s: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        track::check_stations("s", &s).or_raise()?;
        Ok(s.iter()
            .map(|&x| self.profile.elevation(x))
            .collect::<Vec<_>>()
            .into_pyarray(py))
    }
    fn grade<'py>(&self, py: Python<'py>, s: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        track::check_stations("s", &s).or_raise()?;
        Ok(s.iter()
            .map(|&x| self.profile.grade(x))
            .collect::<Vec<_>>()
            .into_pyarray(py))
    }
    /// Plan coordinates (x, y, heading) at stations s.
    fn plan<'py>(&self, py: Python<'py>, s: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        track::check_stations("s", &s).or_raise()?;
        let v: Vec<f64> = s
            .iter()
            .flat_map(|&x| {
                let p = self.plan.point(x);
                [p.x, p.y, p.heading]
            })
            .collect();
        Ok(v.into_pyarray(py))
    }
    /// Named stations: ZH, HY, YH, HZ, SCP (m).
    fn points(&self) -> std::collections::BTreeMap<String, f64> {
        let mut m = self.plan.points().clone();
        m.extend(self.profile.points().iter().map(|(k, v)| (k.clone(), *v)));
        m
    }
}

/// The superelevation (%, > 0 raises the outer side) of cants (rad) on curves of hands
/// `hand` (+1 left-hand, -1 right-hand), element by element: the track's one conversion.
#[pyfunction]
fn superelevation_percent<'py>(
    py: Python<'py>,
    cant: Vec<f64>,
    hand: Vec<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if cant.len() != hand.len() {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "hand: must have the length of cant ({}), got {}",
            cant.len(),
            hand.len()
        )));
    }
    Ok(cant
        .iter()
        .zip(&hand)
        .map(|(&c, &h)| 100.0 * track::superelevation_of_cant(c, h))
        .collect::<Vec<_>>()
        .into_pyarray(py))
}

/// The reader of NetCDF profile files for a scenario's validation: the package's
/// `monorail.track._netcdf_columns(path)` reads the columns, the core checks them (rows
/// named by their index).
pub(crate) fn netcdf_reader(
    py: Python<'_>,
) -> impl FnMut(&Path) -> Result<MeasuredProfile, ProfileError> + '_ {
    move |path| {
        let file = path.display().to_string();
        type Columns = Vec<(String, Option<String>, Vec<f64>)>;
        let columns: Columns = py
            .import("monorail.track")
            .and_then(|m| m.getattr("_netcdf_columns"))
            .and_then(|read| read.call1((file.as_str(),)))
            .and_then(|c| c.extract())
            .map_err(|e| ProfileError::new(&file, None, e.value(py).to_string()))?;
        let columns = columns
            .into_iter()
            .map(|(name, unit, values)| Column { name, unit, values })
            .collect();
        MeasuredProfile::from_columns(&file, columns, &|i| format!("index {i}"))
    }
}

/// The samples on the run's grid of every surface of the scenario with a profile, by
/// surface name: (station, left, right) in metres, what the run reads.
#[pyfunction]
fn irregularity_samples<'py>(
    py: Python<'py>,
    scenario: &PyValidScenario,
) -> PyResult<Bound<'py, PyDict>> {
    let mut pending: Option<PyErr> = None;
    let samples = no_panic(|| {
        py.detach(|| {
            scenario
                .0
                .irregularity_samples(&mut signal_hook(&mut pending))
        })
        .or_raise()
    });
    if let Some(e) = pending {
        return Err(e);
    }
    let d = PyDict::new(py);
    for (surface, s) in track::Surface::ALL.iter().zip(samples?) {
        if let Some(s) = s {
            d.set_item(
                surface.name(),
                (
                    s.station.into_pyarray(py),
                    s.left.into_pyarray(py),
                    s.right.into_pyarray(py),
                ),
            )?;
        }
    }
    Ok(d)
}

/// Write a profile in the CSV format the scenario's `file` reads, at full precision.
#[pyfunction]
fn write_profile_csv(
    path: PathBuf,
    station: PyReadonlyArray1<'_, f64>,
    left: PyReadonlyArray1<'_, f64>,
    right: PyReadonlyArray1<'_, f64>,
) -> PyResult<()> {
    let slice = |a: &PyReadonlyArray1<'_, f64>| a.as_slice().map(<[f64]>::to_vec);
    let (station, left, right) = (slice(&station)?, slice(&left)?, slice(&right)?);
    track::measured::write_csv(&path, &station, [&left, &right]).map_err(|e| {
        pyo3::exceptions::PyOSError::new_err((
            e.raw_os_error().unwrap_or(0),
            e.to_string(),
            path.display().to_string(),
        ))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPsd>()?;
    m.add_class::<PyAlignment>()?;
    m.add_function(wrap_pyfunction!(irregularity, m)?)?;
    m.add_function(wrap_pyfunction!(irregularity_samples, m)?)?;
    m.add_function(wrap_pyfunction!(write_profile_csv, m)?)?;
    m.add_function(wrap_pyfunction!(superelevation_percent, m)?)?;
    m.add("MAX_HARMONICS", track::MAX_HARMONICS)?;
    Ok(())
}
