//! A route: simply supported spans laid end to end, with rigid ground before and after.

use crate::error::{BeamError, positive};
use crate::span::Span;

/// Spans laid end to end from station `start` (m along the track reference line).
///
/// The generalized coordinates of all spans form one vector: span i owns
/// `dof_offset(i) .. dof_offset(i) + spans[i].n_dof()`.
#[derive(Debug, Clone)]
pub struct Route {
    spans: Vec<Span>,
    starts: Vec<f64>,
    offsets: Vec<usize>,
    end: f64,
    n_dof: usize,
}

impl Route {
    /// A route of `spans` whose first span begins at station `start`. At least one span.
    pub fn new(spans: Vec<Span>, start: f64) -> Result<Self, BeamError> {
        if spans.is_empty() {
            return Err(BeamError::invalid(
                "spans",
                "a list of at least one span",
                0,
            ));
        }
        if !start.is_finite() {
            return Err(BeamError::invalid("start", "finite", start));
        }
        let mut starts = Vec::with_capacity(spans.len());
        let mut offsets = Vec::with_capacity(spans.len());
        let (mut s, mut dof) = (start, 0);
        for span in &spans {
            positive("length", span.length())?;
            starts.push(s);
            offsets.push(dof);
            s += span.length();
            dof += span.n_dof();
        }
        Ok(Self {
            spans,
            starts,
            offsets,
            end: s,
            n_dof: dof,
        })
    }

    pub fn spans(&self) -> &[Span] {
        &self.spans
    }
    /// Station where span `i` begins (m).
    pub fn span_start(&self, i: usize) -> f64 {
        self.starts[i]
    }
    /// Index of span `i`'s first coordinate in the route vector.
    pub fn dof_offset(&self, i: usize) -> usize {
        self.offsets[i]
    }
    /// Station of the far end of the last span (m).
    pub fn end(&self) -> f64 {
        self.end
    }
    /// Station of the near end of the first span (m).
    pub fn start(&self) -> f64 {
        self.starts[0]
    }
    /// Total number of beam coordinates.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    /// The span under station `s` and the local coordinate on it, or `None` on rigid ground.
    /// A station exactly on a joint belongs to the span that begins there (both shapes vanish).
    #[inline]
    pub fn locate(&self, s: f64) -> Option<(usize, f64)> {
        if !(s >= self.starts[0] && s < self.end) {
            return None;
        }
        // partition_point: first span starting beyond s; the one before it holds s.
        let i = self.starts.partition_point(|&a| a <= s) - 1;
        Some((i, s - self.starts[i]))
    }

    /// `f = -K q - C q_dot` over the whole route.
    pub fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        for (span, &o) in self.spans.iter().zip(&self.offsets) {
            let r = o..o + span.n_dof();
            span.internal_force(&q[r.clone()], &q_dot[r.clone()], &mut f[r]);
        }
    }

    /// `rhs <- M^{-1} rhs` over the whole route.
    pub fn solve_mass(&self, rhs: &mut [f64]) {
        for (span, &o) in self.spans.iter().zip(&self.offsets) {
            span.solve_mass(&mut rhs[o..o + span.n_dof()]);
        }
    }

    /// `out = M x` over the whole route.
    pub fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        for (span, &o) in self.spans.iter().zip(&self.offsets) {
            let r = o..o + span.n_dof();
            span.mass_times(&x[r.clone()], &mut out[r]);
        }
    }

    /// What route coordinate `dof` is, e.g. `"span 2 vertical deflection mode 3"`.
    pub fn dof_label(&self, dof: usize) -> String {
        let i = self
            .offsets
            .partition_point(|&o| o <= dof)
            .saturating_sub(1);
        match self.spans.get(i) {
            Some(span) if dof < self.offsets[i] + span.n_dof() => {
                format!("span {} {}", i + 1, span.dof_label(dof - self.offsets[i]))
            }
            _ => format!("beam dof {dof}"),
        }
    }

    /// Kinetic plus elastic energy of all spans (J).
    pub fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        self.spans
            .iter()
            .zip(&self.offsets)
            .map(|(span, &o)| {
                let r = o..o + span.n_dof();
                span.energy(&q[r.clone()], &q_dot[r])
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
        for (span, &o) in self.spans.iter().zip(&self.offsets) {
            span.for_each_matrix_entry(offset + o, cm, cc, ck, &mut visit);
        }
    }

    /// Visit every block of every span ([`Span::for_each_block`]) with its offset shifted by
    /// `offset` plus the span's place in the route, in ascending order.
    pub fn for_each_block(
        &self,
        offset: usize,
        mut visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64]),
    ) {
        for (span, &o) in self.spans.iter().zip(&self.offsets) {
            span.for_each_block(|b, d, m, c, k| visit(offset + o + b, d, m, c, k));
        }
    }

    /// `(omega, xi)` of every span's highest mode, for explicit stability checks.
    pub fn highest_modes(&self) -> Vec<(f64, f64)> {
        self.spans.iter().map(Span::highest_mode).collect()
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
