//! Force laws of one tire and their derivatives (the implicit integrators' tangent).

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

/// Derivatives of the radial law with respect to compression and its rate,
/// `(dF/dd, dF/dd_dot) = (k, c)`: those of [`radial_force`] while the tire presses
/// ([`radial_force_unclipped`] > 0); once it has separated the force, and with it every
/// derivative, is zero.
#[inline]
pub fn radial_force_derivatives(p: &TireParams) -> (f64, f64) {
    (p.radial_stiffness, p.radial_damping)
}

/// The slip angle of [`side_force_and_moment`] (rad):
/// `alpha = side_slip_velocity / speed - heading`.
#[inline]
pub fn slip_angle(speed: f64, side_slip_velocity: f64, heading: f64) -> f64 {
    side_slip_velocity / speed - heading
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
    let alpha = slip_angle(speed, side_slip_velocity, heading);
    (-p.cornering_stiffness * alpha, p.aligning_stiffness * alpha)
}

/// Derivatives of [`side_force_and_moment`] with respect to the slip angle,
/// `(dF_a/dalpha, dM_a/dalpha) = (-K_alpha, K_m)`. Through [`slip_angle`], a derivative with
/// respect to the side-slip velocity is the one with respect to `alpha` over the speed, and
/// one with respect to the heading is minus it.
#[inline]
pub fn side_force_and_moment_derivatives(p: &TireParams) -> (f64, f64) {
    (-p.cornering_stiffness, p.aligning_stiffness)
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
    match binding_friction_limit(p, radial, side, longitudinal) {
        None => (side, moment, longitudinal, 1.0),
        Some((limit, demand2)) => {
            let scale = limit / demand2.sqrt();
            (side * scale, moment * scale, longitudinal * scale, scale)
        }
    }
}

/// Coulomb's limit `mu N` and the squared creep demand `|F|^2` of [`friction_limited`] when
/// the limit binds (`|F| > mu N`), else `None`. Compared squared: the square root only when
/// the limit binds.
#[inline]
fn binding_friction_limit(
    p: &TireParams,
    radial: f64,
    side: f64,
    longitudinal: f64,
) -> Option<(f64, f64)> {
    let limit = p.friction * radial.max(0.0);
    let demand2 = side * side + longitudinal * longitudinal;
    if demand2 <= limit * limit {
        None
    } else {
        Some((limit, demand2))
    }
}

/// The factor [`friction_limited`] puts on the creep forces and its derivatives with respect
/// to the radial force and the unlimited side and longitudinal creep forces. A limited force
/// `X scale` then has the derivative `scale dX + X dscale`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionScale {
    pub scale: f64,
    pub d_radial: f64,
    pub d_side: f64,
    pub d_longitudinal: f64,
}

/// [`FrictionScale`] at radial force `radial` and unlimited creep forces `side` and
/// `longitudinal` (N). Below the limit the scale is 1 and its derivatives zero; where it
/// binds, `scale = mu N / |F|` with `|F| = (side^2 + longitudinal^2)^(1/2)`, so
/// `dscale/dN = mu / |F|` (zero for `N <= 0`, where the limit is clipped at zero) and
/// `dscale/dF_i = -scale F_i / |F|^2`.
pub fn friction_limited_derivatives(
    p: &TireParams,
    radial: f64,
    side: f64,
    longitudinal: f64,
) -> FrictionScale {
    match binding_friction_limit(p, radial, side, longitudinal) {
        None => FrictionScale {
            scale: 1.0,
            d_radial: 0.0,
            d_side: 0.0,
            d_longitudinal: 0.0,
        },
        Some((limit, demand2)) => {
            let demand = demand2.sqrt();
            let scale = limit / demand;
            FrictionScale {
                scale,
                d_radial: if radial > 0.0 {
                    p.friction / demand
                } else {
                    0.0
                },
                d_side: -scale * side / demand2,
                d_longitudinal: -scale * longitudinal / demand2,
            }
        }
    }
}

/// Longitudinal creep force (N) of a running tire whose contact point slips forward at
/// `slip_velocity` (m/s) relative to pure rolling: `F_x = -K_x slip_velocity / speed`.
#[inline]
pub fn longitudinal_force(p: &TireParams, speed: f64, slip_velocity: f64) -> f64 {
    -p.longitudinal_stiffness * slip_velocity / speed
}

/// Derivative of [`longitudinal_force`] with respect to the slip ratio
/// `slip_velocity / speed`: `-K_x`.
#[inline]
pub fn longitudinal_force_derivative(p: &TireParams) -> f64 {
    -p.longitudinal_stiffness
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
    use monorail_kinematics::{add_point_force, point_jacobian, point_motion};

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

    /// Central difference of `f` at `x` with step `h`.
    fn central(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn radial_derivatives_are_the_central_differences_of_the_clipped_force() {
        // The law is linear in contact, so the central difference is exact but for rounding:
        // forces ~5e4 N at ulp 7e-12 N over 2h = 2e-6 m (2e-4 m/s) leave 1e-5 N/m (1e-7 N s/m)
        // against k = 1.2e6 (c = 3.5e3): 1e-9 relative covers it with margin.
        let p = running();
        let (k, c) = radial_force_derivatives(&p);
        assert_eq!((k, c), (1.2e6, 3.5e3));
        for (d, d_dot) in [(0.01, 0.1), (-0.02, 0.5), (0.0, -1.0)] {
            let fd_k = central(|x| radial_force(&p, x, d_dot), d, 1e-6);
            let fd_c = central(|x| radial_force(&p, d, x), d_dot, 1e-4);
            assert!((fd_k - k).abs() <= 1e-9 * k, "{d} {d_dot}: {fd_k}");
            assert!((fd_c - c).abs() <= 1e-9 * c, "{d} {d_dot}: {fd_c}");
        }
        // Separated (P0 + k d = 40e3 - 48e3 N): the clipped force is flat, the derivatives
        // apply only in contact.
        assert_eq!(central(|x| radial_force(&p, x, 0.0), -0.04, 1e-6), 0.0);
    }

    #[test]
    fn side_derivatives_carry_through_the_slip_angle() {
        // By hand: F_a = -K_alpha (w / v - h), M_a = K_m (w / v - h), so dF/dw = -K_alpha / v,
        // dF/dh = K_alpha, dM/dw = K_m / v, dM/dh = -K_m. Linear: the central differences are
        // exact but for rounding (forces ~1e3 N, steps 1e-4: 1e-9 relative holds).
        let p = running();
        let (v, w, h) = (12.5, 0.07, -0.003);
        let (dfa, dma) = side_force_and_moment_derivatives(&p);
        assert_eq!((dfa, dma), (-250e3, 5e3));
        let force = |w: f64, h: f64| side_force_and_moment(&p, v, w, h);
        let by_w = [0, 1].map(|k| central(|x| [force(x, h).0, force(x, h).1][k], w, 1e-4));
        let by_h = [0, 1].map(|k| central(|x| [force(w, x).0, force(w, x).1][k], h, 1e-4));
        let expected_w = [-250e3 / v, 5e3 / v];
        let expected_h = [250e3, -5e3];
        for k in 0..2 {
            assert!((by_w[k] - expected_w[k]).abs() <= 1e-9 * expected_w[k].abs());
            assert!((by_h[k] - expected_h[k]).abs() <= 1e-9 * expected_h[k].abs());
        }
        assert_eq!([dfa / v, dma / v], expected_w);
        assert_eq!([-dfa, -dma], expected_h);
        assert_eq!(slip_angle(v, w, h), w / v - h);
    }

    #[test]
    fn longitudinal_derivative_is_per_slip_ratio() {
        // By hand: F_x = -K_x s / v, so dF_x/ds = -K_x / v = (dF_x/d(s/v)) / v. Linear; the
        // central difference is exact but for rounding (1e-9 relative).
        let p = running();
        let v = 8.0;
        let fd = central(|s| longitudinal_force(&p, v, s), 0.02, 1e-4);
        let expected = -300e3 / v;
        assert_eq!(longitudinal_force_derivative(&p), -300e3);
        assert!((fd - expected).abs() <= 1e-9 * expected.abs());
    }

    #[test]
    fn friction_scale_derivatives_match_hand_values_and_central_differences() {
        let p = running();
        // By hand at N = 1000 N, F = (-600, 800) N: |F| = 1000, scale = 0.7 N / |F| = 0.7,
        // dscale/dN = 0.7 / 1000, dscale/dF_s = -0.7 (-600) / 1e6, dscale/dF_x = -0.7 800 / 1e6.
        let d = friction_limited_derivatives(&p, 1000.0, -600.0, 800.0);
        let hand = [0.7, 7e-4, 4.2e-4, -5.6e-4];
        let got = [d.scale, d.d_radial, d.d_side, d.d_longitudinal];
        for k in 0..4 {
            assert!((got[k] - hand[k]).abs() <= 1e-15, "{k}: {got:?}");
        }
        // Against the scale of `friction_limited` by central differences where the limit
        // binds: the scale (~0.5) is smooth there; steps of 1e-3 N on forces ~1e3 N leave a
        // truncation ~h^2 scale / |F|^3 ~1e-16 and a rounding ~1e-16 / 2e-3 = 5e-14, against
        // derivatives ~1e-3: 1e-7 of dscale/dN is a wide margin.
        let scale = |n: f64, s: f64, x: f64| friction_limited(&p, n, s, 1.0, x).3;
        for (n, s, x) in [
            (1000.0, -600.0, 800.0),
            (400.0, 300.0, -450.0),
            (50.0, 0.0, 90.0),
        ] {
            let d = friction_limited_derivatives(&p, n, s, x);
            let fd = [
                central(|y| scale(y, s, x), n, 1e-3),
                central(|y| scale(n, y, x), s, 1e-3),
                central(|y| scale(n, s, y), x, 1e-3),
            ];
            let got = [d.d_radial, d.d_side, d.d_longitudinal];
            assert_eq!(d.scale, scale(n, s, x));
            for k in 0..3 {
                assert!(
                    (got[k] - fd[k]).abs() <= 1e-7 * d.d_radial.abs(),
                    "{k}: {got:?} {fd:?}"
                );
            }
        }
        // Below the limit: the creep forces pass unscaled, nothing to differentiate; lifted
        // off (N <= 0): the limit is clipped at zero, so the scale is flat in N.
        let below = friction_limited_derivatives(&p, 2000.0, -600.0, 800.0);
        assert_eq!((below.scale, below.d_radial, below.d_side), (1.0, 0.0, 0.0));
        let lifted = friction_limited_derivatives(&p, -5.0, -600.0, 800.0);
        assert_eq!((lifted.scale, lifted.d_radial), (0.0, 0.0));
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
