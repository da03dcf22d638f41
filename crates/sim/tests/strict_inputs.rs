//! Inputs that parse but would fly with a meaning the user did not write
//! are refused, each with a located error: arrays of the wrong length,
//! CSV values outside the ranges the script's own fields have, options of
//! a mode the script did not choose, settings that make a statistic
//! impossible; and errors name the field the user wrote, not a neighbour.

#![allow(clippy::unwrap_used, missing_docs)]

use std::path::{Path, PathBuf};

use gtt_sim::scenario::{LoadError, Scenario, parse_str};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped script's text.
fn shipped(name: &str) -> String {
    std::fs::read_to_string(repo().join("scripts").join(name)).unwrap()
}

/// `text` parsed as if it were a script in `scripts/` (relative paths
/// resolve there).
fn parse(text: &str) -> Result<Scenario, LoadError> {
    parse_str(text, &repo().join("scripts/mutated.toml"))
}

/// `text` with `key = value` set in table `table` (created if absent).
fn set(text: &str, table: &str, key: &str, value: &str) -> String {
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    let mut t = doc.as_table_mut();
    for part in table.split('.').filter(|p| !p.is_empty()) {
        t = t
            .entry(part)
            .or_insert_with(toml_edit::table)
            .as_table_mut()
            .unwrap();
    }
    let v: toml_edit::Value = value.parse().unwrap();
    t.insert(key, toml_edit::value(v));
    doc.to_string()
}

/// The one error `text` gets, as printed; panics if it is accepted.
fn refused(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[track_caller]
fn assert_names(e: &str, parts: &[&str]) {
    for p in parts {
        assert!(e.contains(p), "{p:?} not in:\n{e}");
    }
}

#[test]
fn fixed_length_arrays_take_exactly_their_length() {
    let base = shipped("paper_camera.toml");
    for key in ["attitude_bias_deg", "position_bias_m"] {
        for value in ["[1, 2, 3, 4]", "[1, 2]"] {
            let e = refused(&set(&base, "camera.navigation", key, value));
            assert_names(
                &e,
                &[
                    &format!("field `camera.navigation.{key}`"),
                    "exactly 3 elements",
                ],
            );
        }
    }
}

/// A latency trace with `rows`, written next to a copy of a script that
/// uses it; the script's text.
fn with_latency_trace(dir: &Path, rows: &str) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let csv = dir.join("latency.csv");
    std::fs::write(&csv, format!("t_s,latency_s\n{rows}")).unwrap();
    let base = shipped("poor_link.toml");
    let text = set(
        &base,
        "link",
        "latency_csv",
        &format!("{:?}", csv.display().to_string()),
    );
    // The trace replaces the Gaussian latency: its fields go.
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    let link = doc["link"].as_table_mut().unwrap();
    link.remove("latency_s");
    link.remove("jitter_s");
    doc.to_string()
}

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("gtt-strict-{}-{name}", std::process::id()))
}

#[test]
fn latency_trace_values_have_the_script_fields_range() {
    let dir = scratch("latency");
    let text = with_latency_trace(&dir, "0,0.2\n10,400\n");
    let s = parse(&text).expect("the trace is checked when the run is prepared");
    let e = gtt_sim::runner::preflight(&s).unwrap_err().to_string();
    assert_names(
        &e,
        &["latency.csv:3", "column `latency_s`", "400", "[0, 30] s"],
    );
    let text = with_latency_trace(&dir, "0,0.2\n1e12,0.3\n");
    let s = parse(&text).unwrap();
    let e = gtt_sim::runner::preflight(&s).unwrap_err().to_string();
    assert_names(&e, &["latency.csv:3", "column `t_s`", "[0, 86400] s"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn track_values_have_the_script_fields_range() {
    let dir = scratch("track");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("track.csv");
    let base = shipped("replay_track.toml");
    let text = set(
        &base,
        "target",
        "track_csv",
        &format!("{:?}", csv.display().to_string()),
    );
    for (rows, column, range) in [
        ("0,2e6,0\n1,2e6,1\n", "north_m", "[-1000000, 1000000] m"),
        ("-5,0,0\n1,0,1\n", "t_s", "[0, 86400] s"),
    ] {
        std::fs::write(&csv, format!("t_s,north_m,east_m\n{rows}")).unwrap();
        let s = parse(&text).unwrap();
        let e = gtt_sim::runner::preflight(&s).unwrap_err().to_string();
        assert_names(&e, &["track.csv:2", &format!("column `{column}`"), range]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn options_of_a_mode_not_chosen_are_refused_by_name() {
    let dir = scratch("ignored");
    let trace = with_latency_trace(&dir, "0,0.2\n10,0.4\n");
    parse(&trace).expect("a trace without the Gaussian's fields is fine");
    for (key, value) in [("jitter_s", "0.1"), ("latency_s", "0.5")] {
        let e = refused(&set(&trace, "link", key, value));
        assert_names(&e, &[&format!("field `link.{key}`"), "latency_csv"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();

    let base = shipped("paper_flight_test.toml");
    let truth = set(&base, "target.estimator", "kind", "\"truth\"");
    parse(&truth).expect("kind = truth alone is fine");
    for key in [
        "jerk_psd",
        "straight_accel_psd",
        "manoeuvre_jerk_psd",
        "straight_s",
        "manoeuvre_s",
    ] {
        let e = refused(&set(&truth, "target.estimator", key, "0.1"));
        assert_names(
            &e,
            &[&format!("field `target.estimator.{key}`"), "\"truth\""],
        );
    }
    let kalman = set(&base, "target.estimator", "kind", "\"kalman\"");
    for key in [
        "straight_accel_psd",
        "manoeuvre_jerk_psd",
        "straight_s",
        "manoeuvre_s",
    ] {
        let e = refused(&set(&kalman, "target.estimator", key, "0.1"));
        assert_names(
            &e,
            &[&format!("field `target.estimator.{key}`"), "\"kalman\""],
        );
    }
    let imm = set(&base, "target.estimator", "kind", "\"imm\"");
    let e = refused(&set(&imm, "target.estimator", "jerk_psd", "0.1"));
    assert_names(&e, &["field `target.estimator.jerk_psd`", "\"imm\""]);

    let fixed = set(&base, "link.lost_comm", "mode", "\"fixed-point\"");
    let e = refused(&set(&fixed, "link.lost_comm", "horizon_s", "30"));
    assert_names(&e, &["field `link.lost_comm.horizon_s`", "fixed-point"]);
    let predicted = set(&base, "link.lost_comm", "mode", "\"predicted-target\"");
    parse(&set(&predicted, "link.lost_comm", "horizon_s", "30")).unwrap();
}

#[test]
fn a_settling_time_past_the_flight_is_refused() {
    let base = shipped("paper_flight_test.toml");
    let e = refused(&set(&base, "metrics", "settle_s", "1e6"));
    assert_names(&e, &["field `metrics.settle_s`", "duration_s"]);
}

#[test]
fn a_missing_top_level_field_is_not_prefixed_with_the_first_key() {
    // The file's first byte is its first key's (no comment above it): the
    // span toml gives a missing top-level field starts there.
    let base = shipped("paper_flight_test.toml");
    let body: String = base
        .lines()
        .skip_while(|l| l.starts_with('#') || l.is_empty())
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(body.starts_with("name ="), "{body}");
    let mut doc: toml_edit::DocumentMut = body.parse().unwrap();
    doc.remove("aircraft");
    let e = refused(&doc.to_string());
    assert_names(&e, &["field `aircraft`: missing field `aircraft`"]);
}

#[test]
fn a_typo_of_a_required_field_is_named() {
    let base = shipped("paper_flight_test.toml");
    let mut doc: toml_edit::DocumentMut = base.parse().unwrap();
    let g = doc["guidance"].as_table_mut().unwrap();
    g.remove("radius_m")
        .expect("the shipped script sets the radius");
    g.insert("radius_mm", toml_edit::value(200));
    let text = doc.to_string();
    let e = refused(&text);
    let line = text
        .lines()
        .position(|l| l.starts_with("radius_mm"))
        .unwrap()
        + 1;
    assert_names(
        &e,
        &[
            &format!("mutated.toml:{line}:"),
            "field `guidance.radius_mm`",
            "did you mean `radius_m`?",
        ],
    );
}

#[test]
fn a_non_utf8_adaptor_is_reported_as_such() {
    let dir = scratch("adaptor");
    let model = dir.join("my_uav");
    std::fs::create_dir_all(&model).unwrap();
    std::fs::write(
        model.join("gtt.toml"),
        b"[model]\nattach = [\"\xff\xfe\"]\n",
    )
    .unwrap();
    let base = shipped("paper_flight_test.toml");
    let text = set(
        &base,
        "aircraft",
        "model",
        &format!("{:?}", model.display().to_string()),
    );
    let e = refused(&text);
    assert_names(&e, &["gtt.toml", "UTF-8"]);
    assert!(!e.contains("no model adaptor"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_table_is_not_read_from_an_array() {
    let base = shipped("paper_flight_test.toml");
    for (table, value) in [("wind", "[1]"), ("origin", "[38, -9]"), ("metrics", "[1]")] {
        let mut doc: toml_edit::DocumentMut = base.parse().unwrap();
        doc.remove(table);
        doc.insert(
            table,
            toml_edit::value(value.parse::<toml_edit::Value>().unwrap()),
        );
        let e = refused(&doc.to_string());
        assert_names(&e, &[&format!("field `{table}`"), "expected a table"]);
    }
}

#[test]
fn angles_and_event_times_have_ranges() {
    let base = shipped("paper_flight_test.toml");
    for (table, key, value, range) in [
        ("aircraft", "heading_deg", "1e12", "[-360, 360] deg"),
        ("wind", "from_deg", "-1e12", "[-360, 360] deg"),
        ("target", "course_deg", "1e12", "[-360, 360] deg"),
    ] {
        let e = refused(&set(&base, table, key, value));
        assert_names(&e, &[&format!("field `{table}.{key}`"), range]);
    }
    let mut doc: toml_edit::DocumentMut = base.parse().unwrap();
    let legs = doc["target"]["leg"].as_array_of_tables_mut().unwrap();
    legs.get_mut(0).unwrap()["duration_s"] = toml_edit::value(1e12);
    let e = refused(&doc.to_string());
    assert_names(&e, &["field `target.leg[0].duration_s`", "(0, 86400] s"]);
}

/// Each of an estimator's `fields` (key, range) in `base`: 1.0 accepted;
/// out of its range refused by name with the range allowed; set for each
/// of the `other` kinds refused as unused, naming the kind.
fn estimator_fields(base: &str, fields: &[(&str, &str)], other: &[&str]) {
    for (key, range) in fields {
        parse(&set(base, "target.estimator", key, "1.0")).expect(key);
        for bad in ["0.0", "-1.0", "1e3"] {
            let e = refused(&set(base, "target.estimator", key, bad));
            assert_names(&e, &[&format!("target.estimator.{key}"), range]);
        }
        for kind in other {
            let edited = set(base, "target.estimator", "kind", kind);
            let e = refused(&set(&edited, "target.estimator", key, "1.0"));
            assert_names(&e, &[&format!("field `target.estimator.{key}`"), kind]);
        }
    }
}

/// `kind = "imm-turn"`'s fields: each out of its range refused by name
/// with the range allowed, each set for another kind refused as unused;
/// `imm`'s manoeuvre fields refused with it (its manoeuvre is the turn),
/// and so is a camera's estimate on it (the geolocation filter has its
/// own models).
#[test]
fn the_turning_estimator_is_checked() {
    let paper = shipped("paper_flight_test.toml");
    let base = set(&paper, "target.estimator", "kind", "\"imm-turn\"");
    parse(&base).expect("imm-turn on the paper flight");
    let fields = [
        ("turning_rate_psd", "(0, 1] rad²/s³"),
        ("turning_speed_psd", "(0, 100] m²/s⁵"),
        ("turning_accel_psd", "(0, 10] m²/s³"),
        ("turning_s", "(0, 600] s"),
    ];
    let other = ["\"imm\"", "\"kalman\"", "\"truth\"", "\"car\""];
    estimator_fields(&base, &fields, &other);
    for key in ["manoeuvre_jerk_psd", "manoeuvre_s"] {
        let e = refused(&set(&base, "target.estimator", key, "1.0"));
        assert_names(
            &e,
            &[&format!("field `target.estimator.{key}`"), "\"imm-turn\""],
        );
    }
    let camera = shipped("paper_camera_flown.toml");
    let e = refused(&set(&camera, "target.estimator", "kind", "\"imm-turn\""));
    assert_names(&e, &["target.estimator.kind", "\"imm-turn\""]);
}

/// The `car` estimator's fields: each out of its range is refused by name
/// with the range allowed; each set for another kind is refused as unused;
/// the road is refused where there is none (legs) or nothing flies on it
/// (the camera's estimate, the truth).
#[test]
fn the_car_estimator_and_the_road_are_checked() {
    let base = shipped("stop_and_go.toml");
    parse(&base).expect("the shipped script");
    let fields = [
        ("accel_psd", "(0, 100] m²/s⁵"),
        ("accel_tau_s", "(0, 60] s"),
        ("turn_rate_psd", "(0, 1] rad²/s³"),
        ("turn_s", "(0, 600] s"),
        ("accel_limit_mps2", "(0, 20] m/s²"),
        ("brake_limit_mps2", "(0, 20] m/s²"),
        ("lateral_limit_mps2", "(0, 20] m/s²"),
        ("min_turn_radius_m", "(0, 100] m"),
    ];
    estimator_fields(&base, &fields, &["\"imm\"", "\"kalman\"", "\"truth\""]);
    let e = refused(&set(&base, "target.estimator", "manoeuvre_jerk_psd", "0.5"));
    assert_names(
        &e,
        &["field `target.estimator.manoeuvre_jerk_psd`", "\"car\""],
    );
    let e = refused(&set(&base, "target.estimator", "road", "1"));
    assert_names(&e, &["target.estimator.road"]);
    let road = set(&base, "target.estimator", "road", "true");
    parse(&road).expect("a road on a track");
    let e = refused(&set(&road, "target.estimator", "kind", "\"truth\""));
    assert_names(&e, &["target.estimator.road", "\"truth\""]);
    let paper = shipped("paper_flight_test.toml");
    let e = refused(&set(&paper, "target.estimator", "road", "true"));
    assert_names(&e, &["target.estimator.road", "[[target.leg]]"]);
    let waypoints = set(
        &shipped("waypoints.toml"),
        "target.estimator",
        "road",
        "true",
    );
    parse(&waypoints).expect("a road through waypoints");
    let camera = shipped("paper_camera_flown.toml");
    let e = refused(&set(&camera, "target.estimator", "kind", "\"car\""));
    assert_names(&e, &["target.estimator.kind", "\"car\""]);
}
