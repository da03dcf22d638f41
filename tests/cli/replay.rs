//! A 6-DOF run replays in plain jsbsim (regression: bank references
//! changed between the log's rows and the altitude reference was not
//! logged, so an open-loop replay of the logged references drifted by
//! 40–116 m).
//!
//! `gtt fly` writes `commands.csv` (every reference written into the
//! autopilot, at the step it was written) and `replay.json` (the start
//! and the wind); `scripts/replay_jsbsim.py`, which uses only the jsbsim
//! package, flies them again. Its track is gtt's within 1e-6 m.

use std::process::Command;

use gtt_sim::records::log::{CommandRow, read_rows};

use crate::support::{TempDir, repo, run, script, stderr};

/// The flight's length, s (`--duration`).
const DURATION_S: u32 = 240;

#[test]
fn a_pure_jsbsim_replay_reproduces_the_track() {
    let dir = TempDir::new("replay");
    let out = dir.path().join("run");
    // In wind, turbulence and a gust, so that the start's pre-roll, the
    // turbulence seed and the wind written in flight all matter.
    let flight = dir.path().join("gusty.toml");
    let text = std::fs::read_to_string(script("moderate_turbulence.toml")).unwrap();
    std::fs::write(
        &flight,
        format!(
            "{text}\n[[wind.gust]]\nstart_s = 60\nduration_s = 60\nspeed_mps = 4\nfrom_deg = 315\n"
        ),
    )
    .unwrap();
    let o = run(&[
        "fly",
        flight.to_str().unwrap(),
        "--duration",
        &DURATION_S.to_string(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut rdr = csv::Reader::from_path(out.join("commands.csv")).unwrap();
    let commands: Vec<CommandRow> = rdr.deserialize().map(Result::unwrap).collect();
    // A reference written at the start, then at each command that arrives:
    // one per telemetry packet (the script's link rate) on a link without
    // loss. Measured 240 of 240 s at 1 Hz on 2026-12-17 (this test,
    // --nocapture); 5 % for the packets at the ends. Was `> 100`.
    let rate = gtt_sim::scenario::load(&flight).unwrap().link.rate_hz;
    let packets = f64::from(DURATION_S) * rate;
    assert!(
        commands.len() as f64 >= 0.95 * packets,
        "{} commands, {packets} packets",
        commands.len()
    );
    assert!(commands[0].t_s.abs() < 1e-12);
    let recipe: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("replay.json")).unwrap()).unwrap();
    let winds = recipe["wind"]["writes"].as_array().unwrap();
    assert_eq!(winds.len(), 2, "the gust's start and end: {winds:?}");
    assert!(
        recipe["start"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["name"] == "atmosphere/turb-type"),
        "turbulence is set in the start"
    );
    let python = gtt_jsbsim::runtime::runtime()
        .unwrap()
        .env
        .root
        .join("bin/python");
    let o = Command::new(&python)
        .arg(repo().join("scripts/replay_jsbsim.py"))
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rdr = csv::Reader::from_path(out.join("replay_track.csv")).unwrap();
    let replay: Vec<(f64, f64, f64)> = rdr
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[0].parse().unwrap(),
                r[1].parse().unwrap(),
                r[2].parse().unwrap(),
            )
        })
        .collect();
    let log: Vec<_> = read_rows(&out.join("log.csv"))
        .unwrap()
        .map(Result::unwrap)
        .collect();
    assert_eq!(replay.len(), log.len());
    let s = gtt_sim::scenario::load(&flight).unwrap();
    let frame = s.origin.frame();
    let mut worst = 0.0f64;
    for ((t, lat, lon), row) in replay.iter().zip(&log) {
        assert!((t - row.t_s).abs() < 1e-9, "{t} vs {}", row.t_s);
        let [n, e, _] = frame.to_ned(lat.to_radians(), lon.to_radians(), 0.0);
        let [n0, e0, _] = frame.to_ned(
            row.uav_lat_deg.to_radians(),
            row.uav_lon_deg.to_radians(),
            0.0,
        );
        worst = worst.max((n - n0).hypot(e - e0));
    }
    eprintln!(
        "{} commands; replayed track within {worst:.2e} m of gtt's over {} rows",
        commands.len(),
        log.len()
    );
    assert!(
        worst <= 1e-6,
        "the replay is {worst:.3e} m from gtt's track"
    );
}
