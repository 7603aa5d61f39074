//! The scenario: everything a run needs, in one validated schema (TOML or JSON), with the
//! embedded beam presets. km/h exists only here (`train.speed_kmh`); everything built from a
//! scenario is SI.

use std::collections::BTreeMap;

use monorail_beam::{Route, Section, Span, Theory};
use monorail_integrate::Method;
use monorail_vehicle::{LoadCase, Train, TrainPreset};
use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// A beam preset as stored in its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamPreset {
    pub name: String,
    pub description: String,
    pub span_length: f64,
    pub width: f64,
    pub height: f64,
    pub youngs_modulus: f64,
    pub poisson: f64,
    pub density: f64,
    pub damping_ratio: f64,
    pub shear_centre_depth: f64,
    #[serde(default)]
    pub tags: BTreeMap<String, String>,
}

const BEAM_PRESETS: &[(&str, &str)] = &[
    (
        "chongqing-22m",
        include_str!("../presets/chongqing-22m.toml"),
    ),
    ("z206-25", include_str!("../presets/z206-25.toml")),
    ("y210-40", include_str!("../presets/y210-40.toml")),
];

impl BeamPreset {
    /// Names of the embedded beam presets.
    pub fn names() -> Vec<&'static str> {
        BEAM_PRESETS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of an embedded beam preset (with its tags and comments).
    pub fn embedded_text(name: &str, field: &str) -> Result<&'static str, SimError> {
        BEAM_PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| {
                SimError::invalid(
                    field,
                    &format!("one of {:?}", Self::names()),
                    format!("{name:?}"),
                )
            })
    }

    /// An embedded beam preset; `field` names the scenario field that asked for it.
    pub fn embedded(name: &str, field: &str) -> Result<Self, SimError> {
        let text = Self::embedded_text(name, field)?;
        toml::from_str(text).map_err(|e| SimError::invalid(field, "a valid beam preset", e))
    }

    /// The preset's section.
    pub fn section(&self) -> Result<Section, SimError> {
        Ok(Section::rectangle(
            self.width,
            self.height,
            self.youngs_modulus,
            self.poisson,
            self.density,
            self.damping_ratio,
        )?)
    }
}

/// `[train]`: which train, how loaded, how fast.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSection {
    /// Train preset name.
    pub preset: String,
    /// A train preset TOML file of the user's (same format as the embedded ones); replaces
    /// `preset` when given.
    pub preset_file: Option<String>,
    /// `"AW0"`, `"AW2"` or `"AW3"`.
    pub load_case: String,
    /// Number of cars from the front of the preset's formation (default: all).
    pub cars: Option<usize>,
    /// Constant speed (km/h), in (0, 200].
    pub speed_kmh: f64,
}

impl Default for TrainSection {
    fn default() -> Self {
        Self {
            preset: "chongqing-line2".into(),
            preset_file: None,
            load_case: "AW0".into(),
            cars: None,
            speed_kmh: 40.0,
        }
    }
}

/// `[route]`: the spans and the rigid ground around them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RouteSection {
    /// Beam preset name.
    pub beam: String,
    /// Number of identical spans, in [1, 1000].
    pub n_spans: usize,
    /// Span length override (m); default the preset's.
    pub span_length: Option<f64>,
    /// `"timoshenko"` or `"euler"`.
    pub theory: String,
    /// Modes per direction, in [1, 200].
    pub n_modes: usize,
    /// Rigid ground between the train's front at t = 0 and the first span (m), >= 0.
    pub approach: f64,
    /// Rigid ground the whole train runs onto after the last span (m), >= 0.
    pub exit: f64,
}

impl Default for RouteSection {
    fn default() -> Self {
        Self {
            beam: "chongqing-22m".into(),
            n_spans: 10,
            span_length: None,
            theory: "timoshenko".into(),
            n_modes: 10,
            approach: 20.0,
            exit: 10.0,
        }
    }
}

/// `[solver]`: integrator, step and recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSection {
    /// `"zhai"`, `"newmark"` or `"generalized_alpha"`.
    pub integrator: String,
    /// Fixed time step (s), > 0.
    pub dt: f64,
    /// Recorded samples per second (Hz), in (0, 1/dt].
    pub output_rate: f64,
    /// Gravitational acceleration (m/s^2), in [0, 20].
    pub gravity: f64,
    /// End time (s); default when the whole train has run `route.exit` past the last span.
    pub t_end: Option<f64>,
}

impl Default for SolverSection {
    fn default() -> Self {
        Self {
            integrator: "zhai".into(),
            dt: 1e-4,
            output_rate: 1000.0,
            gravity: 9.81,
            t_end: None,
        }
    }
}

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub train: TrainSection,
    pub route: RouteSection,
    pub solver: SolverSection,
}

/// What a scenario builds: the model, ready to run.
pub struct BuiltScenario {
    pub train: Train,
    pub route: Route,
    pub speed: f64,
    pub method: Method,
    pub dt: f64,
    pub record_every: usize,
    pub gravity: f64,
    pub t_end: f64,
    pub shear_centre_depth: f64,
}

fn check(
    ok: bool,
    field: &str,
    allowed: &str,
    got: impl std::fmt::Display,
) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::invalid(field, allowed, got))
    }
}

impl Scenario {
    /// Parse TOML; unknown keys are errors.
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        let s: Self = toml::from_str(text).map_err(|e| {
            SimError::invalid(
                "scenario",
                "valid TOML of the scenario schema",
                e.to_string().trim(),
            )
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Serialize to TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serializes")
    }

    /// Parse JSON (the Python dict form); unknown keys are errors.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        let s: Self = serde_json::from_str(text)
            .map_err(|e| SimError::invalid("scenario", "a dict of the scenario schema", e))?;
        s.validate()?;
        Ok(s)
    }

    /// Serialize to JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a scenario always serializes")
    }

    /// Check every field; errors name the field path and the allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        let t = &self.train;
        check(
            t.speed_kmh.is_finite() && t.speed_kmh > 0.0 && t.speed_kmh <= 200.0,
            "train.speed_kmh",
            "> 0 and <= 200",
            t.speed_kmh,
        )?;
        t.load_case.parse::<LoadCase>().map_err(|_| {
            SimError::invalid(
                "train.load_case",
                "one of \"AW0\", \"AW2\", \"AW3\"",
                format!("{:?}", t.load_case),
            )
        })?;
        let preset = self.train_preset()?;
        if let Some(n) = t.cars {
            let max = preset.formation.len();
            check(
                n >= 1 && n <= max,
                "train.cars",
                &format!("in [1, {max}]"),
                n,
            )?;
        }
        self.cars()?; // every vehicle parameter, with its field path
        let r = &self.route;
        let beam = BeamPreset::embedded(&r.beam, "route.beam")?;
        check(
            (1..=1000).contains(&r.n_spans),
            "route.n_spans",
            "in [1, 1000]",
            r.n_spans,
        )?;
        check(
            (1..=Span::MAX_MODES).contains(&r.n_modes),
            "route.n_modes",
            &format!("in [1, {}]", Span::MAX_MODES),
            r.n_modes,
        )?;
        r.theory.parse::<Theory>().map_err(|_| {
            SimError::invalid(
                "route.theory",
                "one of \"timoshenko\", \"euler\"",
                format!("{:?}", r.theory),
            )
        })?;
        let length = r.span_length.unwrap_or(beam.span_length);
        // A span must hold a whole bogie (its outermost wheels) or contacts would straddle joints
        // from both sides at once.
        let bogie = 2.0
            * preset
                .geometry
                .guide_wheel_x
                .max(preset.geometry.running_tire_x);
        check(
            length.is_finite() && length > bogie,
            "route.span_length",
            &format!("> {bogie} m (longer than a bogie)"),
            length,
        )?;
        check(
            r.approach.is_finite() && r.approach >= 0.0,
            "route.approach",
            ">= 0 (m)",
            r.approach,
        )?;
        check(
            r.exit.is_finite() && r.exit >= 0.0,
            "route.exit",
            ">= 0 (m)",
            r.exit,
        )?;
        let s = &self.solver;
        Method::from_name(&s.integrator).map_err(|_| {
            SimError::invalid(
                "solver.integrator",
                "one of \"zhai\", \"newmark\", \"generalized_alpha\"",
                format!("{:?}", s.integrator),
            )
        })?;
        check(
            s.dt.is_finite() && s.dt > 0.0 && s.dt <= 0.01,
            "solver.dt",
            "> 0 and <= 0.01 (s)",
            s.dt,
        )?;
        check(
            s.output_rate.is_finite()
                && s.output_rate > 0.0
                && s.output_rate <= 1.0 / s.dt * (1.0 + 1e-9),
            "solver.output_rate",
            &format!("> 0 and <= 1/dt = {} (Hz)", 1.0 / s.dt),
            s.output_rate,
        )?;
        check(
            s.gravity.is_finite() && (0.0..=20.0).contains(&s.gravity),
            "solver.gravity",
            "in [0, 20] (m/s^2)",
            s.gravity,
        )?;
        if let Some(te) = s.t_end {
            check(te.is_finite() && te > 0.0, "solver.t_end", "> 0 (s)", te)?;
        }
        Ok(())
    }

    /// The train preset: the user's file if given, else the embedded one.
    pub fn train_preset(&self) -> Result<TrainPreset, SimError> {
        match &self.train.preset_file {
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    SimError::invalid(
                        "train.preset_file",
                        "a readable TOML file",
                        format!("{path:?} ({e})"),
                    )
                })?;
                Ok(TrainPreset::from_toml(path, &text)?)
            }
            None => TrainPreset::embedded(&self.train.preset).map_err(|_| {
                SimError::invalid(
                    "train.preset",
                    &format!("one of {:?}", TrainPreset::names()),
                    format!("{:?}", self.train.preset),
                )
            }),
        }
    }

    /// The validated cars of the scenario's train, front first.
    pub fn cars(&self) -> Result<Vec<monorail_vehicle::CarParams>, SimError> {
        let load: LoadCase = self.train.load_case.parse().map_err(|_| {
            SimError::invalid(
                "train.load_case",
                "one of \"AW0\", \"AW2\", \"AW3\"",
                format!("{:?}", self.train.load_case),
            )
        })?;
        let mut cars = self.train_preset()?.cars(load)?;
        if let Some(n) = self.train.cars {
            cars.truncate(n);
        }
        Ok(cars)
    }

    /// Validate and build the model.
    pub fn build(&self) -> Result<BuiltScenario, SimError> {
        self.validate()?;
        let train = Train::new(self.cars()?)?;
        let beam = BeamPreset::embedded(&self.route.beam, "route.beam")?;
        let section = beam.section()?;
        let theory: Theory = self.route.theory.parse()?;
        let length = self.route.span_length.unwrap_or(beam.span_length);
        let span = Span::new(length, section, theory, self.route.n_modes)?;
        let route = Route::new(vec![span; self.route.n_spans], self.route.approach)?;
        let speed = self.train.speed_kmh / 3.6;
        let dt = self.solver.dt;
        let record_every = ((1.0 / (self.solver.output_rate * dt)).round() as usize).max(1);
        let train_length: f64 = train.cars().iter().map(|c| c.length).sum();
        let t_end = self
            .solver
            .t_end
            .unwrap_or((route.end() + self.route.exit + train_length) / speed);
        Ok(BuiltScenario {
            train,
            route,
            speed,
            method: Method::from_name(&self.solver.integrator)?,
            dt,
            record_every,
            gravity: self.solver.gravity,
            t_end,
            shear_centre_depth: beam.shear_centre_depth,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_toml_and_json() {
        let s = Scenario::default();
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }

    #[test]
    fn bad_fields_are_named_with_their_range() {
        let err = Scenario::from_toml("[train]\nspeed_kmh = -5\n")
            .unwrap_err()
            .to_string();
        assert_eq!(err, "train.speed_kmh: must be > 0 and <= 200, got -5");
        let err = Scenario::from_toml("[route]\nspan_length = 2.0\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("route.span_length: must be > 2.6 m"),
            "{err}"
        );
        let err = Scenario::from_toml("[route]\nbeam = \"nowhere\"\n")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("route.beam: must be one of"), "{err}");
        let err = Scenario::from_toml("[train]\npreset = \"x\"\n")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("train.preset: must be one of"), "{err}");
        let err = Scenario::from_toml("[solver]\ncolour = 1\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("unknown field `colour`"), "{err}");
    }

    #[test]
    fn z206_25_preset_matches_the_measured_frequencies_within_5_percent() {
        // Paper Table 2, measured on Chongqing Line 2: 7.178 Hz vertical, 3.882 Hz lateral.
        let p = BeamPreset::embedded("z206-25", "route.beam").unwrap();
        let span = Span::new(p.span_length, p.section().unwrap(), Theory::Timoshenko, 1).unwrap();
        use monorail_beam::{Direction, Spectrum};
        let fv = span
            .frequencies(Direction::Vertical, Spectrum::Bending)
            .unwrap()[0];
        let fl = span
            .frequencies(Direction::Lateral, Spectrum::Bending)
            .unwrap()[0];
        assert!((fv / 7.178 - 1.0).abs() < 0.05, "{fv}");
        assert!((fl / 3.882 - 1.0).abs() < 0.05, "{fl}");
    }
}
