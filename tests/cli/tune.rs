//! `gtt tune` end to end on the ideal plant, where the best gain has a
//! closed form: the optimiser finds it, constraints bind, a restart flies
//! only what is missing, and a bad tune file gets located errors.
//!
//! The flight (`tests/fixtures/tune_ideal_ise.toml`) starts on the law's
//! linear loop y₁'' + g₁ y₁' + V² g₂ y₁ = 0 (ω = V√g₂, ζ = g₁/(2ω)) with
//! y₁(0) = y₀ = 10 m and y₁'(0) = V sin ψ̃ = 0. Its integral of y₁² is
//!
//!   ∫₀^∞ y₁² dt = y₀² (1 + 4ζ²) / (4ζω),
//!
//! least at ζ = ½ for a given ω: g₁* = ω = V√g₂, where it is y₀²/ω. Over a
//! run of T = 300 s (≫ the 1/(ζω) = 20 s decay) the whole-run y₁ RMS is
//! √(y₀²/(ω T)): at V = 18 m/s and g₂ = 3·10⁻⁵ m⁻², g₁* = 0.0986 s⁻¹ and
//! the RMS 1.838 m.

use std::path::{Path, PathBuf};

use crate::support::{TempDir, fixture, gtt, repo, stderr, stdout};

const V: f64 = 18.0;
const G2: f64 = 3.0e-5;
const Y0: f64 = 10.0;
const T: f64 = 300.0;

/// Writes a tune file flying the ideal fixture, with `body` after the
/// script table.
fn tune_file(dir: &Path, head: &str, body: &str) -> PathBuf {
    let f = dir.join("tune.toml");
    std::fs::write(
        &f,
        format!(
            "{head}\n[[script]]\npath = {:?}\n\n{body}",
            fixture("tune_ideal_ise.toml").display().to_string()
        ),
    )
    .unwrap();
    f
}

const G1_ONLY: &str = "[[parameter]]
field = \"guidance.g1\"
range = [0.02, 0.5]
scale = \"log\"

[[objective]]
metric = \"whole_run.y1_rms_m\"
weight = 1.0
";

fn tune(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "tune".to_owned(),
        file.display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "--jobs".into(),
        "2".into(),
    ];
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    gtt().args(&args).output().unwrap()
}

fn best(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("best.json")).unwrap()).unwrap()
}

/// Both solvers find the damping the closed form predicts, and the least
/// RMS it gives.
/// Tunes `f` into `out` and checks it is refused before anything flies
/// (exit 2) with `expected` and the file's own name in the message; the
/// message, for the caller's further checks.
fn refused_located(k: usize, f: &Path, out: &Path, expected: &str) -> String {
    let o = tune(f, out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "case {k}: {err}");
    assert!(
        err.contains(expected),
        "case {k}: expected {expected:?} in\n{err}"
    );
    assert!(
        err.contains(&format!("{}:", f.display())),
        "case {k}: the file is not named:\n{err}"
    );
    err
}

#[test]
fn tune_finds_the_closed_form_best_damping_on_the_ideal_plant() {
    let g1_star = V * G2.sqrt();
    let rms_star = (Y0 * Y0 / (g1_star * T)).sqrt();
    for (solver, budget) in [("particle-swarm", 40), ("nelder-mead", 30)] {
        let dir = TempDir::new("tune-best");
        let particles = if solver == "particle-swarm" {
            "particles = 8\n"
        } else {
            ""
        };
        let f = tune_file(
            dir.path(),
            &format!("budget = {budget}\nsolver = \"{solver}\"\n{particles}"),
            G1_ONLY,
        );
        let out = dir.path().join("out");
        let o = tune(&f, &out, &[]);
        assert!(o.status.success(), "{solver}: {}{}", stdout(&o), stderr(&o));
        let b = best(&out);
        let g1 = b["chosen"]["values"]["guidance.g1"].as_f64().unwrap();
        let rms = b["chosen"]["means"]["whole_run.y1_rms_m"].as_f64().unwrap();
        assert!(
            (g1 - g1_star).abs() / g1_star < 0.05,
            "{solver}: g1 = {g1}, the closed form's {g1_star:.4}"
        );
        assert!(
            (rms - rms_star).abs() / rms_star < 0.01,
            "{solver}: y1 RMS {rms}, the closed form's {rms_star:.4}"
        );
        // The defaults (g1 = 0.25, ζ = 1.27) are worse, as the closed form
        // says: (1 + 4ζ²)/(4ζ) = 1.52 against 1 at ζ = ½, so √1.52 in RMS.
        let d = b["defaults"]["means"]["whole_run.y1_rms_m"]
            .as_f64()
            .unwrap();
        let zeta = 0.25 / (2.0 * g1_star);
        let predicted = rms_star * ((1.0 + 4.0 * zeta * zeta) / (4.0 * zeta)).sqrt();
        assert!(
            (d - predicted).abs() / predicted < 0.02,
            "defaults' RMS {d}, predicted {predicted:.4}"
        );
        // Every output the help promises.
        for f in [
            "evaluations.csv",
            "front_wear.csv",
            "front.png",
            "front.svg",
            "chosen/tune_ideal_ise.toml",
            "compare/compare.md",
        ] {
            assert!(out.join(f).is_file(), "{solver}: {f} missing");
        }
        // The simplex starts at the scripts' own g1 = 0.25: that is the
        // defaults' evaluation, not flown twice.
        let csv_text = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
        let at_defaults: Vec<String> = csv::Reader::from_reader(csv_text.as_bytes())
            .records()
            .map(|r| r.unwrap())
            .filter(|r| &r[2] == "0.25")
            .map(|r| r[0].to_owned())
            .collect();
        assert_eq!(at_defaults, ["defaults"], "{solver}");
        let chosen = std::fs::read_to_string(out.join("chosen/tune_ideal_ise.toml")).unwrap();
        assert!(chosen.contains(&format!("g1 = {g1}")), "{chosen}");
    }
}

/// With the bank's peak bounded, the stiffer g₂ the unconstrained tune
/// picks is refused: the chosen point meets the bound on its own summary,
/// sits at it (the bound binds), and no feasible row breaks it.
#[test]
fn tune_respects_its_constraints() {
    let g2_param = "[[parameter]]
field = \"guidance.g2\"
range = [1.0e-5, 1.0e-3]
scale = \"log\"

[[objective]]
metric = \"whole_run.y1_rms_m\"
weight = 1.0
";
    let bound = 11.0;
    // The simplex: it walks up to the bound (the swarm, within a budget
    // this small, stops short of it).
    let head = "budget = 40\nsolver = \"nelder-mead\"\n";
    let dir = TempDir::new("tune-constraint");
    let free = tune_file(dir.path(), head, g2_param);
    let free_out = dir.path().join("free");
    let o = tune(&free, &free_out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let free_bank = best(&free_out)["chosen"]["means"]["surfaces.whole_run.bank.max_abs"].as_f64();
    // The bank's peak is not among the free tune's metrics: read it from
    // the chosen evaluation's flight.
    let free_id = best(&free_out)["chosen"]["evaluation"]
        .as_str()
        .unwrap()
        .to_owned();
    let peak = |out: &Path, id: &str| -> f64 {
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                out.join(format!("evals/{id}/tune_ideal_ise-s1/summary.json")),
            )
            .unwrap(),
        )
        .unwrap();
        s["surfaces"]["whole_run"]["bank"]["max_abs"]
            .as_f64()
            .unwrap()
    };
    assert!(free_bank.is_none());
    let free_peak = peak(&free_out, &free_id);
    assert!(
        free_peak > bound + 1.0,
        "unconstrained, the best g2 banks to {free_peak}"
    );

    let bounded = tune_file(
        dir.path(),
        head,
        &format!(
            "{g2_param}\n[[constraint]]\nmetric = \"surfaces.whole_run.bank.max_abs\"\nmax = {bound}\n"
        ),
    );
    let out = dir.path().join("bounded");
    let o = tune(&bounded, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let b = best(&out);
    let id = b["chosen"]["evaluation"].as_str().unwrap();
    let p = peak(&out, id);
    assert!(p <= bound, "the chosen point banks to {p}");
    assert!(p > bound - 0.1, "the bound binds: {p}");
    let csv_text = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c.starts_with(name)).unwrap();
    let (feasible, worst) = (
        col("feasible"),
        col("worst surfaces.whole_run.bank.max_abs"),
    );
    let mut broke = 0;
    for row in r.records() {
        let row = row.unwrap();
        let w: f64 = row[worst].parse().unwrap();
        if &row[feasible] == "true" {
            assert!(w <= bound, "{row:?}");
        } else {
            assert!(w > bound, "{row:?}");
            broke += 1;
        }
    }
    assert!(
        broke > 0,
        "no evaluation broke the bound: it was not tested"
    );
}

/// A tune extended from 16 to 32 evaluations reads the first 16 back and
/// flies the rest, and ends where a fresh 32-evaluation tune ends.
#[test]
fn a_restarted_tune_flies_only_what_is_missing() {
    let dir = TempDir::new("tune-restart");
    let out = dir.path().join("out");
    let f16 = tune_file(dir.path(), "budget = 16\nparticles = 4\n", G1_ONLY);
    let o = tune(&f16, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let n_first = first.lines().count() - 1;
    // The same tune again: nothing flown.
    let o = tune(&f16, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let rows = |t: &str| -> Vec<Vec<String>> {
        csv::Reader::from_reader(t.as_bytes())
            .records()
            .map(|r| r.unwrap().iter().map(str::to_owned).collect())
            .collect()
    };
    for r in rows(&again) {
        assert_eq!(r[1], "true", "flown again: {r:?}");
    }
    // The same rows but for the read-back column.
    let strip = |v: Vec<Vec<String>>| -> Vec<Vec<String>> {
        v.into_iter()
            .map(|mut r| {
                r.remove(1);
                r
            })
            .collect()
    };
    assert_eq!(strip(rows(&again)), strip(rows(&first)));

    // Extended: the first rows read back, the rest flown.
    let dir32 = dir.path().join("t32");
    std::fs::create_dir_all(&dir32).unwrap();
    let f32 = tune_file(&dir32, "budget = 32\nparticles = 4\n", G1_ONLY);
    let o = tune(&f32, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let extended = rows(&std::fs::read_to_string(out.join("evaluations.csv")).unwrap());
    let read_back = extended.iter().filter(|r| r[1] == "true").count();
    assert_eq!(read_back, n_first, "{extended:?}");
    assert!(extended.len() > n_first);
    // A fresh tune of 32 evaluates the same points to the same costs.
    let fresh = dir.path().join("fresh");
    let o = tune(&f32, &fresh, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fresh_rows = rows(&std::fs::read_to_string(fresh.join("evaluations.csv")).unwrap());
    assert_eq!(strip(extended), strip(fresh_rows));
    assert_eq!(
        best(&out)["chosen"]["values"],
        best(&fresh)["chosen"]["values"]
    );

    // A different script in the same folder is refused, and --force
    // starts over.
    let other = dir.path().join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(fixture("tune_ideal_ise.toml"))
            .unwrap()
            .replace("radius_m = 200.0", "radius_m = 210.0"),
    )
    .unwrap();
    let f_other = dir.path().join("tune-other.toml");
    std::fs::write(
        &f_other,
        format!("budget = 16\nparticles = 4\n[[script]]\npath = \"other.toml\"\n{G1_ONLY}"),
    )
    .unwrap();
    let o = tune(&f_other, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds the flights of another tune (its scripts differ)"),
        "{}",
        stderr(&o)
    );
    let o = tune(&f_other, &out, &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let forced = rows(&std::fs::read_to_string(out.join("evaluations.csv")).unwrap());
    assert!(forced.iter().all(|r| r[1] == "false"));
}

/// SIGTERM (a batch scheduler's time limit) ends a tune at the end of its
/// round with 143, keeping every evaluation that finished; the same
/// command then goes on from them.
#[test]
fn a_terminated_tune_keeps_what_finished_and_goes_on() {
    let dir = TempDir::new("tune-sigterm");
    // Long flights (8000 s on the ideal plant, a quarter second each) so
    // the signal lands mid-tune.
    let f = tune_file(
        dir.path(),
        "budget = 24\nparticles = 4\nduration_s = 8000\n",
        G1_ONLY,
    );
    let out = dir.path().join("out");
    let child = gtt()
        .args([
            "tune",
            &f.display().to_string(),
            "--out",
            &out.display().to_string(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Once the defaults and a round have finished.
    let finished = |out: &Path| -> usize {
        std::fs::read_dir(out.join("evals")).map_or(0, |d| {
            d.flatten()
                .filter(|e| e.path().join("evaluation.json").is_file())
                .count()
        })
    };
    let start = std::time::Instant::now();
    while finished(&out) < 3 && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let ok = std::process::Command::new("kill")
        .args(["-TERM".to_owned(), child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    assert!(err.contains("run the same command again to go on"), "{err}");
    let kept = finished(&out);
    let rows = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    assert_eq!(rows.lines().count() - 1, kept, "{rows}");
    assert!(
        !out.join("best.json").exists(),
        "no result from a cut search"
    );
    // Going on: everything kept is read back, and the search ends.
    let o = tune(&f, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read_back = csv::Reader::from_reader(
        std::fs::read_to_string(out.join("evaluations.csv"))
            .unwrap()
            .as_bytes(),
    )
    .records()
    .filter(|r| r.as_ref().unwrap()[1] == *"true")
    .count();
    assert_eq!(read_back, kept);
    assert!(out.join("best.json").is_file());
}

/// The shipped tune files read and check (their flights are 6-DOF and
/// minutes long: too long for the default run), and the check states
/// their cost: the budget's candidates and the defaults' evaluation, each
/// flown on every script with each of its seeds (one if none are given)
/// in every training cell (the combinations of the `[[cell]]` values):
/// 65 × 3, 65 × 6 and 49 × 1 flights, and the law map's tunes' 96 each.
#[test]
fn the_shipped_tune_files_check_and_state_their_flights() {
    let mut files: Vec<String> = std::fs::read_dir(repo().join("scripts/tune"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 11, "{files:?}");
    for f in &files {
        let doc: toml_edit::DocumentMut =
            std::fs::read_to_string(repo().join("scripts/tune").join(f))
                .unwrap()
                .parse()
                .unwrap();
        let evaluations = doc["budget"].as_integer().unwrap() + 1;
        let runs: i64 = doc["script"]
            .as_array_of_tables()
            .unwrap()
            .iter()
            .map(|s| {
                s.get("seeds")
                    .and_then(|v| v.as_array())
                    .map_or(1, |a| a.len() as i64)
            })
            .sum();
        let cells: i64 = doc
            .get("cell")
            .and_then(|c| c.as_array_of_tables())
            .map_or(1, |cells| {
                cells
                    .iter()
                    .map(|c| c["values"].as_array().unwrap().len() as i64)
                    .product()
            });
        let flights = evaluations * runs * cells;
        let o = gtt()
            .args(["tune", &format!("scripts/tune/{f}"), "--check"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{f}: {}", stderr(&o));
        assert!(
            stdout(&o).contains(&format!("at most {flights} flights")),
            "{f}: {}",
            stdout(&o)
        );
    }
}

/// Each mistake is named by file, line, column and field, with what is
/// allowed; nothing is flown.
#[test]
fn a_bad_tune_file_gets_located_errors() {
    let dir = TempDir::new("tune-bad");
    let cases: [(&str, &str, &str); 9] = [
        (
            "budget = 40\nparticle = 8\n",
            G1_ONLY,
            "unknown field `particle`",
        ),
        (
            "budget = 40\n",
            &G1_ONLY.replace("[0.02, 0.5]", "[0.5, 0.02]"),
            "field `parameter[0].range`: [0.5, 0.02]: must be finite with min < max",
        ),
        (
            "budget = 40\n",
            &G1_ONLY.replace("[0.02, 0.5]", "[0.0, 0.5]"),
            "a log scale needs min > 0",
        ),
        (
            "budget = 40\n",
            &G1_ONLY
                .replace("[0.02, 0.5]", "[-0.5, 0.5]")
                .replace("scale = \"log\"\n", ""),
            "guidance.g1 = -0.5 is refused in",
        ),
        (
            "budget = 5\n",
            G1_ONLY,
            "field `budget`: 5: the particle swarm needs at least 16 evaluations",
        ),
        // A stated limit, not a run that never ends.
        (
            "budget = 100000000000\nparticles = 100000000000\n",
            G1_ONLY,
            "field `budget`: 100000000000: at most 100000 evaluations",
        ),
        (
            "budget = 40\n",
            &G1_ONLY.replace("whole_run.y1_rms_m", "whole_run.y1_rms"),
            "field `objective[0].metric`: `whole_run.y1_rms` is not a number in the summary of tune_ideal_ise seed 1; the summary has under `whole_run`: altitude_error_max_m, ",
        ),
        (
            "budget = 40\n",
            &format!("{G1_ONLY}[[constraint]]\nmetric = \"whole_run.y1_p95_m\"\n"),
            "field `constraint[0]`: needs exactly one of `max = …`, `min = …` (finite), `max_vs_defaults = …` or `min_vs_defaults = …`",
        ),
        // An integer field: every value a continuous search tries there
        // but the range's ends would fail.
        (
            "budget = 40\n",
            &G1_ONLY
                .replace("guidance.g1", "seed")
                .replace("[0.02, 0.5]", "[1.0, 5.0]")
                .replace("scale = \"log\"\n", ""),
            "field `parameter[0].range`: seed is an integer field in",
        ),
    ];
    for (k, (head, body, expected)) in cases.iter().enumerate() {
        let case = dir.path().join(format!("c{k}"));
        std::fs::create_dir_all(&case).unwrap();
        let f = tune_file(&case, head, body);
        let out = case.join("out");
        let err = refused_located(k, &f, &out, expected);
        assert!(!err.contains("panicked"), "case {k}: {err}");
        // Only the metric check needs a flight: the defaults.
        let evals = out.join("evals");
        let flown = std::fs::read_dir(&evals).map_or(0, |d| {
            d.flatten().filter(|e| e.file_name() != "defaults").count()
        });
        assert_eq!(flown, 0, "case {k}: candidates were flown");
    }
}

/// Seeds are integers: `seeds = [1, 2]` on a script that does not set
/// `seed` flies every flight with its seed (not `seed = 1.0`, which the
/// script's schema refuses), as `--check` said it would.
#[test]
fn seeds_fly_as_integers() {
    let dir = TempDir::new("tune-seeds");
    let text = std::fs::read_to_string(fixture("tune_ideal_ise.toml")).unwrap();
    assert!(text.contains("\nseed = 1\n"));
    let script = dir.path().join("seedless.toml");
    std::fs::write(&script, text.replace("\nseed = 1\n", "\n")).unwrap();
    let f = dir.path().join("tune.toml");
    std::fs::write(
        &f,
        format!(
            "budget = 4\nparticles = 2\n[[script]]\npath = {:?}\nseeds = [1, 2]\n\n{G1_ONLY}",
            script.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let check = tune(&f, &out, &["--check"]);
    assert!(check.status.success(), "{}", stderr(&check));
    let o = tune(&f, &out, &[]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    for seed in [1, 2] {
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                out.join(format!("evals/defaults/seedless-s{seed}/summary.json")),
            )
            .unwrap(),
        )
        .unwrap();
        assert_eq!(s["seed"], seed);
        assert_eq!(s["complete"], true);
    }
}

/// A script's `set` and a `[[cell]]` grid, each against the closed form:
/// `set` stiffens g₂ fourfold for every flight (so ω = V√g₂ doubles, and
/// with it the best g₁ = ω), and two cells start the UAV y₀ = 10 m and
/// 20 m outside the circle. The RMS of each cell is y₀ √((1 + 4ζ²) /
/// (4ζωT)), so the mean over the cells is least at ζ = ½ too, where it is
/// (10 + 20)/2 / √(ωT). The simplex refines from the script's g₁ = 0.25
/// (the swarm samples the flat bottom too coarsely in 30 evaluations). The
/// cells are training conditions: the chosen script has the `set`, not a
/// cell's start.
#[test]
fn a_tune_flies_every_cell_with_its_scripts_set() {
    let g2 = 4.0 * G2;
    let omega = V * g2.sqrt();
    let dir = TempDir::new("tune-cells");
    let f = tune_file(
        dir.path(),
        "budget = 30\nsolver = \"nelder-mead\"\n",
        &format!(
            "set = {{ \"guidance.g2\" = {g2:e} }}\n\n\
             [[cell]]\nfield = \"aircraft.north_m\"\nvalues = [-210.0, -220.0]\n\n{G1_ONLY}"
        ),
    );
    let out = dir.path().join("out");
    let check = tune(&f, &out, &["--check"]);
    assert!(
        stdout(&check)
            .contains("1 scripts x 2 training cells, 2 flights per evaluation; at most 62 flights"),
        "{}{}",
        stdout(&check),
        stderr(&check)
    );
    let o = tune(&f, &out, &[]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    // The defaults' g₁ = 0.25 in each cell, as the closed form has it.
    let zeta = 0.25 / (2.0 * omega);
    let shape = ((1.0 + 4.0 * zeta * zeta) / (4.0 * zeta * omega * T)).sqrt();
    for (cell, y0) in [("c00", 10.0), ("c01", 20.0)] {
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(format!(
                "evals/defaults/tune_ideal_ise-{cell}-s1/summary.json"
            )))
            .unwrap(),
        )
        .unwrap();
        let rms = s["whole_run"]["y1_rms_m"].as_f64().unwrap();
        let predicted = y0 * shape;
        assert!(
            (rms - predicted).abs() / predicted < 0.02,
            "{cell}: y1 RMS {rms}, the closed form's {predicted:.4}"
        );
    }
    let b = best(&out);
    let g1 = b["chosen"]["values"]["guidance.g1"].as_f64().unwrap();
    assert!(
        (g1 - omega).abs() / omega < 0.05,
        "g1 = {g1}, the closed form's {omega:.4} (without the set: {:.4})",
        V * G2.sqrt()
    );
    let mean = b["chosen"]["means"]["whole_run.y1_rms_m"].as_f64().unwrap();
    let mean_star = 15.0 / (omega * T).sqrt();
    assert!(
        (mean - mean_star).abs() / mean_star < 0.02,
        "mean y1 RMS {mean}, the closed form's {mean_star:.4}"
    );
    let chosen = std::fs::read_to_string(out.join("chosen/tune_ideal_ise.toml")).unwrap();
    assert!(
        chosen.contains(&format!("g1 = {g1}"))
            && chosen.contains("g2 = 0.00012")
            && chosen.contains("north_m = -210.0"),
        "{chosen}"
    );
}

/// A bad `set` or `[[cell]]` is named by file, line, column and field,
/// with what is allowed; nothing is flown.
#[test]
fn a_bad_set_or_cell_gets_located_errors() {
    let dir = TempDir::new("tune-bad-cells");
    let cases: [(&str, &str); 6] = [
        (
            "[[cell]]\nfield = \"aircraft.north_m\"\nvalues = []\n",
            "field `cell[0].values`: needs at least one value",
        ),
        (
            "[[cell]]\nfield = \"wind.speed_mps\"\nvalues = [0.0, -3.0]\n",
            "field `cell[0].values`: -3 (with wind.speed_mps = -3) refused in",
        ),
        (
            "[[cell]]\nfields = \"wind.speed_mps\"\nvalues = [1.0]\n",
            "unknown field `fields`",
        ),
        (
            "set = { \"guidance.k_orbit\" = 2.0 }\n",
            "field `script[0].set`: guidance.k_orbit = 2 refused in",
        ),
        (
            "set = { \"guidance.law\" = [\"orbit\"] }\n",
            "field `script[0].set`: `guidance.law`: a field is set to a number, a name or true/false",
        ),
        // The parameters are checked on the script with its set: g1 is
        // the seed's law's, not the orbit follower's.
        (
            "set = { \"guidance.law\" = \"orbit\", \"guidance.g2\" = 1 }\n",
            "field `script[0].set`: guidance.g2 = 1, guidance.law = orbit refused in",
        ),
    ];
    for (k, (body, expected)) in cases.iter().enumerate() {
        let case = dir.path().join(format!("c{k}"));
        std::fs::create_dir_all(&case).unwrap();
        let f = tune_file(&case, "budget = 40\n", &format!("{body}\n{G1_ONLY}"));
        let out = case.join("out");
        refused_located(k, &f, &out, expected);
        assert!(!out.join("evals").exists(), "case {k}: flights were flown");
    }
}

/// The tuned law map (`scripts/sweeps/law_map_tuned/`) flies exactly
/// `law_map.toml`'s grid, a file per law of it (and the seed's law's wind
/// options, as `law_map_seed_wind.toml`): each file's parameters are the
/// map's with its one law, and its base is `law_map_base.toml` but for the
/// law's own gains, the ones its tune (`scripts/tune/law_STEM.toml`, which
/// names the same law and training cells none of the map's) may choose.
#[test]
fn the_tuned_law_map_flies_the_default_maps_grid_with_each_laws_gains() {
    let sweeps = repo().join("scripts/sweeps");
    let read = |p: &Path| -> toml::Table {
        toml::from_str(&std::fs::read_to_string(p).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    };
    let map = read(&sweeps.join("law_map.toml"));
    let params =
        |t: &toml::Table| -> Vec<toml::Value> { t["parameter"].as_array().unwrap().clone() };
    let (grid, laws): (Vec<_>, Vec<_>) = params(&map)
        .into_iter()
        .partition(|p| p["field"].as_str() != Some("guidance.law"));
    let mut laws: Vec<String> = laws[0]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_owned())
        .collect();
    laws.push("moving-path +wind".into());
    let base = read(&sweeps.join("law_map_base.toml"));
    let mut flown: Vec<String> = Vec::new();
    for e in std::fs::read_dir(sweeps.join("law_map_tuned")).unwrap() {
        let f = e.unwrap().path();
        if f.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
        gtt_lab::sweep::Sweep::load(&f).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let s = read(&f);
        assert_eq!(s["plant"].as_str(), Some("kinematic"), "{stem}");
        let (own_grid, own): (Vec<_>, Vec<_>) = params(&s).into_iter().partition(|p| {
            !p["field"]
                .as_str()
                .is_some_and(|x| x.starts_with("guidance."))
        });
        assert_eq!(own_grid, grid, "{stem}: not law_map.toml's grid");
        let one = |field: &str| -> Option<String> {
            own.iter()
                .find(|p| p["field"].as_str() == Some(field))
                .map(|p| {
                    p["values"].as_array().unwrap()[0]
                        .as_str()
                        .unwrap()
                        .to_owned()
                })
        };
        let law = one("guidance.law").unwrap();
        let wind = one("guidance.ground_speed").is_some();
        flown.push(if wind {
            format!("{law} +wind")
        } else {
            law.clone()
        });
        // The base: law_map_base.toml's, but for its name, its law and
        // the law's own gains.
        let b = read(
            &sweeps
                .join("law_map_tuned")
                .join(s["base"].as_str().unwrap()),
        );
        for (k, v) in &base {
            if k != "name" && k != "guidance" {
                assert_eq!(b.get(k), Some(v), "{stem}: base's {k}");
            }
        }
        let tune = read(&repo().join(format!("scripts/tune/law_{stem}.toml")));
        let set = tune["script"].as_array().unwrap()[0]["set"]
            .as_table()
            .unwrap();
        assert_eq!(set["guidance.law"].as_str(), Some(law.as_str()), "{stem}");
        let tuned: Vec<String> = tune["parameter"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                p["field"]
                    .as_str()
                    .unwrap()
                    .trim_start_matches("guidance.")
                    .to_owned()
            })
            .collect();
        let g = b["guidance"].as_table().unwrap();
        for (k, v) in base["guidance"].as_table().unwrap() {
            if k != "law" {
                assert_eq!(g.get(k), Some(v), "{stem}: guidance.{k}");
            }
        }
        for k in g.keys() {
            let shared = base["guidance"].as_table().unwrap().contains_key(k);
            let fixed = set.contains_key(&format!("guidance.{k}"));
            assert!(
                shared || fixed || tuned.contains(k),
                "{stem}: guidance.{k} is neither the map's, the tune's set nor tuned"
            );
        }
        // Training cells none of the map's.
        for c in tune["cell"].as_array().unwrap() {
            let field = c["field"].clone();
            let mapped = grid.iter().find(|p| p["field"] == field).unwrap();
            for v in c["values"].as_array().unwrap() {
                assert!(
                    !mapped["values"].as_array().unwrap().contains(v),
                    "{stem}: training value {v} of {field} is on the map"
                );
            }
        }
        let seeds = tune["script"].as_array().unwrap()[0]["seeds"]
            .as_array()
            .unwrap();
        let mapped_seeds = grid
            .iter()
            .find(|p| p["field"].as_str() == Some("seed"))
            .unwrap();
        assert!(
            seeds
                .iter()
                .all(|v| !mapped_seeds["values"].as_array().unwrap().contains(v)),
            "{stem}: a training seed is on the map"
        );
    }
    flown.sort();
    laws.sort();
    assert_eq!(flown, laws);
}
