//! A route: track beams laid end to end, with rigid ground before and after. Each beam is a
//! simply supported [`Span`] (closed-form modes, the fast path) or a [`Girder`] continuous
//! over inner supports (finite-element modes). The openings between supports ("spans" in
//! the user's sense) are numbered in route order across the beams: a girder of three spans
//! holds three consecutive openings.

use crate::error::{BeamError, positive};
use crate::girder::{Girder, GirderShapes};
use crate::modal::ModalBeam;
use crate::modes::ModeShapes;
use crate::span::{Direction, NaturalMode, PointEntry, PointLoad, SectionMotion, Span, Spectrum};

/// One beam of a route, owned.
#[derive(Debug, Clone)]
pub enum RouteBeam {
    Simple(Span),
    Continuous(Girder),
}

/// One beam of a route, borrowed: what the coupled model dispatches on. Its
/// [`ModalBeam`] methods forward to the beam's own; the span's stay the fast path (one
/// match per call, then the same arithmetic as calling the span directly).
#[derive(Debug, Clone, Copy)]
pub enum BeamRef<'a> {
    Simple(&'a Span),
    Continuous(&'a Girder),
}

/// Mode values at one station of any beam of a route, reused between calls: a span's in
/// `simple`, a girder's in `continuous` (each buffer as large as the route's largest beam
/// of its kind needs, so one buffer serves every beam without allocating).
#[derive(Debug, Clone)]
pub struct RouteShapes {
    pub simple: ModeShapes,
    pub continuous: GirderShapes,
}

/// An opening between two supports: where it lies and on which beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Opening {
    /// Index of the beam (in route order) that holds it.
    pub beam: usize,
    /// Station of its first support (m).
    pub start: f64,
    pub length: f64,
    /// Its first support's distance from the beam's start (m).
    pub beam_x: f64,
}

impl Opening {
    /// Station of its middle (m).
    pub fn middle(&self) -> f64 {
        self.start + 0.5 * self.length
    }
}

/// Beams laid end to end from station `start` (m along the track reference line).
///
/// The generalized coordinates of all beams form one vector: beam i owns
/// `dof_offset(i) .. dof_offset(i) + beam(i).n_dof()`.
#[derive(Debug, Clone)]
pub struct Route {
    spans: Vec<Span>,
    girders: Vec<Girder>,
    /// Per beam, in route order: which list holds it and its index there.
    kinds: Vec<(bool, usize)>,
    starts: Vec<f64>,
    offsets: Vec<usize>,
    openings: Vec<Opening>,
    /// Per opening of a girder, the girder's mode values at the opening's middle.
    middles: Vec<Option<GirderShapes>>,
    end: f64,
    n_dof: usize,
}

impl Route {
    /// A route of simply supported `spans` whose first span begins at station `start`. At
    /// least one span.
    pub fn new(spans: Vec<Span>, start: f64) -> Result<Self, BeamError> {
        Self::of_beams(spans.into_iter().map(RouteBeam::Simple).collect(), start)
    }

    /// A route of `beams` whose first beam begins at station `start`. At least one beam.
    pub fn of_beams(beams: Vec<RouteBeam>, start: f64) -> Result<Self, BeamError> {
        if beams.is_empty() {
            return Err(BeamError::invalid(
                "spans",
                "a list of at least one span",
                0,
            ));
        }
        if !start.is_finite() {
            return Err(BeamError::invalid("start", "finite", start));
        }
        let mut route = Self {
            spans: Vec::new(),
            girders: Vec::new(),
            kinds: Vec::with_capacity(beams.len()),
            starts: Vec::with_capacity(beams.len()),
            offsets: Vec::with_capacity(beams.len()),
            openings: Vec::with_capacity(beams.len()),
            middles: Vec::with_capacity(beams.len()),
            end: start,
            n_dof: 0,
        };
        for (b, beam) in beams.into_iter().enumerate() {
            let s = route.end;
            route.starts.push(s);
            route.offsets.push(route.n_dof);
            match beam {
                RouteBeam::Simple(span) => {
                    positive("length", span.length())?;
                    route.openings.push(Opening {
                        beam: b,
                        start: s,
                        length: span.length(),
                        beam_x: 0.0,
                    });
                    route.middles.push(None);
                    route.end = s + span.length();
                    route.n_dof += span.n_dof();
                    route.kinds.push((true, route.spans.len()));
                    route.spans.push(span);
                }
                RouteBeam::Continuous(girder) => {
                    let mut x = 0.0;
                    for &l in girder.spans() {
                        route.openings.push(Opening {
                            beam: b,
                            start: s + x,
                            length: l,
                            beam_x: x,
                        });
                        let mut middle = girder.shapes();
                        girder.evaluate(&mut middle, x + 0.5 * l);
                        route.middles.push(Some(middle));
                        x += l;
                    }
                    route.end = s + girder.length();
                    route.n_dof += girder.n_dof();
                    route.kinds.push((false, route.girders.len()));
                    route.girders.push(girder);
                }
            }
        }
        Ok(route)
    }

    /// The simply supported spans, in route order: every beam of a route without girders.
    pub fn spans(&self) -> &[Span] {
        &self.spans
    }
    /// The continuous girders, in route order.
    pub fn girders(&self) -> &[Girder] {
        &self.girders
    }
    /// Number of beams (spans and girders).
    pub fn n_beams(&self) -> usize {
        self.kinds.len()
    }
    /// Beam `i` (route order).
    #[inline]
    pub fn beam(&self, i: usize) -> BeamRef<'_> {
        match self.kinds[i] {
            (true, j) => BeamRef::Simple(&self.spans[j]),
            (false, j) => BeamRef::Continuous(&self.girders[j]),
        }
    }
    /// Every beam, in route order.
    pub fn beams(&self) -> impl Iterator<Item = BeamRef<'_>> + '_ {
        (0..self.n_beams()).map(|i| self.beam(i))
    }
    /// Every opening between supports, in route order ("span k" is `openings()[k - 1]`).
    pub fn openings(&self) -> &[Opening] {
        &self.openings
    }
    /// Station where beam `i` begins (m).
    pub fn span_start(&self, i: usize) -> f64 {
        self.starts[i]
    }
    /// Index of beam `i`'s first coordinate in the route vector.
    pub fn dof_offset(&self, i: usize) -> usize {
        self.offsets[i]
    }
    /// Station of the far end of the last beam (m).
    pub fn end(&self) -> f64 {
        self.end
    }
    /// Station of the near end of the first beam (m).
    pub fn start(&self) -> f64 {
        self.starts[0]
    }
    /// Total number of beam coordinates.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    /// Mode buffers that serve every beam of the route.
    pub fn shapes(&self) -> RouteShapes {
        let n_simple = self.spans.iter().map(Span::n_modes).max().unwrap_or(1);
        let mut continuous = no_girder_shapes();
        for g in &self.girders {
            grow(&mut continuous, &g.shapes());
        }
        RouteShapes {
            simple: ModeShapes::new(n_simple),
            continuous,
        }
    }

    /// The beam under station `s` and the local coordinate on it, or `None` on rigid ground.
    /// A station exactly on a joint belongs to the beam that begins there (both shapes vanish).
    #[inline]
    pub fn locate(&self, s: f64) -> Option<(usize, f64)> {
        if !(s >= self.starts[0] && s < self.end) {
            return None;
        }
        // partition_point: first beam starting beyond s; the one before it holds s.
        let i = self.starts.partition_point(|&a| a <= s) - 1;
        Some((i, s - self.starts[i]))
    }

    /// Beam `beam`'s local station `x` as (opening index, station from its first support).
    pub fn opening_at(&self, beam: usize, x: f64) -> (usize, f64) {
        let first = self.openings.partition_point(|o| o.beam < beam);
        let on_beam = &self.openings[first..];
        let n = on_beam.iter().take_while(|o| o.beam == beam).count().max(1);
        let k = on_beam[..n].partition_point(|o| o.beam_x <= x).max(1) - 1;
        (first + k, x - on_beam[k].beam_x)
    }

    /// Add the quasi-static vertical deflection (m, downward) at the middle of every opening
    /// under a vertical force `p` (N) at local station `x` of beam `beam` into
    /// `out[opening]`: a span's own (closed form), a girder's on each of its openings from
    /// its kept modes ([`Girder::static_vertical_deflection`]). `scratch` holds the loaded
    /// station's modes.
    pub fn add_static_midspan_deflections(
        &self,
        beam: usize,
        x: f64,
        p: f64,
        scratch: &mut RouteShapes,
        out: &mut [f64],
    ) {
        match self.beam(beam) {
            BeamRef::Simple(span) => {
                let (k, _) = self.opening_at(beam, x);
                out[k] += span.static_midspan_deflection(x, p);
            }
            BeamRef::Continuous(girder) => {
                girder.evaluate(&mut scratch.continuous, x);
                for (k, o) in self.openings.iter().enumerate() {
                    if let (true, Some(middle)) = (o.beam == beam, &self.middles[k]) {
                        out[k] += girder.static_vertical_deflection(&scratch.continuous, p, middle);
                    }
                }
            }
        }
    }

    /// `f = -K q - C q_dot` over the whole route.
    pub fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        for (beam, &o) in self.beams().zip(&self.offsets) {
            let r = o..o + beam.n_dof();
            beam.internal_force(&q[r.clone()], &q_dot[r.clone()], &mut f[r]);
        }
    }

    /// `rhs <- M^{-1} rhs` over the whole route.
    pub fn solve_mass(&self, rhs: &mut [f64]) {
        for (beam, &o) in self.beams().zip(&self.offsets) {
            beam.solve_mass(&mut rhs[o..o + beam.n_dof()]);
        }
    }

    /// `out = M x` over the whole route.
    pub fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        for (beam, &o) in self.beams().zip(&self.offsets) {
            let r = o..o + beam.n_dof();
            beam.mass_times(&x[r.clone()], &mut out[r]);
        }
    }

    /// What route coordinate `dof` is, e.g. `"span 2 vertical deflection mode 3"` (a
    /// girder's: `"girder over spans 2-4 vertical mode 1"`).
    pub fn dof_label(&self, dof: usize) -> String {
        let i = self
            .offsets
            .partition_point(|&o| o <= dof)
            .saturating_sub(1);
        if i >= self.n_beams() || dof >= self.offsets[i] + self.beam(i).n_dof() {
            return format!("beam dof {dof}");
        }
        let local = dof - self.offsets[i];
        let first = self.openings.partition_point(|o| o.beam < i);
        match self.beam(i) {
            BeamRef::Simple(span) => format!("span {} {}", first + 1, span.dof_label(local)),
            BeamRef::Continuous(g) => format!(
                "girder over spans {}-{} {}",
                first + 1,
                first + g.spans().len(),
                g.dof_label(local)
            ),
        }
    }

    /// Kinetic plus elastic energy of all beams (J).
    pub fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        self.beams()
            .zip(&self.offsets)
            .map(|(beam, &o)| {
                let r = o..o + beam.n_dof();
                beam.energy(&q[r.clone()], &q_dot[r])
            })
            .sum()
    }

    /// Visit every entry of `cm M + cc C + ck K`, rows and columns shifted by `offset`.
    pub fn for_each_matrix_entry(
        &self,
        offset: usize,
        cm: f64,
        cc: f64,
        ck: f64,
        mut visit: impl FnMut(usize, usize, f64),
    ) {
        for (beam, &o) in self.beams().zip(&self.offsets) {
            beam.for_each_matrix_entry(offset + o, cm, cc, ck, &mut visit);
        }
    }

    /// Visit every block of every beam ([`Span::for_each_block`]) with its offset shifted by
    /// `offset` plus the beam's place in the route, in ascending order.
    pub fn for_each_block(
        &self,
        offset: usize,
        mut visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64]),
    ) {
        for (beam, &o) in self.beams().zip(&self.offsets) {
            beam.for_each_block(|b, d, m, c, k| visit(offset + o + b, d, m, c, k));
        }
    }

    /// `(omega, xi)` of every beam's highest mode, for explicit stability checks.
    pub fn highest_modes(&self) -> Vec<(f64, f64)> {
        self.beams().map(|b| b.highest_mode()).collect()
    }
}

impl BeamRef<'_> {
    pub fn section(&self) -> &crate::Section {
        match self {
            Self::Simple(s) => s.section(),
            Self::Continuous(g) => g.section(),
        }
    }
}

/// Girder mode buffers of no modes.
fn no_girder_shapes() -> GirderShapes {
    GirderShapes {
        w: Vec::new(),
        w_slope: Vec::new(),
        psi: Vec::new(),
        v: Vec::new(),
        v_slope: Vec::new(),
        theta: Vec::new(),
        phi: Vec::new(),
        phi_slope: Vec::new(),
        u: Vec::new(),
    }
}

/// Lengthen `shapes`' buffers to hold `other`'s modes too (a girder reads and writes only
/// the first values of each, as many as it keeps).
fn grow(shapes: &mut GirderShapes, other: &GirderShapes) {
    let pairs = [
        (&mut shapes.w, &other.w),
        (&mut shapes.w_slope, &other.w_slope),
        (&mut shapes.psi, &other.psi),
        (&mut shapes.v, &other.v),
        (&mut shapes.v_slope, &other.v_slope),
        (&mut shapes.theta, &other.theta),
        (&mut shapes.phi, &other.phi),
        (&mut shapes.phi_slope, &other.phi_slope),
        (&mut shapes.u, &other.u),
    ];
    for (a, b) in pairs {
        if a.len() < b.len() {
            a.resize(b.len(), 0.0);
        }
    }
}

/// `match` on the beam's kind and call the same-named method of either.
macro_rules! dispatch {
    ($self:expr, $b:ident => $call:expr) => {
        match $self {
            BeamRef::Simple($b) => $call,
            BeamRef::Continuous($b) => $call,
        }
    };
}

impl ModalBeam for BeamRef<'_> {
    type Shapes = RouteShapes;

    fn length(&self) -> f64 {
        dispatch!(self, b => b.length())
    }
    fn n_dof(&self) -> usize {
        dispatch!(self, b => b.n_dof())
    }
    fn natural_modes(&self) -> &[NaturalMode] {
        dispatch!(self, b => b.natural_modes())
    }
    fn shapes(&self) -> RouteShapes {
        match self {
            Self::Simple(s) => RouteShapes {
                simple: ModeShapes::new(s.n_modes()),
                continuous: no_girder_shapes(),
            },
            Self::Continuous(g) => RouteShapes {
                simple: ModeShapes::new(1),
                continuous: g.shapes(),
            },
        }
    }
    /// A span's modes straight from the closed form (the station is on it: [`Route::locate`]).
    #[inline(always)]
    fn evaluate(&self, shapes: &mut RouteShapes, x: f64) {
        match self {
            Self::Simple(s) => shapes.simple.evaluate(s.length(), x),
            Self::Continuous(g) => g.evaluate(&mut shapes.continuous, x),
        }
    }
    #[inline(always)]
    fn for_each_point_entry(
        &self,
        shapes: &RouteShapes,
        y: f64,
        h: f64,
        visit: impl FnMut(usize, PointEntry),
    ) {
        match self {
            Self::Simple(s) => s.for_each_point_entry(&shapes.simple, y, h, visit),
            Self::Continuous(g) => g.for_each_point_entry(&shapes.continuous, y, h, visit),
        }
    }
    #[inline]
    fn section_motions<const K: usize>(
        &self,
        shapes: &RouteShapes,
        xs: [&[f64]; K],
    ) -> [SectionMotion; K] {
        match self {
            Self::Simple(s) => s.section_motions(&shapes.simple, xs),
            Self::Continuous(g) => g.section_motions(&shapes.continuous, xs),
        }
    }
    #[inline]
    fn add_point_load(&self, shapes: &RouteShapes, load: &PointLoad, f: &mut [f64]) {
        match self {
            Self::Simple(s) => s.add_point_load(&shapes.simple, load, f),
            Self::Continuous(g) => g.add_point_load(&shapes.continuous, load, f),
        }
    }
    fn for_each_block(&self, visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64])) {
        dispatch!(self, b => b.for_each_block(visit))
    }
    #[inline]
    fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        dispatch!(self, b => b.internal_force(q, q_dot, f))
    }
    #[inline]
    fn solve_mass(&self, rhs: &mut [f64]) {
        dispatch!(self, b => b.solve_mass(rhs))
    }
    #[inline]
    fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        dispatch!(self, b => b.mass_times(x, out))
    }
    fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        dispatch!(self, b => b.energy(q, q_dot))
    }
    fn for_each_matrix_entry(
        &self,
        offset: usize,
        cm: f64,
        cc: f64,
        ck: f64,
        visit: impl FnMut(usize, usize, f64),
    ) {
        dispatch!(self, b => b.for_each_matrix_entry(offset, cm, cc, ck, visit))
    }
    fn highest_mode(&self) -> (f64, f64) {
        dispatch!(self, b => b.highest_mode())
    }
    fn frequencies(&self, direction: Direction, spectrum: Spectrum) -> Result<Vec<f64>, BeamError> {
        dispatch!(self, b => b.frequencies(direction, spectrum))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Section, Theory};

    #[test]
    fn locate_finds_the_span_and_local_station() {
        let sec = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let spans = (0..3)
            .map(|_| Span::new(22.0, sec, Theory::Timoshenko, 4).unwrap())
            .collect();
        let r = Route::new(spans, 10.0).unwrap();
        assert_eq!(r.locate(9.99), None);
        assert_eq!(r.locate(10.0), Some((0, 0.0)));
        assert_eq!(r.locate(32.0), Some((1, 0.0)));
        let (i, x) = r.locate(60.5).unwrap();
        assert_eq!(i, 2);
        assert!((x - 6.5).abs() < 1e-12);
        assert_eq!(r.locate(76.0), None);
        assert_eq!(r.dof_offset(1), r.spans()[0].n_dof());
    }
}
