//! A sprung mass crossing one simply supported span (Biggs 1964; Yang & Yau 1997): the
//! smallest vehicle-bridge interaction problem, with the contact coupling the train model uses.
//!
//! Coordinates: the span's modal coordinates, then the mass displacement `u` (up, from its
//! static equilibrium on rigid ground). With `w_c` the beam deflection (up) under the mass and
//! `d = u - w_c` the spring's extension from static,
//! ```text
//! M u''   = -k d - c d'
//! f_beam  = Phi(x_c) (-M g + k d + c d')          (a point force, up positive)
//! d'      = u' - Phi(x_c)' q' - v Phi_x(x_c)' q    (the convective term of a moving contact)
//! ```
//! so the tangent is non-symmetric when `c > 0`. Off the span the ground is rigid (`w_c = 0`).

use monorail_beam::{ModeShapes, PointLoad, Span};
use monorail_integrate::{
    LinearBlock, SecondOrderSystem, StiffMode, TangentAssembler, TangentSystem,
};

pub struct SprungMass {
    span: Span,
    mass: f64,
    stiffness: f64,
    damping: f64,
    speed: f64,
    gravity: f64,
    shapes: ModeShapes,
    /// `Phi(x_c)` and `Phi_x(x_c)` over the span coordinates (vertical W entries only).
    phi: Vec<f64>,
    phi_x: Vec<f64>,
    w_dofs: Vec<usize>,
}

impl SprungMass {
    pub fn new(
        span: Span,
        mass: f64,
        stiffness: f64,
        damping: f64,
        speed: f64,
        gravity: f64,
    ) -> Self {
        let n = span.n_modes();
        let w_dofs = (1..=n).map(|m| span.vertical_dof(m)).collect();
        Self {
            span,
            mass,
            stiffness,
            damping,
            speed,
            gravity,
            shapes: ModeShapes::new(n),
            phi: vec![0.0; n],
            phi_x: vec![0.0; n],
            w_dofs,
        }
    }

    pub fn span(&self) -> &Span {
        &self.span
    }

    /// Index of the mass coordinate.
    pub fn mass_dof(&self) -> usize {
        self.span.n_dof()
    }

    /// Shapes at the contact at time `t`; zero when off the span.
    fn contact_shapes(&mut self, t: f64) {
        let x = self.speed * t;
        if (0.0..=self.span.length()).contains(&x) {
            self.shapes.evaluate(self.span.length(), x);
            for m in 0..self.phi.len() {
                self.phi[m] = self.shapes.sin[m];
                self.phi_x[m] = self.span.wavenumber(m + 1) * self.shapes.cos[m];
            }
        } else {
            self.shapes.clear();
            self.phi.fill(0.0);
            self.phi_x.fill(0.0);
        }
    }
}

impl SecondOrderSystem for SprungMass {
    fn n_dof(&self) -> usize {
        self.span.n_dof() + 1
    }

    fn force(&mut self, t: f64, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        let nb = self.span.n_dof();
        self.span
            .internal_force(&q[..nb], &q_dot[..nb], &mut f[..nb]);
        self.contact_shapes(t);
        let (mut w, mut w_dot) = (0.0, 0.0);
        for (m, &i) in self.w_dofs.iter().enumerate() {
            w += self.phi[m] * q[i];
            w_dot += self.phi[m] * q_dot[i] + self.speed * self.phi_x[m] * q[i];
        }
        let d = q[nb] - w;
        let d_dot = q_dot[nb] - w_dot;
        let spring = self.stiffness * d + self.damping * d_dot;
        f[nb] = -spring;
        let load = PointLoad {
            fz: -self.mass * self.gravity + spring,
            ..PointLoad::default()
        };
        self.span.add_point_load(&self.shapes, &load, &mut f[..nb]);
    }

    fn solve_mass(&self, rhs: &mut [f64]) {
        let nb = self.span.n_dof();
        self.span.solve_mass(&mut rhs[..nb]);
        rhs[nb] /= self.mass;
    }

    fn stiffest_modes(&self) -> Vec<StiffMode> {
        // The spring couples the mass to every vertical mode at once, a contact with the
        // beam's blocks: omega^2 = k / M + k sum_j phi_j^2 over the mass-normalised modes at
        // the mass, bounded with shapes |sin| <= 1 by k times the sum of M^-1's vertical
        // diagonal entries (in each block, Phi Phi' = M_b^-1). The highest beam mode is
        // stiffened by the full spring against its modal mass.
        let (k, c) = (self.stiffness, self.damping);
        let nb = self.span.n_dof();
        let mut unit = vec![0.0; nb];
        let inverse_modal_mass: f64 = self
            .w_dofs
            .iter()
            .map(|&i| {
                unit.fill(0.0);
                unit[i] = 1.0;
                self.span.solve_mass(&mut unit);
                unit[i]
            })
            .sum();
        let beam_rate = k * inverse_modal_mass;
        let w_contact = (k / self.mass + beam_rate).sqrt();
        let xi_spring = c / (2.0 * (k * self.mass).sqrt());
        let modal_mass = 0.5 * self.span.section().mass_per_length() * self.span.length();
        let (w_beam, xi_beam) = self.span.highest_mode();
        let w_beam = (w_beam * w_beam + k / modal_mass).sqrt();
        vec![
            StiffMode::contact(
                w_contact,
                xi_spring,
                beam_rate / (w_contact * w_contact),
                "the sprung mass on its spring against the span's modes",
            ),
            StiffMode::of_linear_blocks(w_beam, xi_beam, "the highest beam mode kept"),
        ]
    }

    fn linear_blocks(&self) -> Vec<LinearBlock> {
        let mut out = Vec::new();
        self.span
            .for_each_block(|offset, dim, mass, damping, stiffness| {
                out.push(LinearBlock {
                    offset,
                    dim,
                    mass: mass.to_vec(),
                    damping: damping.to_vec(),
                    stiffness: stiffness.to_vec(),
                });
            });
        out
    }

    fn dof_name(&self, dof: usize) -> String {
        if dof == self.mass_dof() {
            "the sprung mass".into()
        } else {
            self.span.dof_label(dof)
        }
    }
}

impl TangentSystem for SprungMass {
    fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        let nb = self.span.n_dof();
        self.span.mass_times(&x[..nb], &mut out[..nb]);
        out[nb] = self.mass * x[nb];
    }
    fn pattern_key(&self, _t: f64) -> u64 {
        0
    }
    fn pattern(&self, _t: f64, entries: &mut Vec<(usize, usize)>) {
        self.span
            .for_each_matrix_entry(0, 1.0, 1.0, 1.0, |i, j, _| entries.push((i, j)));
        let u = self.mass_dof();
        entries.push((u, u));
        for &i in &self.w_dofs {
            entries.push((u, i));
            entries.push((i, u));
            for &j in &self.w_dofs {
                entries.push((i, j));
            }
        }
    }
    fn tangent(
        &mut self,
        t: f64,
        _q: &[f64],
        _v: &[f64],
        cm: f64,
        cc: f64,
        ck: f64,
        out: &mut TangentAssembler<'_>,
    ) {
        self.span
            .for_each_matrix_entry(0, cm, cc, ck, |i, j, v| out.add(i, j, v));
        self.contact_shapes(t);
        let (k, c, v) = (self.stiffness, self.damping, self.speed);
        let u = self.mass_dof();
        out.add(u, u, cm * self.mass + cc * c + ck * k);
        for (a, &i) in self.w_dofs.iter().enumerate() {
            let (pa, pxa) = (self.phi[a], self.phi_x[a]);
            // K_t = -df/dq, C_t = -df/dq' (see the module docs).
            out.add(u, i, ck * (-k * pa - c * v * pxa) + cc * (-c * pa));
            out.add(i, u, ck * (-k * pa) + cc * (-c * pa));
            for (b, &j) in self.w_dofs.iter().enumerate() {
                let (pb, pxb) = (self.phi[b], self.phi_x[b]);
                out.add(
                    i,
                    j,
                    ck * (k * pa * pb + c * v * pa * pxb) + cc * (c * pa * pb),
                );
            }
        }
    }
    fn is_linear(&self) -> bool {
        true
    }
}
