//! Malformed scripts: every error names the file, the line and column, and
//! the field, and says what is allowed.

use gtt_sim::scenario::{LoadError, load};

use crate::support::{fixture, run, script, stderr};

/// Loads a fixture and returns its single error's text (and the error).
fn one_error(name: &str) -> (String, gtt_sim::scenario::ScriptError) {
    let err = load(&fixture(name)).unwrap_err();
    let LoadError::Invalid { errors, .. } = &err else {
        panic!("{name}: expected a script error, got {err}")
    };
    assert!(!errors.is_empty());
    (err.to_string(), errors[0].clone())
}

#[test]
fn wrong_type_names_file_line_and_field() {
    let (text, e) = one_error("bad_wrong_type.toml");
    assert!(text.contains("bad_wrong_type.toml:"), "{text}");
    assert_eq!(
        (e.line, e.field.as_str()),
        (8, "aircraft.airspeed_mps"),
        "{text}"
    );
    assert!(e.column > 1, "{text}");
    assert!(
        text.contains("invalid type") || text.contains("expected"),
        "{text}"
    );
}

#[test]
fn unknown_field_names_it_and_the_allowed_ones() {
    let (text, e) = one_error("bad_unknown_field.toml");
    assert_eq!(e.line, 13, "{text}");
    assert!(e.field.contains("bank_limit"), "{text}");
    assert!(
        text.contains("unknown field `bank_limit`") && text.contains("bank_limit_deg"),
        "{text}"
    );
}

#[test]
fn out_of_range_values_are_all_reported_with_their_ranges() {
    let err = load(&fixture("bad_out_of_range.toml")).unwrap_err();
    let errors = err.errors();
    let fields: Vec<&str> = errors.iter().map(|e| e.field.as_str()).collect();
    assert_eq!(
        fields,
        [
            "duration_s",
            "aircraft.airspeed_mps",
            "target.leg[1].speed_mps",
            "link.loss.probability",
            "guidance.g1"
        ],
        "{err}"
    );
    let lines: Vec<usize> = errors.iter().map(|e| e.line).collect();
    assert_eq!(lines, [3, 6, 19, 24, 28], "{err}");
    let text = err.to_string();
    assert!(
        text.contains("target.leg[1].speed_mps`: = -3: must be in [0, 60] m/s"),
        "{text}"
    );
    assert!(
        text.contains("guidance.g1`: = 0: must be in (0, 10] 1/s"),
        "{text}"
    );
}

#[test]
fn missing_field_and_inconsistent_tables() {
    let (text, e) = one_error("bad_missing_field.toml");
    assert_eq!(e.field, "guidance.radius_m", "{text}");
    assert!(text.contains("missing field `radius_m`"), "{text}");
    assert!(e.line >= 1);
    let err = load(&fixture("bad_two_motions.toml")).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("field `target`: needs exactly one kind of motion"),
        "{text}"
    );
    assert!(text.contains("bad_two_motions.toml:4:"), "{text}");
}

#[test]
fn missing_files_are_named() {
    let err = load(&fixture("no_such_script.toml")).unwrap_err();
    assert!(err.to_string().contains("no_such_script.toml"), "{err}");
    let (text, e) = one_error("bad_missing_track.toml");
    assert_eq!(e.field, "target.track_csv");
    assert!(
        text.contains("file not found") && text.contains("no_such_track.csv"),
        "{text}"
    );
}

#[test]
fn cli_reports_script_errors_with_exit_code_2() {
    let f = fixture("bad_out_of_range.toml");
    let o = run(&[
        "fly",
        f.to_str().unwrap(),
        "--out",
        "/nonexistent/never-created",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("bad_out_of_range.toml:19:") && e.contains("target.leg[1].speed_mps"),
        "{e}"
    );
}

#[test]
fn every_shipped_script_loads() {
    for entry in std::fs::read_dir(script("")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            load(&p).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
