//! Natural modes of the train on rigid track.
//!
//! The conservative part of the linearised model about static equilibrium under `gravity`:
//! body masses and inertias `M` (diagonal); suspension springs, radial tire springs and the
//! geometric stiffness of the static loads `K` (symmetric). The velocity-dependent creep
//! terms of the tires (cornering, longitudinal slip), which act like damping, are left out, as
//! are all dampers: these are undamped natural frequencies. Each mode's damping ratio is the
//! modal one of the suspension dampers and the tires' radial damping `C`,
//! `zeta = phi' C phi / (2 omega phi' M phi)` for the undamped mode shape `phi` (exact when `C`
//! is diagonal in the modes, the usual estimate otherwise; the creep terms are left out).

use monorail_kinematics::BODY_DOF;
use nalgebra::{DMatrix, SymmetricEigen};

use crate::error::VehicleError;
use crate::train::Train;

/// One natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleMode {
    /// Natural frequency (Hz).
    pub frequency: f64,
    /// The coordinate with the largest share of the mode's kinetic energy, e.g.
    /// `"MCF.car_body.bounce"`.
    pub dominant: String,
    /// That share, in (0, 1].
    pub share: f64,
    /// Readable label, e.g. `"MCF car body bounce"`.
    pub label: String,
    /// Modal damping ratio of the suspension dampers and the tires' radial damping.
    pub damping_ratio: f64,
}

/// Every natural mode of the train on rigid track under `gravity` (m/s^2), ascending in
/// frequency.
pub fn rigid_track_modes(train: &Train, gravity: f64) -> Result<Vec<VehicleMode>, VehicleError> {
    let n = train.n_dof();
    let m = train.mass_diagonal();
    let eq = train.static_equilibrium(gravity)?;
    let (ks, cs) = train.suspension_matrices();
    let k = ks + train.rigid_track_tire_stiffness() + train.static_load_stiffness(&eq);
    let c = cs + train.rigid_track_tire_damping();
    // M^{-1/2} K M^{-1/2}: symmetric, eigenvalues omega^2, eigenvectors in mass-scaled form.
    let a = DMatrix::from_fn(n, n, |i, j| k[(i, j)] / (m[i] * m[j]).sqrt());
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut modes: Vec<VehicleMode> = (0..n)
        .map(|cl| {
            let col = eig.eigenvectors.column(cl);
            let total: f64 = col.iter().map(|x| x * x).sum();
            let (dof, share) = col
                .iter()
                .enumerate()
                .map(|(i, x)| (i, x * x / total))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0, 0.0));
            let dominant = train.dof_name(dof);
            let body = train.body_name(dof / BODY_DOF);
            let label = format!(
                "{} {}",
                body.replace(".car_body", " car body")
                    .replace(".bogie", " bogie "),
                ["lateral", "bounce", "roll", "pitch", "yaw"][dof % BODY_DOF]
            );
            // phi = M^{-1/2} y with |y| = 1, so phi' M phi = 1.
            let omega = eig.eigenvalues[cl].max(0.0).sqrt();
            let phi: Vec<f64> = (0..n).map(|i| col[i] / m[i].sqrt()).collect();
            let modal_c: f64 = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| phi[i] * c[(i, j)] * phi[j])
                .sum();
            VehicleMode {
                frequency: omega / (2.0 * std::f64::consts::PI),
                dominant,
                share,
                label,
                damping_ratio: if omega > 0.0 {
                    modal_c / (2.0 * omega * total)
                } else {
                    0.0
                },
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency.total_cmp(&b.frequency));
    Ok(modes)
}
