//! The bearings of a girder: a spring and a damper per direction at every support.

use crate::error::{BeamError, Range, repr};

/// Bearings of a girder, the same at every support (SI: N/m and N s/m for the translations,
/// N m/rad and N m s/rad for the roll).
///
/// A stiffness of `f64::INFINITY` is a rigid bearing: the support's coordinate is
/// constrained (eliminated from the model), and its damper has nothing to act on. The vertical
/// and lateral bearings act on the shear-centre axis's `w` and `v`, the torsional one on the
/// roll `phi`, at every support. The longitudinal bearing acts at the girder's first support
/// only (the fixed bearing); the others slide, as [`crate::Span`]'s longitudinal modes
/// (fixed at the start, sliding at the end) assume.
///
/// Every stiffness must be positive: bearings alike at every support with a zero stiffness
/// leave the girder a mechanism in that direction (a rigid-body mode of frequency zero,
/// which the modal integrator cannot hold), so a zero is refused by the range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearings {
    pub vertical_stiffness: f64,
    pub vertical_damping: f64,
    pub lateral_stiffness: f64,
    pub lateral_damping: f64,
    pub longitudinal_stiffness: f64,
    pub longitudinal_damping: f64,
    pub torsional_stiffness: f64,
    pub torsional_damping: f64,
}

impl Default for Bearings {
    /// Rigid bearings without damping: the simply supported (or continuous) girder.
    fn default() -> Self {
        Self {
            vertical_stiffness: f64::INFINITY,
            vertical_damping: 0.0,
            lateral_stiffness: f64::INFINITY,
            lateral_damping: 0.0,
            longitudinal_stiffness: f64::INFINITY,
            longitudinal_damping: 0.0,
            torsional_stiffness: f64::INFINITY,
            torsional_damping: 0.0,
        }
    }
}

/// A finite bearing stiffness (N/m, N m/rad): from 1e4 (10 kN/m, softer than any
/// elastomeric bearing's shear stiffness, ~1e6) to 1e13 (1 mm under 10 GN). Above, give
/// `inf` (rigid): a finite spring far stiffer than the girder only raises the largest
/// eigenvalue and with it the round-off in the low ones. Below, the girder is nearly a
/// mechanism whose rigid-body frequencies the eigen-solver resolves poorly.
pub const BEARING_STIFFNESS: Range = Range::closed(1e4, 1e13, "N/m or N m/rad");
/// A bearing damper (N s/m, N m s/rad): from 0 to 1e10 (10 GN at 1 m/s, beyond any bearing
/// or damper). The modal damping ratios it gives must also stay below 1 (checked with the
/// modes).
pub const BEARING_DAMPING: Range = Range::closed(0.0, 1e10, "N s/m or N m s/rad");

/// A bearing stiffness in its range, or infinite (rigid).
fn stiffness(field: &str, x: f64) -> Result<f64, BeamError> {
    if x == f64::INFINITY || BEARING_STIFFNESS.contains(x) {
        Ok(x)
    } else {
        Err(BeamError::invalid(
            field,
            &format!("{}, or inf (rigid)", BEARING_STIFFNESS.allowed()),
            repr(x),
        ))
    }
}

impl Bearings {
    /// Every field held to its range, by name.
    pub fn validated(self) -> Result<Self, BeamError> {
        Ok(Self {
            vertical_stiffness: stiffness("vertical_stiffness", self.vertical_stiffness)?,
            vertical_damping: BEARING_DAMPING.check("vertical_damping", self.vertical_damping)?,
            lateral_stiffness: stiffness("lateral_stiffness", self.lateral_stiffness)?,
            lateral_damping: BEARING_DAMPING.check("lateral_damping", self.lateral_damping)?,
            longitudinal_stiffness: stiffness(
                "longitudinal_stiffness",
                self.longitudinal_stiffness,
            )?,
            longitudinal_damping: BEARING_DAMPING
                .check("longitudinal_damping", self.longitudinal_damping)?,
            torsional_stiffness: stiffness("torsional_stiffness", self.torsional_stiffness)?,
            torsional_damping: BEARING_DAMPING
                .check("torsional_damping", self.torsional_damping)?,
        })
    }
}

/// One spring-damper of a bearing, `None` stiffness: rigid.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Support {
    pub stiffness: Option<f64>,
    pub damping: f64,
}

impl Support {
    pub fn new(stiffness: f64, damping: f64) -> Self {
        Self {
            stiffness: stiffness.is_finite().then_some(stiffness),
            damping,
        }
    }
    pub fn rigid(&self) -> bool {
        self.stiffness.is_none()
    }
}
