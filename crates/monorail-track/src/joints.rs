//! Expansion joints between beams as a rubber tire reads them: the open gap between two beam
//! ends and the step between their surfaces, seen through the tire's contact patch.
//!
//! A joint at station `s_j` has a gap `g` (the open length the tire crosses: for a finger
//! plate, what its fingers leave open) centred on `s_j` and a step `h` (the next beam's
//! surface above the last one's). The raw surface the tread meets is
//!
//! ```text
//! step:  h H(u)                                          (u = s - s_j)
//! gap:   -(sqrt(R^2 - u^2) - sqrt(R^2 - g^2 / 4))        for |u| < g / 2, else 0
//! ```
//!
//! (inside the gap the tread, of radius `R`, hangs into it as far as its circle does: by
//! `R - sqrt(R^2 - g^2 / 4)` at the middle). The tire reads that surface through its contact
//! patch of length `l` under uniform pressure: its outward displacement is the mean of the
//! raw surface over `[s - l/2, s + l/2]`, so a step becomes a ramp of length `l` and a gap a
//! shallow dip of width `l + g`. The envelope's slope follows by Leibniz's rule:
//! `(r(s + l/2) - r(s - l/2)) / l`. A gap at least as long as the patch would let the tire
//! drop into it; it is refused. The patch length itself follows from the tire's radius and
//! static deflection `d` (the chord of the flattened circle, `2 sqrt(2 R d - d^2)`).

use crate::error::TrackError;
use crate::surfaces::Surface;

/// The open gap of a joint (m): from none to 0.3 m (finger plates of monorail beams open by
/// tens of millimetres; 0.3 m is beyond any expansion length of a 40 m girder).
pub const GAP_M: (f64, f64) = (0.0, 0.3);

/// The step between the two beams' surfaces (m): within 50 mm either way (construction
/// tolerances are a few millimetres; larger is a damaged joint, still within the tire's
/// envelope model).
pub const STEP_M: (f64, f64) = (-0.05, 0.05);

/// A joint's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGeometry {
    /// Open length the tire crosses (m), centred on the joint's station.
    pub gap: f64,
    /// The next beam's surface above the last one's (m).
    pub step: f64,
}

/// How a tire envelops a joint: its contact patch and tread radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireEnvelope {
    /// Length of the contact patch along the track (m), > 0.
    pub patch_length: f64,
    /// Tread radius (m), at least half the patch.
    pub radius: f64,
}

impl TireEnvelope {
    /// The envelope of a tire of `radius` (m) pressed by `deflection` (m) at rest: its patch is
    /// the chord the flattened circle leaves, `2 sqrt(2 R d - d^2)`.
    pub fn of_deflection(radius: f64, deflection: f64) -> Result<Self, TrackError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(TrackError::invalid("radius", "finite and > 0 (m)", radius));
        }
        if !(deflection.is_finite() && deflection > 0.0 && deflection < radius) {
            return Err(TrackError::invalid(
                "deflection",
                "finite and > 0, below the tire's radius (m)",
                deflection,
            ));
        }
        let patch_length = 2.0 * (2.0 * radius * deflection - deflection * deflection).sqrt();
        Ok(Self {
            patch_length,
            radius,
        })
    }
}

impl JointGeometry {
    /// A joint checked against its ranges and against `tire`: the gap must be shorter than
    /// the patch, which bridges it. Errors name `prefix.gap`, `prefix.step`.
    pub fn new(gap: f64, step: f64, tire: &TireEnvelope, prefix: &str) -> Result<Self, TrackError> {
        let (lo, hi) = GAP_M;
        if !(gap.is_finite() && (lo..=hi).contains(&gap)) {
            return Err(TrackError::invalid(
                &format!("{prefix}.gap"),
                "finite and >= 0, in [0, 0.3] (m)",
                gap,
            ));
        }
        if gap >= tire.patch_length {
            return Err(TrackError::invalid(
                &format!("{prefix}.gap"),
                &format!(
                    "shorter than the tire's contact patch, {:.4} m (a longer gap is not \
                     bridged: the tire would drop into it)",
                    tire.patch_length
                ),
                gap,
            ));
        }
        let (lo, hi) = STEP_M;
        if !(step.is_finite() && (lo..=hi).contains(&step)) {
            return Err(TrackError::invalid(
                &format!("{prefix}.step"),
                "finite, in [-0.05, 0.05] (m)",
                step,
            ));
        }
        Ok(Self { gap, step })
    }

    /// The raw surface at `u` (m from the joint's station): the step and the tread's sag
    /// into the gap.
    fn raw(&self, tire: &TireEnvelope, u: f64) -> f64 {
        let step = if u >= 0.0 { self.step } else { 0.0 };
        let half = 0.5 * self.gap;
        let sag = if u.abs() < half {
            let r2 = tire.radius * tire.radius;
            -((r2 - u * u).sqrt() - (r2 - half * half).sqrt())
        } else {
            0.0
        };
        step + sag
    }

    /// `int_0^u` of the raw surface (m^2), in closed form: the step's `h max(u, 0)` and the
    /// circle's segment (`int sqrt(R^2 - x^2) dx = (x sqrt(R^2 - x^2) + R^2 asin(x / R)) / 2`).
    fn raw_integral(&self, tire: &TireEnvelope, u: f64) -> f64 {
        let step = self.step * u.max(0.0);
        let half = 0.5 * self.gap;
        let x = u.clamp(-half, half);
        let r = tire.radius;
        let circle = 0.5 * (x * (r * r - x * x).sqrt() + r * r * (x / r).asin());
        let chord = (r * r - half * half).sqrt() * x;
        step - (circle - chord)
    }

    /// The tire's outward displacement at `u` (m from the joint's station) and its slope
    /// d/ds: the mean of the raw surface over the patch centred there.
    pub fn envelope(&self, tire: &TireEnvelope, u: f64) -> (f64, f64) {
        let l = tire.patch_length;
        let (a, b) = (u - 0.5 * l, u + 0.5 * l);
        let mean = (self.raw_integral(tire, b) - self.raw_integral(tire, a)) / l;
        let slope = (self.raw(tire, b) - self.raw(tire, a)) / l;
        (mean, slope)
    }

    /// Half the length of track the joint's envelope differs from the beam's surface over
    /// (m): beyond it the envelope is flat (the step's full height after, 0 before).
    pub fn reach(&self, tire: &TireEnvelope) -> f64 {
        0.5 * (tire.patch_length + self.gap)
    }
}

/// One joint along the track: its station (the gap's centre), its gap, and where the next
/// beam's surfaces stand against the last one's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Station of the joint (m).
    pub station: f64,
    /// Open length the tires cross (m), on every surface.
    pub gap: f64,
    /// The next beam's running surface above the last one's (m).
    pub step: f64,
    /// The next beam's guide and stabilizing faces to the left of the last one's (m): the
    /// left faces move outward by it, the right faces inward.
    pub side_step: f64,
}

/// The joints of a track in station order, with the level each leaves behind: what a tire
/// reads of them at any station, added to the surface irregularity.
///
/// A beam stands at the sum of the steps of the joints before it (running surface) and of
/// their side steps (side faces); before the first joint the surfaces are the surveyed ones.
/// Each station reads its nearest joint only: the envelopes of neighbouring joints must not
/// overlap, i.e. the joints lie more than a patch plus a gap apart (beams are far longer).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackJoints {
    joints: Vec<Joint>,
    /// Before each joint: the running surface's level and the side faces' lateral offset.
    levels: Vec<[f64; 2]>,
}

impl TrackJoints {
    /// The joints `joints`, whose stations must be finite and strictly ascending.
    pub fn new(joints: Vec<Joint>) -> Result<Self, TrackError> {
        if let Some(j) = joints.iter().find(|j| !j.station.is_finite()) {
            return Err(TrackError::invalid(
                "joints.station",
                "finite (m)",
                j.station,
            ));
        }
        for (k, pair) in joints.windows(2).enumerate() {
            if pair[1].station <= pair[0].station {
                return Err(TrackError::invalid(
                    &format!("joints[{}].station", k + 1),
                    "finite and above the station of the joint before it (m)",
                    pair[1].station,
                ));
            }
        }
        let mut level = [0.0; 2];
        let levels = joints
            .iter()
            .map(|j| {
                let before = level;
                level = [level[0] + j.step, level[1] + j.side_step];
                before
            })
            .collect();
        Ok(Self { joints, levels })
    }

    /// The joints in station order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The level of the running surface and the leftward offset of the side faces before
    /// joint `k` (m): the sums of the steps and side steps of the joints before it.
    pub fn level_before(&self, k: usize) -> [f64; 2] {
        self.levels[k]
    }

    /// Outward displacement (m) of `surface` on the `left` (or right) side at station `s` as
    /// `tire` reads it, and its slope d/ds: the level of the beam before the nearest joint
    /// plus that joint's envelope ([`JointGeometry::envelope`]), its step the joint's `step`
    /// on the running surface and `+-side_step` on the side faces (outward: `+` on the left).
    /// A binary search over the stations; no allocation.
    #[inline]
    pub fn at(&self, tire: &TireEnvelope, surface: Surface, left: bool, s: f64) -> (f64, f64) {
        let n = self.joints.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        let i = self.joints.partition_point(|j| j.station < s);
        let k = if i == n || (i > 0 && s - self.joints[i - 1].station < self.joints[i].station - s)
        {
            i - 1
        } else {
            i
        };
        let j = &self.joints[k];
        let (step, level) = match surface {
            Surface::Running => (j.step, self.levels[k][0]),
            Surface::Guide | Surface::Stabilizing => {
                let sign = if left { 1.0 } else { -1.0 };
                (sign * j.side_step, sign * self.levels[k][1])
            }
        };
        let geometry = JointGeometry { gap: j.gap, step };
        let u = s - j.station;
        let reach = geometry.reach(tire);
        if u <= -reach {
            (level, 0.0)
        } else if u >= reach {
            (level + step, 0.0)
        } else {
            let (r, slope) = geometry.envelope(tire, u);
            (level + r, slope)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tire() -> TireEnvelope {
        TireEnvelope {
            patch_length: 0.2,
            radius: 0.5,
        }
    }

    #[test]
    fn a_step_is_read_as_a_ramp_over_the_patch() {
        // Hand values: the mean of h H(u) over [u - l/2, u + l/2] rises linearly from 0 at
        // u = -l/2 to h at u = +l/2, with slope h / l between.
        let t = tire();
        let j = JointGeometry::new(0.0, 0.004, &t, "joints").unwrap();
        for (u, value) in [
            (-0.2, 0.0),
            (-0.1, 0.0),
            (-0.05, 0.001),
            (0.0, 0.002),
            (0.1, 0.004),
        ] {
            let (r, _) = j.envelope(&t, u);
            assert!((r - value).abs() < 1e-15, "{u}: {r}");
        }
        assert!((j.envelope(&t, 0.03).1 - 0.004 / 0.2).abs() < 1e-15);
        let (after, slope) = j.envelope(&t, 0.3);
        assert!((after - 0.004).abs() < 1e-15 && slope == 0.0);
    }

    #[test]
    fn a_gap_is_read_as_the_mean_of_the_tread_hanging_into_it() {
        // Reference: the moving mean by Simpson's rule over the raw profile written out here
        // (not the closed-form segment area), 20 000 intervals: error far below 1e-12 m.
        let t = tire();
        let (g, r) = (0.08_f64, t.radius);
        let j = JointGeometry::new(g, 0.0, &t, "joints").unwrap();
        let raw = |x: f64| {
            if x.abs() < g / 2.0 {
                -((r * r - x * x).sqrt() - (r * r - g * g / 4.0).sqrt())
            } else {
                0.0
            }
        };
        for u in [-0.13, -0.1, -0.07, -0.02, 0.0, 0.015, 0.06, 0.12] {
            let (a, b) = (u - 0.1, u + 0.1);
            let n = 20_000;
            let h = (b - a) / n as f64;
            let sum: f64 = (0..=n)
                .map(|i| {
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * raw(a + i as f64 * h)
                })
                .sum();
            let reference = sum * h / 3.0 / 0.2;
            let (mean, _) = j.envelope(&t, u);
            // Simpson's error on the kinks at the gap's edges: O(h^2) of the slope jump,
            // below 1e-9 m here; the dip is ~4e-4 m.
            assert!(
                (mean - reference).abs() < 1e-9,
                "{u}: {mean} vs {reference}"
            );
        }
        // The deepest point: the tread's segment area over the patch, about 2/3 of its sag
        // times the gap for a gap far shorter than the radius.
        let sag = r - (r * r - g * g / 4.0).sqrt();
        let (deepest, slope) = j.envelope(&t, 0.0);
        assert!((deepest + 2.0 / 3.0 * sag * g / 0.2).abs() < 1e-3 * deepest.abs());
        assert_eq!(slope, 0.0);
    }

    #[test]
    fn the_slope_is_the_derivative_of_the_envelope() {
        let t = tire();
        let j = JointGeometry::new(0.05, -0.003, &t, "joints").unwrap();
        let h = 1e-6;
        for u in [-0.12, -0.08, -0.01, 0.004, 0.09, 0.11] {
            let fd = (j.envelope(&t, u + h).0 - j.envelope(&t, u - h).0) / (2.0 * h);
            assert!((fd - j.envelope(&t, u).1).abs() < 1e-6, "{u}");
        }
    }

    #[test]
    fn the_patch_is_the_chord_of_the_flattened_tread() {
        // A 0.5 m tread pressed 8 mm: chord 2 sqrt(2 * 0.5 * 0.008 - 0.008^2) = 0.1781685 m.
        let t = TireEnvelope::of_deflection(0.5, 0.008).unwrap();
        assert!((t.patch_length - 0.178_168_5).abs() < 1e-7);
        assert!(TireEnvelope::of_deflection(0.5, 0.6).is_err());
        assert!(TireEnvelope::of_deflection(f64::NAN, 0.01).is_err());
    }

    #[test]
    fn a_joint_outside_its_ranges_or_the_patch_is_refused_by_name() {
        let t = tire();
        let e = JointGeometry::new(0.25, 0.0, &t, "route.joints")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("route.joints.gap: must be shorter than the tire's contact patch"),
            "{e}"
        );
        for (gap, step, field) in [
            (-0.01, 0.0, "route.joints.gap"),
            (f64::NAN, 0.0, "route.joints.gap"),
            (0.01, 0.06, "route.joints.step"),
            (0.01, f64::INFINITY, "route.joints.step"),
        ] {
            let e = JointGeometry::new(gap, step, &t, "route.joints")
                .unwrap_err()
                .to_string();
            assert!(e.starts_with(&format!("{field}: must be")), "{e}");
        }
    }

    #[test]
    fn joints_leave_their_levels_and_each_station_reads_its_nearest() {
        // Hand values: two joints at 10 and 30 m, steps +4 mm then -4 mm (the beam between
        // them 4 mm up), side steps +2 mm then -2 mm; a 0.2 m patch, no gap. Far from both the
        // surfaces are at their beams' levels; within a patch of a joint the ramp of
        // `a_step_is_read_as_a_ramp_over_the_patch`, from the level before it.
        let t = tire();
        let joints = TrackJoints::new(vec![
            Joint {
                station: 10.0,
                gap: 0.0,
                step: 0.004,
                side_step: 0.002,
            },
            Joint {
                station: 30.0,
                gap: 0.0,
                step: -0.004,
                side_step: -0.002,
            },
        ])
        .unwrap();
        let run = |s| joints.at(&t, Surface::Running, true, s);
        assert_eq!(run(0.0), (0.0, 0.0));
        assert_eq!(run(20.0), (0.004, 0.0));
        assert_eq!(run(29.0), (0.004, 0.0));
        assert_eq!(run(50.0), (0.0, 0.0));
        let (r, slope) = run(10.05);
        assert!((r - 0.003).abs() < 1e-15 && (slope - 0.02).abs() < 1e-15);
        let (r, slope) = run(29.95);
        assert!((r - 0.003).abs() < 1e-15 && (slope + 0.02).abs() < 1e-15);
        // Side faces: outward on the left, inward on the right.
        assert_eq!(joints.at(&t, Surface::Guide, true, 20.0), (0.002, 0.0));
        assert_eq!(
            joints.at(&t, Surface::Stabilizing, false, 20.0),
            (-0.002, 0.0)
        );
        assert_eq!(joints.level_before(1), [0.004, 0.002]);
        assert_eq!(
            TrackJoints::default().at(&t, Surface::Running, true, 3.0),
            (0.0, 0.0)
        );
    }

    #[test]
    fn joints_out_of_order_are_refused() {
        let j = |station| Joint {
            station,
            gap: 0.0,
            step: 0.0,
            side_step: 0.0,
        };
        assert!(TrackJoints::new(vec![j(5.0), j(5.0)]).is_err());
        assert!(TrackJoints::new(vec![j(f64::NAN)]).is_err());
        assert!(TrackJoints::new(vec![j(1.0), j(2.0)]).is_ok());
    }
}
