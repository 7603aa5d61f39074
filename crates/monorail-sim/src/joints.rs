//! The expansion joints of a route as the coupled model reads them: where they are (at every
//! beam end) and how every tire of a train envelops them (its contact patch from its tread
//! radius and static deflection). The envelope law is `monorail_track::joints`'
//! (docs/joints.md).

use monorail_beam::Route;
use monorail_contact::TireKind;
use monorail_track::joints::{Joint, JointGeometry, TireEnvelope, TrackJoints};
use monorail_vehicle::{StaticEquilibrium, Train};

use crate::error::SimError;

/// A joint at every end of every beam of `route`: its first start, between consecutive
/// beams, its last end (the rigid ground beyond the route continues at the level the steps
/// leave), `route.n_beams() + 1` joints, each with gap `gap`, running step `steps[k]` and
/// side step `side_steps[k]` (m).
pub fn at_beam_ends(
    route: &Route,
    gap: f64,
    steps: &[f64],
    side_steps: &[f64],
) -> Result<TrackJoints, SimError> {
    let stations = beam_ends(route);
    let n = stations.len();
    if steps.len() != n || side_steps.len() != n {
        return Err(SimError::invalid(
            "joints",
            &format!("a step and a side step for each of the route's {n} joints"),
            format!("{} and {}", steps.len(), side_steps.len()),
        ));
    }
    let joints = stations
        .into_iter()
        .enumerate()
        .map(|(k, station)| Joint {
            station,
            gap,
            step: steps[k],
            side_step: side_steps[k],
        })
        .collect();
    TrackJoints::new(joints).map_err(SimError::invalid_from)
}

/// The stations of every beam end of `route` (m), ascending: where joint `k` (0-based) is.
pub fn beam_ends(route: &Route) -> Vec<f64> {
    (0..route.n_beams())
        .map(|i| route.span_start(i))
        .chain([route.end()])
        .collect()
}

/// Refuse a gap of `joints` that some tire of `envelopes` (one per tire of `train`, as
/// [`tire_envelopes`] gives them) cannot bridge, naming `route.joints.gap` and the tire of
/// the shortest patch.
pub fn check_bridged(
    joints: &TrackJoints,
    train: &Train,
    envelopes: &[TireEnvelope],
) -> Result<(), SimError> {
    let gap = joints.joints().iter().map(|j| j.gap).reduce(f64::max);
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
