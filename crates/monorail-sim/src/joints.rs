//! The expansion joints of a route as the coupled model reads them: where they are (between
//! consecutive beams), the beams that meet at each, and how every tire of a train envelops
//! them (its contact patch from its tread radius and static deflection). The envelope law is
//! `monorail_track::joints`' (docs/joints.md).

use monorail_beam::Route;
use monorail_contact::TireKind;
use monorail_track::joints::{Joint, JointGeometry, TireEnvelope, TrackJoints};
use monorail_vehicle::{StaticEquilibrium, Train};

use crate::error::SimError;

/// The joints of a route: their track geometry and, per joint, the beams (0-based, route
/// order) that end and begin there (`None` for a joint not between two beams of the route,
/// which has no angle).
#[derive(Debug, Clone, PartialEq)]
pub struct RouteJoints {
    track: TrackJoints,
    beams: Vec<Option<(usize, usize)>>,
}

impl RouteJoints {
    /// A joint at every station where a beam of `route` ends and the next begins (not at the
    /// route's first start nor at its last end: the rigid ground beyond them carries no joint
    /// and continues the level of the beam next to it), each with gap `gap`, running step
    /// `steps[k]` and side step `side_steps[k]` (m).
    pub fn between_beams(
        route: &Route,
        gap: f64,
        steps: &[f64],
        side_steps: &[f64],
    ) -> Result<Self, SimError> {
        let n = route.n_beams().saturating_sub(1);
        if steps.len() != n || side_steps.len() != n {
            return Err(SimError::invalid(
                "joints",
                &format!("a step and a side step for each of the route's {n} joints"),
                format!("{} and {}", steps.len(), side_steps.len()),
            ));
        }
        let joints = (0..n)
            .map(|k| Joint {
                station: route.span_start(k + 1),
                gap,
                step: steps[k],
                side_step: side_steps[k],
            })
            .collect();
        Ok(Self {
            track: TrackJoints::new(joints).map_err(SimError::invalid_from)?,
            beams: (0..n).map(|k| Some((k, k + 1))).collect(),
        })
    }

    /// Joints at any stations, between no beams of a route (no angle channels): a feature of
    /// the surface alone, e.g. a step on rigid ground.
    pub fn on_surface(joints: Vec<Joint>) -> Result<Self, SimError> {
        let n = joints.len();
        Ok(Self {
            track: TrackJoints::new(joints).map_err(SimError::invalid_from)?,
            beams: vec![None; n],
        })
    }

    /// The joints' track geometry, in station order.
    pub fn track(&self) -> &TrackJoints {
        &self.track
    }

    /// Per joint, the beams that end and begin there.
    pub fn beams(&self) -> &[Option<(usize, usize)>] {
        &self.beams
    }

    /// The joints' stations (m), ascending.
    pub fn stations(&self) -> Vec<f64> {
        self.track.joints().iter().map(|j| j.station).collect()
    }

    /// Refuse a gap that some tire of `envelopes` (one per tire of `train`, as
    /// [`tire_envelopes`] gives them) cannot bridge, naming `route.joints.gap` and the tire
    /// of the shortest patch.
    pub fn check_bridged(&self, train: &Train, envelopes: &[TireEnvelope]) -> Result<(), SimError> {
        let gap = self.track.joints().iter().map(|j| j.gap).reduce(f64::max);
        let shortest = envelopes
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.patch_length.total_cmp(&b.1.patch_length));
        let (Some(gap), Some((i, envelope))) = (gap, shortest) else {
            return Ok(());
        };
        JointGeometry::new(gap, 0.0, envelope, "route.joints").map_err(|e| {
            let SimError::InvalidParameter {
                field,
                allowed,
                got,
            } = SimError::invalid_from(e)
            else {
                unreachable!("a track error is an invalid parameter")
            };
            SimError::InvalidParameter {
                field,
                allowed: format!("{allowed}; the shortest patch is {}'s", train.tire_name(i)),
                got,
            }
        })?;
        Ok(())
    }
}

/// The field of a tire's tread radius in the train preset, `train.<car>.<tire set>.radius`.
fn radius_field(train: &Train, tire: usize) -> String {
    let t = &train.tires()[tire];
    let set = match t.kind {
        TireKind::Running => "running_tire",
        TireKind::Guide => "guide_wheel",
        TireKind::Stabilizing => "stabilizing_wheel",
    };
    let car = &train.cars()[train.bodies()[t.body].car].name;
    format!("train.{car}.{set}.radius")
}

/// How every tire of `train` envelops a joint, in the train's tire order: its tread radius
/// pressed by its static deflection, the static force of `equilibrium` (the running tires'
/// share of the weight, the side wheels' preload) over its radial stiffness.
pub fn tire_envelopes(
    train: &Train,
    equilibrium: &StaticEquilibrium,
) -> Result<Vec<TireEnvelope>, SimError> {
    train
        .tires()
        .iter()
        .zip(&equilibrium.tire_forces)
        .enumerate()
        .map(|(i, (t, &f0))| {
            let radius = t.tread_radius.ok_or_else(|| {
                SimError::invalid(
                    &radius_field(train, i),
                    "given (m) with route.joints: the tread that envelops a joint",
                    "none",
                )
            })?;
            let deflection = f0 / t.params.radial_stiffness;
            TireEnvelope::of_deflection(radius, deflection).map_err(|_| {
                SimError::invalid(
                    &radius_field(train, i),
                    &format!(
                        "above the static deflection of {} ({deflection:.4e} m, its static \
                         force over its radial stiffness, which must be > 0)",
                        train.tire_name(i)
                    ),
                    radius,
                )
            })
        })
        .collect()
}
