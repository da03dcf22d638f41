//! antex_x02 flies in plain JSBSim, without gtt (a model only gtt could
//! engage would be no use to a JSBSim user): the pinned package's own
//! `jsbsim` command runs `aircraft/antex_x02/jsbsim_orbit.xml` (JSBSim's
//! script format), which trims, sets the four contract properties only
//! (`ap/bank-cmd-rad`, `ap/airspeed-cmd-mps`, `ap/altitude-cmd-m`,
//! `ap/engage = 1`), orbits at 25° of bank and steps the airspeed from 18
//! to 22 m/s. The autopilot samples its own trims on the engage edge, so
//! the engagement is bumpless without the `ap/trim/*` values only gtt's
//! start used to write.

use std::process::Command;

use crate::support::{TempDir, repo};

/// The CSV JSBSim wrote, by property (its columns are `/fdm/jsbsim/NAME`).
struct Output {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Output {
    fn read(path: &std::path::Path) -> Self {
        let mut rdr = csv::Reader::from_path(path).unwrap();
        let names = rdr
            .headers()
            .unwrap()
            .iter()
            .map(|h| h.trim().trim_start_matches("/fdm/jsbsim/").to_owned())
            .collect();
        let rows = rdr
            .records()
            .map(|r| {
                r.unwrap()
                    .iter()
                    .map(|c| c.trim().parse().unwrap())
                    .collect()
            })
            .collect();
        Self { names, rows }
    }

    /// (min, mean, max) of `name` × `scale` over `from..=to` s.
    fn window(&self, name: &str, scale: f64, from: f64, to: f64) -> (f64, f64, f64) {
        let k = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no column {name}: {:?}", self.names));
        let v: Vec<f64> = self
            .rows
            .iter()
            .filter(|r| (from..=to).contains(&r[0]))
            .map(|r| r[k] * scale)
            .collect();
        assert!(v.len() > 10, "{name}: {} samples in {from}–{to} s", v.len());
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            mean,
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }
}

#[test]
fn antex_x02_flies_its_orbit_and_airspeed_step_in_plain_jsbsim() {
    let bin = gtt_jsbsim::runtime::runtime()
        .unwrap()
        .env
        .root
        .join("bin/jsbsim");
    let dir = TempDir::new("native");
    let o = Command::new(&bin)
        .current_dir(repo())
        .args([
            "--root",
            ".",
            "--script",
            "aircraft/antex_x02/jsbsim_orbit.xml",
        ])
        .arg("--outputpath")
        .arg(dir.path())
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{log}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(log.contains("Trim successful"), "{log}");
    let out = Output::read(&dir.path().join("jsbsim_orbit.csv"));
    let (kts, ft) = (0.514_444, 0.3048);
    // Engaged at 2.5 s without a bump: level at the trimmed 18 m/s and
    // 200 m from the first frame (with the trims gtt used to write and a
    // plain JSBSim user did not, the engagement surged to 18.23 m/s and
    // dipped 1.5 m).
    let (lo, mean, hi) = out.window("velocities/vc-kts", kts, 2.6, 20.0);
    assert!(
        (lo - 18.0).abs() < 0.05 && (hi - 18.0).abs() < 0.05,
        "18 m/s level: {lo:.3}–{hi:.3} (mean {mean:.3})"
    );
    let (lo, _, hi) = out.window("position/h-agl-ft", ft, 2.6, 20.0);
    assert!(
        (lo - 200.0).abs() < 0.3 && (hi - 200.0).abs() < 0.3,
        "200 m level: {lo:.2}–{hi:.2}"
    );
    // The orbit holds its 25° within 1° once the roll-in is done.
    let (lo, mean, hi) = out.window("attitude/phi-rad", 1f64.to_degrees(), 40.0, 90.0);
    assert!(
        (mean - 25.0).abs() < 1.0 && lo > 23.5 && hi < 26.5,
        "bank {lo:.2}/{mean:.2}/{hi:.2}"
    );
    let (lo, _, hi) = out.window("velocities/vc-kts", kts, 60.0, 90.0);
    assert!(
        lo > 17.7 && hi < 18.3,
        "18 m/s in the orbit: {lo:.2}–{hi:.2}"
    );
    // The step to 22 m/s, settled 40 s after it (the reference slews at
    // 1 m/s² and the throttle's PI settles in ~20 s).
    let (lo, _, hi) = out.window("velocities/vc-kts", kts, 130.0, 160.0);
    assert!(lo > 21.7 && hi < 22.3, "22 m/s: {lo:.2}–{hi:.2}");
    // Altitude held through all of it within the model's validation bound
    // (10 m: the altitude loss `gtt aircraft check` allows in the airspeed
    // step).
    let (lo, _, hi) = out.window("position/h-agl-ft", ft, 5.0, 160.0);
    assert!(lo > 190.0 && hi < 210.0, "altitude {lo:.1}–{hi:.1} m");
    // The trims the autopilot sampled itself at engagement.
    let (lo, _, hi) = out.window("ap/trim/airspeed-mps", 1.0, 5.0, 160.0);
    assert!(
        (lo - 18.0).abs() < 0.05 && (hi - lo).abs() < 1e-12,
        "trim {lo}–{hi}"
    );
}
