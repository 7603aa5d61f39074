//! The coupler between adjacent car bodies and the optional inter-car dampers: the preset's
//! `[coupler]` table and its checks. The elements are suspension connections
//! ([`crate::Connection`]) between car `i`'s rear coupler point and car `i + 1`'s front one,
//! built by [`crate::Train::with_couplers`]; derivation and sources in `docs/operations.md`.
//!
//! The body model has no along-track coordinate (5 per body), so the cars are held along the
//! track by their prescribed motion: a longitudinal coupler spring would act in series with an
//! infinitely stiff support and turn into a spurious constraint of the car bodies' relative
//! pitch (through the coupler point's height below the centres of gravity). The longitudinal
//! stiffness and damping are therefore carried, checked and documented, but act only once
//! along-track motion is prescribed (speed profiles); at constant speed the coupler's
//! longitudinal force is zero.

use serde::{Deserialize, Serialize};

use crate::error::VehicleError;

/// Largest coupler stiffness (N/m): above a rigid draw-bar's (1e8) by a decade.
pub const COUPLER_STIFFNESS_MAX: f64 = 1e9;
/// Largest coupler or inter-car damper damping (N s/m), as the suspension's.
pub const COUPLER_DAMPING_MAX: f64 = 1e7;

/// The coupler and inter-car dampers of a train (the same at every car junction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplerParams {
    /// Height of the coupler points above the running surface (m).
    pub height: f64,
    /// Stiffness (N/m) and damping (N s/m) along, across and normal to the track.
    pub longitudinal_stiffness: f64,
    pub longitudinal_damping: f64,
    pub lateral_stiffness: f64,
    pub lateral_damping: f64,
    pub vertical_stiffness: f64,
    pub vertical_damping: f64,
    /// Each of the two longitudinal dampers across a junction at `+-yaw_damper_lateral_offset`
    /// and the coupler height (N s/m; 0: none). They damp the relative yaw of the car bodies.
    pub yaw_damper: f64,
    pub yaw_damper_lateral_offset: f64,
    /// A lateral damper between the coupler points (N s/m; 0: none).
    pub lateral_damper: f64,
}

impl CouplerParams {
    /// The field names and values of the stiffnesses and dampings, in the order the scenario
    /// documents them.
    pub fn elements(&self) -> [(&'static str, f64); 8] {
        [
            ("longitudinal_stiffness", self.longitudinal_stiffness),
            ("longitudinal_damping", self.longitudinal_damping),
            ("lateral_stiffness", self.lateral_stiffness),
            ("lateral_damping", self.lateral_damping),
            ("vertical_stiffness", self.vertical_stiffness),
            ("vertical_damping", self.vertical_damping),
            ("yaw_damper", self.yaw_damper),
            ("lateral_damper", self.lateral_damper),
        ]
    }

    /// Set the element `name` of [`CouplerParams::elements`]; `false` for an unknown name.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        let slot = match name {
            "longitudinal_stiffness" => &mut self.longitudinal_stiffness,
            "longitudinal_damping" => &mut self.longitudinal_damping,
            "lateral_stiffness" => &mut self.lateral_stiffness,
            "lateral_damping" => &mut self.lateral_damping,
            "vertical_stiffness" => &mut self.vertical_stiffness,
            "vertical_damping" => &mut self.vertical_damping,
            "yaw_damper" => &mut self.yaw_damper,
            "lateral_damper" => &mut self.lateral_damper,
            _ => return false,
        };
        *slot = value;
        true
    }

    /// Check every value; errors name `{prefix}.{field}`.
    pub fn validate(&self, prefix: &str) -> Result<(), VehicleError> {
        let within = |field: &str, v: f64, hi: f64, says: &str| {
            if v.is_finite() && (0.0..=hi).contains(&v) {
                Ok(())
            } else {
                Err(VehicleError::invalid(&format!("{prefix}.{field}"), says, v))
            }
        };
        for (field, v) in self.elements() {
            if field.ends_with("_stiffness") {
                within(field, v, COUPLER_STIFFNESS_MAX, "in [0, 1e9] (N/m)")?;
            } else {
                within(field, v, COUPLER_DAMPING_MAX, "in [0, 1e7] (N s/m)")?;
            }
        }
        // Heights as the car's: within 100 m of the running surface; offsets as its lengths.
        if !(self.height.is_finite() && self.height.abs() <= 100.0) {
            return Err(VehicleError::invalid(
                &format!("{prefix}.height"),
                "in [-100, 100] (m)",
                self.height,
            ));
        }
        within(
            "yaw_damper_lateral_offset",
            self.yaw_damper_lateral_offset,
            20.0,
            "in [0, 20] (m)",
        )
    }
}
