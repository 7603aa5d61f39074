//! Running a scenario and recording its channels.

use monorail_beam::{Direction, ModeShapes, PointEntry, Span, Spectrum};
use monorail_integrate::{Integrator, Method, ZhaiParams};
use monorail_kinematics::BODY_DOF;
use monorail_vehicle::BodyKind;

use std::sync::Arc;

use monorail_track::Track;
use monorail_vehicle::StaticEquilibrium;

use crate::error::SimError;
use crate::scenario::{BuiltScenario, OutputSection, ValidScenario, Validated};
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
    /// Per tire, by name: its bogie's centre ahead of its car body's centre, and the tire's
    /// contact point ahead of its bogie's centre, both measured along the car (m).
    pub tire_offsets: Vec<(String, f64, f64)>,
    /// Speed (m/s).
    pub speed: f64,
    /// Recorded samples per second (Hz): `1 / (dt * record_every)`, reported as
    /// `solver.output_rate` itself when that is what the integer interval gives.
    pub sample_rate: f64,
    /// The integration step of the run (s): `solver.dt`, or the automatic step.
    pub step: f64,
    /// Upper frequency (Hz) of the band in which a deck's acceleration is judged, per span:
    /// the greatest of 30 Hz, 1.5 times its first vertical bending frequency and its third
    /// (EN 1990 Annex A2, A2.4.4.2.1).
    pub deck_band: Vec<f64>,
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

/// The explicit step when `solver.dt` is not set: the default step, divided by the smallest
/// integer that puts it below 90 % of Zhai's stability limit (which the vehicle sets, e.g. the
/// tire creep of a slow train), with the recording interval multiplied by the same integer so
/// the sample rate stays the requested one. An explicit `solver.dt` is used as given (and
/// refused above the limit).
fn automatic_explicit_step(
    system: &TrainOnRoute,
    params: ZhaiParams,
    dt: f64,
    record_every: usize,
) -> (f64, usize) {
    match monorail_integrate::zhai::stability_limit(system, params) {
        Some((limit, ..)) if dt > 0.9 * limit => {
            let k = (dt / (0.9 * limit)).ceil().max(1.0);
            // k <= dt / (0.9 limit) + 1 stays small: a limit below 1e-9 s would be a model
            // error that the integrator reports.
            let k = k.min(1e6) as usize;
            (dt / k as f64, record_every * k)
        }
        _ => (dt, record_every),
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
    /// Coordinate `dof` of body `body` (lateral, bounce, roll, pitch, yaw), less its rest pose
    /// on the track when `relative`.
    Body {
        body: usize,
        dof: usize,
        relative: bool,
    },
    /// Component `axis` of the dynamic force of suspension connection `connection`.
    Suspension { connection: usize, axis: usize },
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
/// front `route.approach` before the first span and runs until `solver.t_end`. A
/// [`crate::Scenario`] is validated first (once); a [`ValidScenario`] is run as it is.
pub fn simulate<S: Validated + ?Sized>(scenario: &S) -> Result<Record, SimError> {
    simulate_with_progress(scenario, &mut |_| true)
}

/// [`simulate`], calling `progress(fraction done)` about a hundred times over the run and at
/// least every 0.1 s of work (also while the irregularities are synthesized, with fraction
/// 0); the run stops with [`SimError::Cancelled`] when it returns `false`.
pub fn simulate_with_progress<S: Validated + ?Sized>(
    scenario: &S,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Record, SimError> {
    let valid = scenario.validated()?;
    let b = valid.build_cancellable(&mut || !progress(0.0))?;
    let eq = static_equilibrium(&b)?;
    run_built(&valid, &b, Arc::clone(&b.track), &eq, progress)
}

/// The train's rest state on rigid ground, before the run.
pub(crate) fn static_equilibrium(b: &BuiltScenario) -> Result<StaticEquilibrium, SimError> {
    b.train
        .static_equilibrium(b.gravity)
        .map_err(|e| SimError::invalid("train", "a train supported by its tires", e))
}

/// The coupled system of a built model over `track`, from the static equilibrium `eq`, with
/// the step and recording interval it runs at.
fn start(
    valid: &ValidScenario,
    b: &BuiltScenario,
    track: Arc<Track>,
    eq: &StaticEquilibrium,
) -> Result<(TrainOnRoute, f64, usize), SimError> {
    let opts = CouplingOptions {
        speed: b.speed,
        front_station: 0.0,
        shear_centre_depth: b.shear_centre_depth,
    };
    let system = TrainOnRoute::new(b.train.clone(), b.route.clone(), track, eq, opts)?;
    let (dt, record_every) = match (valid.scenario().solver.dt, b.method) {
        (None, Method::Zhai(params)) => {
            automatic_explicit_step(&system, params, b.dt, b.record_every)
        }
        _ => (b.dt, b.record_every),
    };
    Ok((system, dt, record_every))
}

/// Everything a run of the built model would refuse at its start (the step against the
/// explicit stability limit, the integrator's settings), checked without running; returns
/// the names of the channels it would record and their number of samples.
pub(crate) fn check_start(
    valid: &ValidScenario,
    b: &BuiltScenario,
    eq: &StaticEquilibrium,
) -> Result<(Vec<String>, usize), SimError> {
    let (mut system, dt, record_every) = start(valid, b, Arc::clone(&b.track), eq)?;
    let (q0, v0) = system.initial_state();
    Integrator::new(&mut system, b.method, dt, 0.0, &q0, &v0).map_err(SimError::in_scenario)?;
    let n_samples = ((b.t_end / dt).ceil() as usize) / record_every.max(1) + 1;
    Ok((channel_list(&system, &valid.scenario().output).0, n_samples))
}

/// Run a built model over `track` (the model's own, or another realization of its
/// irregularities) from the static equilibrium `eq`.
pub(crate) fn run_built(
    valid: &ValidScenario,
    b: &BuiltScenario,
    track: Arc<Track>,
    eq: &StaticEquilibrium,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Record, SimError> {
    let b_gravity = b.gravity;
    let scenario = valid.scenario();
    let (mut system, dt, record_every) = start(valid, b, track, eq)?;
    // Sizes in checked arithmetic: a step count that does not fit, or a product that would
    // wrap, is refused naming the field. Validation bounded the count at the scenario's
    // step; only a smaller automatic step needs it bounded again.
    let steps = (b.t_end / dt).ceil();
    if dt != b.dt && !(steps.is_finite() && (0.0..=crate::scenario::MAX_STEPS).contains(&steps)) {
        // Name what the user set: the end time if given, else the step (the end time is then
        // the time to cross the route).
        return Err(match scenario.solver.t_end {
            Some(t_end) => SimError::invalid(
                "solver.t_end",
                &format!(
                    "at most 5e7 steps of {dt} s, i.e. <= {} s",
                    crate::scenario::MAX_STEPS * dt
                ),
                t_end,
            ),
            None => SimError::invalid(
                "solver.dt",
                &format!(
                    "large enough for at most 5e7 steps over the {} s run",
                    b.t_end
                ),
                dt,
            ),
        });
    }
    let n_steps = steps as usize;
    let n_samples = n_steps / record_every.max(1) + 1;
    let (channels, units, sources) = channel_list(&system, &scenario.output);
    let needs_suspension = sources
        .iter()
        .any(|s| matches!(s, Source::Suspension { .. }));
    if channels
        .len()
        .checked_mul(n_samples)
        .is_none_or(|n| n > 400_000_000)
    {
        return Err(SimError::invalid(
            "solver.output_rate",
            &format!(
                "low enough for at most 4e8 recorded values ({} channels x {n_samples} \
                 samples here; else shorten solver.t_end or record fewer spans/cars)",
                channels.len()
            ),
            scenario.solver.output_rate,
        ));
    }
    let (q0, v0) = system.initial_state();
    let mut integ =
        Integrator::new(&mut system, b.method, dt, 0.0, &q0, &v0).map_err(SimError::in_scenario)?;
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
    let tire_offsets = train
        .tires()
        .iter()
        .enumerate()
        .map(|(i, tire)| {
            let bogie = &train.bodies()[tire.body];
            let car_body = train
                .bodies()
                .iter()
                .find(|x| x.car == bogie.car && x.kind == BodyKind::CarBody)
                .map_or(bogie.station_offset, |x| x.station_offset);
            (
                train.tire_name(i),
                bogie.station_offset - car_body,
                tire.offset[0],
            )
        })
        .collect();
    let interval = dt * record_every as f64;
    let requested = scenario.solver.output_rate;
    let sample_rate = if (requested * interval - 1.0).abs() <= 1e-9 {
        requested
    } else {
        1.0 / interval
    };
    // Decimal sample times only when the recording interval is the asked-for one to a few
    // ulps (not merely within the 1e-9 that names the rate): then `k / rate` and the steps'
    // own times agree to the last bits.
    let exact_times = (requested * interval - 1.0).abs() <= 4.0 * f64::EPSILON;
    let mut record = Record {
        t: Vec::with_capacity(n_samples),
        channels,
        units,
        data: vec![0.0; sources.len() * n_samples],
        events: Vec::new(),
        static_tire_forces,
        car_offsets,
        front_station: 0.0,
        tire_offsets,
        speed: b.speed,
        sample_rate,
        step: dt,
        deck_band: system
            .route()
            .spans()
            .iter()
            .map(|sp| {
                let f = sp
                    .frequencies(Direction::Vertical, Spectrum::Bending)
                    .unwrap_or_default();
                let third = f.get(2).copied().unwrap_or(0.0);
                30f64
                    .max(1.5 * f.first().copied().unwrap_or(0.0))
                    .max(third)
            })
            .collect(),
    };
    // Each span's mid-span map (the span's point map on the shear-centre axis at L/2),
    // reduced to its non-zeros once: a sample costs a few dot products per span.
    let beam0 = system.beam_offset();
    let probes: Vec<MidspanProbe> = system
        .route()
        .spans()
        .iter()
        .enumerate()
        .map(|(k, sp)| MidspanProbe::new(sp, beam0 + system.route().dof_offset(k)))
        .collect();
    let mut span_static = vec![0.0; probes.len()];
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
                t: step as f64 * dt,
            });
        }
        if step > 0 {
            integ.step(&mut system)?;
        }
        let s = integ.state();
        if integ.forces_at_accepted_state() {
            // The step's last force evaluation was at this state (Zhai; Newmark's last Newton
            // iterate, within its tolerance): its radial forces are the state's.
            system.commit_contacts(s.t);
        } else {
            system.observe_contacts(s.t, &s.q, &s.v);
        }
        if step % record_every != 0 {
            continue;
        }
        // The sample's time as `k / rate` when the interval is exactly the one asked for:
        // the decimal times a user expects (7.906, not 7.906000000000001, which `step * dt`
        // gives); within an ulp of the state's own time.
        record.t.push(if exact_times {
            record.t.len() as f64 / sample_rate
        } else {
            s.t
        });
        // The quasi-static deflection of every span, once per sample.
        system.static_midspan_deflections(s.t, &mut span_static);
        let suspension = if needs_suspension {
            system.connection_forces(s.t, &s.q, &s.v)
        } else {
            Vec::new()
        };
        for (c, src) in sources.iter().enumerate() {
            let value = match *src {
                Source::CarBody { body, x, lateral } => {
                    let o = body * BODY_DOF;
                    if lateral {
                        // Along the rolled car-body floor: cos(phi) times the point's lateral
                        // acceleration in the yawing frame, y'' + x psi'' + v^2 (kappa + x
                        // kappa') (with the frame's centripetal and yaw accelerations), plus
                        // sin(phi) times its vertical specific force g + z'' - x theta''.
                        let (kappa, kappa_rate) = system.body_curvature(body, s.t);
                        let v2 = system.speed().powi(2);
                        let (sp, cp) = s.q[o + 2].sin_cos();
                        cp * (s.a[o] + x * s.a[o + 4] + v2 * (kappa + x * kappa_rate))
                            + sp * (b_gravity + s.a[o + 1] - x * s.a[o + 3])
                    } else {
                        // u_z = z - theta x
                        s.a[o + 1] - x * s.a[o + 3]
                    }
                }
                Source::TireForce(i) => system.radial_forces()[i],
                Source::Midspan { span, quantity } => {
                    let p = &probes[span];
                    match quantity {
                        Midspan::Deflection => -dot(&p.w, &s.q),
                        Midspan::Acceleration => -dot(&p.w, &s.a),
                        Midspan::LateralDeflection => dot(&p.v, &s.q),
                        Midspan::Torsion => dot(&p.phi, &s.q),
                    }
                }
                Source::MidspanStatic(span) => span_static[span],
                Source::Body {
                    body,
                    dof,
                    relative,
                } => {
                    let rest = if relative {
                        system.rest_pose(body, s.t)[dof]
                    } else {
                        0.0
                    };
                    s.q[body * BODY_DOF + dof] - rest
                }
                Source::Suspension { connection, axis } => suspension[connection][axis],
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

/// The mid-span section's vertical and lateral deflection and roll of one span as sparse rows
/// over the system's coordinates.
struct MidspanProbe {
    w: Vec<(usize, f64)>,
    v: Vec<(usize, f64)>,
    phi: Vec<(usize, f64)>,
}

impl MidspanProbe {
    fn new(span: &Span, offset: usize) -> Self {
        let mut shapes = ModeShapes::new(span.n_modes());
        shapes.evaluate(span.length(), 0.5 * span.length());
        let mut p = Self {
            w: Vec::new(),
            v: Vec::new(),
            phi: Vec::new(),
        };
        span.for_each_point_entry(&shapes, 0.0, 0.0, |k, e| {
            let (row, x) = match e {
                PointEntry::Displacement(2, x) => (&mut p.w, x),
                PointEntry::Displacement(1, x) => (&mut p.v, x),
                PointEntry::Rotation(0, x) => (&mut p.phi, x),
                _ => return,
            };
            if x != 0.0 {
                row.push((offset + k, x));
            }
        });
        p
    }
}

#[inline]
fn dot(row: &[(usize, f64)], x: &[f64]) -> f64 {
    row.iter().map(|&(k, c)| c * x[k]).sum()
}

fn channel_list(
    system: &TrainOnRoute,
    output: &OutputSection,
) -> (Vec<String>, Vec<&'static str>, Vec<Source>) {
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
    for group in &output.channels {
        optional_channels(system, group, &mut names, &mut units, &mut sources);
    }
    (names, units, sources)
}

/// The channels of one `[output]` group (docs/scenario.md, `[output]`).
fn optional_channels(
    system: &TrainOnRoute,
    group: &str,
    names: &mut Vec<String>,
    units: &mut Vec<&'static str>,
    sources: &mut Vec<Source>,
) {
    let train = system.train();
    let mut push = |name: String, unit, source| {
        names.push(name);
        units.push(unit);
        sources.push(source);
    };
    match group {
        "displacement" | "roll" => {
            let picks: &[(&str, usize, &str, bool)] = if group == "roll" {
                &[
                    ("roll.relative", 2, "rad", true),
                    ("roll.total", 2, "rad", false),
                ]
            } else {
                &[
                    ("displacement.lateral", 0, "m", true),
                    ("displacement.bounce", 1, "m", true),
                    ("displacement.pitch", 3, "rad", true),
                    ("displacement.yaw", 4, "rad", true),
                ]
            };
            for body in 0..train.bodies().len() {
                for &(what, dof, unit, relative) in picks {
                    let source = Source::Body {
                        body,
                        dof,
                        relative,
                    };
                    push(format!("{}.{what}", train.body_name(body)), unit, source);
                }
            }
        }
        "suspension_force" => {
            for (connection, c) in train.connections().iter().enumerate() {
                for (axis, dir) in ["along", "lateral", "vertical"].into_iter().enumerate() {
                    let source = Source::Suspension { connection, axis };
                    push(format!("{}.force.{dir}", c.name), "N", source);
                }
            }
        }
        _ => unreachable!("output.channels is validated"),
    }
}
