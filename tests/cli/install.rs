//! An installed gtt works from any folder: the binary copied out of the
//! build (as `cargo install` copies it) and run in a temporary folder
//! outside the repository, with the checkout hidden where the test can
//! hide it (as root, a private mount namespace lays an empty tmpfs over the
//! repository, so nothing there can be read), flies a script copied there
//! and lists its models; and the folders it finds models in by name are
//! held to the model cache's trust rules (tests/cli/model_cache.rs).

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::{TempDir, copy_dir, repo, script, stderr, stdout};

/// A gtt installed into `dir/bin`, with a home and a working folder of its
/// own, all outside the repository.
struct Installed {
    dir: TempDir,
}

impl Installed {
    fn new(tag: &str) -> Self {
        let dir = TempDir::new(tag);
        for sub in ["bin", "home", "work"] {
            std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        }
        std::fs::copy(env!("CARGO_BIN_EXE_gtt"), dir.path().join("bin/gtt")).unwrap();
        assert!(
            !dir.path().starts_with(repo()),
            "the test folder is in the repository"
        );
        Self { dir }
    }

    fn path(&self, sub: &str) -> PathBuf {
        self.dir.path().join(sub)
    }

    /// Whether the repository can be hidden: root, and `unshare` there.
    fn can_hide() -> bool {
        euid_is_root()
            && Command::new("unshare")
                .args(["-m", "true"])
                .status()
                .is_ok_and(|s| s.success())
    }

    /// `gtt ARGS` run in `work`, with only the environment a user's shell
    /// would give it (no variable of the build or of the other tests), the
    /// repository hidden if it can be, and `envs` set.
    fn run(&self, args: &[&str], envs: &[(&str, &Path)]) -> Output {
        let bin = self.path("bin/gtt");
        let mut c = if Self::can_hide() {
            let mut c = Command::new("unshare");
            c.args(["-m", "--propagation", "private", "sh", "-c"])
                .arg("mount -t tmpfs gtt-hidden \"$0\" && exec \"$@\"")
                .arg(repo())
                .arg(&bin);
            c
        } else {
            eprintln!("note: the checkout stays visible (hiding it takes root and unshare)");
            Command::new(&bin)
        };
        c.args(args)
            .env_clear()
            .env("PATH", std::env::var_os("PATH").unwrap_or_default())
            .env("HOME", self.path("home"))
            .current_dir(self.path("work"));
        for (k, v) in envs {
            c.env(k, v);
        }
        c.output().unwrap()
    }
}

fn euid_is_root() -> bool {
    // The owner of a file this process makes is its effective user.
    let probe = std::env::temp_dir().join(format!("gtt-euid-{}", std::process::id()));
    std::fs::write(&probe, b"").unwrap();
    let uid = std::fs::metadata(&probe).unwrap().uid();
    let _ = std::fs::remove_file(&probe);
    uid == 0
}

/// The summary of the run in `dir`.
fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn an_installed_gtt_flies_and_lists_its_models_away_from_the_checkout() {
    let g = Installed::new("installed");
    std::fs::copy(
        script("paper_flight_test.toml"),
        g.path("work/paper_flight_test.toml"),
    )
    .unwrap();
    let o = g.run(
        &[
            "fly",
            "paper_flight_test.toml",
            "--plant",
            "kinematic",
            "--no-figures",
            "--out",
            "run",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&g.path("work/run"));
    assert_eq!(s["frame"]["model"], "antex_x02");
    assert!(s["after_convergence"]["y1_rms_m"].as_f64().unwrap() > 0.0);

    let o = g.run(&["aircraft", "list"], &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for model in ["antex_x02", "c172x"] {
        assert!(
            out.lines()
                .any(|l| l.starts_with(model) && l.contains("bundled")),
            "{out}"
        );
    }
    let here = repo().display().to_string();
    assert!(
        !out.contains(&here),
        "a model listed from the checkout: {out}"
    );

    // A wrong name: the models there are, and the nearest.
    let o = g.run(&["aircraft", "check", "antex"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("no model \"antex\"")
            && e.contains("antex_x02 (bundled)")
            && e.contains("c172x (bundled)")
            && e.contains("did you mean \"antex_x02\""),
        "{e}"
    );
}

/// Its Python environment is the user's, in the data folder: with nothing
/// to use and provisioning off, `gtt env` names the environment it would
/// make there and the lock (built into gtt) it would install, written in a
/// folder only the user can enter.
#[test]
fn an_installed_gtt_keeps_its_python_environment_in_the_data_folder() {
    let g = Installed::new("installed-env");
    let o = g.run(&["env"], &[("GTT_NO_PROVISION", Path::new("1"))]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let data = g.path("home/.local/share/gtt");
    assert!(
        e.contains(&format!(
            "-m venv {}",
            data.join("venv-jsbsim-1.3.3").display()
        )) && e.contains(&format!(
            "-r {}",
            data.join("requirements-jsbsim.txt").display()
        )),
        "{e}"
    );
    let lock = std::fs::read_to_string(data.join("requirements-jsbsim.txt")).unwrap();
    assert_eq!(
        lock,
        std::fs::read_to_string(repo().join("requirements-jsbsim.txt")).unwrap()
    );
    assert_eq!(std::fs::metadata(&data).unwrap().mode() & 0o777, 0o700);
    // XDG_DATA_HOME, when set, is where it goes.
    let xdg = g.path("xdg-data");
    let o = g.run(
        &["env"],
        &[
            ("GTT_NO_PROVISION", Path::new("1")),
            ("XDG_DATA_HOME", &xdg),
        ],
    );
    assert!(
        stderr(&o).contains(&xdg.join("gtt/venv-jsbsim-1.3.3").display().to_string()),
        "{}",
        stderr(&o)
    );
}

/// A copy of antex_x02 in `into` whose aileron travel is 21° instead of
/// 20°, which a kinematic flight's summary records.
fn antex_21(into: &Path) -> PathBuf {
    let model = into.join("antex_x02");
    copy_dir(&repo().join("aircraft/antex_x02"), &model);
    let adaptor = model.join("gtt.toml");
    let text = std::fs::read_to_string(&adaptor).unwrap();
    let shipped = "fcs/left-aileron-pos-rad\", travel_deg = 20,";
    assert!(text.contains(shipped), "the shipped aileron travel moved");
    std::fs::write(
        &adaptor,
        text.replace(shipped, "fcs/left-aileron-pos-rad\", travel_deg = 21,"),
    )
    .unwrap();
    model
}

/// The aileron travel a run's summary records, as written there.
fn aileron_travel(run: &Path) -> String {
    summary(run)["frame"]["surfaces"]["aileron"]["travel_deg"].to_string()
}

fn fly_args(out: &str) -> Vec<String> {
    ["fly", "paper_flight_test.toml", "--plant", "kinematic"]
        .into_iter()
        .chain(["--duration", "200", "--no-figures", "--force", "--out", out])
        .map(str::to_owned)
        .collect()
}

fn run_fly(g: &Installed, out: &str, envs: &[(&str, &Path)]) -> Output {
    let args = fly_args(out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    g.run(&args, envs)
}

/// The search order: beside the script, then GTT_AIRCRAFT_PATH, then the
/// built-in models; `gtt aircraft list` shows each and marks the shadowed.
#[test]
fn a_model_is_found_beside_the_script_then_in_the_search_path_then_built_in() {
    let g = Installed::new("search");
    std::fs::copy(
        script("paper_flight_test.toml"),
        g.path("work/paper_flight_test.toml"),
    )
    .unwrap();
    let o = run_fly(&g, "builtin", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(aileron_travel(&g.path("work/builtin")), "20.0");

    let models = g.path("models");
    antex_21(&models);
    let o = run_fly(&g, "searched", &[("GTT_AIRCRAFT_PATH", &models)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(aileron_travel(&g.path("work/searched")), "21.0");
    let o = g.run(&["aircraft", "list"], &[("GTT_AIRCRAFT_PATH", &models)]);
    let out = stdout(&o);
    let first = out.lines().find(|l| l.starts_with("antex_x02")).unwrap();
    assert!(
        first.contains("GTT_AIRCRAFT_PATH") && first.contains(&models.display().to_string()),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.starts_with("antex_x02") && l.contains("bundled") && l.contains("shadowed")),
        "{out}"
    );

    // Beside the script, it comes first; 22° there.
    let beside = antex_21(&g.path("work"));
    let text = std::fs::read_to_string(beside.join("gtt.toml")).unwrap();
    std::fs::write(
        beside.join("gtt.toml"),
        text.replace("travel_deg = 21,", "travel_deg = 22,"),
    )
    .unwrap();
    let o = run_fly(&g, "beside", &[("GTT_AIRCRAFT_PATH", &models)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(aileron_travel(&g.path("work/beside")), "22.0");
}

/// A GTT_AIRCRAFT_PATH entry another user could change (group-writable, or
/// as root one owned by another uid) is refused, naming it: exit 2, nothing
/// flown; and so is a relative entry.
#[test]
fn a_search_path_entry_another_user_could_change_is_refused() {
    let g = Installed::new("search-trust");
    std::fs::copy(
        script("paper_flight_test.toml"),
        g.path("work/paper_flight_test.toml"),
    )
    .unwrap();
    let models = g.path("models");
    antex_21(&models);
    std::fs::set_permissions(&models, std::fs::Permissions::from_mode(0o775)).unwrap();
    let o = run_fly(&g, "group", &[("GTT_AIRCRAFT_PATH", &models)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&format!("GTT_AIRCRAFT_PATH entry {}", models.display()))
            && e.contains("writable by other users (mode 775)"),
        "{e}"
    );
    assert!(!g.path("work/group/summary.json").exists());
    let o = g.run(&["aircraft", "list"], &[("GTT_AIRCRAFT_PATH", &models)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("writable by other users"),
        "{}",
        stderr(&o)
    );

    std::fs::set_permissions(&models, std::fs::Permissions::from_mode(0o755)).unwrap();
    if euid_is_root() {
        std::os::unix::fs::chown(&models, Some(65534), Some(65534)).unwrap();
        let o = run_fly(&g, "owner", &[("GTT_AIRCRAFT_PATH", &models)]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.contains(&models.display().to_string()) && e.contains("owned by uid 65534"),
            "{e}"
        );
        std::os::unix::fs::chown(&models, Some(0), Some(0)).unwrap();
    }
    // A model folder inside a good entry that others can write.
    let model = models.join("antex_x02");
    std::fs::set_permissions(&model, std::fs::Permissions::from_mode(0o777)).unwrap();
    let o = run_fly(&g, "model", &[("GTT_AIRCRAFT_PATH", &models)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&model.display().to_string()) && e.contains("mode 777"),
        "{e}"
    );

    let o = run_fly(
        &g,
        "relative",
        &[("GTT_AIRCRAFT_PATH", Path::new("models"))],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("GTT_AIRCRAFT_PATH entry \"models\" is relative"),
        "{e}"
    );
}
