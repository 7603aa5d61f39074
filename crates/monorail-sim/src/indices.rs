//! The evaluation indices of one run's record: per car (ride comfort, tire forces, contact
//! loss) and per span (deflection, deck acceleration, dynamic amplification).
//!
//! The one place where a record's channels are reduced to indices: `Result.indices` in Python
//! and the Monte Carlo batch both call [`record_indices`]. Definitions: docs/evaluation.md.

use monorail_eval::{
    Direction, EvalError, IsoWeighting, SperlingSettings, acceleration_indices,
    dynamic_amplification, iso2631_weighted_rms, sperling, tire_indices,
};

use crate::run::{NamedEvent, Record};

/// How the indices are computed (the arguments of `Result.indices`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IndexSettings {
    /// Sperling segments, band, window and method.
    pub sperling: SperlingSettings,
    /// Low-pass cut-off (Hz) of the car-body accelerations before their peaks and RMS.
    pub acceleration_lowpass: Option<f64>,
}

impl IndexSettings {
    /// Check the settings against the record's sample rate (Hz) before anything runs: the
    /// Sperling band and the low-pass must lie below the Nyquist frequency.
    pub fn validate(&self, sample_rate: f64) -> Result<(), EvalError> {
        let nyquist = 0.5 * sample_rate;
        let (lo, hi) = self.sperling.band;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && hi <= nyquist) {
            return Err(EvalError::invalid(
                "band",
                &format!("0 < low < high <= {nyquist} Hz (half the sample rate)"),
                format!("({lo}, {hi})"),
            ));
        }
        let segment = self.sperling.segment;
        if !(segment.is_finite() && segment > 0.0 && segment <= 1e4) {
            return Err(EvalError::invalid("segment", "in (0, 1e4] s", segment));
        }
        if let Some(fc) = self.acceleration_lowpass
            && !(fc.is_finite() && fc > 0.0 && fc < nyquist)
        {
            return Err(EvalError::invalid(
                "lowpass_hz",
                &format!("in (0, {nyquist}) Hz (below half the sample rate)"),
                fc,
            ));
        }
        Ok(())
    }
}

/// A record's channels as the indices read them: borrowed, so a NumPy array from Python and
/// a [`Record`] in the batch are evaluated by the same code.
#[derive(Debug, Clone, Copy)]
pub struct RecordView<'a> {
    pub channels: &'a [String],
    /// `data[c * n_samples + k]`: channel `c` at sample `k`.
    pub data: &'a [f64],
    pub n_samples: usize,
    pub sample_rate: f64,
    /// Car names, front to back.
    pub cars: &'a [String],
    pub static_tire_forces: &'a [(String, f64)],
    pub deck_band: &'a [f64],
    pub events: &'a [NamedEvent],
}

impl<'a> RecordView<'a> {
    /// The view of a whole record, with its car names.
    pub fn of(record: &'a Record, cars: &'a [String]) -> Self {
        Self {
            channels: &record.channels,
            data: &record.data,
            n_samples: record.n_samples(),
            sample_rate: record.sample_rate,
            cars,
            static_tire_forces: &record.static_tire_forces,
            deck_band: &record.deck_band,
            events: &record.events,
        }
    }

    fn channel(&self, name: &str) -> Result<&'a [f64], EvalError> {
        let c = self
            .channels
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| EvalError::invalid("channels", "to hold every indexed channel", name))?;
        Ok(&self.data[c * self.n_samples..(c + 1) * self.n_samples])
    }
}

/// Indices of one car body's acceleration in one direction.
#[derive(Debug, Clone, PartialEq)]
pub struct RideIndices {
    /// Peak magnitude and RMS at the centre (m/s^2).
    pub max: f64,
    pub rms: f64,
    /// The larger of the two points over the bogie centres (m/s^2).
    pub over_bogies_max: f64,
    pub over_bogies_rms: f64,
    /// Sperling index: the largest segment's, and every segment's.
    pub sperling: f64,
    pub sperling_segments: Vec<f64>,
    /// ISO 2631-1 weighted RMS (m/s^2): Wk vertically, Wd laterally.
    pub iso2631: f64,
}

/// Extremes of one kind of tire of a car (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireKindIndices {
    pub force_max: f64,
    pub force_min: f64,
    /// Largest `max / static` and `(static - min) / static` over the car's tires of the kind.
    pub dynamic_load_factor: f64,
    pub unloading: f64,
}

/// The tire kinds, as named in the tire names and in the indices.
pub const TIRE_KINDS: [(&str, &str); 3] = [
    ("running", "running_tire"),
    ("guide", "guide_wheel"),
    ("stabilizing", "stabilizing_wheel"),
];

/// Indices of one car.
#[derive(Debug, Clone, PartialEq)]
pub struct CarIndices {
    pub name: String,
    pub vertical: RideIndices,
    pub lateral: RideIndices,
    /// In the order of [`TIRE_KINDS`].
    pub tires: [TireKindIndices; 3],
    /// The car's tires that lost contact (in the train's order) and the number of losses.
    pub contact_loss_tires: Vec<String>,
    pub contact_loss_events: usize,
}

/// Indices of one span at mid-span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanIndices {
    /// Peak deflection (m, positive downward).
    pub deflection_max: f64,
    /// Peak acceleration magnitude (m/s^2) in the deck band, and unfiltered.
    pub acceleration_max: f64,
    pub acceleration_max_unfiltered: f64,
    /// The deck band's upper frequency (Hz); the peak is unfiltered when the sample rate does
    /// not resolve it.
    pub acceleration_band: Option<f64>,
    /// Peak deflection over the peak quasi-static deflection; `None` before the train arrives.
    pub dynamic_amplification: Option<f64>,
    /// Every running tire has been on the span and has left it by the end.
    pub fully_crossed: bool,
}

/// Every index of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordIndices {
    pub cars: Vec<CarIndices>,
    /// Spans in route order (span 1 first).
    pub spans: Vec<SpanIndices>,
}

impl RecordIndices {
    /// The overall beam amplification: the largest over the fully crossed spans (`None` when
    /// there are none: a span the train only began to cross has not seen its peak).
    pub fn dynamic_amplification(&self) -> Option<f64> {
        self.spans
            .iter()
            .filter(|s| s.fully_crossed)
            .filter_map(|s| s.dynamic_amplification)
            .reduce(f64::max)
    }

    /// Every scalar index as `(name, value)`, the columns of a Monte Carlo table: per car
    /// `"{car}.{index}"` (e.g. `"MCF.sperling_vertical"`; `contact_loss` as 0 or 1), then
    /// `"beam.{index}"` over all spans and `"span{k}.{index}"` per span (NaN where an index
    /// does not exist, e.g. the amplification of a span not reached).
    pub fn scalars(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for car in &self.cars {
            let mut push = |what: &str, v: f64| out.push((format!("{}.{what}", car.name), v));
            for (dir, r) in [("vertical", &car.vertical), ("lateral", &car.lateral)] {
                push(&format!("{dir}_acceleration_max"), r.max);
                push(&format!("{dir}_acceleration_rms"), r.rms);
                push(
                    &format!("{dir}_acceleration_over_bogies_max"),
                    r.over_bogies_max,
                );
                push(
                    &format!("{dir}_acceleration_over_bogies_rms"),
                    r.over_bogies_rms,
                );
                push(&format!("sperling_{dir}"), r.sperling);
            }
            push("iso2631_vertical_wk", car.vertical.iso2631);
            push("iso2631_lateral_wd", car.lateral.iso2631);
            for ((_, key), t) in TIRE_KINDS.iter().zip(&car.tires) {
                push(&format!("{key}_force_max"), t.force_max);
                push(&format!("{key}_force_min"), t.force_min);
            }
            push(
                "running_tire_dynamic_load_factor",
                car.tires[0].dynamic_load_factor,
            );
            push("running_tire_unloading_max", car.tires[0].unloading);
            push(
                "contact_loss",
                f64::from(u8::from(car.contact_loss_events > 0)),
            );
            push("contact_loss_events", car.contact_loss_events as f64);
        }
        let max = |f: fn(&SpanIndices) -> f64| self.spans.iter().map(f).fold(f64::NAN, f64::max);
        if !self.spans.is_empty() {
            out.push(("beam.deflection_max".into(), max(|s| s.deflection_max)));
            out.push(("beam.acceleration_max".into(), max(|s| s.acceleration_max)));
            let daf = self.dynamic_amplification().unwrap_or(f64::NAN);
            out.push(("beam.dynamic_amplification".into(), daf));
        }
        for (k, s) in self.spans.iter().enumerate() {
            let name = |what: &str| format!("span{}.{what}", k + 1);
            out.push((name("deflection_max"), s.deflection_max));
            out.push((name("acceleration_max"), s.acceleration_max));
            let daf = s.dynamic_amplification.unwrap_or(f64::NAN);
            out.push((name("dynamic_amplification"), daf));
        }
        out
    }
}

fn ride(
    view: &RecordView<'_>,
    car: &str,
    direction: Direction,
    settings: &IndexSettings,
) -> Result<RideIndices, EvalError> {
    let dir = match direction {
        Direction::Vertical => "vertical",
        Direction::Lateral => "lateral",
    };
    let fs = view.sample_rate;
    let a = view.channel(&format!("{car}.car_body.acceleration.{dir}"))?;
    let centre = acceleration_indices(a, fs, settings.acceleration_lowpass)?;
    let (mut over_max, mut over_rms) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for k in 1..=2 {
        let x = view.channel(&format!("{car}.car_body.over_bogie{k}.acceleration.{dir}"))?;
        let r = acceleration_indices(x, fs, settings.acceleration_lowpass)?;
        over_max = over_max.max(r.max_abs);
        over_rms = over_rms.max(r.rms);
    }
    let w = sperling(a, fs, direction, settings.sperling)?;
    let weighting = match direction {
        Direction::Vertical => IsoWeighting::Wk,
        Direction::Lateral => IsoWeighting::Wd,
    };
    Ok(RideIndices {
        max: centre.max_abs,
        rms: centre.rms,
        over_bogies_max: over_max,
        over_bogies_rms: over_rms,
        sperling: w.max,
        sperling_segments: w.segments,
        iso2631: iso2631_weighted_rms(a, fs, weighting)?,
    })
}

/// Every index of a record (docs/evaluation.md).
pub fn record_indices(
    view: &RecordView<'_>,
    settings: &IndexSettings,
) -> Result<RecordIndices, EvalError> {
    settings.validate(view.sample_rate)?;
    let mut cars = Vec::with_capacity(view.cars.len());
    for car in view.cars {
        let prefix = format!("{car}.");
        let mut tires = [TireKindIndices {
            force_max: f64::NEG_INFINITY,
            force_min: f64::INFINITY,
            dynamic_load_factor: f64::NEG_INFINITY,
            unloading: f64::NEG_INFINITY,
        }; 3];
        for (i, (kind, _)) in TIRE_KINDS.iter().enumerate() {
            let infix = format!(".{kind}.");
            for (name, f_static) in view.static_tire_forces {
                if !(name.starts_with(&prefix) && name.contains(&infix)) {
                    continue;
                }
                let t = tire_indices(view.channel(&format!("{name}.force"))?, *f_static)?;
                let acc = &mut tires[i];
                acc.force_max = acc.force_max.max(t.max);
                acc.force_min = acc.force_min.min(t.min);
                acc.dynamic_load_factor = acc.dynamic_load_factor.max(t.dynamic_load_factor);
                acc.unloading = acc.unloading.max(t.unloading);
            }
        }
        let lost: Vec<&NamedEvent> = view
            .events
            .iter()
            .filter(|e| e.lost && e.tire.starts_with(&prefix))
            .collect();
        let contact_loss_tires = view
            .static_tire_forces
            .iter()
            .map(|(n, _)| n)
            .filter(|n| lost.iter().any(|e| &e.tire == *n))
            .cloned()
            .collect();
        cars.push(CarIndices {
            name: car.clone(),
            vertical: ride(view, car, Direction::Vertical, settings)?,
            lateral: ride(view, car, Direction::Lateral, settings)?,
            tires,
            contact_loss_tires,
            contact_loss_events: lost.len(),
        });
    }
    let n_spans = view
        .channels
        .iter()
        .filter(|c| c.starts_with("span") && c.ends_with(".midspan.deflection"))
        .count();
    let mut spans = Vec::with_capacity(n_spans);
    for s in 1..=n_spans {
        let w = view.channel(&format!("span{s}.midspan.deflection"))?;
        let acc = view.channel(&format!("span{s}.midspan.acceleration"))?;
        let ws = view.channel(&format!("span{s}.midspan.static_deflection"))?;
        let unfiltered = acceleration_indices(acc, view.sample_rate, None)?.max_abs;
        let band = view.deck_band.get(s - 1).copied();
        let in_band = match band.filter(|&f| f < 0.5 * view.sample_rate) {
            Some(f) => acceleration_indices(acc, view.sample_rate, Some(f))?.max_abs,
            None => unfiltered,
        };
        let peak_static = ws.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        spans.push(SpanIndices {
            deflection_max: w.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            acceleration_max: in_band,
            acceleration_max_unfiltered: unfiltered,
            acceleration_band: band,
            dynamic_amplification: dynamic_amplification(w, ws)?,
            // The quasi-static deflection rose and is exactly 0 again (no tire on the span).
            fully_crossed: peak_static > 0.0 && ws.last() == Some(&0.0),
        });
    }
    Ok(RecordIndices { cars, spans })
}
