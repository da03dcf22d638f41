//! Malformed scripts: every error names the file, the line and column, and
//! the field, and says what is allowed.

use gtt_sim::scenario::{LoadError, load};

use crate::support::{fixture, run, script, stderr};

/// The 1-based line of `text` that starts with `prefix`: where an error
/// about that line must point, found rather than counted by hand.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starts with {prefix:?}"))
        + 1
}

/// `line_of` in a fixture.
fn fixture_line(name: &str, prefix: &str) -> usize {
    line_of(&std::fs::read_to_string(fixture(name)).unwrap(), prefix)
}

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
fn scripts_with_a_wrong_type_name_file_line_and_field() {
    let (text, e) = one_error("bad_wrong_type.toml");
    assert!(text.contains("bad_wrong_type.toml:"), "{text}");
    assert_eq!(
        (e.line, e.field.as_str()),
        (
            fixture_line("bad_wrong_type.toml", "airspeed_mps ="),
            "aircraft.airspeed_mps"
        ),
        "{text}"
    );
    assert!(e.column > 1, "{text}");
    assert!(
        text.contains("invalid type") || text.contains("expected"),
        "{text}"
    );
}

#[test]
fn scripts_with_an_unknown_field_name_it_and_the_allowed_ones() {
    let (text, e) = one_error("bad_unknown_field.toml");
    assert_eq!(
        e.line,
        fixture_line("bad_unknown_field.toml", "bank_limit ="),
        "{text}"
    );
    assert!(e.field.contains("bank_limit"), "{text}");
    assert!(
        text.contains("unknown field `bank_limit`") && text.contains("bank_limit_deg"),
        "{text}"
    );
}

#[test]
fn scripts_out_of_range_values_are_all_reported_with_their_ranges() {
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
    // Each error's line is its value's (the fixture's lines 3, 6, 19, 24
    // and 28; the second leg's is its one negative speed).
    let lines: Vec<usize> = errors.iter().map(|e| e.line).collect();
    let text = std::fs::read_to_string(fixture("bad_out_of_range.toml")).unwrap();
    let leg1_speed = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("speed_mps = -3"))
        .map(|(i, _)| i + 1)
        .collect::<Vec<_>>();
    assert_eq!(leg1_speed.len(), 1);
    let want = [
        line_of(&text, "duration_s ="),
        line_of(&text, "airspeed_mps ="),
        leg1_speed[0],
        line_of(&text, "probability ="),
        line_of(&text, "g1 ="),
    ];
    assert_eq!(lines, want, "{err}");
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
fn scripts_with_a_missing_field_or_inconsistent_tables_are_refused() {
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

/// A law's own parameters belong to it: `k_orbit` with the moving-path
/// law is an error at its line naming the law's fields, and the same
/// field with `law = "orbit"` is accepted (the registry's tagged enum).
#[test]
fn a_field_of_another_law_is_rejected() {
    let base = "duration_s = 10\n[aircraft]\nairspeed_mps = 18\naltitude_m = 200\n\
                [target]\n[[target.leg]]\ncourse_deg = 0\nspeed_mps = 0\nduration_s = 10\n\
                [guidance]\nradius_m = 200\n";
    let file = std::path::Path::new("law.toml");
    let err =
        gtt_sim::scenario::parse_str(&format!("{base}law = \"moving-path\"\nk_orbit = 2\n"), file)
            .unwrap_err();
    let e = &err.errors()[0];
    // The line of `k_orbit`: the base's lines, then `law`, then it.
    assert_eq!(
        (e.line, e.field.as_str()),
        (base.lines().count() + 2, "guidance.k_orbit"),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("unknown field `k_orbit`")
            && text.contains("law = \"moving-path\" takes g1, g2, ground_speed, turn"),
        "{text}"
    );
    let s = gtt_sim::scenario::parse_str(&format!("{base}law = \"orbit\"\nk_orbit = 3\n"), file)
        .unwrap();
    assert!(
        matches!(s.guidance.law, gtt_sim::ground::laws::LawSpec::Orbit(o) if o.k_orbit.to_bits() == 3f64.to_bits())
    );
    // A law nobody registered: its line, and the names there are.
    let err =
        gtt_sim::scenario::parse_str(&format!("{base}law = \"pursuit\"\n"), file).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("law.toml:") && text.contains("`pursuit`") && text.contains("moving-path"),
        "{text}"
    );
    // A wrong type inside the law's fields keeps its field and line.
    let err = gtt_sim::scenario::parse_str(&format!("{base}g1 = \"fast\"\n"), file).unwrap_err();
    let e = &err.errors()[0];
    // The line of `g1`: right after the base's lines.
    assert_eq!(
        (e.line, e.field.as_str()),
        (base.lines().count() + 1, "guidance.g1"),
        "{err}"
    );
}

/// `[aircraft] model` by folder path: relative to the script, resolved to
/// the folder's model; a folder without a model adaptor is refused, naming
/// the script's line, the field and the adaptor it looked for.
#[test]
fn a_model_named_by_path_resolves_from_the_script() {
    let dir = crate::support::TempDir::new("modelpath");
    let text = std::fs::read_to_string(script("still_target.toml")).unwrap();
    let repo_model = crate::support::repo().join("aircraft/antex_x02");
    let by_path = text.replacen(
        "[aircraft]\n",
        &format!("[aircraft]\nmodel = \"{}\"\n", repo_model.display()),
        1,
    );
    assert_ne!(by_path, text);
    let good = dir.path().join("abs.toml");
    std::fs::write(&good, &by_path).unwrap();
    let s = load(&good).unwrap();
    assert_eq!(s.vehicle().model, "antex_x02");
    assert_eq!(s.vehicle().dir, repo_model.canonicalize().unwrap());
    std::fs::create_dir_all(dir.path().join("my_uav")).unwrap();
    let missing = text.replacen("[aircraft]\n", "[aircraft]\nmodel = \"./my_uav\"\n", 1);
    let bad = dir.path().join("rel.toml");
    std::fs::write(&bad, &missing).unwrap();
    let e = load(&bad).unwrap_err().to_string();
    let line = missing
        .lines()
        .position(|l| l.starts_with("model = \"./my_uav\""))
        .unwrap()
        + 1;
    assert!(
        e.contains(&format!("rel.toml:{line}:"))
            && e.contains("aircraft.model")
            && e.contains("my_uav/gtt.toml"),
        "{e}"
    );
}
