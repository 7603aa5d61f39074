//! The compound alignment the paper studies (Section 3.4): a curve of radius R with clothoid
//! transitions, and a slope-changing point at distance D from the straight-slowing point ZH
//! (paper's sign: D < 0 when the slope-changing point lies after ZH).

use crate::error::{MAX_LENGTH, TrackError, length_m, positive};
use crate::horizontal::{CantRamp, Element, HorizontalAlignment};
use crate::vertical::{SlopeChange, VerticalProfile};

/// Largest superelevation of the balance-cant default: tan(cant) <= 12 % (docs/parameters.md,
/// Alignment defaults).
pub const MAX_SUPERELEVATION: f64 = 0.12;

/// Vertical-curve radius (m) of the compound case: from 10 m, the smallest plan radius too
/// (a tighter one is a kink, which `allow_sharp` says explicitly; 1e-300 m would be one in
/// disguise), to 1e6 m, where a 1 % grade change takes 10 km, longer than any element.
pub const VERTICAL_RADIUS_M: (f64, f64) = (10.0, 1e6);

/// Design speed of the balance cant (km/h): from 0.1 km/h, the slowest train a scenario
/// runs, to 200 km/h, above every straddle monorail's line speed (past it the 12 % cap
/// decides the cant whatever the speed, so 1e300 km/h would be the cap in disguise).
pub const DESIGN_SPEED_KMH: (f64, f64) = (0.1, 200.0);

/// A design speed given in km/h, checked, in m/s: the one conversion for callers that take
/// the user's km/h (the paper, the scenario and the Python API quote speeds in km/h).
pub fn design_speed_of_kmh(kmh: f64) -> Result<f64, TrackError> {
    let (low, high) = DESIGN_SPEED_KMH;
    if kmh.is_finite() && (low..=high).contains(&kmh) {
        Ok(kmh / 3.6)
    } else {
        Err(TrackError::invalid(
            "alignment.design_speed_kmh",
            &format!("finite and > 0, in [{low}, {high}] (km/h)"),
            kmh,
        ))
    }
}

/// A compound curve-and-grade alignment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompoundSpec {
    /// Signed radius (m): > 0 left-hand, < 0 right-hand.
    pub radius: f64,
    /// Length of each clothoid transition (m).
    pub transition_length: f64,
    /// Length of the circular arc (m).
    pub arc_length: f64,
    /// Tangent before ZH and after HZ (m).
    pub lead_tangent: f64,
    pub exit_tangent: f64,
    /// Grades before and after the slope-changing point (-).
    pub grade_before: f64,
    pub grade_after: f64,
    /// D: station of ZH minus station of the slope-changing point (m).
    pub offset_d: f64,
    /// Vertical-curve radius (m), in [`VERTICAL_RADIUS_M`]; `None`: a sharp slope change
    /// (must be allowed).
    pub vertical_radius: Option<f64>,
    pub allow_sharp: bool,
    /// Cant on the arc (rad); `None`: balance at `design_speed`, capped at 12 %.
    pub cant: Option<f64>,
    /// Design speed for the balance cant (m/s).
    pub design_speed: f64,
    pub cant_ramp: CantRamp,
    pub gravity: f64,
}

/// The cant (rad, right-handed roll about the forward tangent) of a superelevation `tan`
/// (rise of the outer side over the width, > 0 raises the outer side whatever the hand) on a
/// curve of hand `hand` (+1 left-hand, -1 right-hand): `-hand atan(tan)`. The one conversion
/// between the scenario's superelevation and the model's cant; [`superelevation_of_cant`] is
/// its inverse.
#[inline]
pub fn cant_of_superelevation(tan: f64, hand: f64) -> f64 {
    -hand * tan.atan()
}

/// The superelevation (rise over width, > 0 raises the outer side) of a cant on a curve of
/// hand `hand` (+1 left-hand, -1 right-hand): `-hand tan(cant)`.
#[inline]
pub fn superelevation_of_cant(cant: f64, hand: f64) -> f64 {
    -hand * cant.tan()
}

/// The balance cant `-atan(v^2 kappa / g)` capped at `atan(0.12)` in magnitude.
pub fn balance_cant(speed: f64, curvature: f64, gravity: f64) -> f64 {
    let tan = (speed * speed * curvature / gravity).clamp(-MAX_SUPERELEVATION, MAX_SUPERELEVATION);
    // The signed ratio carries the hand: a left-hand curve (kappa > 0) gets cant < 0.
    cant_of_superelevation(tan, 1.0)
}

/// Build the plan and profile of a compound spec, from station 0 at the lead tangent's start.
pub fn compound(spec: &CompoundSpec) -> Result<(HorizontalAlignment, VerticalProfile), TrackError> {
    let t = length_m("alignment.transition_length", spec.transition_length)?;
    let arc = length_m("alignment.arc_length", spec.arc_length)?;
    let lead = length_m("alignment.lead_tangent", spec.lead_tangent)?;
    let exit = length_m("alignment.exit_tangent", spec.exit_tangent)?;
    if !(spec.radius.is_finite() && spec.radius.abs() >= 10.0) {
        return Err(TrackError::invalid(
            "alignment.radius",
            "finite with |radius| >= 10 m (> 0 left, < 0 right)",
            spec.radius,
        ));
    }
    if !(spec.offset_d.is_finite() && spec.offset_d.abs() <= MAX_LENGTH) {
        return Err(TrackError::invalid(
            "alignment.offset_d",
            "in [-1e5, 1e5] (m)",
            spec.offset_d,
        ));
    }
    if !(spec.gravity.is_finite() && spec.gravity > 0.0 && spec.gravity <= 100.0) {
        return Err(TrackError::invalid(
            "gravity",
            "finite and > 0, <= 100 (m/s^2)",
            spec.gravity,
        ));
    }
    if let Some(r) = spec.vertical_radius {
        let (low, high) = VERTICAL_RADIUS_M;
        if !(r.is_finite() && (low..=high).contains(&r)) {
            return Err(TrackError::invalid(
                "alignment.vertical_radius",
                &format!("finite and > 0, in [{low}, {high:e}] (m)"),
                r,
            ));
        }
    }
    let cant = match spec.cant {
        Some(c) => c,
        None => balance_cant(
            positive("alignment.design_speed", spec.design_speed)?,
            1.0 / spec.radius,
            spec.gravity,
        ),
    };
    let plan = HorizontalAlignment::new(
        0.0,
        &[
            Element::Tangent { length: lead },
            Element::Clothoid { length: t },
            Element::Arc {
                length: arc,
                radius: spec.radius,
                cant,
            },
            Element::Clothoid { length: t },
            Element::Tangent { length: exit },
        ],
        spec.cant_ramp,
        false,
    )?;
    let zh = plan.points()["ZH"];
    let profile = VerticalProfile::new(
        0.0,
        0.0,
        spec.grade_before,
        &[SlopeChange {
            station: zh - spec.offset_d,
            grade_after: spec.grade_after,
            radius: spec.vertical_radius,
        }],
        spec.allow_sharp,
    )?;
    Ok((plan, profile))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(d: f64) -> CompoundSpec {
        CompoundSpec {
            radius: 100.0,
            transition_length: 30.0,
            arc_length: 40.0,
            lead_tangent: 60.0,
            exit_tangent: 60.0,
            grade_before: 0.0,
            grade_after: 0.06,
            offset_d: d,
            vertical_radius: Some(1000.0),
            allow_sharp: false,
            cant: None,
            design_speed: design_speed_of_kmh(40.0).unwrap(),
            cant_ramp: CantRamp::Linear,
            gravity: 9.81,
        }
    }

    #[test]
    fn slope_changing_point_sits_at_minus_d_from_zh_with_the_papers_sign() {
        for d in [-15.0, 0.0, 20.0] {
            let (plan, profile) = compound(&spec(d)).unwrap();
            let zh = plan.points()["ZH"];
            assert_eq!(profile.points()["SCP"], zh - d); // D < 0: after ZH
        }
    }

    #[test]
    fn superelevation_and_cant_convert_by_the_section_geometry() {
        // A 1.5 m wide beam raised 0.09 m on its outer side: tan = 6 %. On a left-hand curve
        // the outer side is the right one, so the section rolls right side up (cant < 0).
        let width = 1.5;
        let rise = 0.09;
        let left = cant_of_superelevation(rise / width, 1.0);
        assert!((left + (rise / width).atan()).abs() < 1e-16);
        // Rise over the horizontal width: the outer (right) edge is `width tan|cant|` higher.
        assert!(((-left).tan() * width - rise).abs() < 1e-15);
        assert_eq!(cant_of_superelevation(rise / width, -1.0), -left);
        for hand in [1.0, -1.0] {
            let c = cant_of_superelevation(0.06, hand);
            assert!((superelevation_of_cant(c, hand) - 0.06).abs() < 1e-16);
        }
    }

    #[test]
    fn the_vertical_radius_and_design_speed_are_held_to_their_ranges_by_name() {
        let with_radius = |r| {
            compound(&CompoundSpec {
                vertical_radius: Some(r),
                ..spec(0.0)
            })
        };
        assert!(with_radius(10.0).is_ok() && with_radius(1e6).is_ok());
        for bad in [10.0 * (1.0 - 1e-12), 1e6 * (1.0 + 1e-12), 1e-300, f64::NAN] {
            let e = with_radius(bad).unwrap_err().to_string();
            let head = "alignment.vertical_radius: must be finite and > 0, in [10, 1e6] (m), got ";
            assert!(e.starts_with(head), "{e}");
        }
        // km/h to m/s: 36 km/h is 10 m/s by hand.
        // (3.6 is not a binary fraction: within 2 ulp of 10.)
        assert!((design_speed_of_kmh(36.0).unwrap() - 10.0).abs() < 4e-15);
        assert!(design_speed_of_kmh(0.1).is_ok() && design_speed_of_kmh(200.0).is_ok());
        for bad in [0.1 * (1.0 - 1e-12), 200.0 * (1.0 + 1e-12), 1e300, f64::NAN] {
            let e = design_speed_of_kmh(bad).unwrap_err().to_string();
            let head = "alignment.design_speed_kmh: must be finite and > 0, in [0.1, 200] (km/h)";
            assert!(e.starts_with(head), "{e}");
        }
    }

    #[test]
    fn balance_cant_is_capped_at_12_percent() {
        // 40 km/h on R = 100 m: v^2 / (g R) = 0.126 > 0.12, so the cap applies.
        let (plan, _) = compound(&spec(0.0)).unwrap();
        let hy = plan.points()["HY"];
        assert!((plan.cant(hy + 1.0) + 0.12f64.atan()).abs() < 1e-15);
        // At 30 km/h the balance value is below the cap: v^2 kappa + g tan(phi) = 0.
        let v = design_speed_of_kmh(30.0).unwrap();
        let c = balance_cant(v, 0.01, 9.81);
        assert!((v * v * 0.01 + 9.81 * c.tan()).abs() < 1e-12);
    }
}
