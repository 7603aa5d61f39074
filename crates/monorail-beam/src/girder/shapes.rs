//! The girder's modes at one station and the map between its coordinates and the motion
//! of, or a load on, a point of the section: the same point map, section motion and point
//! load as [`crate::Span`]'s (`docs/beam-model.md` section 7), built from the finite
//! elements' shape functions.

use super::Girder;
use super::element::{bending, bending_dofs, hermite};
use crate::error::BeamError;
use crate::span::{Direction, PointEntry, PointLoad, SectionMotion, Spectrum};

/// The values of every kept mode's fields at one station, reused between calls (no
/// allocation): the vertical modes' `w, w', psi`; the lateral-torsion modes' `v, v', theta,
/// phi, phi'`; the longitudinal modes' `u`. For Euler girders `psi = w'` and `theta = v'`.
#[derive(Debug, Clone)]
pub struct GirderShapes {
    pub w: Vec<f64>,
    pub w_slope: Vec<f64>,
    pub psi: Vec<f64>,
    pub v: Vec<f64>,
    pub v_slope: Vec<f64>,
    pub theta: Vec<f64>,
    pub phi: Vec<f64>,
    pub phi_slope: Vec<f64>,
    pub u: Vec<f64>,
}

impl GirderShapes {
    /// Zero every value: a station off the girder, which its modes do not see.
    pub fn clear(&mut self) {
        for values in [
            &mut self.w,
            &mut self.w_slope,
            &mut self.psi,
            &mut self.v,
            &mut self.v_slope,
            &mut self.theta,
            &mut self.phi,
            &mut self.phi_slope,
            &mut self.u,
        ] {
            values.fill(0.0);
        }
    }
}

/// `sum_i n_i d_i` over the dofs `d` has.
#[inline(always)]
fn dot(n: &[f64], d: &[f64]) -> f64 {
    n.iter().zip(d).map(|(a, b)| a * b).sum()
}

impl Girder {
    /// Buffers for this girder's modes, all zero.
    pub fn shapes(&self) -> GirderShapes {
        let (v, l, u) = (
            self.vertical.count,
            self.lateral.count,
            self.longitudinal.count,
        );
        GirderShapes {
            w: vec![0.0; v],
            w_slope: vec![0.0; v],
            psi: vec![0.0; v],
            v: vec![0.0; l],
            v_slope: vec![0.0; l],
            theta: vec![0.0; l],
            phi: vec![0.0; l],
            phi_slope: vec![0.0; l],
            u: vec![0.0; u],
        }
    }

    /// Fill `shapes` at station `x` (m from the girder's start); off the girder (or NaN),
    /// zero. A station on a node takes the element to its right (the last node, the last
    /// element's end).
    pub fn evaluate(&self, shapes: &mut GirderShapes, x: f64) {
        if !(0.0..=self.length).contains(&x) {
            shapes.clear();
            return;
        }
        let nodes = &self.mesh.nodes;
        let n_e = self.mesh.n_elements();
        let e = nodes[1..].partition_point(|&s| s <= x).min(n_e - 1);
        let l = nodes[e + 1] - nodes[e];
        let xi = ((x - nodes[e]) / l).clamp(0.0, 1.0);
        let bend = bending(self.theory, l, xi);
        let hermite = hermite(l, xi);
        let nb = bending_dofs(self.theory);
        for m in 0..self.vertical.count {
            let d = self.vertical.of(e, m);
            shapes.w[m] = dot(&bend.w, d);
            shapes.w_slope[m] = dot(&bend.w_x, d);
            shapes.psi[m] = dot(&bend.psi, d);
        }
        for m in 0..self.lateral.count {
            let d = self.lateral.of(e, m);
            let (d_bend, roll) = d.split_at(nb);
            shapes.v[m] = dot(&bend.w, d_bend);
            shapes.v_slope[m] = dot(&bend.w_x, d_bend);
            shapes.theta[m] = dot(&bend.psi, d_bend);
            shapes.phi[m] = dot(&hermite.w, roll);
            shapes.phi_slope[m] = dot(&hermite.w_x, roll);
        }
        for m in 0..self.longitudinal.count {
            shapes.u[m] = dot(&hermite.w, self.longitudinal.of(e, m));
        }
    }

    /// Visit every entry of the map from this girder's coordinates to the motion of the
    /// section's point `y` to the left of the symmetry plane and `h` above the shear-centre
    /// axis, at the station of `shapes` (the entries and signs of
    /// [`crate::Span::for_each_point_entry`]): per vertical mode `Displacement(2, w)`,
    /// `Slope(2, w')`, `Rotation(1, -psi)`; per lateral-torsion mode `Displacement(1, v - h
    /// phi)`, `Displacement(2, y phi)`, `Slope(1, v' - h phi')`, `Slope(2, y phi')`,
    /// `Rotation(0, phi)`, `Rotation(2, theta)`, `Twist(phi')`; per longitudinal mode
    /// `Displacement(0, u)`.
    #[inline(always)]
    pub fn for_each_point_entry(
        &self,
        shapes: &GirderShapes,
        y: f64,
        h: f64,
        mut visit: impl FnMut(usize, PointEntry),
    ) {
        use PointEntry::{Displacement, Rotation, Slope, Twist};
        for m in 0..self.vertical.count {
            let k = self.vertical_dof(m);
            visit(k, Displacement(2, shapes.w[m]));
            visit(k, Slope(2, shapes.w_slope[m]));
            visit(k, Rotation(1, -shapes.psi[m]));
        }
        for m in 0..self.lateral.count {
            let k = self.lateral_dof(m);
            let (phi, twist) = (shapes.phi[m], shapes.phi_slope[m]);
            visit(k, Displacement(1, shapes.v[m] - h * phi));
            visit(k, Displacement(2, y * phi));
            visit(k, Slope(1, shapes.v_slope[m] - h * twist));
            visit(k, Slope(2, y * twist));
            visit(k, Rotation(0, phi));
            visit(k, Rotation(2, shapes.theta[m]));
            visit(k, Twist(twist));
        }
        for m in 0..self.longitudinal.count {
            visit(self.longitudinal_dof(m), Displacement(0, shapes.u[m]));
        }
    }

    /// Section motion at the station of `shapes`: the point map on the shear-centre axis.
    #[inline]
    pub fn section_motion(&self, shapes: &GirderShapes, q: &[f64]) -> SectionMotion {
        self.section_motions(shapes, [q])[0]
    }

    /// [`Girder::section_motion`] of several coordinate vectors at once (e.g. `q` and `q'`).
    #[inline]
    pub fn section_motions<const K: usize>(
        &self,
        shapes: &GirderShapes,
        xs: [&[f64]; K],
    ) -> [SectionMotion; K] {
        let (v0, l0, u0) = (
            self.vertical_dof(0),
            self.lateral_dof(0),
            self.longitudinal_dof(0),
        );
        let mut out = [SectionMotion::default(); K];
        for (s, x) in out.iter_mut().zip(xs) {
            for (m, &q) in x[v0..l0].iter().enumerate() {
                s.w += shapes.w[m] * q;
                s.w_slope += shapes.w_slope[m] * q;
                s.w_rotation += shapes.psi[m] * q;
            }
            for (m, &q) in x[l0..u0].iter().enumerate() {
                s.v += shapes.v[m] * q;
                s.v_slope += shapes.v_slope[m] * q;
                s.v_rotation += shapes.theta[m] * q;
                s.phi += shapes.phi[m] * q;
                s.phi_slope += shapes.phi_slope[m] * q;
            }
            for (m, &q) in x[u0..self.n_dof()].iter().enumerate() {
                s.u += shapes.u[m] * q;
            }
        }
        out
    }

    /// Add the generalized forces of `load` at the station of `shapes` into `f`: the
    /// transpose of [`Girder::section_motion`], so the load's virtual work is `f . delta q`.
    #[inline]
    pub fn add_point_load(&self, shapes: &GirderShapes, load: &PointLoad, f: &mut [f64]) {
        let (v0, l0, u0) = (
            self.vertical_dof(0),
            self.lateral_dof(0),
            self.longitudinal_dof(0),
        );
        let n = self.n_dof();
        for (m, fi) in f[v0..l0].iter_mut().enumerate() {
            *fi += load.fz * shapes.w[m] + load.moment_vertical * shapes.psi[m];
        }
        for (m, fi) in f[l0..u0].iter_mut().enumerate() {
            *fi += load.fy * shapes.v[m]
                + load.torque * shapes.phi[m]
                + load.moment_lateral * shapes.theta[m];
        }
        for (m, fi) in f[u0..n].iter_mut().enumerate() {
            *fi += load.fx * shapes.u[m];
        }
    }

    /// Quasi-static vertical deflection (m, along the load) at the station of `observed`
    /// under a vertical force `p` (N) at the station of `loaded`, from the modes kept:
    /// `p sum_m w_m(x_load) w_m(x_obs) / omega_m^2` (the mass-normalised modes' flexibility),
    /// the same truncation as a run (`Span::static_vertical_deflection`).
    pub fn static_vertical_deflection(
        &self,
        loaded: &GirderShapes,
        p: f64,
        observed: &GirderShapes,
    ) -> f64 {
        let modes = &self.modes[self.vertical_dof(0)..self.lateral_dof(0)];
        p * modes
            .iter()
            .zip(loaded.w.iter().zip(&observed.w))
            .map(|(m, (a, b))| a * b / (m.omega * m.omega))
            .sum::<f64>()
    }

    /// The shape of mode `mode` (1-based, ascending among the bending modes of `direction`,
    /// as [`Girder::frequencies`] lists them) at each of `stations`: `w` (vertical), `v`
    /// (lateral, at the shear centre), `phi` (torsion) or `u` (longitudinal), mass-normalised.
    pub fn mode_shape(
        &self,
        direction: Direction,
        mode: usize,
        stations: &[f64],
    ) -> Result<Vec<f64>, BeamError> {
        let modes = self.modes_of(direction, Spectrum::Bending)?;
        if mode == 0 || mode > modes.len() {
            return Err(BeamError::invalid(
                "mode",
                &format!(
                    "an integer in [1, {}] (the {direction:?} modes kept)",
                    modes.len()
                ),
                mode,
            ));
        }
        let coordinate = modes[mode - 1];
        let mut shapes = self.shapes();
        Ok(stations
            .iter()
            .map(|&x| {
                self.evaluate(&mut shapes, x);
                match direction {
                    Direction::Vertical => shapes.w[coordinate - self.vertical_dof(0)],
                    Direction::Lateral => shapes.v[coordinate - self.lateral_dof(0)],
                    Direction::Torsion => shapes.phi[coordinate - self.lateral_dof(0)],
                    Direction::Longitudinal => shapes.u[coordinate - self.longitudinal_dof(0)],
                }
            })
            .collect())
    }
}
