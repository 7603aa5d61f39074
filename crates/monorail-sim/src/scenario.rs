//! The scenario: everything a run needs, in one validated schema (TOML or JSON), with the
//! embedded beam presets. km/h exists only here (`train.speed_kmh`); everything built from a
//! scenario is SI.

use std::collections::BTreeMap;
use std::sync::Arc;

use monorail_beam::{Route, Section, Span, Theory};
use monorail_integrate::Method;
use monorail_track::{
    CantRamp, CompoundSpec, Element, Grid, HorizontalAlignment, Psd, SlopeChange, SurfaceSpec,
    Track, TrackError, TrackIrregularity, VerticalProfile,
};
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
    /// Fixed time step (s), in (0, 0.01]; `None`: [`SolverSection::DEFAULT_STEP`], chosen by
    /// the step-size study of `docs/performance.md`.
    pub dt: Option<f64>,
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
            dt: None,
            output_rate: 1000.0,
            gravity: 9.81,
            t_end: None,
        }
    }
}

impl SolverSection {
    /// The default step (s) of every integrator. With the beam's modal blocks advanced exactly
    /// (explicit) or implicitly, no mode above the indices' band limits it: at 1 ms every car
    /// index is within 0.1 % of its dt -> 0 value for both integrators and the beam's mid-span
    /// acceleration within 2 % in the band that deck-acceleration checks use, and the record
    /// keeps its 1 kHz rate.
    pub const DEFAULT_STEP: f64 = 1e-3;

    /// The step of the run (s): `dt`, or the default.
    pub fn step(&self) -> f64 {
        self.dt.unwrap_or(Self::DEFAULT_STEP)
    }
}

/// The optional channel groups of `[output]`, beyond the default channels.
pub const OUTPUT_GROUPS: [&str; 3] = ["displacement", "roll", "suspension_force"];

/// `[output]`: which optional channel groups to record (none by default).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSection {
    /// Any of [`OUTPUT_GROUPS`], each at most once: `"displacement"` (every body's lateral,
    /// bounce, pitch and yaw from its rest pose on the track), `"roll"` (every body's roll,
    /// from the cant and in total), `"suspension_force"` (every suspension connection's
    /// dynamic force).
    pub channels: Vec<String>,
}

/// An element of a custom horizontal alignment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum ElementSection {
    /// Straight (m).
    Tangent { length: f64 },
    /// Clothoid transition between its neighbours (m).
    Clothoid { length: f64 },
    /// Circular arc: signed radius (m, > 0 left-hand), superelevation (%, > 0 raises the
    /// outer side; default: balance at the design speed, capped at 12 %).
    Arc {
        length: f64,
        radius: f64,
        cant_percent: Option<f64>,
    },
}

/// A slope-changing point of a custom profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlopeChangeSection {
    /// Station (m).
    pub station: f64,
    /// Grade after it (%).
    pub grade_percent: f64,
    /// Vertical-curve radius (m); default `alignment.vertical_radius`.
    pub radius: Option<f64>,
    /// A sharp change (no vertical curve); needs `alignment.allow_sharp_slope_change`.
    #[serde(default)]
    pub sharp: bool,
}

/// `[alignment]`: the line's plan and profile, from station 0 (the train's front at t = 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AlignmentSection {
    /// `"compound"` (the paper's curve with a slope change at D from ZH), `"straight"`
    /// (level tangent), or `"custom"` (`elements` and `slope_changes`).
    pub kind: String,
    /// Compound: signed curve radius (m), |R| in [10, 1e5], > 0 left-hand.
    pub radius: f64,
    /// Compound: clothoid length (m) at each end of the arc, > 0.
    pub transition_length: f64,
    /// Compound: arc length (m), > 0.
    pub arc_length: f64,
    /// Compound: tangent before ZH and after HZ (m), > 0.
    pub lead_tangent: f64,
    pub exit_tangent: f64,
    /// Compound: grades before and after the slope-changing point (%), in [-10, 10].
    pub grade_before_percent: f64,
    pub grade_after_percent: f64,
    /// Compound: D = station of ZH - station of the slope-changing point (m); D < 0: after ZH.
    pub offset_d: f64,
    /// Compound: superelevation on the arc (%, > 0 raises the outer side), in [-20, 20];
    /// default: balance at `design_speed_kmh`, capped at 12 %.
    pub cant_percent: Option<f64>,
    /// Speed the default superelevation balances (km/h); default `train.speed_kmh`.
    pub design_speed_kmh: Option<f64>,
    /// Vertical-curve radius (m), > 0.
    pub vertical_radius: f64,
    /// Allow slope changes without a vertical curve (compound: makes its change sharp).
    pub allow_sharp_slope_change: bool,
    /// `"linear"` or `"smooth"` (half-cosine) cant ramp along transitions.
    pub cant_ramp: String,
    /// Custom: elements from station 0.
    pub elements: Vec<ElementSection>,
    /// Custom: grade at station 0 (%), and the slope changes in ascending stations.
    pub initial_grade_percent: f64,
    pub slope_changes: Vec<SlopeChangeSection>,
    /// Custom: allow direct junctions of different curvature.
    pub allow_curvature_jumps: bool,
}

impl Default for AlignmentSection {
    fn default() -> Self {
        Self {
            kind: "compound".into(),
            radius: 100.0,
            transition_length: 30.0,
            arc_length: 60.0,
            lead_tangent: 60.0,
            exit_tangent: 40.0,
            grade_before_percent: 0.0,
            grade_after_percent: 6.0,
            offset_d: 0.0,
            cant_percent: None,
            design_speed_kmh: None,
            vertical_radius: 1000.0,
            allow_sharp_slope_change: false,
            cant_ramp: "linear".into(),
            elements: Vec::new(),
            initial_grade_percent: 0.0,
            slope_changes: Vec::new(),
            allow_curvature_jumps: false,
        }
    }
}

/// One surface of `[irregularity]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceSection {
    pub enabled: bool,
    /// A PSD preset (`"running"`, `"guide"`, `"stabilizing"`, `"fra6-vertical"`,
    /// `"fra6-lateral"`) or `"table"` (then `table`).
    pub psd: String,
    /// `[[Omega (rad/m), G (m^2/(rad/m))], ...]`, Omega ascending, for `psd = "table"`.
    pub table: Vec<[f64; 2]>,
    /// Multiplies the profile, in [0, 100].
    pub scale: f64,
    /// Share of the variance independent per side, in [0, 1].
    pub independent: f64,
    /// Wavelength band of a preset (m), 0 < min < max.
    pub wavelength_min: f64,
    pub wavelength_max: f64,
    /// Unit a preset's numbers are read in: `"cm2"` (cm^2/(rad/m), the reading of Table 1
    /// that docs/parameters.md explains) or `"m2"`.
    pub unit: String,
    /// The preset's numbers are a two-sided PSD (the one-sided one is twice as large).
    pub two_sided: bool,
}

impl SurfaceSection {
    fn preset(psd: &str) -> Self {
        Self {
            enabled: true,
            psd: psd.into(),
            table: Vec::new(),
            scale: 1.0,
            independent: 0.0,
            wavelength_min: 0.5,
            wavelength_max: 100.0,
            unit: "cm2".into(),
            two_sided: false,
        }
    }
}

impl Default for SurfaceSection {
    fn default() -> Self {
        Self::preset("running")
    }
}

/// `[irregularity]`: beam-surface irregularities, seeded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrregularitySection {
    pub enabled: bool,
    /// Seed of every profile, in [0, 2^63).
    pub seed: u64,
    /// Grid step (m), > 0 and <= half the band's shortest wavelength.
    pub dx: f64,
    /// Harmonics per profile, in [1, 100000].
    pub harmonics: usize,
    /// Profiles start at station 0 and reach full amplitude over this length (m), > 0.
    pub taper_length: f64,
    pub running: SurfaceSection,
    pub guide: SurfaceSection,
    pub stabilizing: SurfaceSection,
}

impl Default for IrregularitySection {
    fn default() -> Self {
        Self {
            enabled: true,
            seed: 1,
            dx: 0.05,
            harmonics: 2000,
            taper_length: 10.0,
            running: SurfaceSection::preset("running"),
            guide: SurfaceSection::preset("guide"),
            stabilizing: SurfaceSection::preset("stabilizing"),
        }
    }
}

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub train: TrainSection,
    pub route: RouteSection,
    pub alignment: AlignmentSection,
    pub irregularity: IrregularitySection,
    pub solver: SolverSection,
    pub output: OutputSection,
}

/// What a scenario builds: the model, ready to run.
pub struct BuiltScenario {
    pub train: Train,
    pub route: Route,
    pub track: Arc<Track>,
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
        self.plan_and_profile()?;
        self.surface_specs()?;
        let ir = &self.irregularity;
        check(
            ir.seed <= i64::MAX as u64,
            "irregularity.seed",
            "in [0, 2^63)",
            ir.seed,
        )?;
        check(
            (1..=100_000).contains(&ir.harmonics),
            "irregularity.harmonics",
            "in [1, 100000]",
            ir.harmonics,
        )?;
        check(
            ir.dx.is_finite() && ir.dx > 0.0,
            "irregularity.dx",
            "> 0 (m)",
            ir.dx,
        )?;
        check(
            ir.taper_length.is_finite() && ir.taper_length > 0.0,
            "irregularity.taper_length",
            "> 0 (m)",
            ir.taper_length,
        )?;
        let s = &self.solver;
        Method::from_name(&s.integrator).map_err(|_| {
            SimError::invalid(
                "solver.integrator",
                "one of \"zhai\", \"newmark\", \"generalized_alpha\"",
                format!("{:?}", s.integrator),
            )
        })?;
        let dt = s.step();
        check(
            dt.is_finite() && dt > 0.0 && dt <= 0.01,
            "solver.dt",
            "> 0 and <= 0.01 (s)",
            dt,
        )?;
        check(
            s.output_rate.is_finite()
                && s.output_rate > 0.0
                && s.output_rate <= 1.0 / dt * (1.0 + 1e-9),
            "solver.output_rate",
            &format!("> 0 and <= 1/dt = {} (Hz)", 1.0 / dt),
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
        let groups = &self.output.channels;
        for (i, g) in groups.iter().enumerate() {
            check(
                OUTPUT_GROUPS.contains(&g.as_str()) && !groups[..i].contains(g),
                &format!("output.channels[{i}]"),
                &format!("one of {OUTPUT_GROUPS:?}, each at most once"),
                format!("{g:?}"),
            )?;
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

    /// The plan and profile `[alignment]` describes (SI inside, from station 0).
    pub fn plan_and_profile(&self) -> Result<(HorizontalAlignment, VerticalProfile), SimError> {
        let a = &self.alignment;
        let grade = |field: &str, g: f64| -> Result<f64, SimError> {
            check(
                g.is_finite() && g.abs() <= 10.0,
                field,
                "in [-10, 10] (%)",
                g,
            )?;
            Ok(g / 100.0)
        };
        let cant_of = |field: &str, pct: Option<f64>, radius: f64| -> Result<f64, SimError> {
            match pct {
                Some(c) => {
                    check(
                        c.is_finite() && c.abs() <= 20.0,
                        field,
                        "in [-20, 20] (%)",
                        c,
                    )?;
                    // Positive superelevation raises the outer side: cant < 0 on a left curve.
                    Ok(-radius.signum() * (c / 100.0).atan())
                }
                None => {
                    let v = a.design_speed_kmh.unwrap_or(self.train.speed_kmh);
                    check(
                        v.is_finite() && v > 0.0 && v <= 200.0,
                        "alignment.design_speed_kmh",
                        "> 0 and <= 200 (km/h)",
                        v,
                    )?;
                    Ok(monorail_track::balance_cant(
                        v / 3.6,
                        1.0 / radius,
                        self.solver.gravity,
                    ))
                }
            }
        };
        let ramp = match a.cant_ramp.as_str() {
            "linear" => CantRamp::Linear,
            "smooth" => CantRamp::Smooth,
            other => {
                return Err(SimError::invalid(
                    "alignment.cant_ramp",
                    "one of \"linear\", \"smooth\"",
                    format!("{other:?}"),
                ));
            }
        };
        check(
            a.vertical_radius.is_finite() && a.vertical_radius > 0.0,
            "alignment.vertical_radius",
            "> 0 (m)",
            a.vertical_radius,
        )?;
        let custom_only = |what: &str, empty: bool| {
            check(
                empty,
                &format!("alignment.{what}"),
                "given only with kind = \"custom\"",
                "a value",
            )
        };
        let track = |e: TrackError| SimError::invalid_from(e);
        match a.kind.as_str() {
            "compound" | "straight" => {
                custom_only("elements", a.elements.is_empty())?;
                custom_only("slope_changes", a.slope_changes.is_empty())?;
            }
            _ => {}
        }
        match a.kind.as_str() {
            "straight" => Ok((
                HorizontalAlignment::new(0.0, &[Element::Tangent { length: 1.0 }], ramp, false)
                    .map_err(track)?,
                VerticalProfile::new(0.0, 0.0, 0.0, &[], false).map_err(track)?,
            )),
            "compound" => {
                check(
                    a.radius.is_finite() && a.radius.abs() >= 10.0 && a.radius.abs() <= 1e5,
                    "alignment.radius",
                    "with |radius| in [10, 1e5] (m; > 0 left-hand, < 0 right-hand)",
                    a.radius,
                )?;
                let spec = CompoundSpec {
                    radius: a.radius,
                    transition_length: a.transition_length,
                    arc_length: a.arc_length,
                    lead_tangent: a.lead_tangent,
                    exit_tangent: a.exit_tangent,
                    grade_before: grade("alignment.grade_before_percent", a.grade_before_percent)?,
                    grade_after: grade("alignment.grade_after_percent", a.grade_after_percent)?,
                    offset_d: a.offset_d,
                    vertical_radius: (!a.allow_sharp_slope_change).then_some(a.vertical_radius),
                    allow_sharp: a.allow_sharp_slope_change,
                    cant: Some(cant_of("alignment.cant_percent", a.cant_percent, a.radius)?),
                    design_speed: self.train.speed_kmh / 3.6,
                    cant_ramp: ramp,
                    gravity: self.solver.gravity,
                };
                monorail_track::compound(&spec).map_err(track)
            }
            "custom" => {
                check(
                    !a.elements.is_empty(),
                    "alignment.elements",
                    "at least one element for kind = \"custom\"",
                    "none",
                )?;
                let mut elements = Vec::with_capacity(a.elements.len());
                for (i, e) in a.elements.iter().enumerate() {
                    elements.push(match *e {
                        ElementSection::Tangent { length } => Element::Tangent { length },
                        ElementSection::Clothoid { length } => Element::Clothoid { length },
                        ElementSection::Arc {
                            length,
                            radius,
                            cant_percent,
                        } => {
                            let field = format!("alignment.elements[{i}].radius");
                            check(
                                radius.is_finite() && radius.abs() >= 10.0 && radius.abs() <= 1e5,
                                &field,
                                "with |radius| in [10, 1e5] (m; > 0 left-hand, < 0 right-hand)",
                                radius,
                            )?;
                            let cant = cant_of(
                                &format!("alignment.elements[{i}].cant_percent"),
                                cant_percent,
                                radius,
                            )?;
                            Element::Arc {
                                length,
                                radius,
                                cant,
                            }
                        }
                    });
                }
                let plan = HorizontalAlignment::new(0.0, &elements, ramp, a.allow_curvature_jumps)
                    .map_err(track)?;
                let mut changes = Vec::with_capacity(a.slope_changes.len());
                for (i, c) in a.slope_changes.iter().enumerate() {
                    let field = format!("alignment.slope_changes[{i}]");
                    if c.sharp {
                        check(
                            a.allow_sharp_slope_change,
                            &format!("{field}.sharp"),
                            "false unless alignment.allow_sharp_slope_change = true",
                            true,
                        )?;
                    }
                    changes.push(SlopeChange {
                        station: c.station,
                        grade_after: grade(&format!("{field}.grade_percent"), c.grade_percent)?,
                        radius: (!c.sharp).then_some(c.radius.unwrap_or(a.vertical_radius)),
                    });
                }
                let profile = VerticalProfile::new(
                    0.0,
                    0.0,
                    grade("alignment.initial_grade_percent", a.initial_grade_percent)?,
                    &changes,
                    a.allow_sharp_slope_change,
                )
                .map_err(track)?;
                Ok((plan, profile))
            }
            other => Err(SimError::invalid(
                "alignment.kind",
                "one of \"compound\", \"straight\", \"custom\"",
                format!("{other:?}"),
            )),
        }
    }

    /// The surface specs of `[irregularity]` (none when disabled).
    pub fn surface_specs(&self) -> Result<[Option<SurfaceSpec>; 3], SimError> {
        let ir = &self.irregularity;
        let one = |name: &str, s: &SurfaceSection| -> Result<Option<SurfaceSpec>, SimError> {
            if !(ir.enabled && s.enabled) {
                return Ok(None);
            }
            let field = format!("irregularity.{name}");
            let psd = if s.psd == "table" {
                let (w, g): (Vec<f64>, Vec<f64>) = s.table.iter().map(|r| (r[0], r[1])).unzip();
                Psd::table(w, g).map_err(|e| SimError::invalid_from(e.within(&field)))?
            } else {
                check(
                    s.table.is_empty(),
                    &format!("{field}.table"),
                    "given only with psd = \"table\"",
                    "a table",
                )?;
                Psd::preset(&s.psd).map_err(|_| {
                    SimError::invalid(
                        &format!("{field}.psd"),
                        "one of \"running\", \"guide\", \"stabilizing\", \"fra6-vertical\", \
                         \"fra6-lateral\", \"table\"",
                        format!("{:?}", s.psd),
                    )
                })?;
                Psd::preset_with(
                    &s.psd,
                    s.wavelength_min,
                    s.wavelength_max,
                    &s.unit,
                    s.two_sided,
                )
                .map_err(|e| SimError::invalid_from(e.within(&field)))?
            };
            check(
                s.scale.is_finite() && (0.0..=100.0).contains(&s.scale),
                &format!("{field}.scale"),
                "in [0, 100]",
                s.scale,
            )?;
            check(
                s.independent.is_finite() && (0.0..=1.0).contains(&s.independent),
                &format!("{field}.independent"),
                "in [0, 1]",
                s.independent,
            )?;
            if !(ir.dx.is_finite() && ir.dx > 0.0 && ir.dx <= std::f64::consts::PI / psd.band().1) {
                return Err(SimError::invalid(
                    "irregularity.dx",
                    &format!(
                        "> 0 and <= pi / Omega_max = {:.4} m (two samples per shortest \
                         wavelength of irregularity.{name})",
                        std::f64::consts::PI / psd.band().1
                    ),
                    ir.dx,
                ));
            }
            Ok(Some(SurfaceSpec {
                psd,
                scale: s.scale,
                independent: s.independent,
            }))
        };
        Ok([
            one("running", &ir.running)?,
            one("guide", &ir.guide)?,
            one("stabilizing", &ir.stabilizing)?,
        ])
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
        let dt = self.solver.step();
        let record_every = ((1.0 / (self.solver.output_rate * dt)).round() as usize).max(1);
        let train_length: f64 = train.cars().iter().map(|c| c.length).sum();
        let t_end = self
            .solver
            .t_end
            .unwrap_or((route.end() + self.route.exit + train_length) / speed);
        let (plan, profile) = self.plan_and_profile()?;
        let ir = &self.irregularity;
        // Every tire's station over the run, with a metre to spare at each end.
        let grid = Grid {
            start: -train_length - 1.0,
            length: train_length + speed * t_end + 2.0,
            dx: ir.dx,
            harmonics: ir.harmonics,
            taper_start: 0.0,
            taper_length: ir.taper_length,
        };
        let irregularity = TrackIrregularity::generate(&self.surface_specs()?, grid, ir.seed)
            .map_err(SimError::invalid_from)?;
        let track = Arc::new(Track {
            plan,
            profile,
            irregularity,
        });
        Ok(BuiltScenario {
            train,
            route,
            track,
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
    fn output_groups_are_named_with_their_index() {
        assert_eq!(Scenario::default().output.channels, Vec::<String>::new());
        let ok =
            Scenario::from_toml("[output]\nchannels = [\"roll\", \"displacement\"]\n").unwrap();
        assert_eq!(ok.output.channels, ["roll", "displacement"]);
        assert_eq!(
            err("[output]\nchannels = [\"roll\", \"forces\"]\n"),
            "output.channels[1]: must be one of [\"displacement\", \"roll\", \"suspension_force\"], \
             each at most once, got \"forces\""
        );
        assert!(
            err("[output]\nchannels = [\"roll\", \"roll\"]\n").starts_with("output.channels[1]:")
        );
        assert!(err("[output]\nextra = 1\n").contains("unknown field `extra`"));
    }

    fn err(toml: &str) -> String {
        Scenario::from_toml(toml).unwrap_err().to_string()
    }

    #[test]
    fn alignment_and_irregularity_errors_name_the_field_and_range() {
        assert_eq!(
            err("[alignment]\nvertical_radius = 0\n"),
            "alignment.vertical_radius: must be > 0 (m), got 0"
        );
        assert!(
            err("[alignment]\ntransition_length = -1\n")
                .starts_with("alignment.transition_length: must be finite and > 0")
        );
        assert_eq!(
            err("[alignment]\ngrade_after_percent = 12\n"),
            "alignment.grade_after_percent: must be in [-10, 10] (%), got 12"
        );
        assert!(err("[alignment]\nradius = 5\n").starts_with("alignment.radius: must be"));
        assert!(
            err("[alignment]\nkind = \"spiral\"\n").starts_with("alignment.kind: must be one of")
        );
        // A tangent straight into an arc: the jump is named with its station.
        let e = err(
            "[alignment]\nkind = \"custom\"\nelements = [{type = \"tangent\", length = 50}, \
             {type = \"arc\", length = 40, radius = 200}, {type = \"clothoid\", length = 20}, \
             {type = \"tangent\", length = 10}]\n",
        );
        assert!(
            e.starts_with("alignment.elements[1]: must be continuous in curvature at station 50 m"),
            "{e}"
        );
        // ... unless explicitly allowed.
        let ok = "[alignment]\nkind = \"custom\"\nallow_curvature_jumps = true\nelements = \
                  [{type = \"tangent\", length = 50}, {type = \"arc\", length = 40, radius = 200}, \
                  {type = \"tangent\", length = 10}]\n";
        Scenario::from_toml(ok).unwrap();
        assert!(
            err(
                "[alignment]\nkind = \"custom\"\nelements = [{type = \"tangent\", length = 5}]\n\
                     slope_changes = [{station = 2, grade_percent = 3, sharp = true}]\n"
            )
            .starts_with("alignment.slope_changes[0].sharp: must be false unless")
        );
        assert!(
            err("[alignment]\nelements = [{type = \"tangent\", length = 5}]\n")
                .starts_with("alignment.elements: must be given only with kind = \"custom\"")
        );
        assert!(
            err("[irregularity.guide]\npsd = \"rough\"\n")
                .starts_with("irregularity.guide.psd: must be one of")
        );
        assert!(
            err("[irregularity]\ndx = 0.5\n").starts_with("irregularity.dx: must be > 0 and <=")
        );
        assert!(
            err("[irregularity.running]\nindependent = 2\n")
                .starts_with("irregularity.running.independent: must be in [0, 1]")
        );
        assert!(
            err("[irregularity.running]\nscale = -1\n")
                .starts_with("irregularity.running.scale: must be in [0, 100]")
        );
        // Irregularities off: the surface settings are not checked.
        Scenario::from_toml("[irregularity]\nenabled = false\ndx = 0.01\n").unwrap();
    }

    #[test]
    fn the_default_is_the_papers_compound_case() {
        let s = Scenario::default();
        let (plan, profile) = s.plan_and_profile().unwrap();
        let zh = plan.points()["ZH"];
        assert_eq!(profile.points()["SCP"], zh); // D = 0
        let hy = plan.points()["HY"];
        assert!((plan.curvature(hy + 1.0) - 0.01).abs() < 1e-15); // R = 100 m, left
        assert!((profile.grade(zh + 100.0) - 0.06).abs() < 1e-15);
        assert!(s.irregularity.enabled);
        assert_eq!(s.train.speed_kmh, 40.0);
        assert_eq!(s.cars().unwrap().len(), 6);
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
