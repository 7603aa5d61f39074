//! `[alignment]` checked and built: the plan and profile from station 0 (SI inside).

use monorail_track::{
    CantRamp, CompoundSpec, Element, HorizontalAlignment, SlopeChange, TrackError, VerticalProfile,
};

use super::fields::*;
use super::validate::AlignmentKind;
use super::{AlignmentSection, ElementSection, Scenario};
use crate::error::SimError;

fn refuse(field: &str, allowed: &str) -> SimError {
    SimError::invalid(field, allowed, "a value")
}

/// A grade (%) of `field` at `path`, as a slope.
fn grade(field: &Field, path: &str, g: f64) -> Result<f64, SimError> {
    field.check_at(path, g)?;
    Ok(g / 100.0)
}

impl Scenario {
    /// The plan and profile `[alignment]` describes, its fields checked in order: the cant
    /// ramp, the fields another kind would ignore, then the kind's own.
    pub(super) fn alignment_checked(
        &self,
    ) -> Result<(AlignmentKind, HorizontalAlignment, VerticalProfile), SimError> {
        let a = &self.alignment;
        let ramp = CANT_RAMP.choose(&a.cant_ramp, |r| match r {
            "linear" => Ok(CantRamp::Linear),
            "smooth" => Ok(CantRamp::Smooth),
            _ => Err(()),
        })?;
        // An unknown kind is reported after the fields it would ignore.
        let kind = a.kind.parse::<AlignmentKind>();
        if matches!(kind, Ok(AlignmentKind::Compound | AlignmentKind::Straight)) {
            for (field, empty) in [
                (&ELEMENTS, a.elements.is_empty()),
                (&SLOPE_CHANGES, a.slope_changes.is_empty()),
            ] {
                if !empty {
                    return Err(refuse(field.path, "given only with kind = \"custom\""));
                }
            }
        }
        if kind != Ok(AlignmentKind::Compound) {
            // The compound case's fields mean nothing for another kind: a value other than
            // the default was meant for something this kind ignores, so refuse it rather
            // than run without it.
            let d = AlignmentSection::default();
            for (field, unchanged) in [
                (&CURVE_RADIUS, a.radius == d.radius),
                (
                    &TRANSITION_LENGTH,
                    a.transition_length == d.transition_length,
                ),
                (&ARC_LENGTH, a.arc_length == d.arc_length),
                (&LEAD_TANGENT, a.lead_tangent == d.lead_tangent),
                (&EXIT_TANGENT, a.exit_tangent == d.exit_tangent),
                (
                    &GRADE_BEFORE,
                    a.grade_before_percent == d.grade_before_percent,
                ),
                (&GRADE_AFTER, a.grade_after_percent == d.grade_after_percent),
                (&OFFSET_D, a.offset_d == d.offset_d),
                (&CANT_PERCENT, a.cant_percent.is_none()),
                (&DESIGN_SPEED_KMH, a.design_speed_kmh.is_none()),
            ] {
                if !unchanged {
                    return Err(refuse(
                        field.path,
                        &format!("given only with kind = \"compound\" (kind is {:?})", a.kind),
                    ));
                }
            }
        }
        let kind = KIND.choose(&a.kind, |_| kind)?;
        let track = SimError::invalid_from;
        let (plan, profile) = match kind {
            AlignmentKind::Straight => (
                HorizontalAlignment::new(0.0, &[Element::Tangent { length: 1.0 }], ramp, false)
                    .map_err(track)?,
                VerticalProfile::new(0.0, 0.0, 0.0, &[], false).map_err(track)?,
            ),
            AlignmentKind::Compound => {
                CURVE_RADIUS.check(a.radius)?;
                let spec = CompoundSpec {
                    radius: a.radius,
                    transition_length: a.transition_length,
                    arc_length: a.arc_length,
                    lead_tangent: a.lead_tangent,
                    exit_tangent: a.exit_tangent,
                    grade_before: grade(&GRADE_BEFORE, GRADE_BEFORE.path, a.grade_before_percent)?,
                    grade_after: grade(&GRADE_AFTER, GRADE_AFTER.path, a.grade_after_percent)?,
                    offset_d: a.offset_d,
                    vertical_radius: (!a.allow_sharp_slope_change).then_some(a.vertical_radius),
                    allow_sharp: a.allow_sharp_slope_change,
                    cant: Some(self.cant(
                        CANT_PERCENT.path,
                        &CANT_PERCENT,
                        a.cant_percent,
                        a.radius,
                    )?),
                    design_speed: self.train.speed_kmh / 3.6,
                    cant_ramp: ramp,
                    gravity: self.solver.gravity,
                };
                monorail_track::compound(&spec).map_err(track)?
            }
            AlignmentKind::Custom => self.custom(ramp)?,
        };
        Ok((kind, plan, profile))
    }

    /// The cant (rad) of an arc of signed `radius` with superelevation `pct` (% of `field` at
    /// `path`), or balancing the design speed when not given.
    fn cant(
        &self,
        path: &str,
        field: &Field,
        pct: Option<f64>,
        radius: f64,
    ) -> Result<f64, SimError> {
        match pct {
            Some(c) => {
                field.check_at(path, c)?;
                // Positive superelevation raises the outer side: cant < 0 on a left curve.
                Ok(monorail_track::cant_of_superelevation(
                    c / 100.0,
                    radius.signum(),
                ))
            }
            // The design speed is in range (or the train's speed is it): checked with the
            // ranges.
            None => {
                let v = self
                    .alignment
                    .design_speed_kmh
                    .unwrap_or(self.train.speed_kmh);
                Ok(monorail_track::balance_cant(
                    v / 3.6,
                    1.0 / radius,
                    self.solver.gravity,
                ))
            }
        }
    }

    /// The plan and profile of `kind = "custom"`.
    fn custom(&self, ramp: CantRamp) -> Result<(HorizontalAlignment, VerticalProfile), SimError> {
        let a = &self.alignment;
        let track = |e: TrackError| SimError::invalid_from(e);
        if a.elements.is_empty() {
            return Err(SimError::invalid(
                ELEMENTS.path,
                "at least one element for kind = \"custom\"",
                "none",
            ));
        }
        let mut elements = Vec::with_capacity(a.elements.len());
        for (i, e) in a.elements.iter().enumerate() {
            elements.push(match *e {
                ElementSection::Tangent { length } => Element::Tangent { length },
                ElementSection::Clothoid { length } => Element::Clothoid { length },
                ElementSection::Arc {
                    length,
                    radius,
                    cant_percent,
                } => {
                    ELEMENT_RADIUS.check_at(&ELEMENT_RADIUS.at("", i), radius)?;
                    let path = ELEMENT_CANT_PERCENT.at("", i);
                    let cant = self.cant(&path, &ELEMENT_CANT_PERCENT, cant_percent, radius)?;
                    Element::Arc {
                        length,
                        radius,
                        cant,
                    }
                }
            });
        }
        let plan = HorizontalAlignment::new(0.0, &elements, ramp, a.allow_curvature_jumps)
            .map_err(track)?;
        let mut changes = Vec::with_capacity(a.slope_changes.len());
        for (i, c) in a.slope_changes.iter().enumerate() {
            if c.sharp && !a.allow_sharp_slope_change {
                return Err(SimError::invalid(
                    &SLOPE_SHARP.at("", i),
                    "false unless alignment.allow_sharp_slope_change = true",
                    true,
                ));
            }
            changes.push(SlopeChange {
                station: c.station,
                grade_after: grade(&SLOPE_GRADE, &SLOPE_GRADE.at("", i), c.grade_percent)?,
                radius: (!c.sharp).then_some(c.radius.unwrap_or(a.vertical_radius)),
            });
        }
        let profile = VerticalProfile::new(
            0.0,
            0.0,
            grade(&INITIAL_GRADE, INITIAL_GRADE.path, a.initial_grade_percent)?,
            &changes,
            a.allow_sharp_slope_change,
        )
        .map_err(track)?;
        Ok((plan, profile))
    }
}
