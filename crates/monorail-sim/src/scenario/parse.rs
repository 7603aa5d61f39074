//! Reading a scenario: TOML or JSON text to [`Scenario`], every error one line naming the
//! field path (serde's error located by trying one path at a time), and the files a
//! scenario names (regular files of at most [`MAX_FILE_BYTES`]).

use monorail_vehicle::TrainPreset;
use serde::Deserialize;

use super::field::{Field, Scalar};
use super::fields::field_docs;
use super::{Scenario, ValidScenario};
use crate::error::SimError;

/// Largest scenario or preset file read (bytes).
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// The row of the field table of a field's path (`irregularity.guide.scale` is the row of
/// `irregularity.<surface>.scale`, `alignment.elements[2].radius` of
/// `alignment.elements[].radius`).
fn row_of(path: &str) -> Option<&'static Field> {
    let mut generic = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                generic.push_str("[]");
            }
            ']' => in_index = false,
            _ if in_index => {}
            _ => generic.push(c),
        }
    }
    let generic = ["running", "guide", "stabilizing"]
        .iter()
        .find_map(|s| {
            generic
                .strip_prefix(&format!("irregularity.{s}."))
                .map(|rest| format!("irregularity.<surface>.{rest}"))
        })
        .unwrap_or(generic);
    field_docs().iter().find(|f| f.path == generic)
}

/// Refuse subnormal numbers anywhere in the scenario (`path` names the field): by the
/// field's own range when it excludes the value, else as subnormal, offering 0 only where
/// the field's ranges hold it.
pub(super) fn no_subnormals(v: &serde_json::Value, path: &str) -> Result<(), SimError> {
    use serde_json::Value;
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64()
                && x != 0.0
                && x.abs() < f64::MIN_POSITIVE
                && n.is_f64()
            {
                let row = row_of(path);
                if let Some(f) = row {
                    f.check_at(path, x)?;
                }
                // 0 is offered only where the field's ranges are known to hold it (a
                // condition checked in code may refuse it).
                let zero_allowed = row.is_some_and(|f| {
                    f.also.is_empty()
                        && !f.ranges().is_empty()
                        && f.ranges().iter().all(|r| 0.0.within(r))
                });
                let allowed = if zero_allowed {
                    "0 or of magnitude >= 2.2e-308 (not subnormal)"
                } else {
                    "of magnitude >= 2.2e-308 (not subnormal)"
                };
                return Err(SimError::invalid(path, allowed, x));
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
pub(super) fn toml_message(e: &toml::de::Error) -> String {
    let m = e.message().trim();
    m.lines().next().unwrap_or(m).to_owned()
}

/// "line L, column C" of a TOML error in `text`.
pub(super) fn toml_place(e: &toml::de::Error, text: &str) -> String {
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
pub(super) fn short(reason: &str) -> String {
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
    /// The scenario is validated ([`Scenario::validate`]).
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        ValidScenario::from_toml(text).map(ValidScenario::into_scenario)
    }

    /// Serialize to TOML.
    pub fn to_toml(&self) -> String {
        if self.route.girders.is_empty() {
            return toml::to_string(self).expect("a scenario always serializes");
        }
        // The long form of the route stands alone, so the file reads back: beside girders a
        // file's `n_spans` is refused even at its default.
        let mut doc = toml::Value::try_from(self).expect("a scenario always serializes");
        if let Some(route) = doc.get_mut("route").and_then(toml::Value::as_table_mut) {
            route.remove("n_spans");
        }
        toml::to_string(&doc).expect("a scenario always serializes")
    }

    /// Parse JSON (the Python dict form); unknown keys are errors. Every error is one line
    /// naming the field path. The scenario is validated ([`Scenario::validate`]).
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        ValidScenario::from_json(text).map(ValidScenario::into_scenario)
    }

    /// Serialize to JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a scenario always serializes")
    }
}

impl ValidScenario {
    /// [`Scenario::from_toml`], keeping what validation built. Relative profile files
    /// (`irregularity.<surface>.file`) are read from the working directory.
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        parse_toml(text)?.validate()
    }

    /// [`Scenario::from_json`], keeping what validation built.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        parse_json(text)?.validate()
    }

    /// A TOML scenario file of at most [`MAX_FILE_BYTES`], its relative profile files read
    /// from its directory ([`Scenario::resolve_files`]).
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, SimError> {
        let shown = path.display().to_string();
        let text = read_regular_file(&shown).map_err(|why| {
            SimError::invalid("scenario", "a readable TOML file of at most 1 MB", why)
        })?;
        let base = path.parent().unwrap_or(std::path::Path::new(""));
        Self::from_toml_reading(&text, Some(base), &mut super::no_netcdf)
    }

    /// [`ValidScenario::from_toml`], relative profile files joined to `base` when given
    /// (the scenario file's directory), NetCDF ones read by `read_netcdf`.
    pub fn from_toml_reading(
        text: &str,
        base: Option<&std::path::Path>,
        read_netcdf: super::ProfileReader,
    ) -> Result<Self, SimError> {
        let mut scenario = parse_toml(text)?;
        if let Some(base) = base {
            scenario.resolve_files(base);
        }
        scenario.validate_reading(read_netcdf)
    }

    /// [`ValidScenario::from_json`], NetCDF profile files read by `read_netcdf`.
    pub fn from_json_reading(
        text: &str,
        read_netcdf: super::ProfileReader,
    ) -> Result<Self, SimError> {
        parse_json(text)?.validate_reading(read_netcdf)
    }
}

/// A TOML scenario read against the schema, not yet validated.
fn parse_toml(text: &str) -> Result<Scenario, SimError> {
    if text.len() > MAX_FILE_BYTES {
        return Err(SimError::invalid(
            "scenario",
            "at most 1 MB of TOML",
            format!("{} bytes", text.len()),
        ));
    }
    let table: toml::Table = toml::from_str(text).map_err(|e| {
        SimError::invalid(
            "scenario",
            "valid TOML",
            format!("{} ({})", toml_message(&e), toml_place(&e, text)),
        )
    })?;
    let value = toml::Value::Table(table);
    // Errors are found on a JSON copy of the document (NaN and datetimes aside, the same
    // tree), deserializing one path at a time.
    let json = || serde_json::to_value(&value).unwrap_or(serde_json::Value::Null);
    tables_where_tables(&json())?;
    if let Some(route) = value.get("route").and_then(toml::Value::as_table) {
        super::girders::one_form_in_document(route)?;
    }
    Scenario::deserialize(value.clone()).map_err(|e| {
        // NaN and infinities have no JSON spelling (the copy holds null there): an integer
        // field given one is named here, as the Python dict form names it.
        non_finite(&value, "")
            .or_else(|| locate(&json()))
            .unwrap_or_else(|| {
                SimError::invalid("scenario", "a scenario of the schema", e.message())
            })
    })
}

/// The first NaN or infinity of a TOML document, as an error naming its field.
fn non_finite(v: &toml::Value, path: &str) -> Option<SimError> {
    use toml::Value;
    let child = |key: String| {
        if path.is_empty() {
            key
        } else {
            format!("{path}.{key}")
        }
    };
    match v {
        Value::Float(x) if !x.is_finite() => Some(SimError::invalid(path, "a finite number", x)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| non_finite(x, &format!("{path}[{i}]"))),
        Value::Table(t) => t.iter().find_map(|(k, x)| non_finite(x, &child(k.clone()))),
        _ => None,
    }
}

/// A JSON scenario read against the schema, not yet validated.
fn parse_json(text: &str) -> Result<Scenario, SimError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        SimError::invalid(
            "scenario",
            "a dict of the scenario schema",
            strip_position(&e),
        )
    })?;
    tables_where_tables(&value)?;
    Scenario::deserialize(&value).map_err(|e| {
        locate(&value)
            .unwrap_or_else(|| SimError::invalid("scenario", "a dict of the scenario schema", e))
    })
}

/// A train preset file of the user's (`train.preset_file`): syntax and schema errors in
/// one line, without the file's lines.
pub(super) fn train_preset_file(path: &str) -> Result<TrainPreset, SimError> {
    let field = "train.preset_file";
    let text = read_regular_file(path)
        .map_err(|why| SimError::invalid(field, "a readable TOML file of at most 1 MB", why))?;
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
    })
}
