//! The long form of the route, `[[route.girders]]` on `[route.bearings]`: its checks, each
//! naming its field, and the route it builds (a one-span girder on rigid bearings as a
//! simply supported span, the fast path; every other girder by finite elements).

use monorail_beam::girder::{BEARING_DAMPING, BEARING_STIFFNESS};
use monorail_beam::{Girder, Route, RouteBeam, Span, Theory};

use super::BeamPreset;
use super::fields::{
    GIRDER_BEAM, GIRDER_COUNT, GIRDER_N_MODES, GIRDER_SPANS, GIRDER_THEORY, GIRDERS, N_SPANS,
    SPAN_LENGTH,
};
use super::schema::RouteSection;
use super::validate::check;
use crate::error::SimError;

/// The girders' path, `route.girders`.
fn girders_path() -> &'static str {
    GIRDERS.path.trim_end_matches("[i]")
}

/// Refuse the short form and the long form together, naming both. In a built scenario
/// (a dict, a struct) `n_spans` at its default counts as not given: the defaults fill it.
fn one_form(r: &RouteSection) -> Result<(), SimError> {
    let short_default = super::schema::RouteSection::default().n_spans;
    if r.n_spans == short_default && r.span_length.is_none() {
        Ok(())
    } else {
        let length = r
            .span_length
            .map_or_else(|| "not given".to_string(), |l| l.to_string());
        Err(both_forms(&r.n_spans.to_string(), &length))
    }
}

/// A TOML document's `[route]`: there a given `n_spans` is seen even at its default value,
/// so `n_spans = 10` beside `[[route.girders]]` is refused instead of ignored.
pub(super) fn one_form_in_document(route: &toml::Table) -> Result<(), SimError> {
    let given = |key: &str| route.get(key).filter(|_| route.contains_key("girders"));
    let shown =
        |v: Option<&toml::Value>| v.map_or_else(|| "not given".to_string(), |v| v.to_string());
    match (given("n_spans"), given("span_length")) {
        (None, None) => Ok(()),
        (n, l) => Err(both_forms(&shown(n), &shown(l))),
    }
}

/// The error of a route given in both forms.
fn both_forms(n_spans: &str, span_length: &str) -> SimError {
    SimError::invalid(
        girders_path(),
        &format!(
            "given without {} and {} (the short form of the route)",
            N_SPANS.path, SPAN_LENGTH.path
        ),
        format!(
            "both forms ({} = {n_spans}, {} = {span_length})",
            N_SPANS.path, SPAN_LENGTH.path
        ),
    )
}

/// The bearings of `[route.bearings]`, each field in its range.
fn bearings(r: &RouteSection) -> Result<monorail_beam::Bearings, SimError> {
    for (path, x) in r.bearings.fields() {
        if path.ends_with("_stiffness") {
            check(
                x == f64::INFINITY || BEARING_STIFFNESS.contains(x),
                path,
                &format!("{}, or inf (rigid)", BEARING_STIFFNESS.allowed()),
                x,
            )?;
        } else {
            check(
                BEARING_DAMPING.contains(x),
                path,
                &BEARING_DAMPING.allowed(),
                x,
            )?;
        }
    }
    Ok(r.bearings.bearings())
}

/// The route of `route.girders` from station `r.approach`; `bogie` is the shortest span
/// allowed (a bogie's wheelbase).
pub(super) fn route(r: &RouteSection, bogie: f64) -> Result<Route, SimError> {
    one_form(r)?;
    let bearings = bearings(r)?;
    let rigid = [
        bearings.vertical_stiffness,
        bearings.lateral_stiffness,
        bearings.longitudinal_stiffness,
        bearings.torsional_stiffness,
    ]
    .iter()
    .all(|&k| k == f64::INFINITY);
    let mut beams = Vec::new();
    let mut n_spans = 0usize;
    for (i, g) in r.girders.iter().enumerate() {
        let at = |f: &super::Field| f.path.replace("[i]", &format!("[{i}]"));
        let spans_path = at(&GIRDER_SPANS).replace("[j]", "");
        check(
            (1..=Girder::MAX_SPANS).contains(&g.spans.len()),
            &spans_path,
            &format!("a list of 1 to {} span lengths (m)", Girder::MAX_SPANS),
            g.spans.len(),
        )?;
        for (j, &l) in g.spans.iter().enumerate() {
            let path = at(&GIRDER_SPANS).replace("[j]", &format!("[{j}]"));
            GIRDER_SPANS.check_at(&path, l)?;
            check(
                l > bogie,
                &path,
                &format!("> {bogie} m (longer than a bogie)"),
                l,
            )?;
        }
        GIRDER_COUNT.check_at(&at(&GIRDER_COUNT), g.count)?;
        let preset = g.beam.as_deref().unwrap_or(&r.beam);
        let section = BeamPreset::embedded(preset, &at(&GIRDER_BEAM))?.section()?;
        let theory_name = g.theory.as_deref().unwrap_or(&r.theory);
        let theory =
            GIRDER_THEORY.choose_at(&at(&GIRDER_THEORY), theory_name, str::parse::<Theory>)?;
        let n_modes = g.n_modes.unwrap_or(r.n_modes);
        let modes_path = at(&GIRDER_N_MODES);
        GIRDER_N_MODES.check_at(&modes_path, n_modes)?;
        n_spans += g.spans.len() * g.count;
        check(
            n_spans <= 1000,
            girders_path(),
            "at most 1000 spans in all (every girder's spans times its count)",
            format!("{n_spans} spans by {modes_path}"),
        )?;
        let beam = if g.spans.len() == 1 && rigid {
            RouteBeam::Simple(Span::new(g.spans[0], section, theory, n_modes)?)
        } else {
            check(
                n_modes <= Girder::MAX_MODES,
                &modes_path,
                &format!(
                    "in [1, {}] on a girder of several spans or on elastic bearings",
                    Girder::MAX_MODES
                ),
                n_modes,
            )?;
            RouteBeam::Continuous(Girder::new(&g.spans, section, theory, n_modes, bearings)?)
        };
        beams.extend(std::iter::repeat_n(beam, g.count));
    }
    Ok(Route::of_beams(beams, r.approach)?)
}
