//! The embedded beam presets (the TOML files under `crates/monorail-sim/presets`).

use std::collections::BTreeMap;

use monorail_beam::Section;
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
        include_str!("../../presets/chongqing-22m.toml"),
    ),
    ("z206-25", include_str!("../../presets/z206-25.toml")),
    ("y210-40", include_str!("../../presets/y210-40.toml")),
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
