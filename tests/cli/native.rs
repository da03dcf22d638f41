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

    /// (t, `name` × `scale`) at every row.
    fn series(&self, name: &str, scale: f64) -> Vec<(f64, f64)> {
        let k = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no column {name}: {:?}", self.names));
        self.rows.iter().map(|r| (r[0], r[k] * scale)).collect()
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

/// Runs the pinned package's `jsbsim` command on `script` (a path from the
/// repository root) and reads the CSV it names `csv` in `dir`.
fn run_jsbsim(dir: &TempDir, script: &std::path::Path, csv: &str) -> Output {
    let bin = gtt_jsbsim::runtime::runtime()
        .unwrap()
        .env
        .root
        .join("bin/jsbsim");
    let o = Command::new(&bin)
        .current_dir(repo())
        .args(["--root", "."])
        .arg("--script")
        .arg(script)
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
    Output::read(&dir.path().join(csv))
}

#[test]
fn antex_x02_flies_its_orbit_and_airspeed_step_in_plain_jsbsim() {
    let dir = TempDir::new("native");
    let out = run_jsbsim(
        &dir,
        std::path::Path::new("aircraft/antex_x02/jsbsim_orbit.xml"),
        "jsbsim_orbit.csv",
    );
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

/// A plain-JSBSim script for antex_x02 as `jsbsim_orbit.xml` starts it
/// (propeller spin-up, trim at 2.5 s, engaged through the four contract
/// properties at 18 m/s and 200 m), then `events`: at each time, the
/// contract properties to write. Written into `dir` as `NAME.xml`; the
/// run writes `NAME.csv` at 10 Hz.
fn limits_script(
    dir: &TempDir,
    name: &str,
    events: &[(f64, &[(&str, f64)])],
    end: f64,
) -> std::path::PathBuf {
    let mut ev = String::new();
    for (i, (t, sets)) in events.iter().enumerate() {
        ev.push_str(&format!(
            "<event name=\"step {i}\"><condition> simulation/sim-time-sec ge {t} </condition>\n"
        ));
        for (prop, v) in *sets {
            ev.push_str(&format!("<set name=\"{prop}\" value=\"{v}\"/>\n"));
        }
        ev.push_str("</event>\n");
    }
    let xml = format!(
        r#"<?xml version="1.0"?>
<runscript name="{name}">
  <use aircraft="antex_x02" initialize="reset_orbit"/>
  <run start="0.0" end="{end}" dt="0.0083333333333333">
    <event name="spin-up"><condition> simulation/sim-time-sec ge 0.0 </condition>
      <set name="fcs/throttle-cmd-norm" value="0.4" action="FG_RAMP" tc="2.0"/></event>
    <event name="trim and engage"><condition> simulation/sim-time-sec ge 2.5 </condition>
      <set name="simulation/do_simple_trim" value="0"/>
      <set name="ap/altitude-cmd-m" value="200.0"/>
      <set name="ap/airspeed-cmd-mps" value="18.0"/>
      <set name="ap/bank-cmd-rad" value="0.0"/>
      <set name="ap/engage" value="1"/></event>
    {ev}
  </run>
  <output name="{name}.csv" type="CSV" rate="10">
    <property> attitude/phi-rad </property>
    <property> velocities/vc-kts </property>
    <property> position/h-agl-ft </property>
    <property> fcs/throttle-pos-norm </property>
    <property> ap/airspeed-ref-mps </property>
    <property> ap/bank-ref-rad </property>
    <property> fcs/left-aileron-pos-rad </property>
  </output>
</runscript>
"#
    );
    let path = dir.path().join(format!("{name}.xml"));
    std::fs::write(&path, xml).unwrap();
    path
}

/// The airspeed loop's own 2 % settling time, 4 τ, with τ the closed
/// loop's time constant m / (kp ∂T/∂δ + ∂D/∂V): 10 kg, the throttle PI's
/// kp 0.4 /(m/s) (piccolo_autopilot.xml), ≈ 20 N of thrust per unit
/// throttle (aircraft/README.md) and ∂D/∂V ≈ 2 D / V = 2 × 10.9 N / 18 m/s
/// for the parasite-dominated drag at cruise: τ = 1.09 s, 4.3 s.
fn airspeed_settling_s() -> f64 {
    let tau = 10.0 / (0.4 * 20.0 + 2.0 * 10.9 / 18.0);
    4.0 * tau
}

/// The last time at or after `from` the throttle sat at full.
fn last_full_throttle(out: &Output, from: f64) -> f64 {
    out.series("fcs/throttle-pos-norm", 1.0)
        .into_iter()
        .filter(|&(t, v)| t >= from && v >= 0.999)
        .map(|(t, _)| t)
        .fold(from, f64::max)
}

/// The last time at or after `from` the airspeed was 0.5 m/s or more off
/// `target` (`from` when it never was).
fn last_off_airspeed(out: &Output, from: f64, target: f64) -> f64 {
    out.series("velocities/vc-kts", KTS)
        .into_iter()
        .filter(|&(t, v)| t >= from && (v - target).abs() >= 0.5)
        .map(|(t, _)| t)
        .fold(from, f64::max)
}

const KTS: f64 = 0.514_444;

/// A command the motor cannot reach (30 m/s against its 27.3 m/s at full
/// throttle) holds the throttle at full; its PI must not wind up there.
/// Back at 18 m/s the airspeed is within 0.5 m/s of it no later, after
/// the throttle leaves full, than the reference's own 1 m/s² slew from
/// the speed then plus the loop's settling time. Before the anti-windup
/// tested the autopilot's own demand (it tested fcs/throttle-pos-norm,
/// which JSBSim rewrites from the manual command each frame), the
/// throttle stayed full 16.3 s after the command and the airspeed took
/// 24.1 s more against a 13.6 s bound.
#[test]
fn antex_x02_airspeed_recovers_from_a_saturating_step_in_plain_jsbsim() {
    let dir = TempDir::new("native-airspeed");
    let script = limits_script(
        &dir,
        "airspeed_limits",
        &[
            (10.0, &[("ap/airspeed-cmd-mps", 30.0)]),
            (70.0, &[("ap/airspeed-cmd-mps", 18.0)]),
        ],
        120.0,
    );
    let out = run_jsbsim(&dir, &script, "airspeed_limits.csv");
    let (_, _, top) = out.window("velocities/vc-kts", KTS, 50.0, 70.0);
    assert!(top < 28.0, "30 m/s is out of reach: {top:.2} m/s");
    let (_, full, _) = out.window("fcs/throttle-pos-norm", 1.0, 40.0, 70.0);
    assert!(full > 0.999, "the throttle saturates: mean {full:.3}");
    let leave = last_full_throttle(&out, 70.0);
    let v_leave = out.window("velocities/vc-kts", KTS, leave, leave + 1.5).1;
    // The reference slews at 1 m/s² (piccolo_autopilot.xml, References).
    let slew_mps2 = 1.0;
    let bound = (v_leave - 18.0) / slew_mps2 + airspeed_settling_s();
    let settled = last_off_airspeed(&out, 70.0, 18.0);
    assert!(
        settled - leave <= bound,
        "18 m/s within 0.5 m/s {:.1} s after the throttle left full at {leave:.1} s \
         ({v_leave:.2} m/s): bound {bound:.1} s",
        settled - leave
    );
}

/// A bank command held at the 25° limit through roll-ins and reversals:
/// the bank never more than 1° past it. Without anti-windup on the bank
/// PI (and with the turn's own aileron and roll rate left to its
/// integrator) the reversal overshot to 32.1° and the roll-in to 27.9°.
#[test]
fn antex_x02_bank_stays_within_its_limit_in_a_roll_reversal_in_plain_jsbsim() {
    let dir = TempDir::new("native-bank");
    let limit = 25f64.to_radians();
    let script = limits_script(
        &dir,
        "bank_limits",
        &[
            (5.0, &[("ap/bank-cmd-rad", limit)]),
            (35.0, &[("ap/bank-cmd-rad", -limit)]),
            // Beyond the limit: the autopilot clips it to 25°.
            (65.0, &[("ap/bank-cmd-rad", 0.6)]),
        ],
        95.0,
    );
    let out = run_jsbsim(&dir, &script, "bank_limits.csv");
    let (lo, _, hi) = out.window("attitude/phi-rad", 1f64.to_degrees(), 2.5, 95.0);
    assert!(
        hi <= 26.0 && lo >= -26.0,
        "bank {lo:.2}..{hi:.2} deg against the ±25° limit (1° allowed)"
    );
    let (lo, _, _) = out.window("attitude/phi-rad", 1f64.to_degrees(), 55.0, 65.0);
    assert!(lo < -24.0, "the reversal reached the limit: {lo:.2}");
}

/// A 60 m climb at 24 m/s needs more power than the motor has: the
/// throttle sits at full and the airspeed sags. The altitude's and the
/// throttle's integrators must not wind up there: the climb ends within
/// 5 % of the step (3 m), and the airspeed is back within 0.5 m/s of 24
/// m/s within the loop's settling time after the throttle leaves full.
/// Before, the altitude overshot by 45 m and the speed by 5 m/s.
#[test]
fn antex_x02_altitude_hold_survives_a_climb_beyond_its_power_in_plain_jsbsim() {
    let dir = TempDir::new("native-climb");
    let script = limits_script(
        &dir,
        "climb_limits",
        &[
            (3.0, &[("ap/airspeed-cmd-mps", 24.0)]),
            (33.0, &[("ap/altitude-cmd-m", 260.0)]),
        ],
        130.0,
    );
    let out = run_jsbsim(&dir, &script, "climb_limits.csv");
    let (_, full, _) = out.window("fcs/throttle-pos-norm", 1.0, 36.0, 50.0);
    assert!(
        full > 0.999,
        "the climb saturates the throttle: mean {full:.3}"
    );
    let (_, _, top) = out.window("position/h-agl-ft", 0.3048, 33.0, 130.0);
    assert!(
        top - 260.0 <= 3.0,
        "climb overshoot {:.1} m (3 m allowed)",
        top - 260.0
    );
    let leave = last_full_throttle(&out, 36.0);
    let settled = last_off_airspeed(&out, leave, 24.0);
    let bound = airspeed_settling_s();
    assert!(
        settled - leave <= bound,
        "24 m/s within 0.5 m/s {:.1} s after the throttle left full at {leave:.1} s: bound {bound:.1} s",
        settled - leave
    );
    let (lo, _, hi) = out.window("velocities/vc-kts", KTS, leave + bound, 130.0);
    assert!(
        lo > 23.5 && hi < 24.5,
        "24 m/s after the climb: {lo:.2}..{hi:.2}"
    );
}

/// The bank reference shaping of antex_x02's adaptor
/// (aircraft/antex_x02/gtt.toml `[autopilot.bank_ref]`, the same values
/// piccolo_autopilot.xml holds for a plain JSBSim user): its rate limit
/// (rad/s) and each stage's time constant (s).
fn bank_ref_shaping() -> (f64, f64) {
    let v = gtt_sim::aircraft::adaptor::Vehicle::resolve("antex_x02").unwrap();
    let b = v.adaptor.autopilot.bank_ref.unwrap();
    (b.rate_limit_dps.to_radians(), b.tau_s)
}

/// A 25° bank step, as a 1 Hz command from the ground arrives: the
/// reference the loop flies moves no faster than the adaptor's rate
/// limit, never past the command, and is within 1 % of it no later than
/// the rate-limited slew plus seven time constants (two stages: 99 % of
/// their step response by 6.6 τ; measured 1.65 s against 2.23 s). Unshaped,
/// the reference was the step itself (25° in one sample) and the aileron
/// reached 13.6°; shaped it reaches 5.1°, under the 7.5° allowed: the
/// deflection a steady roll at the rate limit needs (30/110 of the 20°
/// travel, ≈ 5.5°: the airframe rolls about 110°/s at full aileron)
/// plus 2° for the loop to regulate with.
#[test]
fn antex_x02_bank_reference_is_shaped_in_plain_jsbsim() {
    let dir = TempDir::new("native-bank-ref");
    let (rate, tau) = bank_ref_shaping();
    let step = 25f64.to_radians();
    let t0 = 5.0;
    let script = limits_script(
        &dir,
        "bank_ref",
        &[(t0, &[("ap/bank-cmd-rad", step)])],
        15.0,
    );
    let out = run_jsbsim(&dir, &script, "bank_ref.csv");
    let r = out.series("ap/bank-ref-rad", 1.0);
    let fastest = r
        .windows(2)
        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        .fold(0.0, f64::max);
    assert!(
        fastest <= rate * 1.001,
        "reference rate {:.1} deg/s against the limit {:.1}",
        fastest.to_degrees(),
        rate.to_degrees()
    );
    let top = r.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    assert!(
        top <= step + 1e-9,
        "reference {:.3} deg past the command",
        (top - step).to_degrees()
    );
    let reached = r
        .iter()
        .find(|p| p.1 >= 0.99 * step)
        .map_or(f64::INFINITY, |p| p.0 - t0);
    let bound = step / rate + 7.0 * tau;
    assert!(
        reached <= bound,
        "within 1 % of the command {reached:.2} s after it: bound {bound:.2} s"
    );
    let (lo, _, hi) = out.window("fcs/left-aileron-pos-rad", 1f64.to_degrees(), t0, 15.0);
    assert!(
        lo.abs().max(hi.abs()) < 7.5,
        "aileron {lo:.2}..{hi:.2} deg in a shaped 25 deg step"
    );
}

/// A roll-in ramped by 1 Hz commands at 2.5°/s up to the 25° limit (as
/// the law rolls into a long turn, target_at_ground_speed), a reversal to
/// −25° and a ramp back: the bank never more than 1° past the limit. The
/// loop lagged a moving reference, its integrator learned the lag as a
/// trim and carried the bank past the limit where the ramp stopped: 26.02°
/// before the shaped reference's rate was fed forward.
#[test]
fn antex_x02_bank_stays_within_its_limit_after_a_ramped_roll_in_in_plain_jsbsim() {
    let dir = TempDir::new("native-bank-ramp");
    let deg = |d: f64| d.to_radians();
    let cmds: Vec<(f64, f64)> = (0..=10)
        .map(|k| (5.0 + f64::from(k), deg(2.5 * f64::from(k))))
        .chain([(40.0, deg(-25.0))])
        .chain((0..=20).map(|k| (70.0 + f64::from(k), deg(-25.0 + 2.5 * f64::from(k)))))
        .collect();
    let sets: Vec<[(&str, f64); 1]> = cmds
        .iter()
        .map(|&(_, b)| [("ap/bank-cmd-rad", b)])
        .collect();
    let events: Vec<(f64, &[(&str, f64)])> = cmds
        .iter()
        .zip(&sets)
        .map(|(&(t, _), s)| (t, s.as_slice()))
        .collect();
    let script = limits_script(&dir, "bank_ramp", &events, 110.0);
    let out = run_jsbsim(&dir, &script, "bank_ramp.csv");
    let (lo, _, hi) = out.window("attitude/phi-rad", 1f64.to_degrees(), 2.5, 110.0);
    assert!(
        hi <= 26.0 && lo >= -26.0,
        "bank {lo:.2}..{hi:.2} deg against the ±25° limit (1° allowed)"
    );
    let (_, _, hi) = out.window("attitude/phi-rad", 1f64.to_degrees(), 15.0, 40.0);
    assert!(hi > 24.0, "the ramp reached the limit: {hi:.2}");
}
