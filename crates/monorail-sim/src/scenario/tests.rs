//! The scenario's unit tests: parsing, error messages, validation, presets.

use monorail_beam::{Span, Theory};

use super::*;

#[test]
fn default_round_trips_through_toml_and_json() {
    let s = Scenario::default();
    assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
}

#[test]
fn bad_fields_are_named_with_their_range() {
    let err = Scenario::from_toml("[train]\nspeed_kmh = -5\n")
        .unwrap_err()
        .to_string();
    assert_eq!(err, "train.speed_kmh: must be > 0 and <= 200, got -5");
    let err = Scenario::from_toml("[route]\nspan_length = 2.0\n")
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("route.span_length: must be > 2.6 m"),
        "{err}"
    );
    let err = Scenario::from_toml("[route]\nbeam = \"nowhere\"\n")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("route.beam: must be one of"), "{err}");
    let err = Scenario::from_toml("[train]\npreset = \"x\"\n")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("train.preset: must be one of"), "{err}");
    let err = Scenario::from_toml("[solver]\ncolour = 1\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `colour`"), "{err}");
}

#[test]
fn output_groups_are_named_with_their_index() {
    assert_eq!(Scenario::default().output.channels, Vec::<String>::new());
    let ok = Scenario::from_toml("[output]\nchannels = [\"roll\", \"displacement\"]\n").unwrap();
    assert_eq!(ok.output.channels, ["roll", "displacement"]);
    assert_eq!(
        err("[output]\nchannels = [\"roll\", \"forces\"]\n"),
        "output.channels[1]: must be one of [\"displacement\", \"roll\", \"suspension_force\"], \
         each at most once, or a glob pattern (`*` any run of characters, `?` one) matching a \
         channel name (nearest: [\"M1.bogie1.roll.total\", \"M1.bogie2.roll.total\", \
         \"M2.bogie1.roll.total\"]), got \"forces\""
    );
    assert!(err("[output]\nchannels = [\"roll\", \"roll\"]\n").starts_with("output.channels[1]:"));
    assert!(err("[output]\nextra = 1\n").contains("unknown field `extra`"));
}

fn err(toml: &str) -> String {
    Scenario::from_toml(toml).unwrap_err().to_string()
}

#[test]
fn alignment_and_irregularity_errors_name_the_field_and_range() {
    assert_eq!(
        err("[alignment]\nvertical_radius = 0\n"),
        "alignment.vertical_radius: must be > 0 (m), got 0"
    );
    assert!(
        err("[alignment]\ntransition_length = -1\n")
            .starts_with("alignment.transition_length: must be finite and > 0")
    );
    assert_eq!(
        err("[alignment]\ngrade_after_percent = 12\n"),
        "alignment.grade_after_percent: must be in [-10, 10] (%), got 12"
    );
    assert!(err("[alignment]\nradius = 5\n").starts_with("alignment.radius: must be"));
    assert!(err("[alignment]\nkind = \"spiral\"\n").starts_with("alignment.kind: must be one of"));
    // A tangent straight into an arc: the jump is named with its station.
    let e = err(
        "[alignment]\nkind = \"custom\"\nelements = [{type = \"tangent\", length = 50}, \
         {type = \"arc\", length = 40, radius = 200}, {type = \"clothoid\", length = 20}, \
         {type = \"tangent\", length = 10}]\n",
    );
    assert!(
        e.starts_with("alignment.elements[1]: must be continuous in curvature at station 50 m"),
        "{e}"
    );
    // ... unless explicitly allowed.
    let ok = "[alignment]\nkind = \"custom\"\nallow_curvature_jumps = true\nelements = \
              [{type = \"tangent\", length = 50}, {type = \"arc\", length = 40, radius = 200}, \
              {type = \"tangent\", length = 10}]\n";
    Scenario::from_toml(ok).unwrap();
    assert!(
        err(
            "[alignment]\nkind = \"custom\"\nelements = [{type = \"tangent\", length = 5}]\n\
                 slope_changes = [{station = 2, grade_percent = 3, sharp = true}]\n"
        )
        .starts_with("alignment.slope_changes[0].sharp: must be false unless")
    );
    assert!(
        err("[alignment]\nelements = [{type = \"tangent\", length = 5}]\n")
            .starts_with("alignment.elements: must be given only with kind = \"custom\"")
    );
    assert!(
        err("[irregularity.guide]\npsd = \"rough\"\n")
            .starts_with("irregularity.guide.psd: must be one of")
    );
    assert!(err("[irregularity]\ndx = 0.5\n").starts_with("irregularity.dx: must be > 0 and <="));
    assert!(
        err("[irregularity.running]\nindependent = 2\n")
            .starts_with("irregularity.running.independent: must be in [0, 1]")
    );
    assert!(
        err("[irregularity.running]\nscale = -1\n")
            .starts_with("irregularity.running.scale: must be in [0, 100]")
    );
    // Irregularities off: the surface settings are not checked.
    Scenario::from_toml("[irregularity]\nenabled = false\ndx = 0.01\n").unwrap();
}

#[test]
fn a_partial_surface_table_keeps_its_own_surface_defaults() {
    let s = Scenario::from_toml("[irregularity.guide]\nscale = 2\n").unwrap();
    assert_eq!(s.irregularity.guide.psd, "guide");
    assert_eq!(s.irregularity.guide.scale, 2.0);
    assert_eq!(s.irregularity.stabilizing.psd, "stabilizing");
    let s =
        Scenario::from_json(r#"{"irregularity": {"stabilizing": {"independent": 0.5}}}"#).unwrap();
    assert_eq!(s.irregularity.stabilizing.psd, "stabilizing");
    assert_eq!(
        s.irregularity.running,
        Scenario::default().irregularity.running
    );
}

#[test]
fn sizes_and_ranges_are_refused_before_the_run_naming_the_field() {
    for (toml, field) in [
        // The step count would saturate and the sample count wrap.
        (
            "[solver]\ndt = 1e-4\nt_end = 1e300\noutput_rate = 10000\n[irregularity]\nenabled = false\n",
            "solver.t_end: ",
        ),
        ("[solver]\ndt = 1e-12\n", "solver.dt: "),
        ("[solver]\ndt = 5e-324\n", "solver.dt: "),
        ("[solver]\nt_end = 9000\ndt = 1e-4\n", "solver.dt: "),
        ("[solver]\nt_end = 1e9\n", "solver.t_end: "),
        ("[solver]\nt_end = 0.01\n", "solver.t_end: "),
        ("[solver]\ngravity = 0\n", "solver.gravity: "),
        ("[solver]\ngravity = nan\n", "solver.gravity: "),
        ("[solver]\noutput_rate = 50\n", "solver.output_rate: "),
        ("[train]\nspeed_kmh = 0.1\n", "solver.t_end: "),
        ("[train]\nspeed_kmh = 1e-3\n", "train.speed_kmh: "),
        (
            "[alignment]\nlead_tangent = 1e9\n",
            "alignment.lead_tangent: ",
        ),
        ("[alignment]\noffset_d = 1e308\n", "alignment.offset_d: "),
        // Fields another kind would ignore.
        (
            "[alignment]\nkind = \"straight\"\ncant_percent = 10\n",
            "alignment.cant_percent: must be given only with kind = \"compound\"",
        ),
        (
            "[alignment]\nkind = \"straight\"\ndesign_speed_kmh = 80\n",
            "alignment.design_speed_kmh: ",
        ),
        (
            "[alignment]\nkind = \"custom\"\nradius = 300\n[[alignment.elements]]\ntype = \"tangent\"\nlength = 100\n",
            "alignment.radius: ",
        ),
        (
            "[alignment]\nvertical_radius = 1e308\n",
            "alignment.vertical_radius: ",
        ),
        ("[route]\nspan_length = 1e308\n", "route.span_length: "),
        (
            "[irregularity]\nharmonics = 100000\n",
            "irregularity.harmonics: ",
        ),
        ("[irregularity]\ndx = 5e-324\n", "irregularity.dx: "),
        ("[irregularity]\ndx = 1e-6\n", "irregularity.dx: "),
        (
            "[irregularity.running]\nwavelength_min = 1e-300\n",
            "irregularity.running.wavelength_min: ",
        ),
        (
            "[train]\nspeed_kmh = \"fast\"\n",
            "train.speed_kmh: invalid type",
        ),
        ("[solver]\ncolour = 1\n", "solver.colour: unknown field"),
        ("[solver\n", "scenario: must be valid TOML"),
        (
            "[alignment]\nkind = \"custom\"\nelements = [{type = \"arc\", length = 5}]\n",
            "alignment.elements[0]: missing field `radius`",
        ),
    ] {
        let e = err(toml);
        assert!(e.starts_with(field), "{toml:?}: {e}");
        assert!(!e.contains('\n') && e.len() < 400, "{e}");
    }
    // A huge key is named cut short, with the reason kept.
    let e = err(&format!("[solver]\n{} = 1\n", "k".repeat(900_000)));
    assert!(
        e.starts_with("solver.kkk") && e.contains("unknown field") && e.len() < 400,
        "{}",
        &e[..e.len().min(500)]
    );
    // A huge value is echoed cut short.
    let e = err(&format!(
        "[train]\nload_case = \"{}\"\n",
        "x".repeat(1_000_000)
    ));
    assert!(
        e.starts_with("train.load_case: ") && e.len() < 300,
        "{}",
        e.len()
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_preset_file_must_be_a_small_regular_file() {
    let e = err("[train]\npreset_file = \"/dev/zero\"\n");
    assert!(e.starts_with("train.preset_file: ") && e.contains("not a regular file"));
    let dir = std::env::temp_dir().join(format!("monorail-preset-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("notes.toml");
    std::fs::write(&p, "secret line\n").unwrap();
    let e = err(&format!(
        "[train]\npreset_file = {:?}\n",
        p.to_str().unwrap()
    ));
    assert!(
        e.starts_with("train.preset_file: ") && !e.contains("secret"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_default_is_the_papers_compound_case() {
    let s = Scenario::default();
    let (plan, profile) = s.plan_and_profile().unwrap();
    let zh = plan.points()["ZH"];
    assert_eq!(profile.points()["SCP"], zh); // D = 0
    let hy = plan.points()["HY"];
    assert!((plan.curvature(hy + 1.0) - 0.01).abs() < 1e-15); // R = 100 m, left
    assert!((profile.grade(zh + 100.0) - 0.06).abs() < 1e-15);
    assert!(s.irregularity.enabled);
    assert_eq!(s.train.speed_kmh, 40.0);
    assert_eq!(s.cars().unwrap().len(), 6);
}

#[test]
fn z206_25_preset_matches_the_measured_frequencies_within_5_percent() {
    // Paper Table 2, measured on Chongqing Line 2: 7.178 Hz vertical, 3.882 Hz lateral.
    let p = BeamPreset::embedded("z206-25", "route.beam").unwrap();
    let span = Span::new(p.span_length, p.section().unwrap(), Theory::Timoshenko, 1).unwrap();
    use monorail_beam::{Direction, Spectrum};
    let fv = span
        .frequencies(Direction::Vertical, Spectrum::Bending)
        .unwrap()[0];
    let fl = span
        .frequencies(Direction::Lateral, Spectrum::Bending)
        .unwrap()[0];
    assert!((fv / 7.178 - 1.0).abs() < 0.05, "{fv}");
    assert!((fl / 3.882 - 1.0).abs() < 0.05, "{fl}");
}

fn small() -> Scenario {
    let mut s = Scenario::default();
    s.train.cars = Some(1);
    s.route.n_spans = 2;
    s.alignment.kind = "straight".into();
    s.solver.t_end = Some(0.2);
    s
}

#[test]
fn a_run_validates_its_scenario_once() {
    let s = small();
    let count = validations_on_this_thread;
    let before = count();
    crate::simulate(&s).unwrap();
    assert_eq!(count() - before, 1, "simulate of a Scenario");
    let valid = s.validate().unwrap();
    let before = count();
    crate::simulate(&valid).unwrap();
    assert_eq!(count() - before, 0, "simulate of a ValidScenario");
    let before = count();
    ValidScenario::from_toml(&s.to_toml()).unwrap();
    Scenario::from_json(&s.to_json()).unwrap();
    assert_eq!(count() - before, 2, "parsing validates once");
    let before = count();
    let batch = crate::Batch::new(&s, Default::default(), Default::default()).unwrap();
    batch.run_collect(1, &[0, 1], 1).unwrap();
    assert_eq!(count() - before, 1, "a batch of two samples");
}

#[test]
fn what_validation_builds_is_the_scenarios() {
    // Hand values of the default scenario: six cars, 40 km/h, 1 ms, 1 kHz; ten 22 m spans
    // after 20 m of approach and 10 m of exit.
    let v = Scenario::default().validate().unwrap();
    assert_eq!(v.cars().len(), 6);
    assert_eq!(v.load_case(), monorail_vehicle::LoadCase::AW0);
    assert_eq!(v.theory(), Theory::Timoshenko);
    assert_eq!(v.alignment_kind(), AlignmentKind::Compound);
    assert!(matches!(v.method(), monorail_integrate::Method::Zhai(_)));
    assert_eq!((v.dt(), v.record_every()), (1e-3, 1));
    let train_length: f64 = v.cars().iter().map(|c| c.length).sum();
    let t_end = (20.0 + 10.0 * 22.0 + 10.0 + train_length) / (40.0 / 3.6);
    // The route's end is a sum of ten spans: exact in binary for 22 m.
    assert_eq!(v.t_end(), t_end);
    assert_eq!(v.speed(), 40.0 / 3.6);
    assert!(v.surface_specs().iter().all(Option::is_some));
    let mut off = Scenario::default();
    off.irregularity.guide.enabled = false;
    let v = off.validate().unwrap();
    assert!(v.surface_specs()[1].is_none() && v.surface_specs()[2].is_some());
}

#[test]
fn every_choice_of_the_table_is_one_its_parser_takes() {
    use fields::*;
    let takes = |f: &Field, ok: &dyn Fn(&str) -> bool| {
        for name in f.choices() {
            assert!(ok(name), "{}: {name}", f.path);
        }
        assert!(!ok("nothing"), "{}", f.path);
    };
    takes(&INTEGRATOR, &|n| {
        monorail_integrate::Method::from_name(n).is_ok()
    });
    takes(&LOAD_CASE, &|n| {
        n.parse::<monorail_vehicle::LoadCase>().is_ok()
    });
    takes(&THEORY, &|n| n.parse::<Theory>().is_ok());
    takes(&KIND, &|n| n.parse::<AlignmentKind>().is_ok());
    takes(&CANT_RAMP, &|n| {
        let mut s = Scenario::default();
        s.alignment.cant_ramp = n.into();
        s.validate().is_ok()
    });
    takes(&PSD, &|n| {
        n == "table" || monorail_track::Psd::preset(n).is_ok()
    });
    // The message lists the table's choices.
    assert_eq!(
        err("[solver]\nintegrator = \"rk4\"\n"),
        "solver.integrator: must be one of \"zhai\", \"newmark\", \"generalized_alpha\", got \"rk4\""
    );
}

#[test]
fn ranges_compare_integers_exactly_and_document_their_intersection() {
    use fields::*;
    // 2^63 - 1 rounds to 2^63 as a float: the seed's bound must still admit it.
    assert!(SEED.check(i64::MAX as u64).is_ok());
    assert!(SEED.check(1u64 << 63).is_err());
    assert!(HARMONICS.check(100_000usize).is_ok() && HARMONICS.check(100_001usize).is_err());
    assert!(CURVE_RADIUS.check(-50.0).is_ok() && CURVE_RADIUS.check(-5.0).is_err());
    assert!(GRAVITY.check(f64::NAN).is_err());
    // (0, 200] and [0.1, inf) meet in [0.1, 200].
    assert_eq!(SPEED_KMH.allowed_text(), "[0.1, 200]");
    assert_eq!(
        T_END.allowed_text(),
        "[0.1, 1e4]; 0.1 s: the shortest record the comfort indices resolve"
    );
    assert_eq!(
        DT.allowed_text(),
        "[1e-7, 0.01]; at most 5e7 steps to t_end; Zhai: below its stability limit"
    );
    assert_eq!(SEED.allowed_text(), "[0, 2^63)");
    assert_eq!(APPROACH.allowed_text(), "[0, 1e5]");
    assert_eq!(CURVE_RADIUS.allowed_text(), "magnitude in [10, 1e5]");
    assert_eq!(
        (SCALE.section(), SCALE.name()),
        ("irregularity.<surface>", "scale")
    );
    assert_eq!(
        (SLOPE_RADIUS.section(), SLOPE_RADIUS.name()),
        ("alignment", "slope_changes[].radius")
    );
    assert_eq!(TABLE_G.at("guide", 3), "irregularity.guide.table[3][1]");
}

#[test]
fn every_field_of_the_schema_has_a_row() {
    // The default scenario's fields (surfaces' once), against the table's top-level rows.
    let doc = serde_json::to_value(Scenario::default()).unwrap();
    let mut schema = Vec::new();
    for (section, fields) in doc.as_object().unwrap() {
        for (name, v) in fields.as_object().unwrap() {
            if section == "irregularity" && v.is_object() {
                if name == "running" {
                    for key in v.as_object().unwrap().keys() {
                        schema.push(format!("irregularity.<surface>.{key}"));
                    }
                }
            } else {
                schema.push(format!("{section}.{name}"));
            }
        }
    }
    let mut rows: Vec<String> = field_docs()
        .iter()
        .filter(|f| !f.path.contains('['))
        .map(|f| f.path.to_owned())
        .collect();
    schema.sort();
    rows.sort();
    assert_eq!(rows, schema);
}

/// The tables of docs/scenario.md, in order.
fn docs_tables(text: &str) -> Vec<String> {
    let mut tables = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.starts_with("| field |") {
            let mut table = format!("{line}\n");
            while let Some(l) = lines.next_if(|l| l.starts_with('|')) {
                table.push_str(l);
                table.push('\n');
            }
            tables.push(table);
        }
    }
    tables
}

const DOCS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/scenario.md");

#[test]
fn the_field_tables_of_the_docs_are_the_tables() {
    let text = std::fs::read_to_string(DOCS).unwrap();
    let tables = docs_tables(&text);
    assert_eq!(tables.len(), fields::SECTIONS.len());
    for (table, section) in tables.iter().zip(fields::SECTIONS) {
        assert_eq!(
            *table,
            fields::markdown_table(section),
            "{section}: run `cargo test -p monorail-sim -- --ignored write_the_docs_tables`"
        );
    }
}

/// Writes the field tables into docs/scenario.md.
#[test]
#[ignore]
fn write_the_docs_tables() {
    let mut text = std::fs::read_to_string(DOCS).unwrap();
    for (table, section) in docs_tables(&text.clone()).iter().zip(fields::SECTIONS) {
        text = text.replacen(table.as_str(), &fields::markdown_table(section), 1);
    }
    std::fs::write(DOCS, text).unwrap();
}

#[test]
fn a_subnormal_is_refused_in_the_words_of_its_fields_range() {
    // A step of 1e-310 s is outside the step's own range: that range is the message.
    let dt = err("[solver]\ndt = 1e-310\n");
    assert!(dt.contains("solver.dt: must be >= 1e-7 (s)"), "{dt}");
    // A scale may be 0 (in [0, 100]): the subnormal message offers 0, naming the surface.
    let scale = err("[irregularity.guide]\nscale = 1e-310\n");
    assert!(
        scale.contains("irregularity.guide.scale: must be 0 or of magnitude >= 2.2e-308"),
        "{scale}"
    );
    // A radius of a custom element is in a magnitude range that refuses 0 and 1e-310.
    let radius = err(
        "[alignment]\nkind = \"custom\"\n[[alignment.elements]]\ntype = \"arc\"\n\
         length = 10.0\nradius = 1e-310\n",
    );
    assert!(
        radius.contains("alignment.elements[0].radius: must be"),
        "{radius}"
    );
    assert!(!radius.contains("0 or of magnitude"), "{radius}");
}

#[test]
fn a_nan_in_an_integer_field_is_named() {
    let e = err("[irregularity]\nharmonics = nan\n");
    assert!(
        e.starts_with("irregularity.harmonics: must be a finite number, got NaN"),
        "{e}"
    );
    let e = err("[route]\nn_spans = 2\nn_modes = -inf\n");
    assert!(
        e.starts_with("route.n_modes: must be a finite number"),
        "{e}"
    );
}
