//! The train as rigid bodies, suspension connections and tires, with its constant matrices.
//!
//! Coordinates: 5 per body, `(y, z, phi, theta, psi)`, bodies in the order car body, front
//! bogie (1), rear bogie (2) of each car, cars front to back. Every connection and tire acts
//! at a point whose small motion is `G(r) q_body` ([`monorail_kinematics::point_jacobian`]).

use monorail_contact::{TireKind, TireParams, radial_force_derivatives, radial_force_unclipped};
use monorail_kinematics::{BODY_DOF, point_jacobian, point_motion};
use nalgebra::{DMatrix, DVector};

use crate::coupler::CouplerParams;
use crate::error::VehicleError;
use crate::params::{BodyInertia, CarParams};
use crate::suspension::ConnectionFrame;

/// What a body is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    CarBody,
    /// Bogie 1 (front) or 2 (rear).
    Bogie(u8),
}

/// A rigid body of the train.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub car: usize,
    pub kind: BodyKind,
    /// Station of the body's centre relative to the front of the train (m, <= 0).
    pub station_offset: f64,
    /// Height of its centre of gravity above the running surface (m).
    pub cg_height: f64,
    pub inertia: BodyInertia,
}

/// Where a tire sits on its bogie.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TirePosition {
    FrontLeft,
    FrontRight,
    RearLeft,
    RearRight,
    Left,
    Right,
}

impl TirePosition {
    pub fn name(self) -> &'static str {
        match self {
            Self::FrontLeft => "front_left",
            Self::FrontRight => "front_right",
            Self::RearLeft => "rear_left",
            Self::RearRight => "rear_right",
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

/// One tire: its bogie, the contact point relative to the bogie's centre of gravity, and the
/// outward unit normal of the surface it rolls on (+z top, +y left face, -y right face).
#[derive(Debug, Clone, PartialEq)]
pub struct Tire {
    pub body: usize,
    pub kind: TireKind,
    pub position: TirePosition,
    pub offset: [f64; 3],
    pub normal: [f64; 3],
    pub params: TireParams,
    /// Tread radius (m), when the preset gives it.
    pub tread_radius: Option<f64>,
}

/// A spring-damper between points of two bodies, diagonal in track axes (x, y, z).
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub name: String,
    pub body_a: usize,
    pub body_b: usize,
    pub offset_a: [f64; 3],
    pub offset_b: [f64; 3],
    pub stiffness: [f64; 3],
    pub damping: [f64; 3],
}

/// Static equilibrium on rigid, smooth, straight track.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticEquilibrium {
    /// Body displacements from the unloaded reference (m, rad).
    pub q: Vec<f64>,
    /// Radial force of every tire (N), in [`Train::tires`] order.
    pub tire_forces: Vec<f64>,
    /// Force of every connection on its `body_b` (N, track axes), in
    /// [`Train::connections`] order; `body_a` carries the opposite.
    pub connection_forces: Vec<[f64; 3]>,
}

/// Geometric stiffness of a constant force `force` (track axes) acting at offset `r` of a body,
/// on the body's rotations `(phi, theta, psi)`: the second-order motion of the point,
/// `u2 = theta x (theta x r) / 2`, makes the force's potential `-F . u` quadratic in the
/// angles, with Hessian `K = (F . r) I - (F r' + r F') / 2`. A load pressing on a point below
/// the centre of gravity (`F . r < 0`) destabilizes; a squeezing preload stabilizes.
pub fn force_geometric_stiffness(force: [f64; 3], r: [f64; 3]) -> [[f64; 3]; 3] {
    let fr: f64 = (0..3).map(|i| force[i] * r[i]).sum();
    let mut k = [[0.0; 3]; 3];
    for (i, row) in k.iter_mut().enumerate() {
        for (j, kij) in row.iter_mut().enumerate() {
            *kij = if i == j { fr } else { 0.0 } - 0.5 * (force[i] * r[j] + r[i] * force[j]);
        }
    }
    k
}

/// The elements of one car junction, as indices into [`Train::connections`].
#[derive(Debug, Clone, PartialEq)]
pub struct CouplerLink {
    /// `coupler{k}`, `k` from 1 at the junction behind the front car.
    pub name: String,
    /// The front car (its car body is each element's `body_a`).
    pub front_car: usize,
    /// The coupler's lateral and vertical spring-damper.
    pub coupler: usize,
    /// The inter-car dampers (yaw dampers left and right, lateral damper), when present.
    pub dampers: Vec<usize>,
}

/// A train of cars.
#[derive(Debug, Clone)]
pub struct Train {
    cars: Vec<CarParams>,
    bodies: Vec<Body>,
    tires: Vec<Tire>,
    connections: Vec<Connection>,
    /// The coupler values and the junctions' elements, which follow the suspension's in
    /// `connections`.
    coupler: Option<CouplerParams>,
    couplers: Vec<CouplerLink>,
}

impl Train {
    /// Build the train from validated car parameters, front car first.
    pub fn new(cars: Vec<CarParams>) -> Result<Self, VehicleError> {
        if cars.is_empty() {
            return Err(VehicleError::invalid(
                "train.formation",
                "at least one car",
                0,
            ));
        }
        for car in &cars {
            car.validate()?;
        }
        let mut train = Self {
            cars,
            bodies: Vec::new(),
            tires: Vec::new(),
            connections: Vec::new(),
            coupler: None,
            couplers: Vec::new(),
        };
        let mut front = 0.0;
        for c in 0..train.cars.len() {
            let car = train.cars[c].clone();
            train.add_car(c, &car, front - 0.5 * car.length);
            front -= car.length;
        }
        Ok(train)
    }

    fn add_car(&mut self, c: usize, car: &CarParams, centre: f64) {
        let g = &car.geometry;
        let body_index = self.bodies.len();
        self.bodies.push(Body {
            car: c,
            kind: BodyKind::CarBody,
            station_offset: centre,
            cg_height: car.car_body_cg_height,
            inertia: car.car_body,
        });
        let (hc, hb) = (car.car_body_cg_height, g.bogie_cg_height);
        for (i, sign) in [(1u8, 1.0), (2u8, -1.0)] {
            let bogie = self.bodies.len();
            let xb = sign * g.bogie_half_spacing;
            self.bodies.push(Body {
                car: c,
                kind: BodyKind::Bogie(i),
                station_offset: centre + xb,
                cg_height: hb,
                inertia: car.bogie,
            });
            for (side, y) in [
                ("left", g.air_spring_lateral_offset),
                ("right", -g.air_spring_lateral_offset),
            ] {
                self.connections.push(Connection {
                    name: format!("{}.bogie{i}.air_spring.{side}", car.name),
                    body_a: body_index,
                    body_b: bogie,
                    offset_a: [xb, y, g.air_spring_height - hc],
                    offset_b: [0.0, y, g.air_spring_height - hb],
                    stiffness: car.air_spring_stiffness,
                    damping: car.air_spring_damping,
                });
            }
            self.connections.push(Connection {
                name: format!("{}.bogie{i}.lateral_damper", car.name),
                body_a: body_index,
                body_b: bogie,
                offset_a: [xb, 0.0, g.lateral_damper_height - hc],
                offset_b: [0.0, 0.0, g.lateral_damper_height - hb],
                stiffness: [0.0; 3],
                damping: [0.0, car.lateral_damper, 0.0],
            });
            use TirePosition::*;
            let (lf, bd, lg, w) = (
                g.running_tire_x,
                g.running_tire_y,
                g.guide_wheel_x,
                g.beam_half_width,
            );
            for (pos, x, y) in [
                (FrontLeft, lf, bd),
                (FrontRight, lf, -bd),
                (RearLeft, -lf, bd),
                (RearRight, -lf, -bd),
            ] {
                self.tires.push(Tire {
                    body: bogie,
                    kind: TireKind::Running,
                    position: pos,
                    offset: [x, y, -hb],
                    normal: [0.0, 0.0, 1.0],
                    params: car.running_tire,
                    tread_radius: car.tread_radius[0],
                });
            }
            for (pos, x, y) in [
                (FrontLeft, lg, w),
                (FrontRight, lg, -w),
                (RearLeft, -lg, w),
                (RearRight, -lg, -w),
            ] {
                self.tires.push(Tire {
                    body: bogie,
                    kind: TireKind::Guide,
                    position: pos,
                    offset: [x, y, g.guide_wheel_height - hb],
                    normal: [0.0, y.signum(), 0.0],
                    params: car.guide_wheel,
                    tread_radius: car.tread_radius[1],
                });
            }
            for (pos, y) in [(Left, w), (Right, -w)] {
                self.tires.push(Tire {
                    body: bogie,
                    kind: TireKind::Stabilizing,
                    position: pos,
                    offset: [0.0, y, g.stabilizing_wheel_height - hb],
                    normal: [0.0, y.signum(), 0.0],
                    params: car.stabilizing_wheel,
                    tread_radius: car.tread_radius[2],
                });
            }
        }
    }

    /// Couple every pair of adjacent car bodies with `coupler` (`docs/operations.md`): a
    /// spring-damper between car `i`'s rear coupler point `(-x_i, 0, h - H_i)` and car
    /// `i + 1`'s front one `(x_{i+1}, 0, h - H_{i+1})` (`x` each car's `coupler_x`, `h` the
    /// coupler height, `H` the car body's centre of gravity), lateral and vertical; then the
    /// yaw dampers at `+-yaw_damper_lateral_offset` (longitudinal) and the lateral damper at
    /// the coupler points, each when its damping is not 0. The longitudinal element is kept
    /// ([`Train::coupler`]) but does not act without along-track motion (see
    /// [`crate::coupler`]). The elements follow every suspension connection, so the
    /// suspension's indices are those of the uncoupled train.
    pub fn with_couplers(mut self, coupler: &CouplerParams) -> Result<Self, VehicleError> {
        coupler.validate("train.couplers")?;
        let car_bodies: Vec<usize> = (0..self.bodies.len())
            .filter(|&b| self.bodies[b].kind == BodyKind::CarBody)
            .collect();
        let x: Vec<f64> = self
            .cars
            .iter()
            .map(|car| {
                car.coupler_x.ok_or_else(|| {
                    VehicleError::invalid(
                        &format!("train.{}.coupler_x", car.name),
                        "given by the preset's car type for coupled cars",
                        "none",
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        let (h, b) = (coupler.height, coupler.yaw_damper_lateral_offset);
        for (i, pair) in car_bodies.windows(2).enumerate() {
            let (a, rear) = (pair[0], pair[1]);
            let name = format!("coupler{}", i + 1);
            let point = |y: f64| {
                (
                    [-x[i], y, h - self.bodies[a].cg_height],
                    [x[i + 1], y, h - self.bodies[rear].cg_height],
                )
            };
            let mut element = |name: String, y: f64, damping: [f64; 3], stiffness: [f64; 3]| {
                let (offset_a, offset_b) = point(y);
                self.connections.push(Connection {
                    name,
                    body_a: a,
                    body_b: rear,
                    offset_a,
                    offset_b,
                    stiffness,
                    damping,
                });
                self.connections.len() - 1
            };
            let spring = element(
                name.clone(),
                0.0,
                [0.0, coupler.lateral_damping, coupler.vertical_damping],
                [0.0, coupler.lateral_stiffness, coupler.vertical_stiffness],
            );
            let mut dampers = Vec::new();
            if coupler.yaw_damper > 0.0 {
                for (side, y) in [("left", b), ("right", -b)] {
                    dampers.push(element(
                        format!("{name}.yaw_damper.{side}"),
                        y,
                        [coupler.yaw_damper, 0.0, 0.0],
                        [0.0; 3],
                    ));
                }
            }
            if coupler.lateral_damper > 0.0 {
                dampers.push(element(
                    format!("{name}.lateral_damper"),
                    0.0,
                    [0.0, coupler.lateral_damper, 0.0],
                    [0.0; 3],
                ));
            }
            self.couplers.push(CouplerLink {
                name,
                front_car: self.bodies[a].car,
                coupler: spring,
                dampers,
            });
        }
        self.coupler = Some(*coupler);
        Ok(self)
    }

    /// The coupler values the train was coupled with ([`Train::with_couplers`]).
    pub fn coupler(&self) -> Option<&CouplerParams> {
        self.coupler.as_ref()
    }
    /// The car junctions' elements (empty for an uncoupled train).
    pub fn couplers(&self) -> &[CouplerLink] {
        &self.couplers
    }
    /// The suspension's connections come first: the number of them.
    pub fn n_suspension_connections(&self) -> usize {
        self.couplers
            .first()
            .map_or(self.connections.len(), |c| c.coupler)
    }

    pub fn cars(&self) -> &[CarParams] {
        &self.cars
    }
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    pub fn tires(&self) -> &[Tire] {
        &self.tires
    }
    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }
    /// Number of coordinates (15 per car).
    pub fn n_dof(&self) -> usize {
        BODY_DOF * self.bodies.len()
    }

    /// Name of a body, e.g. `"MCF.car_body"`, `"M1.bogie2"`.
    pub fn body_name(&self, body: usize) -> String {
        let b = &self.bodies[body];
        let car = &self.cars[b.car].name;
        match b.kind {
            BodyKind::CarBody => format!("{car}.car_body"),
            BodyKind::Bogie(i) => format!("{car}.bogie{i}"),
        }
    }

    /// Name of a tire, e.g. `"MCF.bogie1.guide.front_left"`.
    pub fn tire_name(&self, tire: usize) -> String {
        let t = &self.tires[tire];
        let kind = match t.kind {
            TireKind::Running => "running",
            TireKind::Guide => "guide",
            TireKind::Stabilizing => "stabilizing",
        };
        format!("{}.{kind}.{}", self.body_name(t.body), t.position.name())
    }

    /// Name of coordinate `dof`, e.g. `"MCF.bogie1.roll"`.
    pub fn dof_name(&self, dof: usize) -> String {
        const NAMES: [&str; BODY_DOF] = ["lateral", "bounce", "roll", "pitch", "yaw"];
        match self.bodies.get(dof / BODY_DOF) {
            Some(_) => format!(
                "{}.{}",
                self.body_name(dof / BODY_DOF),
                NAMES[dof % BODY_DOF]
            ),
            None => format!("vehicle dof {dof}"),
        }
    }

    /// The diagonal of the mass matrix: `m, m, I_roll, I_pitch, I_yaw` per body.
    pub fn mass_diagonal(&self) -> Vec<f64> {
        self.bodies
            .iter()
            .flat_map(|b| {
                let i = b.inertia;
                [
                    i.mass,
                    i.mass,
                    i.roll_inertia,
                    i.pitch_inertia,
                    i.yaw_inertia,
                ]
            })
            .collect()
    }

    /// The frame of connection `c` on level straight track with every body in its level rest
    /// pose ([`ConnectionFrame::level`]).
    pub fn level_frame(&self, c: &Connection) -> ConnectionFrame {
        let (a, b) = (&self.bodies[c.body_a], &self.bodies[c.body_b]);
        ConnectionFrame::level(
            c,
            a.cg_height,
            b.cg_height,
            b.station_offset - a.station_offset,
        )
    }

    /// Visit every entry of `cc C_s + ck K_s`, the secondary suspension's constant damping and
    /// stiffness on level straight track: each connection's tangent
    /// ([`Connection::for_each_tangent_entry`]) in its level frame.
    pub fn for_each_suspension_entry(
        &self,
        cc: f64,
        ck: f64,
        mut visit: impl FnMut(usize, usize, f64),
    ) {
        for c in &self.connections {
            let index = |k: usize| {
                if k < BODY_DOF {
                    c.body_a * BODY_DOF + k
                } else {
                    c.body_b * BODY_DOF + k - BODY_DOF
                }
            };
            c.for_each_tangent_entry(&self.level_frame(c), cc, ck, |r, k, x| {
                visit(index(r), index(k), x)
            });
        }
    }

    /// Radial stiffness of every tire on rigid ground, `sum k G' n n' G` (N/m, N m/rad).
    pub fn rigid_track_tire_stiffness(&self) -> DMatrix<f64> {
        self.rigid_track_tire_matrix(|p| radial_force_derivatives(p).0)
    }

    /// Radial damping of every tire on rigid ground, `sum c G' n n' G` (N s/m, N m s/rad).
    pub fn rigid_track_tire_damping(&self) -> DMatrix<f64> {
        self.rigid_track_tire_matrix(|p| radial_force_derivatives(p).1)
    }

    /// `sum coefficient(tire) G' n n' G` over the tires (dense): the radial spring or damper
    /// of every tire acting along its normal on rigid ground.
    fn rigid_track_tire_matrix(&self, coefficient: impl Fn(&TireParams) -> f64) -> DMatrix<f64> {
        let n = self.n_dof();
        let mut k = DMatrix::zeros(n, n);
        for t in &self.tires {
            let g = point_jacobian(t.offset);
            let row: Vec<f64> = (0..BODY_DOF)
                .map(|j| (0..3).map(|d| t.normal[d] * g[d][j]).sum())
                .collect();
            let o = t.body * BODY_DOF;
            let c = coefficient(&t.params);
            for a in 0..BODY_DOF {
                for b in 0..BODY_DOF {
                    k[(o + a, o + b)] += c * row[a] * row[b];
                }
            }
        }
        k
    }

    /// Dense suspension stiffness `K_s` and damping `C_s`.
    pub fn suspension_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n_dof();
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        self.for_each_suspension_entry(0.0, 1.0, |i, j, v| k[(i, j)] += v);
        self.for_each_suspension_entry(1.0, 0.0, |i, j, v| c[(i, j)] += v);
        (k, c)
    }

    /// Static equilibrium under `gravity` on rigid, smooth, straight track: solve
    /// `(K_s + K_tires) q = F_g + sum G' n P0` and read each tire's radial force `P0 + k d(q)`.
    pub fn static_equilibrium(&self, gravity: f64) -> Result<StaticEquilibrium, VehicleError> {
        if !(gravity.is_finite() && gravity >= 0.0) {
            return Err(VehicleError::invalid("gravity", "finite and >= 0", gravity));
        }
        let (ks, _) = self.suspension_matrices();
        let k = ks + self.rigid_track_tire_stiffness();
        let mut f = DVector::zeros(self.n_dof());
        for (i, b) in self.bodies.iter().enumerate() {
            f[i * BODY_DOF + 1] = -b.inertia.mass * gravity;
        }
        // Tire preloads push their bogies along the outward normal (G' n P0).
        for t in &self.tires {
            let g = point_jacobian(t.offset);
            for j in 0..BODY_DOF {
                f[t.body * BODY_DOF + j] +=
                    (0..3).map(|d| g[d][j] * t.normal[d]).sum::<f64>() * t.params.preload;
            }
        }
        let q = k.lu().solve(&f).ok_or_else(|| {
            VehicleError::invalid(
                "train",
                "supported by its tires (a non-singular stiffness)",
                "singular",
            )
        })?;
        let q = q.as_slice().to_vec();
        let motion = |body: usize, r: [f64; 3]| -> [f64; 3] {
            point_motion(
                &point_jacobian(r),
                &q[body * BODY_DOF..(body + 1) * BODY_DOF],
            )
        };
        let tire_forces = self
            .tires
            .iter()
            .map(|t| {
                let u = motion(t.body, t.offset);
                let un: f64 = (0..3).map(|d| t.normal[d] * u[d]).sum();
                // At rest: no compression rate.
                radial_force_unclipped(&t.params, -un, 0.0)
            })
            .collect();
        let body_q = |b: usize| &q[b * BODY_DOF..(b + 1) * BODY_DOF];
        let connection_forces = self
            .connections
            .iter()
            .map(|c| {
                let frame = self.level_frame(c);
                let (qa, qb) = (body_q(c.body_a), body_q(c.body_b));
                let (d, _) = c.deflection(&frame, (qa, qa), (qb, qb));
                c.force(&frame, d, [0.0; 3], [0.0; 3]).0
            })
            .collect();
        Ok(StaticEquilibrium {
            q,
            tire_forces,
            connection_forces,
        })
    }

    /// Geometric stiffness of the static loads (tire forces, suspension forces) on the body
    /// rotations, see [`force_geometric_stiffness`].
    pub fn static_load_stiffness(&self, eq: &StaticEquilibrium) -> DMatrix<f64> {
        let n = self.n_dof();
        let mut k = DMatrix::zeros(n, n);
        let mut add = |body: usize, force: [f64; 3], r: [f64; 3]| {
            let kg = force_geometric_stiffness(force, r);
            let o = body * BODY_DOF + 2;
            for i in 0..3 {
                for j in 0..3 {
                    k[(o + i, o + j)] += kg[i][j];
                }
            }
        };
        for (t, f) in self.tires.iter().zip(&eq.tire_forces) {
            add(t.body, t.normal.map(|c| c * f), t.offset);
        }
        for (c, f) in self.connections.iter().zip(&eq.connection_forces) {
            add(c.body_b, *f, c.offset_b);
            add(c.body_a, f.map(|x| -x), c.offset_a);
        }
        k
    }
}
