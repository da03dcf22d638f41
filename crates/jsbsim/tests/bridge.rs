//! The bridge against the real pinned jsbsim: the stock c172p through a
//! root directory, property validation, errors, wind, several FDMs and
//! several processes.

#![allow(clippy::unwrap_used, missing_docs)]

use std::path::PathBuf;

use gtt_jsbsim::BridgeError;
use gtt_jsbsim::env::{EnvOptions, locate};
use gtt_jsbsim::fdm::{Fdm, FdmPaths, HealthProbe, InitialConditions, TrimMode};
use gtt_jsbsim::runtime::runtime;
use gtt_jsbsim::wind::{Turbulence, WindControl};

const KT: f64 = 1852.0 / 3600.0;

fn stock() -> FdmPaths {
    FdmPaths::standard(runtime().unwrap().stock_root_dir().unwrap())
}

/// A c172p at 3000 ft and 100 kt, heading north, engine running, before
/// run_ic.
fn c172p(engine_running: bool) -> Fdm {
    let mut fdm = Fdm::new(stock()).unwrap();
    fdm.load_model("c172p").unwrap();
    fdm.set_initial(&InitialConditions {
        latitude_rad: 38.83f64.to_radians(),
        longitude_rad: -9.34f64.to_radians(),
        terrain_elevation_m: 0.0,
        altitude_msl_m: 3000.0 * 0.3048,
        calibrated_airspeed_mps: 100.0 * KT,
        heading_rad: 0.0,
    })
    .unwrap();
    if engine_running {
        fdm.property("propulsion/set-running")
            .unwrap()
            .set(-1.0)
            .unwrap();
    }
    fdm.run_ic().unwrap();
    fdm.property("fcs/mixture-cmd-norm")
        .unwrap()
        .set(1.0)
        .unwrap();
    fdm.property("fcs/throttle-cmd-norm")
        .unwrap()
        .set(0.8)
        .unwrap();
    fdm
}

/// Trimmed (full trim), the c172p holds altitude and airspeed for 60 s
/// with the controls fixed. JSBSim's trim accepts residual accelerations of
/// order 1e-3 ft/s² per axis: over 60 s that is ½·3e-4·60² ≈ 0.5 m of
/// altitude and 0.02 m/s of speed, plus the phugoid the residual excites
/// (period ≈ 30 s, its amplitude a few times the residual). Bounds: 3 m and
/// 0.5 m/s. (Measured: 0.09 m and 0.004 m/s.)
#[test]
fn c172p_trims_and_holds_straight_and_level_for_60_s() {
    let fdm = c172p(true);
    fdm.trim(TrimMode::Full).unwrap();
    let h = fdm.property("position/h-sl-ft").unwrap();
    let v = fdm.property("velocities/vc-kts").unwrap();
    let (h0, v0) = (h.get().unwrap(), v.get().unwrap());
    assert!((h0 - 914.4).abs() < 1.0, "trimmed at {h0} m");
    assert!((v0 - 100.0 * KT).abs() < 0.5, "trimmed at {v0} m/s");
    let dt = fdm.dt().unwrap();
    let steps = (60.0 / dt).round() as u32;
    fdm.step(steps).unwrap();
    assert!((fdm.sim_time() - 60.0).abs() < dt, "t = {}", fdm.sim_time());
    let (h1, v1) = (h.get().unwrap(), v.get().unwrap());
    assert!((h1 - h0).abs() < 3.0, "altitude drifted {:.2} m", h1 - h0);
    assert!((v1 - v0).abs() < 0.5, "airspeed drifted {:.3} m/s", v1 - v0);
    fdm.check_health(&HealthProbe::new(&fdm).unwrap()).unwrap();
}

#[test]
fn a_misspelt_property_is_an_error_naming_the_nearest() {
    let fdm = c172p(false);
    let err = match fdm.property("position/h-sl-fft") {
        Err(e) => e,
        Ok(_) => panic!("a misspelt property was accepted"),
    };
    let msg = err.to_string();
    assert!(matches!(err, BridgeError::UnknownProperty { .. }), "{msg}");
    assert!(
        msg.contains("`position/h-sl-fft`") && msg.contains("position/h-sl-ft"),
        "{msg}"
    );
    assert!(msg.contains("c172p"), "{msg}");
}

#[test]
fn a_missing_model_names_the_paths_tried() {
    let paths = stock();
    let mut fdm = Fdm::new(paths.clone()).unwrap();
    let err = fdm.load_model("no_such_plane").unwrap_err();
    let msg = err.to_string();
    let expected = paths
        .root_dir
        .join("aircraft/no_such_plane/no_such_plane.xml");
    assert!(msg.contains(&expected.display().to_string()), "{msg}");
    assert!(matches!(
        fdm.property("position/h-sl-ft"),
        Err(BridgeError::NoModel)
    ));
}

#[test]
fn a_python_exception_brings_its_traceback() {
    let missing = PathBuf::from("/nonexistent/jsbsim-root");
    let err = match Fdm::new(FdmPaths::standard(&missing)) {
        Err(e) => e,
        Ok(_) => panic!("created an FDM in a missing folder"),
    };
    let BridgeError::Python {
        kind,
        message,
        traceback,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(kind, "FileNotFoundError");
    assert!(message.contains("/nonexistent/jsbsim-root"), "{message}");
    assert!(
        traceback.contains("gtt_bridge.py") && traceback.contains("make_fdm"),
        "{traceback}"
    );
    assert!(err.to_string().contains("Traceback"), "{err}");
}

#[test]
fn a_failed_trim_is_a_typed_error() {
    // Engine off at 100 kt: no thrust to balance drag, the full trim fails.
    let fdm = c172p(false);
    let err = fdm.trim(TrimMode::Full).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, BridgeError::TrimFailed { mode: "full", .. }),
        "{msg}"
    );
    assert!(msg.contains("Trim Failed"), "{msg}");
}

#[test]
fn an_environment_without_jsbsim_and_the_opt_out_give_the_command_to_run() {
    let dir = std::env::temp_dir().join(format!("gtt-noenv-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A real, empty venv of the embedded Python.
    let mut opts = EnvOptions::from_env();
    let venv = dir.join("empty-venv");
    let status = std::process::Command::new(&opts.python)
        .arg("-m")
        .arg("venv")
        .arg("--without-pip")
        .arg(&venv)
        .status()
        .unwrap();
    assert!(status.success());
    opts.explicit = None;
    opts.virtual_env = Some(venv.clone());
    opts.project_dir = dir.clone();
    opts.data_home = Ok(dir.join("data"));
    opts.provision = false;
    let msg = locate(&opts).unwrap_err().to_string();
    assert!(
        msg.contains(&format!("{} has no jsbsim", venv.display())),
        "{msg}"
    );
    assert!(msg.contains("GTT_NO_PROVISION"), "{msg}");
    assert!(
        msg.contains(&format!(
            "-m venv {}",
            dir.join("data/gtt/venv-jsbsim-1.3.3").display()
        )),
        "{msg}"
    );
    assert!(
        msg.contains("pip install --require-hashes --only-binary=:all:")
            && msg.contains("-r ")
            && msg.contains("requirements-jsbsim.txt"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn several_fdms_one_after_another() {
    for k in 0..3 {
        let fdm = c172p(true);
        fdm.trim(TrimMode::Longitudinal).unwrap();
        fdm.step(120 + k).unwrap();
        let t = fdm.sim_time();
        assert!(
            (t - f64::from(120 + k) * fdm.dt().unwrap()).abs() < 1e-9,
            "FDM {k}: t = {t}"
        );
        fdm.reset().unwrap();
        assert!(fdm.sim_time().abs() < 1e-12);
    }
}

#[test]
fn steady_wind_and_turbulence_reach_jsbsim() {
    let fdm = c172p(true);
    fdm.trim(TrimMode::Full).unwrap();
    let wind = WindControl::new(&fdm).unwrap();
    wind.set_steady([5.0, -3.0, 0.0]).unwrap();
    fdm.step(10).unwrap();
    let total_n = fdm.property("atmosphere/total-wind-north-fps").unwrap();
    let total_e = fdm.property("atmosphere/total-wind-east-fps").unwrap();
    assert!((total_n.get().unwrap() - 5.0).abs() < 1e-9);
    assert!((total_e.get().unwrap() + 3.0).abs() < 1e-9);
    let [n, e, _] = wind.steady().unwrap();
    assert!((n - 5.0).abs() < 1e-12 && (e + 3.0).abs() < 1e-12);
    // Light turbulence (index 3, 8 m/s at 20 ft): the total wind departs
    // from the steady one.
    wind.set_turbulence(Some(Turbulence {
        severity: 3,
        wind_at_20ft_mps: 8.0,
        seed: 7,
    }))
    .unwrap();
    let mut max_dev: f64 = 0.0;
    for _ in 0..60 {
        fdm.step(12).unwrap();
        max_dev = max_dev.max((total_n.get().unwrap() - 5.0).abs());
    }
    assert!(max_dev > 0.2, "turbulence had no effect: {max_dev} m/s");
    wind.set_turbulence(None).unwrap();
}

/// The child of `processes_in_parallel`: one trimmed c172p for 10 s.
#[test]
#[ignore = "run by processes_in_parallel"]
fn child_flight() {
    let fdm = c172p(true);
    fdm.trim(TrimMode::Full).unwrap();
    fdm.step((10.0 / fdm.dt().unwrap()).round() as u32).unwrap();
    assert!((fdm.sim_time() - 10.0).abs() < 0.01);
}

#[test]
fn processes_in_parallel() {
    let exe = std::env::current_exe().unwrap();
    let children: Vec<_> = (0..3)
        .map(|_| {
            std::process::Command::new(&exe)
                .args([
                    "--ignored",
                    "--exact",
                    "child_flight",
                    "--test-threads",
                    "1",
                ])
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success() && out.contains("1 passed"),
            "{out}\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
