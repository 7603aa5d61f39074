//! Running a scenario and recording its channels.

use monorail_beam::ModeShapes;
use monorail_contact::BODY_DOF;
use monorail_integrate::Integrator;
use monorail_vehicle::BodyKind;

use crate::error::SimError;
use crate::scenario::Scenario;
use crate::train_system::{CouplingOptions, TrainOnRoute};

/// A contact event with the tire's name.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedEvent {
    pub t: f64,
    pub tire: String,
    /// `true`: contact lost; `false`: regained.
    pub lost: bool,
}

/// Recorded time series: `data[c * n_samples + k]` is channel `c` at `t[k]`.
#[derive(Debug, Clone, Default)]
pub struct Record {
    pub t: Vec<f64>,
    pub channels: Vec<String>,
    pub units: Vec<&'static str>,
    pub data: Vec<f64>,
    pub events: Vec<NamedEvent>,
    /// Static radial force of every tire by name (N), in the train's tire order.
    pub static_tire_forces: Vec<(String, f64)>,
    /// Station of every car body's centre relative to the train's front (m, <= 0), and the
    /// front's station at t = 0 (m): a car's centre is at `front + offset + speed t`.
    pub car_offsets: Vec<(String, f64)>,
    pub front_station: f64,
    /// Speed (m/s).
    pub speed: f64,
}

impl Record {
    pub fn n_samples(&self) -> usize {
        self.t.len()
    }

    /// The samples of one channel.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        let c = self.channels.iter().position(|n| n == name)?;
        let n = self.n_samples();
        Some(&self.data[c * n..(c + 1) * n])
    }
}

/// What one channel reads from the state.
enum Source {
    /// Acceleration of car body `body` at `x` ahead of its centre (m): vertical, or lateral
    /// as felt in the floor.
    CarBody { body: usize, x: f64, lateral: bool },
    /// Radial force of a tire.
    TireForce(usize),
    /// Mid-span motion of a span: its vertical deflection (positive downward) or that
    /// deflection's acceleration, the shear centre's lateral deflection (positive left), or
    /// the section's roll (right-handed about x: positive raises the left side).
    Midspan { span: usize, quantity: Midspan },
    /// Quasi-static mid-span deflection under the static tire loads, of a span.
    MidspanStatic(usize),
}

/// What a mid-span channel reads from the section motion.
#[derive(Clone, Copy)]
enum Midspan {
    Deflection,
    Acceleration,
    LateralDeflection,
    Torsion,
}

/// Run a scenario: the train starts at rest in static equilibrium on rigid ground with its
/// front `route.approach` before the first span and runs until `solver.t_end`.
pub fn simulate(scenario: &Scenario) -> Result<Record, SimError> {
    simulate_with_progress(scenario, &mut |_| true)
}

/// [`simulate`], calling `progress(fraction done)` about a hundred times over the run and at
/// least every 0.1 s of work (also while the irregularities are synthesized, with fraction
/// 0); the run stops with [`SimError::Cancelled`] when it returns `false`.
pub fn simulate_with_progress(
    scenario: &Scenario,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Record, SimError> {
    let b = scenario.build_cancellable(&mut || !progress(0.0))?;
    let b_gravity = b.gravity;
    let eq = b
        .train
        .static_equilibrium(b.gravity)
        .map_err(|e| SimError::invalid("train", "a train supported by its tires", e))?;
    let opts = CouplingOptions {
        speed: b.speed,
        front_station: 0.0,
        shear_centre_depth: b.shear_centre_depth,
    };
    let mut system = TrainOnRoute::new(b.train, b.route, b.track, &eq, opts)?;
    // Sizes in checked arithmetic: a step count that does not fit, or a product that would
    // wrap, is refused naming the field (validation bounds both well before).
    let steps = (b.t_end / b.dt).ceil();
    if !(steps.is_finite() && (0.0..=crate::scenario::MAX_STEPS).contains(&steps)) {
        return Err(SimError::invalid(
            "solver.dt",
            "large enough for at most 5e7 steps over solver.t_end",
            b.dt,
        ));
    }
    let n_steps = steps as usize;
    let n_samples = n_steps / b.record_every.max(1) + 1;
    let (channels, units, sources) = channel_list(&system);
    if channels
        .len()
        .checked_mul(n_samples)
        .is_none_or(|n| n > 400_000_000)
    {
        return Err(SimError::invalid(
            "solver.output_rate",
            "low enough for at most 4e8 recorded values",
            scenario.solver.output_rate,
        ));
    }
    let (q0, v0) = system.initial_state();
    let mut integ = Integrator::new(&mut system, b.method, b.dt, 0.0, &q0, &v0)
        .map_err(SimError::in_scenario)?;
    let train = system.train();
    let static_tire_forces = system
        .static_tire_forces()
        .into_iter()
        .enumerate()
        .map(|(i, f)| (train.tire_name(i), f))
        .collect();
    let car_offsets = train
        .bodies()
        .iter()
        .filter(|b| b.kind == BodyKind::CarBody)
        .map(|b| (train.cars()[b.car].name.clone(), b.station_offset))
        .collect();
    let mut record = Record {
        t: Vec::with_capacity(n_samples),
        channels,
        units,
        data: vec![0.0; sources.len() * n_samples],
        events: Vec::new(),
        static_tire_forces,
        car_offsets,
        front_station: opts.front_station,
        speed: b.speed,
    };
    let midspan: Vec<ModeShapes> = system
        .route()
        .spans()
        .iter()
        .map(|s| {
            let mut m = ModeShapes::new(s.n_modes());
            m.evaluate(s.length(), 0.5 * s.length());
            m
        })
        .collect();
    let beam0 = system.beam_offset();
    let mut sample = 0;
    let report_every = (n_steps / 100).max(1);
    let mut last_report = std::time::Instant::now();
    let report_interval = std::time::Duration::from_millis(100);
    for step in 0..=n_steps {
        if (step % report_every == 0 || last_report.elapsed() >= report_interval) && {
            last_report = std::time::Instant::now();
            !progress(step as f64 / n_steps.max(1) as f64)
        } {
            return Err(SimError::Cancelled {
                t: step as f64 * b.dt,
            });
        }
        if step > 0 {
            integ.step(&mut system)?;
        }
        let s = integ.state();
        match integ {
            // Zhai's last force evaluation was at this accepted state.
            Integrator::Explicit(_) => system.commit_contacts(s.t),
            Integrator::Implicit(_) => system.observe_contacts(s.t, &s.q, &s.v),
        }
        if step % b.record_every != 0 {
            continue;
        }
        record.t.push(s.t);
        for (c, src) in sources.iter().enumerate() {
            let value = match *src {
                Source::CarBody { body, x, lateral } => {
                    let o = body * BODY_DOF;
                    if lateral {
                        // Along the rolled car-body floor: cos(phi) times the point's lateral
                        // acceleration in the yawing frame, y'' + x psi'' + v^2 (kappa + x
                        // kappa') (with the frame's centripetal and yaw accelerations), plus
                        // sin(phi) times its vertical specific force g + z'' - x theta''.
                        let ps = system.track().plan.state(system.body_station(body, s.t));
                        let v2 = system.speed().powi(2);
                        let (sp, cp) = s.q[o + 2].sin_cos();
                        cp * (s.a[o] + x * s.a[o + 4] + v2 * (ps.curvature + x * ps.curvature_rate))
                            + sp * (b_gravity + s.a[o + 1] - x * s.a[o + 3])
                    } else {
                        // u_z = z - theta x
                        s.a[o + 1] - x * s.a[o + 3]
                    }
                }
                Source::TireForce(i) => system.radial_forces()[i],
                Source::Midspan { span, quantity } => {
                    let o = beam0 + system.route().dof_offset(span);
                    let sp = &system.route().spans()[span];
                    let x = match quantity {
                        Midspan::Acceleration => &s.a,
                        _ => &s.q,
                    };
                    let m = sp.section_motion(&midspan[span], &x[o..o + sp.n_dof()]);
                    match quantity {
                        Midspan::Deflection | Midspan::Acceleration => -m.w,
                        Midspan::LateralDeflection => m.v,
                        Midspan::Torsion => m.phi,
                    }
                }
                Source::MidspanStatic(span) => system.static_midspan_deflection(span, s.t),
            };
            record.data[c * n_samples + sample] = value;
        }
        sample += 1;
    }
    debug_assert_eq!(sample, n_samples);
    record.events = system
        .contact_monitor()
        .events()
        .iter()
        .map(|e| NamedEvent {
            t: e.t,
            tire: system.train().tire_name(e.tire),
            lost: e.lost,
        })
        .collect();
    Ok(record)
}

fn channel_list(system: &TrainOnRoute) -> (Vec<String>, Vec<&'static str>, Vec<Source>) {
    let mut names = Vec::new();
    let mut units = Vec::new();
    let mut sources = Vec::new();
    let train = system.train();
    // Each car body at its centre and over its bogie centres (docs/evaluation.md, Car body).
    for (i, body) in train.bodies().iter().enumerate() {
        if body.kind == BodyKind::CarBody {
            let car = &train.cars()[body.car].name;
            let mut points = vec![("car_body".to_owned(), 0.0)];
            for b in train.bodies() {
                if let (true, BodyKind::Bogie(k)) = (b.car == body.car, b.kind) {
                    points.push((
                        format!("car_body.over_bogie{k}"),
                        b.station_offset - body.station_offset,
                    ));
                }
            }
            for (place, x) in points {
                for (dir, lateral) in [("vertical", false), ("lateral", true)] {
                    names.push(format!("{car}.{place}.acceleration.{dir}"));
                    units.push("m/s^2");
                    sources.push(Source::CarBody {
                        body: i,
                        x,
                        lateral,
                    });
                }
            }
        }
    }
    for t in 0..train.tires().len() {
        names.push(format!("{}.force", train.tire_name(t)));
        units.push("N");
        sources.push(Source::TireForce(t));
    }
    for s in 0..system.route().spans().len() {
        let mut midspan = |what: &str, unit, source| {
            names.push(format!("span{}.midspan.{what}", s + 1));
            units.push(unit);
            sources.push(source);
        };
        let motion = |quantity| Source::Midspan { span: s, quantity };
        midspan("deflection", "m", motion(Midspan::Deflection));
        midspan("acceleration", "m/s^2", motion(Midspan::Acceleration));
        midspan("static_deflection", "m", Source::MidspanStatic(s));
        midspan(
            "lateral_deflection",
            "m",
            motion(Midspan::LateralDeflection),
        );
        midspan("torsion", "rad", motion(Midspan::Torsion));
    }
    (names, units, sources)
}
