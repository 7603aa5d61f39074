//! Drivers of the beam verification problems: a moving constant force and a moving sprung
//! mass on one simply supported span. Both record every step.

use monorail_beam::{Direction, ModeShapes, PointLoad, Range, Route, Span};
use monorail_integrate::{Integrator, Method};

use crate::error::SimError;
use crate::moving_loads::{MovingLoad, MovingLoads};
use crate::sprung_mass::SprungMass;

// Physical ranges of the benchmarks' arguments. Each bound keeps out what has no meaning
// (NaN, infinities, signs) and magnitudes that only look like numbers (a 5e-324 s step, a
// 1e308 N force), which would end as a run that "diverged" or never ends.

/// Moving force (N): from 1 N (the problem is linear: a smaller force is the same run scaled
/// down) to 1e8 N (ten thousand tonnes, a hundred trains' axle loads on one point).
pub const FORCE_N: Range = Range::closed(1.0, 1e8, "N");
/// Speed (m/s): from 1/36 m/s (0.1 km/h, the scenario's slowest train) to 1000 m/s. Not
/// 200 m/s (above every rail vehicle): the moving-load benchmarks are run in terms of the
/// beam's critical speed 2 f1 L, up to and past it, and that is 220 m/s for the 22 m concrete
/// span of the verification report (its alpha = 0.9 case runs at 206 m/s) and more for
/// shorter, stiffer spans.
pub const SPEED_M_S: Range = Range::closed(1.0 / 36.0, 1000.0, "m/s");
/// Time step (s): from 1e-7 s (the scenario's smallest step: 10 MHz, above every beam mode
/// kept) to 1 s (slower than a span's lowest mode, ~0.1 Hz for 1 km).
pub const DT_S: Range = Range::closed(1e-7, 1.0, "s");
/// End time (s): from 1 us (a step or a few) to 1e4 s (the scenario's longest run).
pub const T_END_S: Range = Range::closed(1e-6, 1e4, "s");
/// Sprung mass (kg): from 1 kg (a laboratory model) to 1000 t (five loaded six-car trains).
pub const MASS_KG: Range = Range::closed(1.0, 1e6, "kg");
/// Spring stiffness (N/m): from 1 kN/m (softer than any suspension: 1 t on it bounces at
/// 0.16 Hz) to 1e10 N/m (a rigid contact).
pub const STIFFNESS_N_M: Range = Range::closed(1e3, 1e10, "N/m");
/// Dashpot coefficient (N s/m): 0 to 1e9, five times the largest critical damping
/// 2 sqrt(k m) of the mass and stiffness ranges (2e8).
pub const DAMPING_N_S_M: Range = Range::closed(0.0, 1e9, "N s/m");
/// Gravity (m/s^2): 0 (no weight: the dynamic problem alone) to 100, ten g (the alignment's
/// bound).
pub const GRAVITY_M_S2: Range = Range::closed(0.0, 100.0, "m/s^2");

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

/// A constant force `force` (N) crossing `span` at `speed` (m/s), entering at x = 0 at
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
    let force = FORCE_N.check("force", force)?;
    let speed = SPEED_M_S.check("speed", speed)?;
    let dt = DT_S.check("dt", dt)?;
    let t_end = match t_end {
        Some(t) => T_END_S.check("t_end", t)?,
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
    let mass = MASS_KG.check("mass", mass)?;
    let stiffness = STIFFNESS_N_M.check("stiffness", stiffness)?;
    let speed = SPEED_M_S.check("speed", speed)?;
    let dt = DT_S.check("dt", dt)?;
    let damping = DAMPING_N_S_M.check("damping", damping)?;
    let gravity = GRAVITY_M_S2.check("gravity", gravity)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use monorail_beam::{Section, Theory};

    fn span() -> Span {
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        Span::new(22.0, s, Theory::EulerBernoulli, 1).unwrap()
    }

    /// The message of a run's refusal (`None` when it ran).
    fn refusal(x: f64, run: &dyn Fn(f64) -> Result<(), SimError>) -> Option<String> {
        run(x).err().map(|e| e.to_string())
    }

    fn bounds_hold(range: Range, field: &str, run: &dyn Fn(f64) -> Result<(), SimError>) {
        // Each bound accepted; the nearest values outside refused naming the field and range.
        for x in [range.low, range.high] {
            assert_eq!(refusal(x, run), None, "{field} = {x}");
        }
        let below = range.low - range.low.abs().max(f64::MIN_POSITIVE) * 1e-12;
        for x in [below, range.high * (1.0 + 1e-12), f64::NAN] {
            let e = refusal(x, run).unwrap_or_else(|| panic!("{field} = {x} accepted"));
            let head = format!("{field}: must be {}, got ", range.allowed());
            assert!(e.starts_with(&head), "{e}");
        }
    }

    #[test]
    fn moving_force_arguments_are_held_to_their_ranges_by_name() {
        // Short runs: t_end bounds the steps (a bound of dt or speed alone would run long).
        let s = span();
        let m = Method::from_name("newmark").unwrap();
        let run = |f, v, dt, t| moving_force(&s, Direction::Vertical, f, v, dt, m, Some(t));
        bounds_hold(FORCE_N, "force", &|x| run(x, 20.0, 1e-3, 1e-2).map(drop));
        bounds_hold(SPEED_M_S, "speed", &|x| run(1e5, x, 1e-3, 1e-2).map(drop));
        bounds_hold(DT_S, "dt", &|x| run(1e5, 20.0, x, 1e-6).map(drop));
        bounds_hold(T_END_S, "t_end", &|x| run(1e5, 20.0, 1.0, x).map(drop));
    }

    #[test]
    fn sprung_mass_arguments_are_held_to_their_ranges_by_name() {
        // A 0.1 m span crossed at 1000 m/s in 1e-4 s: a few steps whatever the bound tried
        // (the speed's own test crosses the 22 m span only at the upper bound).
        let short = {
            let s = Section::rectangle(0.05, 0.05, 2.1e11, 0.3, 7850.0, 0.02).unwrap();
            Span::new(0.1, s, Theory::EulerBernoulli, 1).unwrap()
        };
        let m = Method::from_name("newmark").unwrap();
        let run = |span: &Span, mass, k, v, dt, c, g| {
            moving_sprung_mass(span, mass, k, v, dt, c, m, g).map(drop)
        };
        bounds_hold(MASS_KG, "mass", &|x| {
            run(&short, x, 1e6, 1000.0, 1e-5, 0.0, 9.81)
        });
        bounds_hold(STIFFNESS_N_M, "stiffness", &|x| {
            run(&short, 1e3, x, 1000.0, 1e-5, 0.0, 9.81)
        });
        bounds_hold(DAMPING_N_S_M, "damping", &|x| {
            run(&short, 1e3, 1e6, 1000.0, 1e-5, x, 9.81)
        });
        bounds_hold(GRAVITY_M_S2, "gravity", &|x| {
            run(&short, 1e3, 1e6, 1000.0, 1e-5, 0.0, x)
        });
        bounds_hold(DT_S, "dt", &|x| run(&short, 1e3, 1e6, 1000.0, x, 0.0, 9.81));
        // The slowest speed on the short span: 0.1 m at 1/36 m/s is 3.6 s, 360 steps.
        bounds_hold(SPEED_M_S, "speed", &|x| {
            run(&short, 1e3, 1e6, x, 1e-2, 0.0, 9.81)
        });
    }
}
