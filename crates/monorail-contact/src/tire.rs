//! Force laws of one tire.

use thiserror::Error;

/// Where a tire rolls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TireKind {
    /// Running (driving) tire on the top surface; normal +z.
    Running,
    /// Guide wheel on a side face; normal +-y.
    Guide,
    /// Stabilizing wheel on a side face, lower than the guide wheels; normal +-y.
    Stabilizing,
}

/// Parameters of one tire (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireParams {
    /// Radial stiffness k (N/m) and damping c (N s/m).
    pub radial_stiffness: f64,
    pub radial_damping: f64,
    /// Cornering stiffness K_alpha (N/rad): side force per slip angle.
    pub cornering_stiffness: f64,
    /// Aligning stiffness K_m (N m/rad).
    pub aligning_stiffness: f64,
    /// Longitudinal slip stiffness K_x (N per unit slip); running tires only.
    pub longitudinal_stiffness: f64,
    /// Radial preload P0 (N) at the reference state.
    pub preload: f64,
    /// Friction coefficient mu (-): the creep forces (side and longitudinal together) never
    /// exceed `mu` times the radial force ([`friction_limited`]).
    pub friction: f64,
}

/// A tire parameter outside its range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: must be {allowed}, got {got}")]
pub struct TireParamError {
    pub field: String,
    pub allowed: String,
    pub got: f64,
}

impl TireParams {
    /// Check every value; `prefix` is the field path of this tire set (e.g. `"running_tire"`).
    pub fn validate(&self, prefix: &str) -> Result<(), TireParamError> {
        let checks = [
            ("radial_stiffness", self.radial_stiffness, true),
            ("radial_damping", self.radial_damping, false),
            ("cornering_stiffness", self.cornering_stiffness, false),
            ("aligning_stiffness", self.aligning_stiffness, false),
            ("longitudinal_stiffness", self.longitudinal_stiffness, false),
            ("preload", self.preload, false),
            ("friction", self.friction, true),
        ];
        for (name, value, strict) in checks {
            let ok = value.is_finite() && if strict { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(TireParamError {
                    field: format!("{prefix}.{name}"),
                    allowed: if strict {
                        "finite and > 0"
                    } else {
                        "finite and >= 0"
                    }
                    .into(),
                    got: value,
                });
            }
        }
        Ok(())
    }
}

/// Radial force (N, >= 0) pressing the tire onto its surface for compression `d` (m, > 0 when
/// the tire is pushed into the surface beyond the reference) and its rate:
/// `F = max(0, P0 + k d + c d_dot)`. Contact is unilateral: the force is never tensile.
#[inline]
pub fn radial_force(p: &TireParams, compression: f64, compression_rate: f64) -> f64 {
    radial_force_unclipped(p, compression, compression_rate).max(0.0)
}

/// The radial law before the unilateral clip, `P0 + k d + c d_dot` (N): the tire is in contact
/// exactly when it is positive, and then [`radial_force`] equals it.
#[inline]
pub fn radial_force_unclipped(p: &TireParams, compression: f64, compression_rate: f64) -> f64 {
    p.preload + p.radial_stiffness * compression + p.radial_damping * compression_rate
}

/// Side force and aligning moment from the slip of the contact point.
///
/// `alpha = side_slip_velocity / speed - heading`, where `side_slip_velocity` is the velocity
/// of the contact point relative to the surface along the tire's side direction (m/s) and
/// `heading` the angle of its rolling plane relative to the surface tangent, measured in the
/// same sense (rad). Returns `(F_a, M_a) = (-K_alpha alpha, K_m alpha)`: the side force opposes
/// the slip; the aligning moment turns the rolling plane towards the velocity.
#[inline]
pub fn side_force_and_moment(
    p: &TireParams,
    speed: f64,
    side_slip_velocity: f64,
    heading: f64,
) -> (f64, f64) {
    let alpha = side_slip_velocity / speed - heading;
    (-p.cornering_stiffness * alpha, p.aligning_stiffness * alpha)
}

/// The creep forces of a tire pressed on with radial force `radial` (N) under Coulomb's
/// limit: the side force `side` and longitudinal creep `longitudinal` (N) of the linear laws
/// together, and the aligning moment `moment` with them, scaled by `min(1, mu N / |F|)` where
/// `|F|` is the magnitude of the creep force vector. The forces then vanish continuously as
/// the tire unloads (no jump when contact is lost). Returns `(side, moment, longitudinal,
/// scale)`.
#[inline]
pub fn friction_limited(
    p: &TireParams,
    radial: f64,
    side: f64,
    moment: f64,
    longitudinal: f64,
) -> (f64, f64, f64, f64) {
    let demand = side.hypot(longitudinal);
    let limit = p.friction * radial.max(0.0);
    if demand <= limit {
        return (side, moment, longitudinal, 1.0);
    }
    let scale = limit / demand;
    (side * scale, moment * scale, longitudinal * scale, scale)
}

/// Longitudinal creep force (N) of a running tire whose contact point slips forward at
/// `slip_velocity` (m/s) relative to pure rolling: `F_x = -K_x slip_velocity / speed`.
#[inline]
pub fn longitudinal_force(p: &TireParams, speed: f64, slip_velocity: f64) -> f64 {
    -p.longitudinal_stiffness * slip_velocity / speed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creep_is_friction_limited_and_vanishes_with_the_radial_force() {
        // Coulomb's limit by hand: mu N = 0.7 * 1000 = 700 N against a demand of
        // |(-600, 800)| = 1000 N scales every creep term by 0.7.
        let p = running();
        let (s, m, x, k) = friction_limited(&p, 1000.0, -600.0, 50.0, 800.0);
        assert!((k - 0.7).abs() < 1e-15);
        assert!((s + 420.0).abs() < 1e-9 && (x - 560.0).abs() < 1e-9 && (m - 35.0).abs() < 1e-9);
        assert_eq!(
            friction_limited(&p, 2000.0, -600.0, 50.0, 800.0),
            (-600.0, 50.0, 800.0, 1.0)
        );
        let (s, m, x, _) = friction_limited(&p, 0.0, -600.0, 50.0, 800.0);
        assert_eq!((s, m, x), (0.0, 0.0, 0.0));
    }
    use crate::kinematics::{add_point_force, point_jacobian, point_motion};

    fn running() -> TireParams {
        TireParams {
            radial_stiffness: 1.2e6,
            radial_damping: 3.5e3,
            cornering_stiffness: 250e3,
            aligning_stiffness: 5e3,
            longitudinal_stiffness: 300e3,
            preload: 40e3,
            friction: 0.7,
        }
    }

    #[test]
    fn radial_force_is_preload_plus_spring_and_never_tensile() {
        let p = running();
        assert_eq!(radial_force(&p, 0.0, 0.0), 40e3);
        assert!((radial_force(&p, 0.01, 0.1) - (40e3 + 12e3 + 350.0)).abs() < 1e-9);
        // Lifted beyond the static deflection P0 / k: no tension, exactly zero.
        assert_eq!(radial_force(&p, -0.04, 0.0), 0.0);
        assert_eq!(radial_force(&p, -0.2, -5.0), 0.0);
    }

    #[test]
    fn axle_creep_gives_the_yaw_resisting_moment_of_the_paper() {
        // Two running tires at y = +-b_d on one axle, the bogie yawing at rate psi_dot: the
        // contact points slip by -psi_dot ry; summed through G', the yaw moment must be
        // -2 K_x b_d^2 psi_dot / v (paper Eq. 5j-k), and no net longitudinal force.
        let p = running();
        let (b_d, v, psi_dot) = (0.22, 11.1, 0.03);
        let mut f = [0.0; 5];
        let mut fx_sum = 0.0;
        for ry in [b_d, -b_d] {
            let g = point_jacobian([0.75, ry, -0.2]);
            let slip = point_motion(&g, &[0.0, 0.0, 0.0, 0.0, psi_dot])[0];
            let fx = longitudinal_force(&p, v, slip);
            fx_sum += fx;
            add_point_force(&g, [fx, 0.0, 0.0], &mut f);
        }
        let expected = -2.0 * p.longitudinal_stiffness * b_d * b_d * psi_dot / v;
        assert!((f[4] - expected).abs() < 1e-9 * expected.abs());
        assert!(fx_sum.abs() < 1e-9);
    }

    #[test]
    fn side_force_opposes_slip_and_aligning_moment_turns_towards_the_velocity() {
        let p = running();
        // Sliding left (+y) at 0.1 m/s at 10 m/s with the tire straight: alpha = 0.01.
        let (fa, ma) = side_force_and_moment(&p, 10.0, 0.1, 0.0);
        assert!((fa + 2500.0).abs() < 1e-9 && fa < 0.0);
        assert!(ma > 0.0); // a positive yaw moment turns the heading towards +y
        // Heading turned to follow the velocity exactly: no slip, no force.
        let (fa, ma) = side_force_and_moment(&p, 10.0, 0.1, 0.01);
        assert!(fa.abs() < 1e-9 && ma.abs() < 1e-9);
    }

    #[test]
    fn validation_names_the_field_path() {
        let mut p = running();
        p.radial_stiffness = -1.0;
        let err = p.validate("train.running_tire").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("train.running_tire.radial_stiffness: must be")
        );
    }
}
