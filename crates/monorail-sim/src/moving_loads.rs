//! Constant point loads moving at constant speed over a route of flexible spans: the
//! moving-force benchmark (Fryba) and the beam kernel the train model builds on.

use monorail_beam::{ModalBeam, PointLoad, Route, RouteShapes};
use monorail_integrate::{
    LinearBlock, SecondOrderSystem, StiffMode, TangentAssembler, TangentSystem,
};

/// A load at station `s0 + speed t`, with components in the span axes.
#[derive(Debug, Clone, Copy)]
pub struct MovingLoad {
    pub initial_station: f64,
    pub load: PointLoad,
}

/// `M q'' + C q' + K q = sum_loads Phi(s_j(t))' P_j`: linear, with constant matrices.
pub struct MovingLoads {
    route: Route,
    loads: Vec<MovingLoad>,
    speed: f64,
    shapes: RouteShapes,
}

impl MovingLoads {
    pub fn new(route: Route, loads: Vec<MovingLoad>, speed: f64) -> Self {
        Self {
            shapes: route.shapes(),
            route,
            loads,
            speed,
        }
    }

    pub fn route(&self) -> &Route {
        &self.route
    }

    /// Add the generalized forces of every load on the route at time `t` into `f`.
    fn add_loads(&mut self, t: f64, f: &mut [f64]) {
        for load in &self.loads {
            let s = load.initial_station + self.speed * t;
            if let Some((i, x)) = self.route.locate(s) {
                let span = self.route.beam(i);
                let o = self.route.dof_offset(i);
                span.evaluate(&mut self.shapes, x);
                span.add_point_load(&self.shapes, &load.load, &mut f[o..o + span.n_dof()]);
            }
        }
    }

    /// Station of load `j` at time `t`.
    pub fn load_station(&self, j: usize, t: f64) -> f64 {
        self.loads[j].initial_station + self.speed * t
    }
}

impl SecondOrderSystem for MovingLoads {
    fn n_dof(&self) -> usize {
        self.route.n_dof()
    }

    fn force(&mut self, t: f64, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        self.route.internal_force(q, q_dot, f);
        self.add_loads(t, f);
    }

    fn coupling_rates(&mut self, t: f64, _q: &[f64], _q_dot: &[f64], out: &mut [f64]) -> bool {
        // Every coordinate is in a linear block: the loads are the coupling force.
        out.fill(0.0);
        self.add_loads(t, out);
        true
    }

    fn solve_mass(&self, rhs: &mut [f64]) {
        self.route.solve_mass(rhs);
    }

    fn stiffest_modes(&self) -> Vec<StiffMode> {
        self.route
            .highest_modes()
            .into_iter()
            .enumerate()
            .map(|(i, (w, xi))| {
                StiffMode::of_linear_blocks(
                    w,
                    xi,
                    format!("the highest mode kept on span {}", i + 1),
                )
            })
            .collect()
    }

    fn linear_blocks(&self) -> Vec<LinearBlock> {
        crate::route_linear_blocks(&self.route, 0)
    }

    fn dof_name(&self, dof: usize) -> String {
        self.route.dof_label(dof)
    }
}

impl TangentSystem for MovingLoads {
    fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        self.route.mass_times(x, out);
    }
    fn pattern_key(&self, _t: f64) -> u64 {
        0
    }
    fn pattern(&self, _t: f64, entries: &mut Vec<(usize, usize)>) {
        self.route
            .for_each_matrix_entry(0, 1.0, 1.0, 1.0, |i, j, _| entries.push((i, j)));
    }
    fn tangent(
        &mut self,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
        cm: f64,
        cc: f64,
        ck: f64,
        out: &mut TangentAssembler<'_>,
    ) {
        self.route
            .for_each_matrix_entry(0, cm, cc, ck, |i, j, v| out.add(i, j, v));
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn tangent_is_constant(&self) -> bool {
        true
    }
}
