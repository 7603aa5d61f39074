//! `[route.joints]`: its checks, each naming its field, and the joints it places between
//! the route's beams. A constant step alternates in sign from joint to joint, so every beam
//! stands at 0 or `step` and the surface never drifts from the surveyed alignment; a
//! `steps` list gives every joint's own (docs/joints.md).

use monorail_beam::Route;
use monorail_vehicle::{CarParams, Train};

use super::fields::{JOINT_GAP, JOINT_SIDE_STEP, JOINT_STEP_FIELD, JOINT_STEPS};
use super::schema::JointsSection;
use super::validate::check;
use crate::error::SimError;
use crate::joints::{RouteJoints, tire_envelopes};

/// `step` over `n` joints, `+step` onto the second beam, `-step` onto the third, ...: the
/// beams stand at 0, `step`, 0, `step`, ...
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
) -> Result<Option<RouteJoints>, SimError> {
    if !j.enabled {
        return Ok(None);
    }
    JOINT_GAP.check(j.gap)?;
    JOINT_STEP_FIELD.check(j.step)?;
    JOINT_SIDE_STEP.check(j.side_step)?;
    let n = route.n_beams() - 1;
    let steps_path = JOINT_STEPS.path.trim_end_matches("[k]");
    let steps = if j.steps.is_empty() {
        alternating(j.step, n)
    } else {
        check(
            j.step == 0.0,
            steps_path,
            &format!("given without {} (it replaces it)", JOINT_STEP_FIELD.path),
            format!("both ({} = {})", JOINT_STEP_FIELD.path, j.step),
        )?;
        check(
            j.steps.len() == n,
            steps_path,
            &format!(
                "a list of {n} steps (m), one per joint: the route's {} beams less one",
                n + 1
            ),
            format!("{} steps", j.steps.len()),
        )?;
        for (k, &h) in j.steps.iter().enumerate() {
            JOINT_STEPS.check_at(&JOINT_STEPS.path.replace("[k]", &format!("[{k}]")), h)?;
        }
        j.steps.clone()
    };
    let joints = RouteJoints::between_beams(route, j.gap, &steps, &alternating(j.side_step, n))?;
    let train = Train::new(cars.to_vec())?;
    let equilibrium = crate::run::equilibrium(&train, gravity)?;
    joints.check_bridged(&train, &tire_envelopes(&train, &equilibrium)?)?;
    Ok(Some(joints))
}
