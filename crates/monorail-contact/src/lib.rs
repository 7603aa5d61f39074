//! The tire-contact model of a straddle-type monorail: radial spring-damper along the surface
//! normal with preload and unilateral contact, cornering force and aligning moment from the
//! slip angle, longitudinal slip of the running tires, and the contact kinematics (rigid-body
//! point Jacobians) that map a tire force onto vehicle degrees of freedom.
//!
//! Frames (docs/vehicle-model.md section 1): x forward, y left, z up; a rigid body's five
//! coordinates are `(y, z, phi, theta, psi)` (lateral, vertical, roll, pitch, yaw), small
//! motions. The derivation of every sign is in `docs/vehicle-model.md` sections 1 and 3 and
//! `docs/coupled-model.md` sections 3-6.

pub mod events;
pub mod kinematics;
pub mod tire;

pub use events::{ContactEvent, ContactMonitor};
pub use kinematics::{
    BODY_DOF, PointJacobian, Rotation, add_point_force, cross, point_jacobian, point_motion,
    sin_cos,
};
pub use tire::{
    TireKind, TireParams, friction_limited, longitudinal_force, radial_force,
    radial_force_unclipped, side_force_and_moment,
};
