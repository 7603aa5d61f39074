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

/// A `[irregularity.<surface>]` table as written: `psd` absent means the surface's own
/// preset, so a partial table keeps the defaults of its own surface.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RawSurfaceSection {
    enabled: bool,
    psd: Option<String>,
    table: Vec<[f64; 2]>,
    scale: f64,
    independent: f64,
    wavelength_min: f64,
    wavelength_max: f64,
    unit: String,
    two_sided: bool,
}

impl Default for RawSurfaceSection {
    fn default() -> Self {
        let d = SurfaceSection::default();
        Self {
            enabled: d.enabled,
            psd: None,
            table: d.table,
            scale: d.scale,
            independent: d.independent,
            wavelength_min: d.wavelength_min,
            wavelength_max: d.wavelength_max,
            unit: d.unit,
            two_sided: d.two_sided,
        }
    }
}

impl RawSurfaceSection {
    fn on(self, surface: &str) -> SurfaceSection {
        SurfaceSection {
            enabled: self.enabled,
            psd: self.psd.unwrap_or_else(|| surface.into()),
            table: self.table,
            scale: self.scale,
            independent: self.independent,
            wavelength_min: self.wavelength_min,
            wavelength_max: self.wavelength_max,
            unit: self.unit,
            two_sided: self.two_sided,
        }
    }
}

/// `[irregularity]` as written (see [`RawSurfaceSection`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIrregularitySection {
    enabled: Option<bool>,
    seed: Option<u64>,
    dx: Option<f64>,
    harmonics: Option<usize>,
    taper_length: Option<f64>,
    running: Option<RawSurfaceSection>,
    guide: Option<RawSurfaceSection>,
    stabilizing: Option<RawSurfaceSection>,
}

impl From<RawIrregularitySection> for IrregularitySection {
    fn from(r: RawIrregularitySection) -> Self {
        let d = Self::default();
        let surface = |raw: Option<RawSurfaceSection>, own: SurfaceSection, name: &str| {
            raw.map_or(own, |raw| raw.on(name))
        };
        Self {
            enabled: r.enabled.unwrap_or(d.enabled),
            seed: r.seed.unwrap_or(d.seed),
            dx: r.dx.unwrap_or(d.dx),
            harmonics: r.harmonics.unwrap_or(d.harmonics),
            taper_length: r.taper_length.unwrap_or(d.taper_length),
            running: surface(r.running, d.running, "running"),
            guide: surface(r.guide, d.guide, "guide"),
            stabilizing: surface(r.stabilizing, d.stabilizing, "stabilizing"),
        }
    }
}

/// `[irregularity]`: beam-surface irregularities, seeded. A partial surface table keeps the
/// defaults of its own surface (its own PSD preset).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "RawIrregularitySection")]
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
    /// The grid the irregularities were synthesized on (for other seeds' realizations).
    pub irregularity_grid: Grid,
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

/// Largest scenario or preset file read (bytes).
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// Bounds of the run's size (docs/user-guide.md, Validation): at most 5e7 time steps, 1e4 s
/// of simulated time and 2e9 harmonic evaluations of irregularity synthesis.
pub const MAX_STEPS: f64 = 5e7;
pub const MAX_T_END: f64 = 1e4;
pub const MAX_SYNTHESIS: f64 = 2e9;
/// The shortest record the comfort indices resolve (s): their band, 0.5-40 Hz, needs a line
/// spacing below 39.5 Hz and eight samples; 0.1 s leaves margin for both.
pub const MIN_T_END: f64 = 0.1;
/// The lowest recording rate the comfort indices accept (Hz): twice the band's 40 Hz.
pub const MIN_OUTPUT_RATE: f64 = 80.0;
const MIN_DT: f64 = 1e-7;
const MIN_SPEED_KMH: f64 = 0.1;
const MIN_GRAVITY: f64 = 1.0;
const MIN_DX: f64 = 1e-4;
const MAX_SPAN: f64 = 100.0;
const MAX_LENGTH: f64 = monorail_track::MAX_LENGTH;
const MIN_VERTICAL_RADIUS: f64 = 10.0;
const MAX_VERTICAL_RADIUS: f64 = 1e6;
const MAX_ITEMS: usize = 1000;

/// Refuse subnormal numbers anywhere in the scenario (`path` names the field).
fn no_subnormals(v: &serde_json::Value, path: &str) -> Result<(), SimError> {
    use serde_json::Value;
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64()
                && x != 0.0
                && x.abs() < f64::MIN_POSITIVE
                && n.is_f64()
            {
                return Err(SimError::invalid(
                    path,
                    "0 or of magnitude >= 2.2e-308 (not subnormal)",
                    x,
                ));
            }
            Ok(())
        }
        Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, x)| no_subnormals(x, &format!("{path}[{i}]"))),
        Value::Object(m) => m.iter().try_for_each(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            no_subnormals(x, &p)
        }),
        _ => Ok(()),
    }
}

/// The text of a regular file of at most [`MAX_FILE_BYTES`]; FIFOs, devices and directories
/// are refused without being opened for reading (a FIFO would block, `/dev/zero` never ends).
pub fn read_regular_file(path: &str) -> Result<String, String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| format!("{path:?} ({e})"))?;
    if !meta.is_file() {
        return Err(format!("{path:?} (not a regular file)"));
    }
    if meta.len() > MAX_FILE_BYTES as u64 {
        return Err(format!("{path:?} ({} bytes)", meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("{path:?} ({e})"))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{path:?} ({e})"))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(format!("{path:?} (more than {MAX_FILE_BYTES} bytes)"));
    }
    String::from_utf8(bytes).map_err(|_| format!("{path:?} (not UTF-8 text)"))
}

/// A TOML error's message without its echo of the document.
fn toml_message(e: &toml::de::Error) -> String {
    let m = e.message().trim();
    m.lines().next().unwrap_or(m).to_owned()
}

/// "line L, column C" of a TOML error in `text`.
fn toml_place(e: &toml::de::Error, text: &str) -> String {
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}")
        }
        None => "unknown position".into(),
    }
}

/// A serde_json error without its " at line L column C" (of our own serialization).
fn strip_position(e: &serde_json::Error) -> String {
    let m = e.to_string();
    match m.rfind(" at line ") {
        Some(i) => m[..i].to_owned(),
        None => m,
    }
}

/// The first field of `doc` that does not deserialize, with serde's reason: each path is
/// tried alone (every other field at its default), from the sections down to the leaves and
/// array items.
fn locate(doc: &serde_json::Value) -> Option<SimError> {
    use serde_json::Value;
    fn fails(path: &[PathStep], leaf: &Value) -> Option<String> {
        let mut v = leaf.clone();
        for step in path.iter().rev() {
            v = match step {
                PathStep::Key(k) => {
                    let mut m = serde_json::Map::new();
                    m.insert(k.clone(), v);
                    Value::Object(m)
                }
                PathStep::Index(_) => Value::Array(vec![v]),
            };
        }
        Scenario::deserialize(&v).err().map(|e| e.to_string())
    }
    fn name(path: &[PathStep]) -> String {
        // A key is the user's text: a long one is cut, so the message stays one short line
        // with the reason still in it.
        let key = |k: &str| {
            if k.chars().count() > 40 {
                format!("{}...", k.chars().take(37).collect::<String>())
            } else {
                k.to_owned()
            }
        };
        let mut out = String::new();
        for step in path {
            match step {
                PathStep::Key(k) if out.is_empty() => out.push_str(&key(k)),
                PathStep::Key(k) => {
                    out.push('.');
                    out.push_str(&key(k));
                }
                PathStep::Index(i) => out.push_str(&format!("[{i}]")),
            }
        }
        out
    }
    // A child is the culprit when it fails alone, unless what fails is a missing sibling
    // (removed to try the child alone); with no culprit the parent itself is reported.
    fn walk(path: &mut Vec<PathStep>, v: &Value, reason: &str) -> SimError {
        let sibling_missing = |r: &str| match v {
            Value::Object(m) => r
                .split_once("missing field `")
                .and_then(|(_, rest)| rest.split_once('`'))
                .is_some_and(|(missing, _)| m.contains_key(missing)),
            _ => false,
        };
        let children: Vec<(PathStep, &Value)> = match v {
            Value::Object(m) if !m.keys().any(|k| k.starts_with("$__")) => m
                .iter()
                .map(|(k, c)| (PathStep::Key(k.clone()), c))
                .collect(),
            Value::Array(a) if !path.is_empty() => a
                .iter()
                .enumerate()
                .map(|(i, c)| (PathStep::Index(i), c))
                .collect(),
            _ => Vec::new(),
        };
        for (step, child) in children {
            path.push(step);
            if let Some(r) = fails(path, child).filter(|r| !sibling_missing(r)) {
                return walk(path, child, &r);
            }
            path.pop();
        }
        SimError::Schema {
            field: if path.is_empty() {
                "scenario".into()
            } else {
                name(path)
            },
            reason: short(reason),
        }
    }
    if !doc.is_object() {
        return Some(SimError::invalid(
            "scenario",
            "a table of sections",
            doc.to_string(),
        ));
    }
    let reason = Scenario::deserialize(doc).err()?.to_string();
    Some(walk(&mut Vec::new(), doc, &reason))
}

/// A reason on one line and at most 300 characters (serde lists every expected key), any
/// quoted input in it cut to 60 characters.
fn short(reason: &str) -> String {
    let first = reason.lines().next().unwrap_or("").trim();
    let mut line = String::with_capacity(first.len().min(400));
    for (i, part) in first.split('"').enumerate() {
        if i > 0 {
            line.push('"');
        }
        if i % 2 == 1 && part.chars().count() > 60 {
            line.extend(part.chars().take(57));
            line.push_str("...");
        } else {
            line.push_str(part);
        }
    }
    if line.chars().count() <= 300 {
        line
    } else {
        format!("{}...", line.chars().take(297).collect::<String>())
    }
}

/// Tables where the schema has tables: serde would also read a struct from a sequence of its
/// fields in order, which no user means.
fn tables_where_tables(doc: &serde_json::Value) -> Result<(), SimError> {
    use serde_json::Value;
    let table = |v: &Value, field: &str| -> Result<(), SimError> {
        match v {
            Value::Object(_) => Ok(()),
            other => Err(SimError::Schema {
                field: field.into(),
                reason: short(&format!(
                    "invalid type: {}, expected a table of fields",
                    match other {
                        Value::Array(_) => "sequence".to_owned(),
                        _ => other.to_string(),
                    }
                )),
            }),
        }
    };
    let Value::Object(root) = doc else {
        return Ok(()); // reported by `locate`
    };
    for (name, section) in root {
        if !matches!(section, Value::Array(_)) {
            continue; // other types are reported by `locate`
        }
        table(section, name)?;
    }
    if let Some(Value::Object(ir)) = root.get("irregularity") {
        for name in ["running", "guide", "stabilizing"] {
            if let Some(v @ Value::Array(_)) = ir.get(name) {
                table(v, &format!("irregularity.{name}"))?;
            }
        }
    }
    if let Some(Value::Object(a)) = root.get("alignment")
        && let Some(Value::Array(items)) = a.get("slope_changes")
    {
        for (i, v) in items.iter().enumerate() {
            if let Value::Array(_) = v {
                table(v, &format!("alignment.slope_changes[{i}]"))?;
            }
        }
    }
    Ok(())
}

enum PathStep {
    Key(String),
    Index(usize),
}

impl Scenario {
    /// Parse TOML; unknown keys are errors. Every error is one line naming the field path.
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        check(
            text.len() <= MAX_FILE_BYTES,
            "scenario",
            "at most 1 MB of TOML",
            format!("{} bytes", text.len()),
        )?;
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            SimError::invalid(
                "scenario",
                "valid TOML",
                format!("{} ({})", toml_message(&e), toml_place(&e, text)),
            )
        })?;
        let value = toml::Value::Table(table);
        tables_where_tables(&serde_json::to_value(&value).unwrap_or(serde_json::Value::Null))?;
        let s = match Self::deserialize(value.clone()) {
            Ok(s) => s,
            Err(e) => {
                // Find the field on a JSON copy of the document (NaN and datetimes aside, the
                // same tree), deserializing one path at a time.
                let json = serde_json::to_value(&value).unwrap_or(serde_json::Value::Null);
                return Err(locate(&json).unwrap_or_else(|| {
                    SimError::invalid("scenario", "a scenario of the schema", e.message())
                }));
            }
        };
        s.validate()?;
        Ok(s)
    }

    /// Serialize to TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serializes")
    }

    /// Parse JSON (the Python dict form); unknown keys are errors. Every error is one line
    /// naming the field path.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            SimError::invalid(
                "scenario",
                "a dict of the scenario schema",
                strip_position(&e),
            )
        })?;
        tables_where_tables(&value)?;
        let s = match Self::deserialize(&value) {
            Ok(s) => s,
            Err(e) => {
                return Err(locate(&value).unwrap_or_else(|| {
                    SimError::invalid("scenario", "a dict of the scenario schema", e)
                }));
            }
        };
        s.validate()?;
        Ok(s)
    }

    /// Serialize to JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a scenario always serializes")
    }

    /// Check every field; errors name the field path and the allowed range. The scalar
    /// ranges come first (so a derived check never blames another field), then what the
    /// fields build, then the size of the run.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_ranges()?;
        self.validate_model()?;
        self.validate_work()?;
        Ok(())
    }

    /// The range of every scalar field, independent of the others; no subnormal numbers.
    fn validate_ranges(&self) -> Result<(), SimError> {
        no_subnormals(&serde_json::to_value(self).unwrap_or_default(), "")?;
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
        check(dt >= MIN_DT, "solver.dt", ">= 1e-7 (s)", dt)?;
        check(
            s.output_rate.is_finite()
                && s.output_rate > 0.0
                && s.output_rate <= 1.0 / dt * (1.0 + 1e-9),
            "solver.output_rate",
            &format!("> 0 and <= 1/dt = {} (Hz)", 1.0 / dt),
            s.output_rate,
        )?;
        check(
            s.output_rate >= MIN_OUTPUT_RATE,
            "solver.output_rate",
            ">= 80 (Hz; the comfort indices' band reaches 40 Hz)",
            s.output_rate,
        )?;
        check(
            s.gravity.is_finite() && (MIN_GRAVITY..=20.0).contains(&s.gravity),
            "solver.gravity",
            "in [1, 20] (m/s^2; the train rests on its tires and the tire indices are relative \
             to their static forces)",
            s.gravity,
        )?;
        if let Some(te) = s.t_end {
            check(
                te.is_finite() && te > 0.0 && te <= MAX_T_END,
                "solver.t_end",
                "> 0 and <= 1e4 (s)",
                te,
            )?;
        }
        let t = &self.train;
        check(
            t.speed_kmh.is_finite() && t.speed_kmh > 0.0 && t.speed_kmh <= 200.0,
            "train.speed_kmh",
            "> 0 and <= 200",
            t.speed_kmh,
        )?;
        // Creep forces scale with 1 / speed: a crawl would make them (and the explicit
        // stability limit) unbounded.
        check(
            t.speed_kmh >= MIN_SPEED_KMH,
            "train.speed_kmh",
            ">= 0.1 (km/h)",
            t.speed_kmh,
        )?;
        if let Some(v) = self.alignment.design_speed_kmh {
            check(
                v.is_finite() && (MIN_SPEED_KMH..=200.0).contains(&v),
                "alignment.design_speed_kmh",
                "in [0.1, 200] (km/h)",
                v,
            )?;
        }
        let r = &self.route;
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
        if let Some(l) = r.span_length {
            check(
                l.is_finite() && l <= MAX_SPAN,
                "route.span_length",
                "<= 100 (m)",
                l,
            )?;
        }
        for (field, v) in [("route.approach", r.approach), ("route.exit", r.exit)] {
            check(
                v.is_finite() && (0.0..=MAX_LENGTH).contains(&v),
                field,
                "in [0, 1e5] (m)",
                v,
            )?;
        }
        let a = &self.alignment;
        if a.kind == "compound" {
            for (field, v) in [
                ("alignment.transition_length", a.transition_length),
                ("alignment.arc_length", a.arc_length),
                ("alignment.lead_tangent", a.lead_tangent),
                ("alignment.exit_tangent", a.exit_tangent),
            ] {
                check(
                    v.is_finite() && (0.01..=MAX_LENGTH).contains(&v),
                    field,
                    "finite and > 0, in [0.01, 1e5] (m)",
                    v,
                )?;
            }
            // The slope-changing point on the alignment: its station lead_tangent - D within
            // [0, the alignment's length].
            let total = a.lead_tangent + 2.0 * a.transition_length + a.arc_length + a.exit_tangent;
            check(
                a.offset_d.is_finite()
                    && a.offset_d <= a.lead_tangent
                    && a.offset_d >= a.lead_tangent - total,
                "alignment.offset_d",
                &format!(
                    "in [{}, {}] (m; the slope-changing point on the alignment)",
                    a.lead_tangent - total,
                    a.lead_tangent
                ),
                a.offset_d,
            )?;
        }
        check(
            a.vertical_radius.is_finite() && a.vertical_radius > 0.0,
            "alignment.vertical_radius",
            "> 0 (m)",
            a.vertical_radius,
        )?;
        check(
            (MIN_VERTICAL_RADIUS..=MAX_VERTICAL_RADIUS).contains(&a.vertical_radius),
            "alignment.vertical_radius",
            "in [10, 1e6] (m)",
            a.vertical_radius,
        )?;
        check(
            a.elements.len() <= MAX_ITEMS,
            "alignment.elements",
            "at most 1000 elements",
            a.elements.len(),
        )?;
        check(
            a.slope_changes.len() <= MAX_ITEMS,
            "alignment.slope_changes",
            "at most 1000 slope changes",
            a.slope_changes.len(),
        )?;
        for (i, c) in a.slope_changes.iter().enumerate() {
            check(
                c.station.is_finite() && c.station.abs() <= 1e6,
                &format!("alignment.slope_changes[{i}].station"),
                "in [-1e6, 1e6] (m)",
                c.station,
            )?;
            if let Some(radius) = c.radius {
                check(
                    radius.is_finite()
                        && (MIN_VERTICAL_RADIUS..=MAX_VERTICAL_RADIUS).contains(&radius),
                    &format!("alignment.slope_changes[{i}].radius"),
                    "in [10, 1e6] (m)",
                    radius,
                )?;
            }
        }
        let ir = &self.irregularity;
        if ir.enabled {
            check(
                (1..=100_000).contains(&ir.harmonics),
                "irregularity.harmonics",
                "in [1, 100000]",
                ir.harmonics,
            )?;
            check(
                ir.dx.is_finite() && ir.dx >= MIN_DX,
                "irregularity.dx",
                ">= 1e-4 (m)",
                ir.dx,
            )?;
            check(
                ir.taper_length.is_finite() && (0.01..=MAX_LENGTH).contains(&ir.taper_length),
                "irregularity.taper_length",
                "> 0, in [0.01, 1e5] (m)",
                ir.taper_length,
            )?;
            for (name, sf) in [
                ("running", &ir.running),
                ("guide", &ir.guide),
                ("stabilizing", &ir.stabilizing),
            ] {
                if !sf.enabled {
                    continue;
                }
                let field = |f: &str| format!("irregularity.{name}.{f}");
                check(
                    sf.scale.is_finite() && (0.0..=100.0).contains(&sf.scale),
                    &field("scale"),
                    "in [0, 100]",
                    sf.scale,
                )?;
                check(
                    sf.independent.is_finite() && (0.0..=1.0).contains(&sf.independent),
                    &field("independent"),
                    "in [0, 1]",
                    sf.independent,
                )?;
                if sf.psd != "table" {
                    for (f, v) in [
                        ("wavelength_min", sf.wavelength_min),
                        ("wavelength_max", sf.wavelength_max),
                    ] {
                        check(
                            v.is_finite() && (0.01..=1e4).contains(&v),
                            &field(f),
                            "in [0.01, 1e4] (m)",
                            v,
                        )?;
                    }
                }
                check(
                    sf.table.len() <= 10_000,
                    &field("table"),
                    "at most 10000 rows",
                    sf.table.len(),
                )?;
                for (i, row) in sf.table.iter().enumerate() {
                    check(
                        row[0].is_finite() && (1e-4..=1e4).contains(&row[0]),
                        &format!("irregularity.{name}.table[{i}][0]"),
                        "in [1e-4, 1e4] (Omega, rad/m)",
                        row[0],
                    )?;
                    check(
                        row[1].is_finite() && (1e-30..=1.0).contains(&row[1]),
                        &format!("irregularity.{name}.table[{i}][1]"),
                        "in [1e-30, 1] (G, m^2/(rad/m))",
                        row[1],
                    )?;
                }
            }
        }
        Ok(())
    }

    /// The end time of the run (s): `solver.t_end`, or when the whole train has run
    /// `route.exit` past the last span; and the train's length (m).
    fn run_time_and_train_length(&self) -> Result<(f64, f64, bool), SimError> {
        let cars = self.cars()?;
        let train_length: f64 = cars.iter().map(|c| c.length).sum();
        let beam = BeamPreset::embedded(&self.route.beam, "route.beam")?;
        let r = &self.route;
        let span = r.span_length.unwrap_or(beam.span_length);
        let route_end = r.approach + r.n_spans as f64 * span;
        let speed = self.train.speed_kmh / 3.6;
        Ok(match self.solver.t_end {
            Some(t) => (t, train_length, true),
            None => (
                (route_end + r.exit + train_length) / speed,
                train_length,
                false,
            ),
        })
    }

    /// The size of the run, bounded before anything starts: time steps, the irregularity
    /// grid and its synthesis, and one Sperling segment of record.
    fn validate_work(&self) -> Result<(), SimError> {
        let (t_end, train_length, given) = self.run_time_and_train_length()?;
        if !given {
            check(
                t_end <= MAX_T_END,
                "solver.t_end",
                &format!(
                    "<= 1e4 (s) (the default, when the train has left the route at \
                     train.speed_kmh = {} km/h; set solver.t_end or raise the speed)",
                    self.train.speed_kmh
                ),
                t_end,
            )?;
        }
        check(
            t_end >= MIN_T_END,
            "solver.t_end",
            ">= 0.1 (s; the comfort indices need a record resolving their 0.5-40 Hz band)",
            t_end,
        )?;
        let s = &self.solver;
        // With the automatic explicit step (dt not given, Zhai) the run's step may be smaller
        // than this one; the run checks its own count again.
        let dt = s.step();
        let steps = (t_end / dt).ceil();
        check(
            steps <= MAX_STEPS,
            "solver.dt",
            &format!(
                ">= t_end / 5e7 = {:.3e} s (at most 5e7 steps over t_end = {t_end} s)",
                t_end / MAX_STEPS
            ),
            dt,
        )?;
        let ir = &self.irregularity;
        let surfaces = [&ir.running, &ir.guide, &ir.stabilizing];
        let profiles: f64 = surfaces
            .iter()
            .filter(|sf| ir.enabled && sf.enabled)
            .map(|sf| if sf.independent > 0.0 { 3.0 } else { 1.0 })
            .sum();
        if profiles > 0.0 {
            let speed = self.train.speed_kmh / 3.6;
            let length = train_length + speed * t_end + 2.0;
            let samples = (length / ir.dx).ceil() + 1.0;
            check(
                samples <= monorail_track::irregularity::MAX_SAMPLES as f64,
                "irregularity.dx",
                &format!(
                    ">= {:.3e} m (at most 5e7 samples over the {length:.0} m the train runs)",
                    length / monorail_track::irregularity::MAX_SAMPLES as f64
                ),
                ir.dx,
            )?;
            let work = profiles * ir.harmonics as f64 * samples;
            check(
                work <= MAX_SYNTHESIS,
                "irregularity.harmonics",
                &format!(
                    "<= {} here (harmonics times {samples} samples times {profiles} profiles \
                     <= 2e9; or raise irregularity.dx)",
                    (MAX_SYNTHESIS / (profiles * samples)).floor()
                ),
                ir.harmonics,
            )?;
        }
        Ok(())
    }

    /// What the fields build: presets, vehicle, alignment and irregularity specs.
    fn validate_model(&self) -> Result<(), SimError> {
        // The scalar ranges (speed, spans, modes, approach, exit) were checked by
        // `validate_ranges`, which runs first.
        let t = &self.train;
        t.load_case.parse::<LoadCase>().map_err(|_| {
            SimError::invalid(
                "train.load_case",
                "one of \"AW0\", \"AW2\", \"AW3\"",
                format!("{:?}", t.load_case),
            )
        })?;
        let preset = self.train_preset()?;
        if preset.formation.is_empty() {
            return Err(SimError::invalid(
                "train.formation",
                "at least one car",
                "[]",
            ));
        }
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
                let field = "train.preset_file";
                let text = read_regular_file(path).map_err(|why| {
                    SimError::invalid(field, "a readable TOML file of at most 1 MB", why)
                })?;
                // Syntax and schema errors in one line, without the file's lines.
                let table: toml::Table = toml::from_str(&text).map_err(|e| {
                    SimError::invalid(
                        field,
                        "a train preset in TOML",
                        format!("{path:?}: {} ({})", toml_message(&e), toml_place(&e, &text)),
                    )
                })?;
                TrainPreset::deserialize(toml::Value::Table(table)).map_err(|e| {
                    SimError::invalid(
                        field,
                        "a train preset of the preset schema",
                        format!("{path:?}: {}", short(e.message())),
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
        if a.kind != "compound" {
            // The compound case's fields mean nothing for another kind: a value other than
            // the default was meant for something this kind ignores, so refuse it rather
            // than run without it.
            let d = AlignmentSection::default();
            for (field, unchanged) in [
                ("radius", a.radius == d.radius),
                (
                    "transition_length",
                    a.transition_length == d.transition_length,
                ),
                ("arc_length", a.arc_length == d.arc_length),
                ("lead_tangent", a.lead_tangent == d.lead_tangent),
                ("exit_tangent", a.exit_tangent == d.exit_tangent),
                (
                    "grade_before_percent",
                    a.grade_before_percent == d.grade_before_percent,
                ),
                (
                    "grade_after_percent",
                    a.grade_after_percent == d.grade_after_percent,
                ),
                ("offset_d", a.offset_d == d.offset_d),
                ("cant_percent", a.cant_percent.is_none()),
                ("design_speed_kmh", a.design_speed_kmh.is_none()),
            ] {
                check(
                    unchanged,
                    &format!("alignment.{field}"),
                    &format!("given only with kind = \"compound\" (kind is {:?})", a.kind),
                    "a value",
                )?;
            }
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
        self.build_cancellable(&mut || false)
    }

    /// [`Scenario::build`], asking `cancel()` at least every 50 ms of irregularity synthesis
    /// whether to stop ([`SimError::Cancelled`] at t = 0 when it said so).
    pub fn build_cancellable(
        &self,
        cancel: &mut dyn FnMut() -> bool,
    ) -> Result<BuiltScenario, SimError> {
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
        // Every k-th step is recorded with k rounded down, so the recorded rate is at least
        // `output_rate` (the indices' band up to 40 Hz needs 80 Hz): 80 Hz at 1 ms records
        // every 12th step (83.3 Hz), not every 13th (76.9 Hz). The tolerance keeps an exact
        // ratio such as 1000 Hz at 1 ms from falling to the integer below by round-off.
        let record_every = ((1.0 / (self.solver.output_rate * dt) + 1e-9).floor() as usize).max(1);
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
        let irregularity =
            TrackIrregularity::generate_cancellable(&self.surface_specs()?, grid, ir.seed, cancel)
                .map_err(SimError::invalid_from)?
                .ok_or(SimError::Cancelled { t: 0.0 })?;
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
            irregularity_grid: grid,
        })
    }

    /// The built model's track with the irregularities of another seed: the same plan,
    /// profile, spectra and grid, realized from `seed` (what `irregularity.seed = seed` would
    /// build). `cancel` is asked as in [`Scenario::build_cancellable`].
    pub fn track_for_seed(
        &self,
        built: &BuiltScenario,
        seed: u64,
        cancel: &mut dyn FnMut() -> bool,
    ) -> Result<Arc<Track>, SimError> {
        let irregularity = TrackIrregularity::generate_cancellable(
            &self.surface_specs()?,
            built.irregularity_grid,
            seed,
            cancel,
        )
        .map_err(SimError::invalid_from)?
        .ok_or(SimError::Cancelled { t: 0.0 })?;
        Ok(Arc::new(Track {
            plan: built.track.plan.clone(),
            profile: built.track.profile.clone(),
            irregularity,
        }))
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
    fn a_partial_surface_table_keeps_its_own_surface_defaults() {
        let s = Scenario::from_toml("[irregularity.guide]\nscale = 2\n").unwrap();
        assert_eq!(s.irregularity.guide.psd, "guide");
        assert_eq!(s.irregularity.guide.scale, 2.0);
        assert_eq!(s.irregularity.stabilizing.psd, "stabilizing");
        let s = Scenario::from_json(r#"{"irregularity": {"stabilizing": {"independent": 0.5}}}"#)
            .unwrap();
        assert_eq!(s.irregularity.stabilizing.psd, "stabilizing");
        assert_eq!(
            s.irregularity.running,
            Scenario::default().irregularity.running
        );
    }

    #[test]
    fn sizes_and_ranges_are_refused_before_the_run_naming_the_field() {
        for (toml, field) in [
            // The step count would saturate and the sample count wrap.
            (
                "[solver]\ndt = 1e-4\nt_end = 1e300\noutput_rate = 10000\n[irregularity]\nenabled = false\n",
                "solver.t_end: ",
            ),
            ("[solver]\ndt = 1e-12\n", "solver.dt: "),
            ("[solver]\ndt = 5e-324\n", "solver.dt: "),
            ("[solver]\nt_end = 9000\ndt = 1e-4\n", "solver.dt: "),
            ("[solver]\nt_end = 1e9\n", "solver.t_end: "),
            ("[solver]\nt_end = 0.01\n", "solver.t_end: "),
            ("[solver]\ngravity = 0\n", "solver.gravity: "),
            ("[solver]\ngravity = nan\n", "solver.gravity: "),
            ("[solver]\noutput_rate = 50\n", "solver.output_rate: "),
            ("[train]\nspeed_kmh = 0.1\n", "solver.t_end: "),
            ("[train]\nspeed_kmh = 1e-3\n", "train.speed_kmh: "),
            (
                "[alignment]\nlead_tangent = 1e9\n",
                "alignment.lead_tangent: ",
            ),
            ("[alignment]\noffset_d = 1e308\n", "alignment.offset_d: "),
            // Fields another kind would ignore.
            (
                "[alignment]\nkind = \"straight\"\ncant_percent = 10\n",
                "alignment.cant_percent: must be given only with kind = \"compound\"",
            ),
            (
                "[alignment]\nkind = \"straight\"\ndesign_speed_kmh = 80\n",
                "alignment.design_speed_kmh: ",
            ),
            (
                "[alignment]\nkind = \"custom\"\nradius = 300\n[[alignment.elements]]\ntype = \"tangent\"\nlength = 100\n",
                "alignment.radius: ",
            ),
            (
                "[alignment]\nvertical_radius = 1e308\n",
                "alignment.vertical_radius: ",
            ),
            ("[route]\nspan_length = 1e308\n", "route.span_length: "),
            (
                "[irregularity]\nharmonics = 100000\n",
                "irregularity.harmonics: ",
            ),
            ("[irregularity]\ndx = 5e-324\n", "irregularity.dx: "),
            ("[irregularity]\ndx = 1e-6\n", "irregularity.dx: "),
            (
                "[irregularity.running]\nwavelength_min = 1e-300\n",
                "irregularity.running.wavelength_min: ",
            ),
            (
                "[train]\nspeed_kmh = \"fast\"\n",
                "train.speed_kmh: invalid type",
            ),
            ("[solver]\ncolour = 1\n", "solver.colour: unknown field"),
            ("[solver\n", "scenario: must be valid TOML"),
            (
                "[alignment]\nkind = \"custom\"\nelements = [{type = \"arc\", length = 5}]\n",
                "alignment.elements[0]: missing field `radius`",
            ),
        ] {
            let e = err(toml);
            assert!(e.starts_with(field), "{toml:?}: {e}");
            assert!(!e.contains('\n') && e.len() < 400, "{e}");
        }
        // A huge key is named cut short, with the reason kept.
        let e = err(&format!("[solver]\n{} = 1\n", "k".repeat(900_000)));
        assert!(
            e.starts_with("solver.kkk") && e.contains("unknown field") && e.len() < 400,
            "{}",
            &e[..e.len().min(500)]
        );
        // A huge value is echoed cut short.
        let e = err(&format!(
            "[train]\nload_case = \"{}\"\n",
            "x".repeat(1_000_000)
        ));
        assert!(
            e.starts_with("train.load_case: ") && e.len() < 300,
            "{}",
            e.len()
        );
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_preset_file_must_be_a_small_regular_file() {
        let e = err("[train]\npreset_file = \"/dev/zero\"\n");
        assert!(e.starts_with("train.preset_file: ") && e.contains("not a regular file"));
        let dir = std::env::temp_dir().join(format!("monorail-preset-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("notes.toml");
        std::fs::write(&p, "secret line\n").unwrap();
        let e = err(&format!(
            "[train]\npreset_file = {:?}\n",
            p.to_str().unwrap()
        ));
        assert!(
            e.starts_with("train.preset_file: ") && !e.contains("secret"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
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
