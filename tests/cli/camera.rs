//! The onboard camera (the paper's future work: the target located by a
//! sensor onboard): the project's goals for it (in view ≥ 95 % of the
//! frames after convergence, geolocation ≤ 10 m RMS with 0.5° of attitude
//! noise, y₁ p95 ≤ 50 m flown on it) on the paper's flight in 6-DOF, the gimbal's angles in a steady orbit against
//! their closed form, a target outside the gimbal's travel, a camera that
//! only watches (the flight is the same with it), and located errors for
//! bad sections.

use gtt_sim::records::log::{LogRow, read_rows};
use gtt_sim::scenario::{LoadError, parse_str};

use crate::support::{TempDir, fly_6dof, gtt, script, stderr};

fn text(name: &str) -> String {
    std::fs::read_to_string(script(name)).unwrap()
}

fn count(v: &serde_json::Value, path: &str) -> u64 {
    path.split('.')
        .fold(v, |v, k| &v[k])
        .as_u64()
        .unwrap_or_else(|| panic!("{path} missing in the summary"))
}

/// Whether `x` is `want` (a fraction of all or none of the frames).
fn exactly(x: f64, want: f64) -> bool {
    (x - want).abs() < 1e-12
}

fn num(v: &serde_json::Value, path: &str) -> f64 {
    path.split('.')
        .fold(v, |v, k| &v[k])
        .as_f64()
        .unwrap_or_else(|| panic!("{path} missing in the summary"))
}

/// The paper's flight with the camera watching (the law on the GPS
/// fixes): the target in view ≥ 95 % of the frames after convergence and
/// located within 10 m RMS, with 0.5° of attitude noise.
#[test]
fn camera_meets_its_in_view_and_geolocation_goals_on_the_paper_flight() {
    let dir = TempDir::new("camera-paper");
    let t = text("paper_camera.toml");
    assert!(t.contains("attitude_noise_deg = 0.5"));
    let s = fly_6dof(dir.path(), "paper_camera", &t);
    let in_view = num(&s, "camera.after_convergence.in_view_fraction");
    let geo = num(&s, "camera.after_convergence.geolocation_rms_m");
    // 95 % and 10 m are the project's goals for the camera (requirements,
    // not measurements), checked as written.
    assert!(in_view >= 0.95, "in view {in_view:.4} after convergence");
    assert!(geo <= 10.0, "geolocation RMS {geo:.2} m");
    assert_eq!(count(&s, "camera.geolocation.dropped_late"), 0);
    // The script's detector finds the target in every frame that shows it
    // (detection_probability = 1), so the detections sent are exactly the
    // frames in view over the whole run. Those are ≥ 90 % of the frames: a
    // floor, not a derivation (measured 8194 of 8201, 99.9 %, on
    // 2026-12-17 with `gtt fly scripts/paper_camera.toml --plant jsbsim`),
    // which a camera that loses the target for 82 s of the 820 s fails.
    let sc = parse_str(&t, &script("paper_camera.toml")).unwrap();
    assert!(exactly(
        sc.camera.as_ref().unwrap().detection_probability,
        1.0
    ));
    let frames = count(&s, "camera.whole_run.frames");
    let shown = num(&s, "camera.whole_run.in_view_fraction") * frames as f64;
    assert_eq!(
        count(&s, "camera.detections_sent"),
        shown.round() as u64,
        "detections against frames in view"
    );
    assert!(10 * count(&s, "camera.detections_sent") > 9 * frames);
    // Every leg of the script is reported.
    assert_eq!(
        s["camera"]["legs"].as_array().unwrap().len(),
        sc.target.leg.len()
    );

    // Watching changes nothing: the same flight without the camera has
    // the same tracking and surface figures, bit for bit.
    let bare = fly_6dof(
        dir.path(),
        "paper_flight_test",
        &text("paper_flight_test.toml"),
    );
    assert!(bare.get("camera").is_none());
    for key in ["after_convergence", "whole_run", "surfaces", "link"] {
        assert_eq!(s[key], bare[key], "{key} differs with the camera on");
    }
}

/// A 1° roll bias in the navigation, on the same flight: the target is
/// located off by the first-order ρ·δ / sin ε at the orbit's mean slant
/// range ρ and depression ε (sin ε = h / ρ), on top of the unbiased
/// flight's own error: RMS ≈ √(bias² + unbiased²), within 10 %.
#[test]
fn camera_roll_bias_adds_its_first_order_geolocation_error() {
    let dir = TempDir::new("camera-bias");
    let t = text("paper_camera.toml");
    let plain = fly_6dof(dir.path(), "plain", &t);
    let biased = t.replace(
        "attitude_bias_deg = [0.0, 0.0, 0.0]",
        "attitude_bias_deg = [1.0, 0.0, 0.0]",
    );
    assert_ne!(biased, t);
    let s = fly_6dof(dir.path(), "biased", &biased);
    let range = num(&s, "camera.after_convergence.slant_range_mean_m");
    // h: the script's altitude above the (flat) ground; δ: the 1° above.
    let h = parse_str(&biased, &script("paper_camera.toml"))
        .unwrap()
        .aircraft
        .altitude_m;
    let sin_e = h / range;
    let first_order = range * 1f64.to_radians() / sin_e;
    let unbiased = num(&plain, "camera.after_convergence.geolocation_rms_m");
    let expected = first_order.hypot(unbiased);
    let got = num(&s, "camera.after_convergence.geolocation_rms_m");
    // 10 %: the first order drops the δ² term, δ/ tan ε ≈ 2 % at 1° and
    // ε ≈ 45°, and the mean range stands for the range's spread around
    // the orbit (± a few %); the sum adds in quadrature only if the bias
    // and the noise are uncorrelated.
    assert!(
        (got - expected).abs() < 0.1 * expected,
        "geolocation RMS {got:.2} m; first order {first_order:.2} m with {unbiased:.2} m unbiased: {expected:.2} m"
    );
}

/// Flown on the camera's estimate instead of the fixes: y₁ p95 after
/// convergence ≤ 50 m. Fused with the fixes, the late fixes are filtered
/// in (none dropped) and the goal holds too.
#[test]
fn flying_on_the_camera_s_estimate_meets_the_y1_p95_goal() {
    let dir = TempDir::new("camera-flown");
    let t = text("paper_camera_flown.toml");
    assert!(t.contains("source = \"camera\""));
    let s = fly_6dof(dir.path(), "camera", &t);
    // 50 m: the project's goal for flying on the camera (a requirement).
    let p95 = num(&s, "after_convergence.y1_p95_m");
    assert!(p95 <= 50.0, "y1 p95 {p95:.1} m on the camera");
    assert_eq!(count(&s, "camera.geolocation.fixes"), 0);

    let fused = fly_6dof(
        dir.path(),
        "fused",
        &t.replace("source = \"camera\"", "source = \"fused\""),
    );
    let p95 = num(&fused, "after_convergence.y1_p95_m");
    assert!(p95 <= 50.0, "y1 p95 {p95:.1} m fused");
    // Every GPS fix that arrives in the flight is filtered in: one per
    // 1/rate_hz, less those still in flight (delay_s) at the end; the
    // script's fixes are never lost. 820 s at 1 Hz, 1 s late: ≥ 819
    // (measured 820 on 2026-12-17, `gtt fly` of this script with source =
    // "fused", --plant jsbsim). Was `> 700`, without a reason.
    let sc = parse_str(&t, &script("paper_camera_flown.toml")).unwrap();
    let gps = &sc.target.gps;
    let arrived = ((sc.duration_s - gps.delay_s) * gps.rate_hz).floor() as u64;
    assert!(
        count(&fused, "camera.geolocation.fixes") >= arrived,
        "{} fixes filtered in, {arrived} arrived",
        count(&fused, "camera.geolocation.fixes")
    );
    assert_eq!(count(&fused, "camera.geolocation.dropped_late"), 0);
}

/// A still target, no wind, exact navigation and the true target: in the
/// steady orbit the gimbal looks square to the left wing (pan −90° for a
/// counter-clockwise orbit) and its tilt below the banked airframe is the
/// line of sight's depression less the bank, atan(h/d) − |φ|; the target
/// sits at the image centre.
fn orbit_script(extra_camera: &str) -> String {
    format!(
        "duration_s = 300\nseed = 3\nlog_rate_hz = 10\n\
         [aircraft]\nairspeed_mps = 18\naltitude_m = 200\nnorth_m = -400\n\
         [target]\nspeed_mps = 0\n[[target.leg]]\ncourse_deg = 0\nspeed_mps = 0\nduration_s = 300\n\
         [target.estimator]\nkind = \"truth\"\n\
         [link]\nlatency_s = 0\njitter_s = 0\n\
         [guidance]\nradius_m = 200\ndirection = \"ccw\"\n\
         [camera]\npixel_noise_px = 0\n{extra_camera}\n\
         [camera.navigation]\nattitude_noise_deg = 0\nposition_noise_m = 0\n"
    )
}

fn fly_kinematic(
    dir: &std::path::Path,
    name: &str,
    text: &str,
) -> (serde_json::Value, Vec<LogRow>) {
    let f = dir.join(format!("{name}.toml"));
    std::fs::write(&f, text).unwrap();
    let out = dir.join(name);
    let o = gtt()
        .args(["fly", f.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(["--plant", "kinematic", "--no-figures"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let s =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rows = read_rows(&out.join("log.csv"))
        .unwrap()
        .map(Result::unwrap)
        .collect();
    (s, rows)
}

#[test]
fn camera_gimbal_angles_in_a_steady_orbit_are_the_closed_form() {
    let dir = TempDir::new("camera-orbit");
    let (s, rows) = fly_kinematic(dir.path(), "orbit", &orbit_script(""));
    // The closed form holds for an exact circle; what is left is the
    // orbit's residual course error, largest at the window's start. Measured
    // 2026-12-17 (`gtt fly` of orbit_script("") --plant kinematic, the log
    // from 200 s): pan within 0.002° of −90°, tilt within 5e-6° of the
    // closed form, the target within 1.2e-4 px of the centre. Bounds: pan
    // 0.1° (50× the measurement), tilt 0.01° (and pixel 1 px: one pixel,
    // the image's own resolution), tightened from 1°, 0.2° and 10 px.
    let sc = parse_str(&orbit_script(""), std::path::Path::new("orbit.toml")).unwrap();
    let cam = sc.camera.as_ref().unwrap();
    let centre = (
        f64::from(cam.width_px) / 2.0,
        f64::from(cam.height_px) / 2.0,
    );
    let mut checked = 0;
    for r in rows.iter().filter(|r| r.t_s >= 200.0) {
        let d = (r.uav_n_m - r.target_n_m).hypot(r.uav_e_m - r.target_e_m);
        let tilt = (r.alt_m / d).atan() - r.bank_rad.abs();
        let (pan_got, tilt_got) = (r.cam_pan_rad.unwrap(), r.cam_tilt_rad.unwrap());
        assert!(r.bank_rad < 0.0, "a ccw orbit banks left");
        assert!(
            (pan_got.to_degrees() + 90.0).abs() < 0.1,
            "t {}: pan {:.2} deg",
            r.t_s,
            pan_got.to_degrees()
        );
        assert!(
            (tilt_got - tilt).abs().to_degrees() < 0.01,
            "t {}: tilt {:.3} deg, closed form {:.3} deg",
            r.t_s,
            tilt_got.to_degrees(),
            tilt.to_degrees()
        );
        let (u, v) = (r.cam_u_px.unwrap(), r.cam_v_px.unwrap());
        assert!(
            (u - centre.0).hypot(v - centre.1) < 1.0,
            "pixel ({u:.1}, {v:.1})"
        );
        checked += 1;
    }
    // Every logged row from 200 s to the end, both ends included: read
    // from the script (was `> 900`).
    let expected = ((sc.duration_s - 200.0) * sc.log_rate_hz).round() as usize + 1;
    assert_eq!(checked, expected, "{checked} rows from 200 s");
    assert!(exactly(
        num(&s, "camera.after_convergence.in_view_fraction"),
        1.0
    ));
    assert!(exactly(
        num(&s, "camera.after_convergence.gimbal_limit_fraction"),
        0.0
    ));
}

/// A gimbal that pans only ±30° cannot look abeam: in the steady orbit
/// the target (90° to the left) is outside its travel, reported at the
/// limit and out of view in every frame.
#[test]
fn camera_reports_a_target_outside_the_gimbal_s_travel_out_of_view() {
    let dir = TempDir::new("camera-travel");
    let (s, rows) = fly_kinematic(
        dir.path(),
        "narrow",
        &orbit_script("[camera.gimbal]\npan_travel_deg = 30"),
    );
    assert!(exactly(
        num(&s, "camera.after_convergence.in_view_fraction"),
        0.0
    ));
    assert!(exactly(
        num(&s, "camera.after_convergence.gimbal_limit_fraction"),
        1.0
    ));
    let late: Vec<&LogRow> = rows.iter().filter(|r| r.t_s >= 200.0).collect();
    assert!(late.iter().all(|r| r.cam_in_view == Some(0)));
    assert!(
        late.iter()
            .all(|r| (r.cam_pan_rad.unwrap().to_degrees() + 30.0).abs() < 1e-6),
        "held at the −30° stop"
    );
}

/// A detector that finds the target in half the frames that show it
/// sends half the detections (within 4σ of the binomial), and the frames
/// still count as in view.
#[test]
fn camera_detector_misses_frames_at_its_stated_rate() {
    let dir = TempDir::new("camera-pd");
    let (s, _) = fly_kinematic(
        dir.path(),
        "half",
        &orbit_script("").replace("[camera]\n", "[camera]\ndetection_probability = 0.5\n"),
    );
    let frames = count(&s, "camera.whole_run.frames") as f64;
    let sent = count(&s, "camera.detections_sent") as f64;
    let sigma = (frames * 0.25).sqrt();
    assert!(
        (sent - 0.5 * frames).abs() < 4.0 * sigma,
        "{sent} detections of {frames} frames"
    );
    assert!(exactly(
        num(&s, "camera.after_convergence.in_view_fraction"),
        1.0
    ));
}

/// Same script and seed, the same camera, bit for bit; another seed,
/// other navigation and pixel noise.
#[test]
fn camera_is_deterministic_for_a_seed() {
    let dir = TempDir::new("camera-seed");
    let noisy = orbit_script("")
        .replace("attitude_noise_deg = 0", "attitude_noise_deg = 0.5")
        .replace("pixel_noise_px = 0", "pixel_noise_px = 1");
    let log = |name: &str, text: &str| {
        fly_kinematic(dir.path(), name, text);
        std::fs::read(dir.path().join(name).join("log.csv")).unwrap()
    };
    let (a, b) = (log("a", &noisy), log("b", &noisy));
    let c = log("c", &noisy.replace("seed = 3", "seed = 4"));
    assert!(a == b, "same seed, different camera logs");
    assert!(a != c, "another seed must change the noise");
}

/// A sweep of camera scripts merges the camera's figures with the
/// tracking's: a gimbal panning ±30° sees nothing of the orbit's target,
/// one panning ±180° sees all of it.
#[test]
fn sweep_merges_the_camera_s_figures() {
    let dir = TempDir::new("camera-sweep");
    std::fs::write(dir.path().join("base.toml"), orbit_script("")).unwrap();
    let sweep = dir.path().join("travel.toml");
    std::fs::write(
        &sweep,
        "base = \"base.toml\"\nplant = \"kinematic\"\ndesign = \"grid\"\n\
         [[parameter]]\nfield = \"camera.gimbal.pan_travel_deg\"\nvalues = [30.0, 180.0]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    for args in [
        vec![
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["sweep", "merge", out.to_str().unwrap()],
    ] {
        let o = gtt().args(&args).output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    let mut r = csv::Reader::from_path(out.join("merged.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no {name} in {header:?}"))
    };
    let (travel, in_view) = (
        col("camera.gimbal.pan_travel_deg"),
        col("camera.after_settling.in_view_fraction"),
    );
    let mut seen: Vec<(f64, f64)> = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            (rec[travel].parse().unwrap(), rec[in_view].parse().unwrap())
        })
        .collect();
    seen.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(seen.len(), 2);
    assert!(
        exactly(seen[0].1, 0.0) && exactly(seen[1].1, 1.0),
        "{seen:?}"
    );
}

#[test]
fn camera_sections_out_of_range_get_located_errors() {
    let base = orbit_script("");
    let file = std::path::Path::new("/scripts/cam.toml");
    let cases: [(&str, &str, &str, &str); 6] = [
        (
            "[camera]\n",
            "[camera]\nhfov_deg = 0\n",
            "camera.hfov_deg",
            "[1, 150]",
        ),
        (
            "[camera.navigation]\n",
            "[camera.gimbal]\ntilt_min_deg = 40\ntilt_max_deg = 20\n[camera.navigation]\n",
            "camera.gimbal.tilt_max_deg",
            "at least tilt_min_deg",
        ),
        (
            "[camera]\n",
            "[camera]\nwidth_px = 4\n",
            "camera.width_px",
            "[16, 16384]",
        ),
        (
            "kind = \"truth\"\n",
            "kind = \"truth\"\nsource = \"camera\"\n",
            "target.estimator.kind",
            "kind = \"imm\" or \"kalman\"",
        ),
        (
            "kind = \"truth\"\n",
            "kind = \"kalman\"\nsource = \"fused\"\n",
            "",
            "",
        ),
        (
            "kind = \"truth\"\n",
            "kind = \"imm\"\nsource = \"camera\"\n",
            "",
            "",
        ),
    ];
    for (from, to, field, allowed) in cases {
        let t = base.replacen(from, to, 1);
        assert_ne!(t, base);
        if field.is_empty() {
            parse_str(&t, file).unwrap_or_else(|e| panic!("{e}"));
            continue;
        }
        let err = parse_str(&t, file).unwrap_err();
        let LoadError::Invalid { errors, .. } = &err else {
            panic!("{err}")
        };
        let e = errors
            .iter()
            .find(|e| e.field == field)
            .unwrap_or_else(|| panic!("no error at {field}: {err}"));
        assert!(e.line > 1 && e.message.contains(allowed), "{err}");
        assert!(err.to_string().contains("cam.toml:"), "{err}");
    }
    // A camera source without a camera.
    let no_camera = base
        .split("[camera]")
        .next()
        .unwrap()
        .replace("kind = \"truth\"", "kind = \"kalman\"\nsource = \"camera\"");
    let err = parse_str(&no_camera, file).unwrap_err().to_string();
    assert!(
        err.contains("target.estimator.source") && err.contains("add a [camera] section"),
        "{err}"
    );
}

/// A frame rate the plant's step cannot keep is refused before the
/// flight, naming the field and the rates it can.
#[test]
fn camera_frame_rate_off_the_plant_s_grid_is_refused() {
    let dir = TempDir::new("camera-rate");
    let f = dir.path().join("rate.toml");
    std::fs::write(
        &f,
        orbit_script("").replace("[camera]\n", "[camera]\nframe_rate_hz = 7\n"),
    )
    .unwrap();
    let o = gtt()
        .args(["fly", f.to_str().unwrap(), "--out"])
        .arg(dir.path().join("out"))
        .args(["--plant", "kinematic", "--no-figures"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("rate.toml:") && e.contains("camera.frame_rate_hz`: = 7 Hz: must divide"),
        "{e}"
    );
}
