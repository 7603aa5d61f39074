//! The horizontal alignment: tangents, clothoid transitions and circular arcs, with cant.
//!
//! A clothoid takes its end curvatures and cants from its neighbours, so a transition is
//! continuous by construction; a direct junction of elements with different curvature (a
//! tangent straight into an arc) is an error naming the station unless explicitly allowed.
//! Beyond both ends the alignment continues as a tangent along its end heading.

use monorail_kinematics::sin_cos;
use std::collections::BTreeMap;

use crate::error::{TrackError, length_m};

/// An element of the horizontal alignment, as the user specifies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    /// Straight, no cant.
    Tangent { length: f64 },
    /// Transition: curvature linear in s between its neighbours' curvatures, cant ramped
    /// between their cants.
    Clothoid { length: f64 },
    /// Circular arc of signed radius (> 0 left-hand) with constant cant (rad, < 0 on a
    /// left-hand curve: outer rail raised).
    Arc { length: f64, radius: f64, cant: f64 },
}

/// How cant changes along a transition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CantRamp {
    /// Linear in s (kinks in the cant rate at both ends).
    #[default]
    Linear,
    /// Half-cosine in s: zero cant rate at both ends.
    Smooth,
}

/// A point of the plan: position (m) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanPoint {
    pub x: f64,
    pub y: f64,
    pub heading: f64,
}

/// Where a station lies seen from another, and how that changes as both advance together.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Relative {
    /// Along the tangent at the first station (m).
    pub chord: f64,
    /// To the left of that tangent (m): the versine-type offset.
    pub offset: f64,
    /// Heading of the second station relative to the first (rad).
    pub heading: f64,
    /// d/ds of the three when both stations advance by ds (per m of advance).
    pub chord_rate: f64,
    pub offset_rate: f64,
    pub heading_rate: f64,
}

/// Curvature, its rate and the cant (with its rate) at one station.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanState {
    pub curvature: f64,
    pub curvature_rate: f64,
    pub cant: f64,
    pub cant_rate: f64,
}

/// `sin(x) / x`, accurate near 0.
#[inline]
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// A resolved element: stations, end curvatures and cants, start pose.
#[derive(Debug, Clone, Copy)]
struct Segment {
    s0: f64,
    length: f64,
    kappa0: f64,
    kappa1: f64,
    cant0: f64,
    cant1: f64,
    ramp: bool,
    start: PlanPoint,
}

/// The horizontal alignment from station `start`.
#[derive(Debug, Clone)]
pub struct HorizontalAlignment {
    segments: Vec<Segment>,
    cant_ramp: CantRamp,
    points: BTreeMap<String, f64>,
    end: PlanPoint,
}

// Gauss-Legendre, 8 points on [-1, 1].
const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

// Gauss-Legendre, 4 points on [-1, 1]: for a piece turning by at most SHORT_TURN its error on
// the heading integral is about 3e-7 l (2 turn)^8, below 1e-14 relative (the 8-point rule
// otherwise, on sub-pieces of at most 0.25 rad).
const GL4_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GL4_W: [f64; 4] = [
    0.347_854_845_137_453_8,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_8,
];
const SHORT_TURN: f64 = 0.05;

impl Segment {
    #[inline]
    fn curvature(&self, u: f64) -> f64 {
        self.kappa0 + (self.kappa1 - self.kappa0) * u / self.length
    }

    #[inline]
    fn heading(&self, u: f64) -> f64 {
        self.start.heading
            + self.kappa0 * u
            + 0.5 * (self.kappa1 - self.kappa0) * u * u / self.length
    }

    /// Position at local coordinate `u` by composite Gauss-Legendre on `(cos, sin)(theta)`.
    /// The heading is a quadratic in u; over sub-intervals of at most 2 m its change is at most
    /// 0.02 rad on a 100 m radius, and the 8-point rule is exact to round-off there.
    fn point(&self, u: f64) -> PlanPoint {
        let n = ((u / 2.0).ceil() as usize).max(1);
        let h = u / n as f64;
        let (mut x, mut y) = (self.start.x, self.start.y);
        for k in 0..n {
            let a = k as f64 * h;
            for (xi, wi) in GL_X.iter().zip(&GL_W) {
                let th = self.heading(a + 0.5 * h * (1.0 + xi));
                x += 0.5 * h * wi * th.cos();
                y += 0.5 * h * wi * th.sin();
            }
        }
        PlanPoint {
            x,
            y,
            heading: self.heading(u),
        }
    }

    #[inline]
    fn cant(&self, u: f64, ramp: CantRamp) -> f64 {
        if !self.ramp {
            return self.cant0;
        }
        let f = u / self.length;
        let w = match ramp {
            CantRamp::Linear => f,
            CantRamp::Smooth => 0.5 * (1.0 - (std::f64::consts::PI * f).cos()),
        };
        self.cant0 + (self.cant1 - self.cant0) * w
    }

    #[inline]
    fn cant_rate(&self, u: f64, ramp: CantRamp) -> f64 {
        if !self.ramp {
            return 0.0;
        }
        let dw = match ramp {
            CantRamp::Linear => 1.0,
            CantRamp::Smooth => {
                let pi = std::f64::consts::PI;
                0.5 * pi * (pi * u / self.length).sin()
            }
        };
        (self.cant1 - self.cant0) * dw / self.length
    }
}

/// `int_0^l (cos, sin)(h0 + k0 u + k1 u^2 / 2) du` for a signed length `l`: exact for constant
/// curvature, 8-point Gauss-Legendre on pieces of at most 0.25 rad of heading change otherwise
/// (the rule's error is then below 1e-15 of the length).
fn heading_integral(h0: f64, k0: f64, k1: f64, l: f64) -> (f64, f64) {
    if k1 == 0.0 {
        let half = 0.5 * k0 * l;
        let (sn, cs) = sin_cos(h0 + half);
        let f = l * sinc(half);
        return (f * cs, f * sn);
    }
    let turn = (k0 * l).abs() + (0.5 * k1 * l * l).abs();
    if turn <= SHORT_TURN {
        let (mut x, mut y) = (0.0, 0.0);
        for (xi, wi) in GL4_X.iter().zip(&GL4_W) {
            let u = 0.5 * l * (1.0 + xi);
            let (sn, cs) = sin_cos(h0 + k0 * u + 0.5 * k1 * u * u);
            x += 0.5 * l * wi * cs;
            y += 0.5 * l * wi * sn;
        }
        return (x, y);
    }
    let n = ((turn / 0.25).ceil() as usize).max(1);
    let h = l / n as f64;
    let (mut x, mut y) = (0.0, 0.0);
    for j in 0..n {
        let a = j as f64 * h;
        for (xi, wi) in GL_X.iter().zip(&GL_W) {
            let u = a + 0.5 * h * (1.0 + xi);
            let (sn, cs) = sin_cos(h0 + k0 * u + 0.5 * k1 * u * u);
            x += 0.5 * h * wi * cs;
            y += 0.5 * h * wi * sn;
        }
    }
    (x, y)
}

impl HorizontalAlignment {
    /// Build from `elements` starting at station `start` at the origin, heading 0.
    /// `allow_curvature_jumps` permits direct junctions of different curvature.
    pub fn new(
        start: f64,
        elements: &[Element],
        cant_ramp: CantRamp,
        allow_curvature_jumps: bool,
    ) -> Result<Self, TrackError> {
        if !start.is_finite() {
            return Err(TrackError::invalid("alignment.start", "finite", start));
        }
        if elements.is_empty() {
            return Err(TrackError::invalid(
                "alignment.elements",
                "at least one element",
                0,
            ));
        }
        // End curvature and cant of each element as seen by a neighbouring clothoid.
        let ends = |e: &Element| -> (f64, f64) {
            match *e {
                Element::Tangent { .. } => (0.0, 0.0),
                Element::Arc { radius, cant, .. } => (1.0 / radius, cant),
                Element::Clothoid { .. } => (f64::NAN, f64::NAN),
            }
        };
        let mut segments = Vec::with_capacity(elements.len());
        let mut points = BTreeMap::new();
        let mut pose = PlanPoint {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
        };
        let mut s = start;
        let (mut n_in, mut n_out) = (0, 0);
        for (i, e) in elements.iter().enumerate() {
            let field = format!("alignment.elements[{i}]");
            let (length, k0, k1, c0, c1, ramp) = match *e {
                Element::Tangent { length } => (
                    length_m(&format!("{field}.length"), length)?,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    false,
                ),
                Element::Arc {
                    length,
                    radius,
                    cant,
                } => {
                    let length = length_m(&format!("{field}.length"), length)?;
                    if !(radius.is_finite() && radius.abs() >= 1.0) {
                        return Err(TrackError::invalid(
                            &format!("{field}.radius"),
                            "finite with |radius| >= 1 m (> 0 left, < 0 right)",
                            radius,
                        ));
                    }
                    if !(cant.is_finite() && cant.abs() <= 0.2) {
                        return Err(TrackError::invalid(
                            &format!("{field}.cant"),
                            "finite with |cant| <= 0.2 rad",
                            cant,
                        ));
                    }
                    (length, 1.0 / radius, 1.0 / radius, cant, cant, false)
                }
                Element::Clothoid { length } => {
                    let length = length_m(&format!("{field}.length"), length)?;
                    let before = if i == 0 {
                        (0.0, 0.0)
                    } else {
                        ends(&elements[i - 1])
                    };
                    let after = elements.get(i + 1).map_or((0.0, 0.0), ends);
                    if before.0.is_nan() || after.0.is_nan() {
                        return Err(TrackError::invalid(
                            &field,
                            "a clothoid between two non-clothoid elements",
                            "two adjacent clothoids",
                        ));
                    }
                    if before.0 == 0.0 && after.0 != 0.0 {
                        n_in += 1;
                        let tag = if n_in == 1 {
                            String::new()
                        } else {
                            n_in.to_string()
                        };
                        points.insert(format!("ZH{tag}"), s);
                        points.insert(format!("HY{tag}"), s + length);
                    } else if before.0 != 0.0 && after.0 == 0.0 {
                        n_out += 1;
                        let tag = if n_out == 1 {
                            String::new()
                        } else {
                            n_out.to_string()
                        };
                        points.insert(format!("YH{tag}"), s);
                        points.insert(format!("HZ{tag}"), s + length);
                    }
                    (length, before.0, after.0, before.1, after.1, true)
                }
            };
            if let Some(prev) = segments.last() {
                let prev: &Segment = prev;
                let jump = (prev.kappa1 - k0).abs();
                if jump > 1e-12 && !allow_curvature_jumps {
                    return Err(TrackError::invalid(
                        &field,
                        &format!(
                            "continuous in curvature at station {s} m (insert a clothoid, or allow \
                             curvature jumps explicitly)"
                        ),
                        format!("a jump of {jump:.6} 1/m"),
                    ));
                }
            } else if k0.abs() > 1e-12 && !allow_curvature_jumps {
                return Err(TrackError::invalid(
                    &field,
                    &format!("continuous in curvature at station {s} m (the line starts straight)"),
                    format!("a jump of {k0:.6} 1/m"),
                ));
            }
            let seg = Segment {
                s0: s,
                length,
                kappa0: k0,
                kappa1: k1,
                cant0: c0,
                cant1: c1,
                ramp,
                start: pose,
            };
            pose = seg.point(length);
            s += length;
            segments.push(seg);
        }
        let last = segments.last().expect("at least one element");
        if last.kappa1.abs() > 1e-12 && !allow_curvature_jumps {
            return Err(TrackError::invalid(
                &format!("alignment.elements[{}]", elements.len() - 1),
                &format!("continuous in curvature at station {s} m (the line ends straight)"),
                format!("a jump of {:.6} 1/m", last.kappa1),
            ));
        }
        Ok(Self {
            segments,
            cant_ramp,
            points,
            end: pose,
        })
    }

    /// Station of the first element's start and of the last element's end (m).
    pub fn range(&self) -> (f64, f64) {
        let last = self.segments.last().expect("non-empty");
        (self.segments[0].s0, last.s0 + last.length)
    }

    /// Named stations: ZH, HY, YH, HZ (numbered from the second curve on: ZH2, ...).
    pub fn points(&self) -> &BTreeMap<String, f64> {
        &self.points
    }

    fn locate(&self, s: f64) -> Option<(&Segment, f64)> {
        let (a, b) = self.range();
        if s < a || s > b {
            return None;
        }
        let i = self
            .segments
            .partition_point(|g| g.s0 <= s)
            .saturating_sub(1);
        let g = &self.segments[i];
        Some((g, (s - g.s0).min(g.length)))
    }

    /// Curvature (1/m) at station `s`; 0 beyond the ends.
    pub fn curvature(&self, s: f64) -> f64 {
        self.locate(s).map_or(0.0, |(g, u)| g.curvature(u))
    }

    /// d(curvature)/ds (1/m^2) at `s`.
    pub fn curvature_rate(&self, s: f64) -> f64 {
        self.locate(s)
            .map_or(0.0, |(g, _)| (g.kappa1 - g.kappa0) / g.length)
    }

    /// Cant (rad) at `s`; 0 beyond the ends.
    pub fn cant(&self, s: f64) -> f64 {
        self.locate(s)
            .map_or(0.0, |(g, u)| g.cant(u, self.cant_ramp))
    }

    /// Curvature, curvature rate, cant and cant rate at `s` with one lookup (0 beyond the ends).
    pub fn state(&self, s: f64) -> PlanState {
        self.locate(s)
            .map_or(PlanState::default(), |(g, u)| PlanState {
                curvature: g.curvature(u),
                curvature_rate: (g.kappa1 - g.kappa0) / g.length,
                cant: g.cant(u, self.cant_ramp),
                cant_rate: g.cant_rate(u, self.cant_ramp),
            })
    }

    /// d(cant)/ds (rad/m) at `s`.
    pub fn cant_rate(&self, s: f64) -> f64 {
        self.state(s).cant_rate
    }

    /// The curvature piece met when leaving `p` in direction `dir` (+1 or -1): curvature at
    /// `p`, its slope d(kappa)/ds, and the station where the piece ends.
    fn piece(&self, p: f64, dir: f64) -> (f64, f64, f64) {
        let (a, b) = self.range();
        if dir > 0.0 {
            if p < a {
                return (0.0, 0.0, a);
            }
            if p >= b {
                return (0.0, 0.0, f64::INFINITY);
            }
            let i = self.segments.partition_point(|g| g.s0 <= p) - 1;
            let g = &self.segments[i];
            let slope = (g.kappa1 - g.kappa0) / g.length;
            (g.curvature(p - g.s0), slope, g.s0 + g.length)
        } else {
            if p > b {
                return (0.0, 0.0, b);
            }
            if p <= a {
                return (0.0, 0.0, f64::NEG_INFINITY);
            }
            let i = self.segments.partition_point(|g| g.s0 < p) - 1;
            let g = &self.segments[i];
            let slope = (g.kappa1 - g.kappa0) / g.length;
            (g.curvature(p - g.s0), slope, g.s0)
        }
    }

    /// [`HorizontalAlignment::relative`] by integrating the heading from `s_a` to `s_b` only
    /// (a few sines for nearby stations, no round-off from far plan coordinates), with the
    /// rates as both stations advance together:
    /// `chord' = cos(dpsi) - 1 + kappa_a offset`, `offset' = sin(dpsi) - kappa_a chord`,
    /// `dpsi' = kappa_b - kappa_a` (derivation: `docs/alignment.md`).
    pub fn relative_motion(&self, s_a: f64, s_b: f64) -> Relative {
        // Both stations strictly inside one element (a tire and its bogie, mostly): one
        // lookup instead of three, the same arithmetic as the general walk below.
        if let Some((g, _)) = self.locate(s_a)
            && s_a > g.s0
            && s_a < g.s0 + g.length
            && s_b > g.s0
            && s_b < g.s0 + g.length
        {
            let (ka, kb) = (g.curvature(s_a - g.s0), g.curvature(s_b - g.s0));
            let k1 = (g.kappa1 - g.kappa0) / g.length;
            let l = s_b - s_a;
            let (x, y) = heading_integral(0.0, ka, k1, l);
            let h = ka * l + 0.5 * k1 * l * l;
            return Self::relative_from(x, y, h, ka, kb);
        }
        let dir = if s_b >= s_a { 1.0 } else { -1.0 };
        let (mut x, mut y, mut h) = (0.0, 0.0, 0.0);
        let mut p = s_a;
        while (s_b - p) * dir > 0.0 {
            let (k0, k1, end) = self.piece(p, dir);
            let e = if (end - s_b) * dir > 0.0 { s_b } else { end };
            let l = e - p;
            let (dx, dy) = heading_integral(h, k0, k1, l);
            x += dx;
            y += dy;
            h += k0 * l + 0.5 * k1 * l * l;
            p = e;
        }
        Self::relative_from(x, y, h, self.curvature(s_a), self.curvature(s_b))
    }

    /// The relative geometry from the chord `x`, offset `y` and heading `h` of `s_b` seen
    /// from `s_a`, with the curvatures `ka`, `kb` at the two stations.
    fn relative_from(x: f64, y: f64, h: f64, ka: f64, kb: f64) -> Relative {
        let (sn, cs) = sin_cos(h);
        Relative {
            chord: x,
            offset: y,
            heading: h,
            chord_rate: cs - 1.0 + ka * y,
            offset_rate: sn - ka * x,
            heading_rate: kb - ka,
        }
    }

    /// Position and heading at `s` (beyond the ends: the tangent continuation).
    pub fn point(&self, s: f64) -> PlanPoint {
        let (a, b) = self.range();
        let straight = |p: PlanPoint, d: f64| PlanPoint {
            x: p.x + d * p.heading.cos(),
            y: p.y + d * p.heading.sin(),
            heading: p.heading,
        };
        if s < a {
            return straight(self.segments[0].start, s - a);
        }
        if s > b {
            return straight(self.end, s - b);
        }
        let (g, u) = self.locate(s).expect("inside the range");
        g.point(u)
    }

    /// Where the point at station `s_b` lies in the frame of station `s_a` (m): along the
    /// tangent at `s_a` (chord) and to its left (versine-type offset), and the heading of
    /// `s_b` relative to `s_a` (rad).
    pub fn relative(&self, s_a: f64, s_b: f64) -> (f64, f64, f64) {
        let (pa, pb) = (self.point(s_a), self.point(s_b));
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let (sn, cs) = pa.heading.sin_cos();
        (
            cs * dx + sn * dy,
            -sn * dx + cs * dy,
            pb.heading - pa.heading,
        )
    }
}
