//! `gtt sweep merge`'s map of which law wins where, on a tiny real sweep
//! (2 target speeds × 2 winds × 3 seeds × 2 laws, kinematic): the
//! best-law table against a computation by hand from merged.csv, a failed
//! run shown as such, a tie where two laws fly alike; and `--keep
//! summary`, which leaves each run only what the merge reads.

use std::collections::BTreeMap;
use std::path::Path;

use gtt_analysis::stats::paired_bootstrap;

use crate::support::{TempDir, copy_dir, repo, run, stderr, stdout, sweep_into};

/// The tiny map's sweep file in `dir`: the wind's speed swept before the
/// target's, so that the map's axes must follow the file's order.
fn write_map_sweep(dir: &Path) -> std::path::PathBuf {
    let f = dir.join("map.toml");
    std::fs::write(
        &f,
        format!(
            "base = {:?}\nplant = \"kinematic\"\nduration_s = 260\n\
             [[parameter]]\nfield = \"wind.speed_mps\"\nvalues = [0.0, 4.0]\n\
             [[parameter]]\nfield = [\"target.speed_mps\", \"target.leg[0].speed_mps\"]\nvalues = [0.0, 9.0]\n\
             [[parameter]]\nfield = \"seed\"\nvalues = [1, 2, 3]\n\
             [[parameter]]\nfield = \"guidance.law\"\nvalues = [\"moving-path\", \"orbit\"]\n",
            repo().join("scripts/sweeps/law_map_base.toml")
        ),
    )
    .unwrap();
    f
}

/// merged.csv's rows as maps of column to cell.
fn read_csv(file: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(file).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

/// One cell's row of law_map_best.csv.
fn best_row<'a>(
    rows: &'a [BTreeMap<String, String>],
    wind: &str,
    speed: &str,
) -> &'a BTreeMap<String, String> {
    rows.iter()
        .find(|r| r["wind.speed_mps"] == wind && r["target.leg[0].speed_mps"] == speed)
        .unwrap_or_else(|| panic!("no row for wind {wind}, speed {speed}: {rows:?}"))
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// The y1 p95 of each law in a cell, seed by seed, from merged.csv.
fn by_law(
    merged: &[BTreeMap<String, String>],
    wind: &str,
    speed: &str,
) -> BTreeMap<String, Vec<f64>> {
    let mut laws: BTreeMap<String, Vec<(i64, f64)>> = BTreeMap::new();
    for r in merged {
        if r["wind.speed_mps"] == wind
            && r["target.leg[0].speed_mps"] == speed
            && r["status"] == "ok"
        {
            laws.entry(r["guidance.law"].clone())
                .or_default()
                .push((num(&r["seed"]) as i64, num(&r["after_settling.y1_p95_m"])));
        }
    }
    laws.into_iter()
        .map(|(l, mut v)| {
            v.sort_by_key(|p| p.0);
            (l, v.into_iter().map(|p| p.1).collect())
        })
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn the_best_law_map_matches_a_hand_computation_shows_failures_and_ties() {
    let dir = TempDir::new("lawmap");
    let f = write_map_sweep(dir.path());
    let out = dir.path().join("out");
    let o = run(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A run that could not fly: orbit, seed 2, in the 4 m/s wind at 9 m/s
    // (run 3 · 2 · 2 … : found by its params.json).
    let failed = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| {
            let params = std::fs::read_to_string(p.join("params.json")).unwrap();
            let v: serde_json::Value = serde_json::from_str(&params).unwrap();
            v["guidance.law"] == "orbit"
                && v["seed"] == 2
                && v["wind.speed_mps"] == 4.0
                && v["target.leg[0].speed_mps"] == 9.0
        })
        .unwrap();
    std::fs::remove_file(failed.join("summary.json")).unwrap();
    std::fs::write(
        failed.join("error.txt"),
        "gtt fly exited with 1: the plant failed\n",
    )
    .unwrap();

    let o = run(&["sweep", "merge", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("the law map:"), "{}", stdout(&o));
    let merged = read_csv(&out.join("merged.csv"));
    assert!(merged[0].contains_key("after_settling.y1_p95_m"));
    let best = read_csv(&out.join("law_map_best.csv"));
    // The axes follow the sweep file: wind first (x), the target's speed
    // (y); a row per cell.
    let header: Vec<&String> = best[0].keys().collect();
    assert!(header.iter().any(|h| *h == "wind.speed_mps"), "{header:?}");
    assert_eq!(best.len(), 4);
    for (wind, speed) in [("0", "0"), ("0", "9"), ("4", "0")] {
        let laws = by_law(&merged, wind, speed);
        let mut ranked: Vec<(&String, &Vec<f64>)> = laws.iter().collect();
        ranked.sort_by(|a, b| mean(a.1).total_cmp(&mean(b.1)));
        let (b, r) = (ranked[0], ranked[1]);
        let row = best_row(&best, wind, speed);
        assert_eq!(&row["best"], b.0, "{row:?}");
        assert_eq!(&row["runner-up"], r.0, "{row:?}");
        assert_eq!(row["replicates"], "3");
        let hand = mean(r.1) - mean(b.1);
        assert!(
            (num(&row["difference"]) - hand).abs() < 1e-3,
            "{row:?}: {hand}"
        );
        let i = paired_bootstrap(r.1, b.1, 2000, 1).unwrap();
        assert!((num(&row["95 % lo"]) - i.lo).abs() < 1e-3, "{row:?}: {i:?}");
        assert!((num(&row["95 % hi"]) - i.hi).abs() < 1e-3, "{row:?}: {i:?}");
        let tie = i.lo <= 0.0 && i.hi >= 0.0;
        assert_eq!(row["verdict"], if tie { "tie" } else { "best" }, "{row:?}");
    }
    // The cell with the failed run: orbit is named as not flown there, not
    // dropped; the one law left is the cell's only one flown.
    let row = best_row(&best, "4", "9");
    assert_eq!(row["could not fly"], "orbit (1 of 3)", "{row:?}");
    assert_eq!(
        (row["best"].as_str(), row["verdict"].as_str()),
        ("moving-path", "only law flown")
    );
    let svg = std::fs::read_to_string(out.join("law_map_y1_p95.svg")).unwrap();
    assert!(
        svg.contains("failed") && svg.contains("1/3"),
        "the orbit panel's cell says it failed"
    );
    for stem in [
        "law_map_y1_rms",
        "law_map_psi_rms",
        "law_map_bank_sat",
        "law_map_best",
        "law_map_versus",
    ] {
        assert!(out.join(format!("{stem}.png")).is_file(), "{stem}");
    }

    // Two laws that fly alike tie: the moving-path runs again, labelled
    // another law (their seeds' differences are all zero).
    let twins = dir.path().join("twins");
    std::fs::create_dir_all(twins.join("runs")).unwrap();
    for e in std::fs::read_dir(out.join("runs")).unwrap().flatten() {
        let params = std::fs::read_to_string(e.path().join("params.json")).unwrap();
        if !params.contains("\"moving-path\"") {
            continue;
        }
        let name = e.file_name().to_string_lossy().into_owned();
        for (to, law) in [(name.clone(), "moving-path"), (format!("t{name}"), "twin")] {
            let d = twins.join("runs").join(to);
            copy_dir(&e.path(), &d);
            std::fs::write(
                d.join("params.json"),
                params.replace("\"moving-path\"", &format!("{law:?}")),
            )
            .unwrap();
        }
    }
    let o = run(&["sweep", "merge", twins.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = read_csv(&twins.join("law_map_best.csv"));
    assert_eq!(best.len(), 4);
    for row in &best {
        assert_eq!(row["verdict"], "tie", "{row:?}");
        assert_eq!(row["difference"], "0.0000", "{row:?}");
    }
}

/// `--keep summary`: each run keeps its script, params and summary, not
/// its log, and the merge reads it whole; the default keeps the log; a
/// value other than all or summary is refused (exit 2, naming both).
#[test]
fn keep_summary_leaves_what_the_merge_reads() {
    let dir = TempDir::new("keep");
    let f = write_map_sweep(dir.path());
    let out = dir.path().join("out");
    let o = sweep_into(&f, &out, &["--keep", "summary"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = out.join("runs/r0000");
    for kept in ["summary.json", "params.json", "script.toml"] {
        assert!(r.join(kept).is_file(), "{kept}");
    }
    for gone in ["log.csv", "commands.csv"] {
        assert!(!r.join(gone).exists(), "{gone} is removed");
    }
    let o = run(&["sweep", "merge", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let merged = read_csv(&out.join("merged.csv"));
    assert_eq!(merged.len(), 24);
    assert!(merged.iter().all(|r| r["status"] == "ok"));

    let all = dir.path().join("all");
    let o = sweep_into(&f, &all, &["--shard", "1/24"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        all.join("runs/r0000/log.csv").is_file(),
        "the default keeps the log"
    );

    let o = sweep_into(&f, &all, &["--keep", "logs"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--keep takes all or summary"),
        "{}",
        stderr(&o)
    );
}
