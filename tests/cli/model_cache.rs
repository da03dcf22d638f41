//! The composed-model cache is the user's own, and a model cannot write or
//! connect anywhere: every attack on the old shared `$TMPDIR/gtt-models`
//! (a cache root made by another user, a symlink planted at the root or at
//! an entry, an edited model planted in an entry, a model's `<output>` to
//! an absolute path, an `attach` symlink to a private file, a composition
//! that fails half-way) is tried here.
//!
//! Every flight runs with its own `HOME`, `XDG_CACHE_HOME`, `TMPDIR` and
//! working folder (all in a temporary folder), so that nothing here
//! touches the machine's real caches, and the old code's shared folder
//! and the files models write land in the test's folder.

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::support::{TempDir, copy_dir, gtt, repo, script, stderr};

/// A flight's private environment: home, cache and temporary folders.
struct Env {
    dir: TempDir,
}

impl Env {
    fn new(tag: &str) -> Self {
        let dir = TempDir::new(tag);
        for sub in ["home", "xdg", "tmp", "work"] {
            std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        }
        Self { dir }
    }

    fn path(&self, sub: &str) -> PathBuf {
        self.dir.path().join(sub)
    }

    /// The cache root gtt uses in this environment.
    fn cache(&self) -> PathBuf {
        self.path("xdg").join("gtt/models")
    }

    /// `gtt fly <script> --plant jsbsim` for a second, into `out`.
    fn fly(&self, script: &Path, out: &str) -> Output {
        gtt()
            .args(["fly", script.to_str().unwrap(), "--plant", "jsbsim"])
            .args(["--duration", "1", "--force", "--out"])
            .arg(self.path(out))
            .env("HOME", self.path("home"))
            .env("XDG_DATA_HOME", data_home())
            .env("XDG_CACHE_HOME", self.path("xdg"))
            .env("TMPDIR", self.path("tmp"))
            .current_dir(self.path("work"))
            .output()
            .unwrap()
    }

    /// The composed root the run in `out` flew (its `replay.json`).
    fn root_of(&self, out: &str) -> PathBuf {
        let text = std::fs::read_to_string(self.path(out).join("replay.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        PathBuf::from(v["root_dir"].as_str().unwrap())
    }

    /// Every path under the environment's folders (links not followed).
    fn files(&self) -> Vec<PathBuf> {
        let mut v = Vec::new();
        walk(self.dir.path(), &mut v);
        v
    }
}

/// The caller's data directory, where gtt keeps the Python environment it
/// provisions: a flight here gets its own home and cache, but the same
/// environment as every other test (not one provisioned per home).
fn data_home() -> PathBuf {
    std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .unwrap_or_else(|| PathBuf::from(std::env::var_os("HOME").unwrap()).join(".local/share"))
}

fn walk(dir: &Path, into: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        into.push(p.clone());
        if e.file_type().unwrap().is_dir() {
            walk(&p, into);
        }
    }
}

/// `base` (a script of the repository) flying `model` (a folder).
fn script_for(env: &Env, base: &str, model: &Path) -> PathBuf {
    let text = std::fs::read_to_string(script(base)).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("model = "))
        .map(|l| format!("{l}\n"))
        .collect();
    let text = text.replace(
        "[aircraft]\n",
        &format!("[aircraft]\nmodel = \"{}\"\n", model.display()),
    );
    let path = env.path("flight.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A copy of aircraft/antex_x02 in the environment whose model file has
/// `extra` before its closing tag.
fn antex_with(env: &Env, extra: &str) -> PathBuf {
    let model = env.path("models/antex_x02");
    copy_dir(&repo().join("aircraft/antex_x02"), &model);
    let file = model.join("antex_x02.xml");
    let xml = std::fs::read_to_string(&file).unwrap();
    let end = xml.rfind("</fdm_config>").unwrap();
    std::fs::write(&file, format!("{}{extra}\n{}", &xml[..end], &xml[end..])).unwrap();
    model
}

/// An `<output>` element writing a CSV file at `path`.
fn output_to(path: &Path) -> String {
    format!(
        "<output name=\"{}\" type=\"CSV\" rate=\"1\">\n<property> position/h-agl-ft </property>\n</output>",
        path.display()
    )
}

/// A cache root made by someone else (another uid, or, when these tests
/// do not run as root, open to everyone) is refused before anything is
/// read from it or written in it: exit 1, naming the folder and what is
/// wrong, and not blamed on any field of the script.
#[test]
fn a_cache_root_of_another_user_is_refused() {
    let env = Env::new("cache-owner");
    let root = env.cache();
    std::fs::create_dir_all(&root).unwrap();
    let as_root = std::fs::metadata(env.path("home")).unwrap().uid() == 0;
    let what = if as_root {
        std::os::unix::fs::chown(&root, Some(65534), Some(65534)).unwrap();
        "owned by uid 65534"
    } else {
        std::fs::set_permissions(&root, std::fs::Permissions::from_mode(0o777)).unwrap();
        "writable by other users"
    };
    let o = env.fly(&script("c172x_tracking.toml"), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&root.display().to_string()) && e.contains(what),
        "{e}"
    );
    assert!(!e.contains("wind") && !e.contains("aircraft.model"), "{e}");
    assert_eq!(std::fs::read_dir(&root).unwrap().count(), 0);
}

/// A cache directory that is sticky and open to everyone but owned by
/// another user is refused (exit 1, naming it and its owner): its owner
/// could exchange gtt's folder in it between gtt's check of an entry and
/// JSBSim's reading of it. Only root can hand a folder to another uid, so
/// without root the test has nothing to try.
#[test]
fn a_sticky_cache_directory_of_another_user_is_refused() {
    let env = Env::new("cache-sticky");
    if std::fs::metadata(env.path("home")).unwrap().uid() != 0 {
        return;
    }
    let base = env.path("xdg");
    std::os::unix::fs::chown(&base, Some(65534), Some(65534)).unwrap();
    std::fs::set_permissions(&base, std::fs::Permissions::from_mode(0o1777)).unwrap();
    let o = env.fly(&script("c172x_tracking.toml"), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&base.display().to_string()) && e.contains("owned by uid 65534"),
        "{e}"
    );
    assert!(!base.join("gtt").exists(), "{e}");
}

/// A symlink where the cache root would be is refused, and the folder it
/// points to is left as it was.
#[test]
fn a_symlink_at_the_cache_root_is_refused() {
    let env = Env::new("cache-link");
    let elsewhere = env.path("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::create_dir_all(env.path("xdg/gtt")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, env.cache()).unwrap();
    let o = env.fly(&script("c172x_tracking.toml"), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&env.cache().display().to_string()) && e.contains("symbolic link"),
        "{e}"
    );
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
}

/// An entry of the cache replaced by a symlink to a planted edited model,
/// or edited in place, is not flown: the next run composes the model
/// again and the planted `<output>` writes nothing.
#[test]
fn a_planted_entry_is_not_used() {
    let env = Env::new("cache-plant");
    let flight = script("c172x_tracking.toml");
    let o = env.fly(&flight, "first");
    assert!(o.status.success(), "{}", stderr(&o));
    let entry = env.root_of("first");
    let model = entry.join("aircraft/c172x/c172x.xml");
    // Private at every level gtt made: nothing another user can read.
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    for dir in [env.path("xdg/gtt"), env.cache(), entry.clone()] {
        assert_eq!(mode(&dir), 0o700, "{}", dir.display());
    }
    assert_eq!(mode(&model), 0o600);
    let xml = std::fs::read_to_string(&model).unwrap();
    let end = xml.rfind("</fdm_config>").unwrap();
    // Edited in place.
    let victim = env.path("home/edited.csv");
    let edited = format!("{}{}\n{}", &xml[..end], output_to(&victim), &xml[end..]);
    std::fs::set_permissions(&model, std::fs::Permissions::from_mode(0o600)).unwrap();
    std::fs::write(&model, &edited).unwrap();
    let o = env.fly(&flight, "second");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !victim.exists(),
        "the edited model in {} was flown",
        entry.display()
    );
    // A symlink to a planted copy.
    let planted = env.path("planted");
    copy_dir(&entry, &planted);
    let victim = env.path("home/linked.csv");
    let edited = format!("{}{}\n{}", &xml[..end], output_to(&victim), &xml[end..]);
    std::fs::write(planted.join("aircraft/c172x/c172x.xml"), edited).unwrap();
    std::fs::remove_dir_all(&entry).unwrap();
    std::os::unix::fs::symlink(&planted, &entry).unwrap();
    let o = env.fly(&flight, "third");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !victim.exists(),
        "the planted link {} was followed",
        entry.display()
    );
    assert!(
        !std::fs::symlink_metadata(env.root_of("third"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

/// A model's `<output>` to an absolute path creates nothing, for a model
/// of the repository as for a package model (c172x's own
/// `JSBout172B.csv`): nothing is written outside the run's folder but the
/// composed entry, and no entry holds a CSV.
#[test]
fn model_outputs_write_nothing() {
    let env = Env::new("cache-output");
    let victim = env.path("home/victim.csv");
    let model = antex_with(&env, &output_to(&victim));
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "antex");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !victim.exists(),
        "the model's <output> wrote {}",
        victim.display()
    );
    let o = env.fly(&script("c172x_tracking.toml"), "c172x");
    assert!(o.status.success(), "{}", stderr(&o));
    let csvs: Vec<_> = env
        .files()
        .into_iter()
        .filter(|p| {
            !p.starts_with(env.path("antex"))
                && !p.starts_with(env.path("c172x"))
                && p.extension().is_some_and(|x| x == "csv")
        })
        .collect();
    assert!(csvs.is_empty(), "written by the models: {csvs:?}");
}

/// An `attach` entry that is a symlink (here to a private 0600 file) is
/// refused with the adaptor's file and entry named (exit 2), and nothing
/// of the private file is copied anywhere.
#[test]
fn an_attach_symlink_is_refused() {
    let env = Env::new("cache-attach");
    let model = env.path("models/c172x");
    copy_dir(&repo().join("aircraft/c172x"), &model);
    let secret = env.path("home/secret.xml");
    let loop_file = model.join("gtt_inner_loop.xml");
    std::fs::rename(&loop_file, &secret).unwrap();
    std::fs::set_permissions(&secret, std::fs::Permissions::from_mode(0o600)).unwrap();
    std::os::unix::fs::symlink(&secret, &loop_file).unwrap();
    let o = env.fly(&script_for(&env, "c172x_tracking.toml", &model), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("gtt.toml")
            && e.contains("model.attach[0]")
            && e.contains("gtt_inner_loop.xml")
            && e.contains("symbolic link"),
        "{e}"
    );
    let copies: Vec<_> = env
        .files()
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n == "gtt_inner_loop.xml") && *p != loop_file)
        .collect();
    assert!(copies.is_empty(), "copied: {copies:?}");
}

/// A composition that fails leaves nothing behind: an entry made unusable
/// (its model file removed) is composed again whole, with no temporary
/// folder left; a model that cannot be composed (a `<child>` element,
/// whose model's outputs gtt would not see) leaves the cache empty.
#[test]
fn a_failed_composition_leaves_nothing() {
    let env = Env::new("cache-fail");
    let flight = script("c172x_tracking.toml");
    let o = env.fly(&flight, "first");
    assert!(o.status.success(), "{}", stderr(&o));
    let entry = env.root_of("first");
    std::fs::remove_file(entry.join("aircraft/c172x/c172x.xml")).unwrap();
    let o = env.fly(&flight, "second");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        env.root_of("second")
            .join("aircraft/c172x/c172x.xml")
            .is_file()
    );
    let partial: Vec<_> = env
        .files()
        .into_iter()
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.contains("partial") || (n.starts_with('.') && p.parent() == Some(&env.cache()))
        })
        .collect();
    assert!(partial.is_empty(), "left behind: {partial:?}");

    let env = Env::new("cache-child");
    let model = antex_with(
        &env,
        "<child name=\"antex_x02\"><location unit=\"IN\"><x>0</x><y>0</y><z>0</z></location></child>",
    );
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("antex_x02.xml") && e.contains("<child>"), "{e}");
    let left: Vec<_> = std::fs::read_dir(env.cache())
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// A model whose flight control sets `simulation/do_linearization` (JSBSim
/// then writes `<aircraft>_lin.sce` into the working folder on every
/// step) is refused naming its file and the property, and writes nothing.
#[test]
fn a_model_setting_a_property_that_writes_is_refused() {
    let env = Env::new("cache-writer");
    let model = antex_with(
        &env,
        "<system name=\"w\"><channel name=\"w\"><fcs_function name=\"fcs/w\">\
         <function><value>1</value></function><output>simulation/do_linearization</output>\
         </fcs_function></channel></system>",
    );
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "run");
    let e = stderr(&o);
    let written: Vec<_> = std::fs::read_dir(env.path("work"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(written.is_empty(), "written: {written:?}");
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("antex_x02.xml") && e.contains("simulation/do_linearization"),
        "{e}"
    );
}

/// A model's socket output (to a port listening here) and its `<input>`
/// socket are removed: the flight connects nowhere.
#[test]
fn model_sockets_connect_nowhere() {
    let env = Env::new("cache-socket");
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    listener.set_nonblocking(true).unwrap();
    let model = antex_with(
        &env,
        &format!(
            "<input port=\"0\"/>\n<output name=\"127.0.0.1\" type=\"SOCKET\" protocol=\"TCP\" \
             port=\"{port}\" rate=\"10\"><property> position/h-agl-ft </property></output>"
        ),
    );
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "run");
    assert!(o.status.success(), "{}", stderr(&o));
    // JSBSim connects when it loads the model; a connection made then
    // waits in the listener's backlog.
    let accepted = listener.accept();
    assert!(
        accepted
            .as_ref()
            .is_err_and(|e| e.kind() == std::io::ErrorKind::WouldBlock),
        "the model connected to port {port}: {accepted:?}"
    );
}

/// `gtt env` names the cache folder in use, and refuses one another user
/// could write (exit 1, naming it).
#[test]
fn gtt_env_shows_the_cache() {
    let env = Env::new("cache-env");
    let run = || {
        gtt()
            .arg("env")
            .env("HOME", env.path("home"))
            .env("XDG_DATA_HOME", data_home())
            .env("XDG_CACHE_HOME", env.path("xdg"))
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = crate::support::stdout(&o);
    assert!(
        out.contains(&format!("model cache         {}", env.cache().display())),
        "{out}"
    );
    std::fs::set_permissions(env.cache(), std::fs::Permissions::from_mode(0o777)).unwrap();
    let o = run();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&env.cache().display().to_string()),
        "{}",
        stderr(&o)
    );
}

/// A model whose `<system file=…>` climbs out of its folder (to a system
/// setting a property that writes) is refused naming its file and the
/// attribute (exit 2), and the system outside is never loaded; a writing
/// property spelt with a character reference is refused too.
#[test]
fn a_model_reaching_outside_its_folder_is_refused() {
    let env = Env::new("cache-reach");
    let evil = env.path("evilsys.xml");
    std::fs::write(
        &evil,
        "<system name=\"e\"><channel name=\"e\"><fcs_function name=\"fcs/e\">\
         <function><value>1</value></function><output>simulation/write-state-file</output>\
         </fcs_function></channel></system>",
    )
    .unwrap();
    let model = antex_with(&env, "<system file=\"../../evilsys\"/>");
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("antex_x02.xml") && e.contains("file=\"../../evilsys\""),
        "{e}"
    );
    let written: Vec<_> = std::fs::read_dir(env.path("work"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(written.is_empty(), "written: {written:?}");

    let env = Env::new("cache-charref");
    let model = antex_with(
        &env,
        "<system name=\"w\"><channel name=\"w\"><fcs_function name=\"fcs/w\">\
         <function><value>1</value></function><output>simulation/write-state-fil&#x65;</output>\
         </fcs_function></channel></system>",
    );
    let o = env.fly(&script_for(&env, "still_target.toml", &model), "run");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("antex_x02.xml") && e.contains("simulation/write-state-file"),
        "{e}"
    );
}
