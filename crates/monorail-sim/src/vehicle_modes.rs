//! The scenario's train on rigid track: its natural modes.

use monorail_vehicle::{VehicleMode, rigid_track_modes};

use crate::error::SimError;
use crate::scenario::Validated;

/// Natural modes of the scenario's train on rigid track under its gravity, ascending in
/// frequency. Only the train is built (no beam, no irregularity synthesis).
pub fn vehicle_modes<S: Validated + ?Sized>(scenario: &S) -> Result<Vec<VehicleMode>, SimError> {
    let valid = scenario.validated()?;
    let train = valid.train()?;
    Ok(rigid_track_modes(&train, valid.scenario().solver.gravity)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The two bounce frequencies (Hz) of a car body on the in-phase bounce of its two
    /// bogies, from the series springs by hand: `M = diag(m_c, 2 m_b)`,
    /// `K = [[k_z, -k_z], [-k_z, k_z + k_t]]` with `k_z` the four air springs' vertical
    /// stiffness and `k_t` the eight running tires' radial stiffness.
    fn two_mass_bounce(car: &monorail_vehicle::CarParams) -> [f64; 2] {
        let (mc, mb) = (car.car_body.mass, car.bogie.mass);
        let kz = 4.0 * car.air_spring_stiffness[2];
        let kt = 8.0 * car.running_tire.radial_stiffness;
        // Roots of det(K - w^2 M) = 0: w^4 (2 mc mb) - w^2 (kz 2 mb + (kz + kt) mc) + kz kt = 0.
        let (a, b, c) = (2.0 * mc * mb, -(2.0 * mb * kz + mc * (kz + kt)), kz * kt);
        let disc = (b * b - 4.0 * a * c).sqrt();
        [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)]
            .map(|w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI))
    }

    #[test]
    fn one_car_has_the_bounce_of_its_series_springs_at_the_scenarios_load_case() {
        for load_case in ["AW0", "AW3"] {
            let text = format!("[train]\ncars = 1\nload_case = \"{load_case}\"\n");
            let scenario = Scenario::from_toml(&text).unwrap();
            let cars = scenario.cars().unwrap();
            assert_eq!(cars.len(), 1);
            let modes = vehicle_modes(&scenario).unwrap();
            // A car body and two bogies of five coordinates each.
            assert_eq!(modes.len(), 15);
            for f in two_mass_bounce(&cars[0]) {
                let nearest = modes
                    .iter()
                    .map(|m| (m.frequency - f).abs())
                    .fold(f64::INFINITY, f64::min);
                // By symmetry the two roots are exact modes of the full model; the gap is the
                // eigen-solver's error on a 15x15 symmetric matrix (~1e-13 relative) and the
                // quadratic's rounding, far below 1e-9.
                assert!(
                    nearest < 1e-9 * f,
                    "{load_case}: {f} Hz not found ({nearest})"
                );
            }
        }
    }

    #[test]
    fn an_invalid_train_is_an_input_error() {
        let scenario = Scenario::from_toml("[train]\ncars = 1\nload_case = \"AW9\"\n");
        let err = match scenario {
            Ok(s) => vehicle_modes(&s).unwrap_err(),
            Err(e) => e,
        };
        assert!(err.is_input_error());
        assert!(err.to_string().contains("train.load_case"), "{err}");
    }
}
