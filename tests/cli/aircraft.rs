//! `gtt aircraft check MODEL`: the validation flights of any model with an
//! adaptor, through the binary.

use crate::support::{TempDir, antex_with_gain, copy_dir, repo, run, script, stderr, stdout};

/// The shipped model passes, and the table and its files say so.
#[test]
fn aircraft_check_passes_antex_x02_and_writes_its_table() {
    let dir = TempDir::new("acheck");
    let out = dir.path().join("out");
    let o = run(&[
        "aircraft",
        "check",
        "antex_x02",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("58 checks, 0 missed"), "{}", stdout(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("validation.json")).unwrap())
            .unwrap();
    let checks = json["checks"].as_array().unwrap();
    // 58: a pin, not a derivation: the checks the validation defines for
    // a model with antex_x02's adaptor (each design figure in each
    // condition it is flown in). A check dropped or added must change it
    // here, deliberately; the printed count is the file's.
    assert_eq!(checks.len(), 58);
    assert!(checks.iter().all(|c| c["pass"] == true));
    let md = std::fs::read_to_string(out.join("validation.md")).unwrap();
    assert!(
        md.contains("| check | bound | calm | wind | light turbulence |")
            && md.contains("| stall speed (m/s) | 10.8–13.2 |"),
        "{md}"
    );
    // Read as GitHub reads it: every row with every column, the bound in
    // its cell.
    let rows = &crate::support::markdown_tables(&md)[0];
    assert!(
        rows.iter()
            .any(|r| r[..2] == ["stall speed (m/s)", "10.8–13.2"]),
        "{md}"
    );
}

/// A model whose bank loop's proportional gain is 8× too low (a copy of
/// antex_x02 named by its path, bank kp 2.5 → 0.3) is slow to the bank
/// step in every condition: its integrator runs only within 3° of the
/// reference (the anti-windup of aircraft/antex_x02/Systems/
/// piccolo_autopilot.xml), so the weak proportional path alone must bring
/// the bank there (measured 6.8–7.7 s from 10 to 90 % against the 2.5 s
/// bound): exit 1, each miss named.
#[test]
fn a_mistuned_bank_loop_is_named() {
    let dir = TempDir::new("acheck-slow");
    let model = antex_with_gain(dir.path(), "ap/gain/bank-kp", "2.5", "0.3");
    let out = dir.path().join("out");
    let o = run(&[
        "aircraft",
        "check",
        model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let e = stderr(&o);
    for c in ["calm", "wind", "light turbulence"] {
        assert!(
            e.contains(&format!("missed: bank step: 10–90 % rise (s) ({c})")),
            "{e}"
        );
    }
    assert!(out.join("validation.md").is_file(), "the table is kept");
    assert!(
        std::fs::read_to_string(out.join("validation.md"))
            .unwrap()
            .contains("(FAILED)")
    );
}

/// A model without design figures, or no model at all: exit 2, naming
/// the adaptor and what is missing.
#[test]
fn a_model_without_design_figures_is_refused() {
    let dir = TempDir::new("acheck-bad");
    let model = dir.path().join("antex_x02");
    copy_dir(&repo().join("aircraft/antex_x02"), &model);
    let adaptor = model.join("gtt.toml");
    let text = std::fs::read_to_string(&adaptor).unwrap();
    let cut = text.find("[validation]").unwrap();
    std::fs::write(&adaptor, &text[..cut]).unwrap();
    let o = run(&["aircraft", "check", model.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("gtt.toml: no [validation] section")
            && stderr(&o).contains("stall_mps"),
        "{}",
        stderr(&o)
    );
    let o = run(&["aircraft", "check", "no_such_model"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no_such_model"), "{}", stderr(&o));
}

/// An autopilot property the model does not have is the adaptor's error:
/// named at its line in gtt.toml, not at the script's `aircraft.model`.
#[test]
fn an_unknown_autopilot_property_is_blamed_on_the_adaptor() {
    let dir = TempDir::new("badprop");
    let model = dir.path().join("antex_x02");
    copy_dir(&repo().join("aircraft/antex_x02"), &model);
    let adaptor = model.join("gtt.toml");
    let text = std::fs::read_to_string(&adaptor).unwrap();
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("bank_cmd"))
        .unwrap()
        + 1;
    let wrong = text.replace("\"ap/bank-cmd-rad\"", "\"ap/bank-cmd-radx\"");
    assert_ne!(wrong, text);
    std::fs::write(&adaptor, wrong).unwrap();
    let s = std::fs::read_to_string(script("still_target.toml"))
        .unwrap()
        .replacen(
            "[aircraft]\n",
            &format!("[aircraft]\nmodel = {:?}\n", model.display().to_string()),
            1,
        );
    let p = dir.path().join("s.toml");
    std::fs::write(&p, s).unwrap();
    let out = dir.path().join("run");
    let o = run(&[
        "fly",
        p.to_str().unwrap(),
        "--plant",
        "jsbsim",
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&format!("gtt.toml:{line}:")) && e.contains("autopilot.bank_cmd"),
        "{e}"
    );
}
