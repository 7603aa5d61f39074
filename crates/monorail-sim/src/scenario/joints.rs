//! `[route.joints]`: its checks, each naming its field, and the joints it places at every
//! end of the route's beams. A constant step alternates in sign from joint to joint, so every
//! beam stands at 0 or `step` and the surface never drifts from the surveyed alignment; a
//! `steps` list gives every joint's own (docs/joints.md).

use monorail_beam::Route;
use monorail_vehicle::{CarParams, Train};

use super::fields::{JOINT_GAP, JOINT_STEP, JOINTS};
use super::schema::JointsSection;
use super::validate::check;
use crate::error::SimError;
use crate::joints::{at_beam_ends, check_bridged, tire_envelopes};
use monorail_track::joints::TrackJoints;

/// `step` over `n` joints, `+step` onto the first beam, `-step` onto the second, ...: the
/// beams stand at `step`, 0, `step`, 0, ... and the ground after the route at 0 or `step`.
fn alternating(step: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| if k % 2 == 0 { step } else { -step })
        .collect()
}

/// The joints of `[route.joints]` on `route` (`None` when off), every tire of the train the
/// cars make (on its static equilibrium under `gravity`) bridging their gap.
pub(super) fn joints(
    j: &JointsSection,
    route: &Route,
    cars: &[CarParams],
    gravity: f64,
) -> Result<Option<TrackJoints>, SimError> {
    if !j.enabled {
        return Ok(None);
    }
    let path = |name: &str| format!("{}.{name}", JOINTS.path);
    JOINT_GAP.check(&path("gap"), j.gap)?;
    JOINT_STEP.check(&path("step"), j.step)?;
    JOINT_STEP.check(&path("side_step"), j.side_step)?;
    let n = route.n_beams() + 1;
    let steps_path = path("steps");
    let steps = if j.steps.is_empty() {
        alternating(j.step, n)
    } else {
        check(
            j.step == 0.0,
            &steps_path,
            &format!("given without {} (it replaces it)", path("step")),
            format!("both ({} = {})", path("step"), j.step),
        )?;
        check(
            j.steps.len() == n,
            &steps_path,
            &format!(
                "a list of {n} steps (m), one per joint: the route's {} beams' ends",
                n - 1
            ),
            format!("{} steps", j.steps.len()),
        )?;
        for (k, &h) in j.steps.iter().enumerate() {
            JOINT_STEP.check(&format!("{steps_path}[{k}]"), h)?;
        }
        j.steps.clone()
    };
    let joints = at_beam_ends(route, j.gap, &steps, &alternating(j.side_step, n))?;
    let train = Train::new(cars.to_vec())?;
    let equilibrium = crate::run::equilibrium(&train, gravity)?;
    check_bridged(&joints, &train, &tire_envelopes(&train, &equilibrium)?)?;
    Ok(Some(joints))
}
