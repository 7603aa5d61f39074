//! The relative-motion map of every tire: `u_rel = R q + delta(t)` with `R = [G(R0 r), -T B]`
//! (tire point minus beam surface point, in the bogie's frame), the convection map `C` of the
//! moving contact (`u_rel' = R q' - v C q + delta'`) and the aligning map `a` (the relative
//! rotation about the normal). `build_map` fills the dense rows for the tangent and the
//! diagnostics; `contact_at` is the force evaluation's fast path, the same sums from the
//! beam's section motion at the contact station.

use monorail_beam::{BeamRef, ModalBeam, PointEntry, RouteShapes};
use monorail_kinematics::{BODY_DOF, PointJacobian, Rotation as Rot, point_motion};

use super::forces::TireResponse;
use super::rest::TireGeometry;
use super::{TireData, TrainOnRoute};

/// One non-zero of a tire's beam map: a row of `R` or `C` (axis, value), or the aligning map.
#[derive(Debug, Clone, Copy)]
enum Entry {
    R(usize, f64),
    C(usize, f64),
    A(f64),
}

/// Per-tire scratch of length `5 + span dofs`: rows of `R`, `C`, the aligning map `a`.
#[derive(Debug, Clone)]
pub(super) struct TireMap {
    pub(super) len: usize,
    /// Global indices of the local coordinates.
    pub(super) idx: Vec<usize>,
    pub(super) r: [Vec<f64>; 3],
    pub(super) cv: [Vec<f64>; 3],
    pub(super) a: Vec<f64>,
    pub(super) geometry: TireGeometry,
    /// Section axes at the contact into the bogie's frame. The body columns of `r` are in the
    /// bogie's frame, the beam columns (and `cv`) in section axes: a projection onto a frame
    /// direction `w` uses `w` for the body and `T' w` (`n0`, `s0`, `e_x` for `n`, `s`, `t`)
    /// for the beam, so no column is ever rotated.
    pub(super) rot: Rot,
}

impl TireMap {
    pub(super) fn new(max_len: usize) -> Self {
        let v = || vec![0.0; max_len];
        Self {
            len: 0,
            idx: vec![0; max_len],
            r: [v(), v(), v()],
            cv: [v(), v(), v()],
            a: v(),
            geometry: TireGeometry::default(),
            rot: Rot::IDENTITY,
        }
    }
}

/// `G q` for the 5 coordinates of one body starting at `q[o]`.
#[inline]
fn motion(g: &PointJacobian, q: &[f64], o: usize) -> [f64; 3] {
    point_motion(g, &q[o..o + BODY_DOF])
}

impl TrainOnRoute {
    /// Fill `self.map` for tire `i` at time `t`: its bogie's columns, those of the span under
    /// it (if any), and the alignment at its station.
    pub(super) fn build_map(&mut self, i: usize, t: f64) {
        self.update_geometry(t);
        let tire = self.model.tires[i];
        let (rot, geometry) = self.tire_geometry[i];
        let s = geometry.station;
        let m = &mut self.map;
        m.geometry = geometry;
        m.rot = rot;
        let b0 = tire.body * BODY_DOF;
        for k in 0..BODY_DOF {
            m.idx[k] = b0 + k;
            for d in 0..3 {
                m.r[d][k] = geometry.g[d][k];
                m.cv[d][k] = 0.0;
            }
            m.a[k] = 0.0;
        }
        // Relative rotation about the normal: bogie part (phi, theta, psi) . n.
        m.a[2] = geometry.n[0];
        m.a[3] = geometry.n[1];
        m.a[4] = geometry.n[2];
        m.len = BODY_DOF;
        let Some((span_index, x)) = self.model.route.locate(s) else {
            return;
        };
        let span = self.model.route.beam(span_index);
        let o = self.model.n_vehicle + self.model.route.dof_offset(span_index);
        let nd = span.n_dof();
        m.len = BODY_DOF + nd;
        for k in 0..nd {
            m.idx[BODY_DOF + k] = o + k;
            for d in 0..3 {
                m.r[d][BODY_DOF + k] = 0.0;
                m.cv[d][BODY_DOF + k] = 0.0;
            }
            m.a[BODY_DOF + k] = 0.0;
        }
        // Left and right tires at one offset share the shapes.
        if self.shapes_at != Some((span_index, x)) {
            span.evaluate(&mut self.shapes, x);
            self.shapes_at = Some((span_index, x));
        }
        let (r, cv, a) = (&mut m.r, &mut m.cv, &mut m.a);
        Self::for_each_beam_entry(&self.model.tires[i], span, &self.shapes, |k, e| match e {
            Entry::R(d, v) => r[d][BODY_DOF + k] += v,
            Entry::C(d, v) => cv[d][BODY_DOF + k] += v,
            Entry::A(v) => a[BODY_DOF + k] += v,
        });
    }

    /// Gather the local coordinates of the current map.
    pub(super) fn gather(&mut self, q: &[f64], v: &[f64]) {
        for k in 0..self.map.len {
            self.local_q[k] = q[self.map.idx[k]];
            self.local_v[k] = v[self.map.idx[k]];
        }
    }

    pub(super) fn dot(row: &[f64], x: &[f64], len: usize) -> f64 {
        row[..len].iter().zip(&x[..len]).map(|(a, b)| a * b).sum()
    }

    /// `rows x` of the current map as a vector in the bogie's frame: the body columns as
    /// they are, the beam columns' sum rotated from section axes.
    pub(super) fn map_times(&self, rows: &[Vec<f64>; 3], x: &[f64]) -> [f64; 3] {
        let len = self.map.len;
        let mut body = [0.0; 3];
        let mut beam = [0.0; 3];
        for d in 0..3 {
            body[d] = Self::dot(&rows[d], x, BODY_DOF);
            beam[d] = rows[d][BODY_DOF..len]
                .iter()
                .zip(&x[BODY_DOF..len])
                .map(|(a, b)| a * b)
                .sum();
        }
        let b = self.map.rot.apply(beam);
        [body[0] + b[0], body[1] + b[1], body[2] + b[2]]
    }

    /// Tire `i`'s response at `(q, v)` (`tire_response`) and the span under it: the fast path
    /// of the force evaluation, at the time of the last `update_geometry`. The beam's motion
    /// is summed over the modes once per contact station ([`TrainOnRoute::station_motion`])
    /// and read at each tire's point of the section.
    pub(super) fn contact(
        &mut self,
        i: usize,
        q: &[f64],
        v: &[f64],
    ) -> (TireResponse, Option<(usize, f64)>) {
        let located = self.locate_tire(i);
        (self.contact_at(i, located, q, v), located)
    }

    /// The span under tire `i` and the local station, at the time of the last
    /// `update_geometry`.
    #[inline]
    pub(super) fn locate_tire(&self, i: usize) -> Option<(usize, f64)> {
        self.model.route.locate(self.tire_geometry[i].1.station)
    }

    /// [`TrainOnRoute::contact`] with the span under the tire already located.
    pub(super) fn contact_at(
        &mut self,
        i: usize,
        located: Option<(usize, f64)>,
        q: &[f64],
        v: &[f64],
    ) -> TireResponse {
        if let Some((span, x)) = located {
            self.update_station_motion(span, x, q, v);
        }
        let tire = &self.model.tires[i];
        let ob = tire.body * BODY_DOF;
        let (rot, g) = &self.tire_geometry[i];
        let (mut rq, mut rv) = (motion(&g.g, q, ob), motion(&g.g, v, ob));
        let mut cq = [0.0; 3];
        if let (Some(_), Some((_, mq, mv))) = (located, &self.station_motion) {
            // R = [G, -T B]: the beam part of R q is minus the surface point's motion.
            let (dq, sq) = mq.at_point(tire.beam_y, tire.beam_h);
            let (dv, _) = mv.at_point(tire.beam_y, tire.beam_h);
            let (bq, bv) = (rot.apply(dq), rot.apply(dv));
            for d in 0..3 {
                rq[d] -= bq[d];
                rv[d] -= bv[d];
            }
            cq = rot.apply(sq);
        }
        self.tire_response(i, g, rq, rv, cq, q[ob + 3], q[ob + 4])
    }

    /// The section motion (from `q` and `v`) of span `span` at local station `x`, kept in
    /// `station_motion` for every tire at that station until the next force evaluation.
    fn update_station_motion(&mut self, span: usize, x: f64, q: &[f64], v: &[f64]) {
        if matches!(self.station_motion, Some((key, ..)) if key == (span, x)) {
            return;
        }
        let sp = self.model.route.beam(span);
        if self.shapes_at != Some((span, x)) {
            sp.evaluate(&mut self.shapes, x);
            self.shapes_at = Some((span, x));
        }
        let o = self.model.n_vehicle + self.model.route.dof_offset(span);
        let r = o..o + sp.n_dof();
        let [mq, mv] = sp.section_motions(&self.shapes, [&q[r.clone()], &v[r]]);
        self.station_motion = Some(((span, x), mq, mv));
    }

    /// Visit the non-zero beam entries of tire `i`'s map on `span` (local column `k`): rows
    /// of `R` (`-B`: tire minus surface) and of `C` (`+B_x`) in section axes, and the
    /// aligning map `a` (the section's rotation about the normal). The surface point moves by
    /// `u_x = U sl`, `u_y = (V - h Phi) sin`, `u_z = (W + y Phi) sin`; the section rotates
    /// about z by the lateral bending rotation and about y by minus the vertical one (Euler:
    /// the slopes `k cos`). One definition for the dense map, the motion and the load; each
    /// call site is inlined with its entry kind known, so only non-zeros cost anything.
    #[inline(always)]
    fn for_each_beam_entry(
        tire: &TireData,
        span: BeamRef<'_>,
        shapes: &RouteShapes,
        mut visit: impl FnMut(usize, Entry),
    ) {
        // The surface point's map `B` (monorail-beam): `R = -B`, `C = +B_x`, and the aligning
        // map minus the section's rotation about n (n_x = 0: the roll never enters).
        let n0 = tire.n0;
        span.for_each_point_entry(shapes, tire.beam_y, tire.beam_h, |k, e| match e {
            PointEntry::Displacement(d, v) => visit(k, Entry::R(d, -v)),
            PointEntry::Slope(d, v) => visit(k, Entry::C(d, v)),
            PointEntry::Rotation(d, v) if d > 0 => visit(k, Entry::A(-n0[d] * v)),
            PointEntry::Rotation(..) | PointEntry::Twist(_) => {}
        });
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use monorail_integrate::SecondOrderSystem;

    use super::super::test_support::{
        SHEAR_CENTRE_DEPTH, front_bogie, front_bogie_on_span, head_car,
    };
    use super::*;

    #[test]
    fn on_level_straight_track_the_body_columns_are_the_rigid_body_point_motion() {
        // By hand: a point at offset r from the centre of gravity of a body moving by
        // (y, z, phi, theta, psi) moves by (0, y, z) + (phi, theta, psi) x r; on level straight
        // track the rest pose is level, so this is the tire point's motion, and its rest
        // geometry `delta` and rate vanish (the contact sits under the tire). Rounding of
        // products ~1e-2 m: 1e-15 m.
        let mut sys = front_bogie_on_span(head_car());
        let n = sys.n_dof();
        let qb = [0.011, -0.007, 0.013, -0.004, 0.009];
        for i in 0..sys.model.tires.len() {
            let tire = sys.train().tires()[i].clone();
            let mut q = vec![0.0; n];
            q[tire.body * BODY_DOF..(tire.body + 1) * BODY_DOF].copy_from_slice(&qb);
            sys.build_map(i, 0.2);
            sys.gather(&q, &q);
            let u = sys.map_times(&sys.map.r, &sys.local_q);
            let [rx, ry, rz] = tire.offset;
            let [y, z, phi, theta, psi] = qb;
            let hand = [
                theta * rz - psi * ry,
                y + psi * rx - phi * rz,
                z + phi * ry - theta * rx,
            ];
            let g = sys.map.geometry;
            for d in 0..3 {
                assert!((u[d] - hand[d]).abs() < 1e-15, "{i}: {u:?} vs {hand:?}");
                assert!(g.delta[d].abs() < 1e-15 && g.delta_rate[d].abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_beam_columns_are_minus_the_surface_point_motion_of_the_mode_shapes() {
        // By hand (Euler span, docs/beam-model.md section 7): with vertical W_1, lateral V_1,
        // torsion Phi_1 and longitudinal U_1 at station x of a span of length L, a point
        // `y` left of the symmetry plane and `h` above the shear centre moves by
        // (U_1 sin(pi x / 2L), (V_1 - h Phi_1) sin(kx), (W_1 + y Phi_1) sin(kx)), k = pi / L,
        // and the slopes along x are (0, (V_1 - h Phi_1) k cos(kx), (W_1 + y Phi_1) k cos(kx)).
        // The map holds `R = -B` (tire minus surface) and `C = +B_x`; on level straight track
        // the section axes are the bogie's. The fast path of the force evaluation must give
        // the same relative motion. Values ~1e-3 m: 1e-15 m.
        let mut sys = front_bogie_on_span(head_car());
        let n = sys.n_dof();
        let nv = sys.beam_offset();
        let span = sys.route().spans()[0].clone();
        let (w, vl, phi, ul) = (2e-3, -1.5e-3, 4e-4, 7e-4);
        let mut q = vec![0.0; n];
        q[nv + span.vertical_dof(1)] = w;
        q[nv + span.lateral_dof(1)] = vl;
        q[nv + span.torsion_dof(1)] = phi;
        q[nv + span.longitudinal_dof(1)] = ul;
        let v: Vec<f64> = q.iter().map(|x| 3.0 * x).collect();
        let bogie = front_bogie(&sys);
        let length = span.length();
        let k = PI / length;
        for i in 0..sys.model.tires.len() {
            let tire = sys.train().tires()[i].clone();
            if tire.body != bogie {
                continue;
            }
            sys.build_map(i, 0.0);
            sys.gather(&q, &v);
            let (_, x) = sys.route().locate(sys.map.geometry.station).unwrap();
            let y = tire.offset[1];
            let h = tire.offset[2] + sys.train().bodies()[bogie].cg_height + SHEAR_CENTRE_DEPTH;
            let (sn, cn) = (k * x).sin_cos();
            let surface = [
                ul * (0.5 * k * x).sin(),
                (vl - h * phi) * sn,
                (w + y * phi) * sn,
            ];
            let slope = [0.0, (vl - h * phi) * k * cn, (w + y * phi) * k * cn];
            let rq = sys.map_times(&sys.map.r, &sys.local_q);
            let cq = sys.map_times(&sys.map.cv, &sys.local_q);
            for d in 0..3 {
                assert!(
                    (rq[d] + surface[d]).abs() < 1e-15,
                    "{i}: {rq:?} vs {surface:?}"
                );
                assert!((cq[d] - slope[d]).abs() < 1e-15, "{i}: {cq:?} vs {slope:?}");
            }
            let dense = sys.tire_state(i);
            sys.update_geometry(0.0);
            sys.station_motion = None;
            let (fast, located) = sys.contact(i, &q, &v);
            assert_eq!(located.map(|(s, _)| s), Some(0));
            for (a, b) in [(dense.0, fast.0), (dense.1, fast.1), (dense.2, fast.2)] {
                assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{i}: {a} vs {b}");
            }
        }
    }
}
