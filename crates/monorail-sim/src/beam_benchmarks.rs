//! Drivers of the beam verification problems: a moving constant force and a moving sprung
//! mass on one simply supported span. Both record every step.

use monorail_beam::{Direction, ModeShapes, PointLoad, Route, Span};
use monorail_integrate::{Integrator, Method};

use crate::error::{SimError, non_negative, positive};
use crate::moving_loads::{MovingLoad, MovingLoads};
use crate::sprung_mass::SprungMass;

/// Largest number of recorded samples (a guard against a dt that would exhaust memory).
pub const MAX_SAMPLES: usize = 20_000_000;

/// Time histories of the moving-force problem.
#[derive(Debug, Clone, Default)]
pub struct MovingForceRecord {
    pub t: Vec<f64>,
    pub load_position: Vec<f64>,
    /// Mid-span deflection along the force (m, positive along the force).
    pub midspan_deflection: Vec<f64>,
    /// Mid-span acceleration along the force (m/s^2).
    pub midspan_acceleration: Vec<f64>,
}

/// Time histories of the sprung-mass problem; every quantity positive downward.
#[derive(Debug, Clone, Default)]
pub struct SprungMassRecord {
    pub t: Vec<f64>,
    pub midspan_deflection: Vec<f64>,
    /// Displacement of the mass from its static equilibrium on rigid ground (m).
    pub mass_displacement: Vec<f64>,
    pub mass_acceleration: Vec<f64>,
}

impl MovingForceRecord {
    fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            load_position: Vec::with_capacity(n),
            midspan_deflection: Vec::with_capacity(n),
            midspan_acceleration: Vec::with_capacity(n),
        }
    }
}

impl SprungMassRecord {
    fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            midspan_deflection: Vec::with_capacity(n),
            mass_displacement: Vec::with_capacity(n),
            mass_acceleration: Vec::with_capacity(n),
        }
    }
}

fn step_count(dt: f64, t_end: f64) -> Result<usize, SimError> {
    let n = (t_end / dt).ceil();
    if n > MAX_SAMPLES as f64 {
        return Err(SimError::invalid(
            "dt",
            &format!("large enough for at most {MAX_SAMPLES} steps until t_end = {t_end} s"),
            dt,
        ));
    }
    Ok((n as usize).max(1))
}

/// A constant force `force` (N, > 0) crossing `span` at `speed` (m/s), entering at x = 0 at
/// t = 0. Vertical: the force acts downward; lateral: towards +y. `t_end` defaults to the
/// time the load leaves the span.
pub fn moving_force(
    span: &Span,
    direction: Direction,
    force: f64,
    speed: f64,
    dt: f64,
    method: Method,
    t_end: Option<f64>,
) -> Result<MovingForceRecord, SimError> {
    let force = positive("force", force)?;
    let speed = positive("speed", speed)?;
    let dt = positive("dt", dt)?;
    let t_end = match t_end {
        Some(t) => positive("t_end", t)?,
        None => span.length() / speed,
    };
    let (load, sign) = match direction {
        Direction::Vertical => (
            PointLoad {
                fz: -force,
                ..PointLoad::default()
            },
            -1.0,
        ),
        Direction::Lateral => (
            PointLoad {
                fy: force,
                ..PointLoad::default()
            },
            1.0,
        ),
        other => {
            return Err(SimError::invalid(
                "direction",
                "\"vertical\" or \"lateral\"",
                format!("{:?}", format!("{other:?}").to_lowercase()),
            ));
        }
    };
    let n_steps = step_count(dt, t_end)?;
    let route = Route::new(vec![span.clone()], 0.0)?;
    let mut system = MovingLoads::new(
        route,
        vec![MovingLoad {
            initial_station: 0.0,
            load,
        }],
        speed,
    );
    let n = span.n_dof();
    let zeros = vec![0.0; n];
    let mut integ = Integrator::new(&mut system, method, dt, 0.0, &zeros, &zeros)?;
    let mut mid = ModeShapes::new(span.n_modes());
    mid.evaluate(span.length(), 0.5 * span.length());
    let pick = |m: monorail_beam::SectionMotion| match direction {
        Direction::Vertical => sign * m.w,
        _ => sign * m.v,
    };
    let mut rec = MovingForceRecord::with_capacity(n_steps + 1);
    for step in 0..=n_steps {
        if step > 0 {
            integ.step(&mut system)?;
        }
        let s = integ.state();
        rec.t.push(s.t);
        rec.load_position.push(system.load_station(0, s.t));
        rec.midspan_deflection
            .push(pick(span.section_motion(&mid, &s.q)));
        rec.midspan_acceleration
            .push(pick(span.section_motion(&mid, &s.a)));
    }
    Ok(rec)
}

/// A mass `mass` (kg) on a spring `stiffness` (N/m) and dashpot `damping` (N s/m) crossing
/// `span` at `speed` (m/s), entering at x = 0, t = 0 in static equilibrium; until it leaves.
#[allow(clippy::too_many_arguments)]
pub fn moving_sprung_mass(
    span: &Span,
    mass: f64,
    stiffness: f64,
    speed: f64,
    dt: f64,
    damping: f64,
    method: Method,
    gravity: f64,
) -> Result<SprungMassRecord, SimError> {
    let mass = positive("mass", mass)?;
    let stiffness = positive("stiffness", stiffness)?;
    let speed = positive("speed", speed)?;
    let dt = positive("dt", dt)?;
    let damping = non_negative("damping", damping)?;
    let gravity = non_negative("gravity", gravity)?;
    let n_steps = step_count(dt, span.length() / speed)?;
    let mut system = SprungMass::new(span.clone(), mass, stiffness, damping, speed, gravity);
    let zeros = vec![0.0; system.span().n_dof() + 1];
    let mut integ = Integrator::new(&mut system, method, dt, 0.0, &zeros, &zeros)?;
    let mut mid = ModeShapes::new(span.n_modes());
    mid.evaluate(span.length(), 0.5 * span.length());
    let u = system.mass_dof();
    let mut rec = SprungMassRecord::with_capacity(n_steps + 1);
    for step in 0..=n_steps {
        if step > 0 {
            integ.step(&mut system)?;
        }
        let s = integ.state();
        rec.t.push(s.t);
        rec.midspan_deflection
            .push(-span.section_motion(&mid, &s.q[..u]).w);
        rec.mass_displacement.push(-s.q[u]);
        rec.mass_acceleration.push(-s.a[u]);
    }
    Ok(rec)
}
