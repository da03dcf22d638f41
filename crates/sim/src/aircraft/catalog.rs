//! Where a model a script names (`[aircraft] model = "antex_x02"`) is
//! found, so that an installed gtt flies from any folder: in order,
//!
//! 1. a folder of that name beside the script (`<script's folder>/<name>/`
//!    with its `gtt.toml`);
//! 2. each folder of `GTT_AIRCRAFT_PATH` (absolute folders separated by
//!    `:`, as `PATH`), `<entry>/<name>/`;
//! 3. the models built into gtt: the repository's `aircraft/` at build time
//!    (`build.rs`), so `cargo install --path crates/cli` needs no checkout
//!    to fly them.
//!
//! The first found is flown. A folder found in 1 or 2 must be one no other
//! user can change ([`crate::trust`]: this user's or root's, writable by
//! nobody else, under folders no other user can replace it in), and every
//! `GTT_AIRCRAFT_PATH` entry searched must be such a folder: on a shared
//! machine a model planted in someone's search path would be flown (and
//! its adaptor trusted) as theirs. Anything else is refused, naming the
//! folder and what is wrong, never skipped. A model named by its folder's
//! path (`model = "./my_uav"`) is that folder, as written.

use std::fmt;
use std::path::{Path, PathBuf};

use super::adaptor::FILE_NAME;

/// The environment variable of the search path.
pub const SEARCH_PATH_VAR: &str = "GTT_AIRCRAFT_PATH";

/// A model folder built into gtt: every file, by its path in the folder.
#[derive(Debug, PartialEq, Eq)]
pub struct Bundle {
    /// The model's name (its folder's).
    pub name: &'static str,
    /// Every file: path relative to the folder (`/`-separated), bytes.
    pub files: &'static [(&'static str, &'static [u8])],
}

impl Bundle {
    /// The file `rel` of the folder, if it has one.
    pub fn file(&self, rel: &str) -> Option<&'static [u8]> {
        self.files.iter().find(|(p, _)| *p == rel).map(|(_, b)| *b)
    }

    /// Where the model is said to be: not a folder on disk, a name for
    /// messages and reports.
    pub fn label(&self) -> PathBuf {
        PathBuf::from(format!("(built into gtt)/aircraft/{}", self.name))
    }
}

/// The models built into this gtt, by name.
pub static BUNDLED: &[Bundle] = include!(concat!(env!("OUT_DIR"), "/bundled_aircraft.rs"));

/// Where a model was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// Named by its folder's path.
    Path,
    /// A folder beside the script.
    ScriptFolder,
    /// A folder of `GTT_AIRCRAFT_PATH`.
    SearchPath,
    /// Built into gtt.
    Bundled,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Origin::Path => "path",
            Origin::ScriptFolder => "script folder",
            Origin::SearchPath => SEARCH_PATH_VAR,
            Origin::Bundled => "bundled",
        })
    }
}

/// A model found: where from, and its folder (or the bundle's label).
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The model's name.
    pub name: String,
    /// Where it was found.
    pub origin: Origin,
    /// Its folder (a bundle's [`Bundle::label`]).
    pub dir: PathBuf,
    /// The bundle, for a model built into gtt.
    pub bundle: Option<&'static Bundle>,
}

/// Why a named model cannot be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FindError {
    /// A folder on the way is one another user could change.
    #[error(
        "{place}: {} {problem}; another user could put a model there that gtt would fly as \
         yours: make it yours and private (chmod go-w), or keep models elsewhere",
        dir.display()
    )]
    Refused {
        /// Which place (`the script's folder`, `GTT_AIRCRAFT_PATH entry`).
        place: String,
        /// The folder at fault.
        dir: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
    /// A `GTT_AIRCRAFT_PATH` entry that is not an absolute folder.
    #[error(
        "{SEARCH_PATH_VAR} entry {entry:?} is relative: give absolute folders, separated by ':'"
    )]
    Relative {
        /// The entry.
        entry: String,
    },
    /// No place has the model.
    #[error("{}", not_found(name, searched, available))]
    NotFound {
        /// The name asked for.
        name: String,
        /// The places looked in, in order.
        searched: Vec<String>,
        /// Every model found there: name and origin.
        available: Vec<(String, Origin)>,
    },
}

fn not_found(name: &str, searched: &[String], available: &[(String, Origin)]) -> String {
    let names: Vec<String> = available
        .iter()
        .map(|(n, o)| format!("{n} ({o})"))
        .collect();
    let mut s = format!(
        "no model {name:?} (looked in {}); the models there: {}",
        searched.join(", "),
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    );
    s.push_str(&crate::located::suggest::did_you_mean(
        name,
        available.iter().map(|(n, _)| n.as_str()),
        crate::located::suggest::Quote::Value,
    ));
    s
}

/// A place models are looked for in.
#[derive(Debug, Clone, PartialEq)]
enum Place {
    /// A folder holding model folders.
    Folder(Origin, PathBuf),
    /// The models built into gtt.
    Bundled,
}

impl Place {
    fn describe(&self) -> String {
        match self {
            Place::Folder(Origin::ScriptFolder, d) => {
                format!("the script's folder {}", d.display())
            }
            Place::Folder(_, d) => format!("{SEARCH_PATH_VAR} entry {}", d.display()),
            Place::Bundled => "the models built into gtt".into(),
        }
    }
}

/// The places, in order: the script's folder (if any), then each
/// `GTT_AIRCRAFT_PATH` entry, then the bundled models.
fn places(script_dir: Option<&Path>) -> Result<Vec<Place>, FindError> {
    let mut v = Vec::new();
    if let Some(d) = script_dir {
        let d = if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        };
        v.push(Place::Folder(Origin::ScriptFolder, d.to_owned()));
    }
    if let Some(path) = std::env::var_os(SEARCH_PATH_VAR) {
        for entry in std::env::split_paths(&path) {
            if entry.as_os_str().is_empty() {
                continue;
            }
            if !entry.is_absolute() {
                return Err(FindError::Relative {
                    entry: entry.display().to_string(),
                });
            }
            v.push(Place::Folder(Origin::SearchPath, entry));
        }
    }
    v.push(Place::Bundled);
    Ok(v)
}

/// A refusal of `dir`, searched as `place`, if another user could change it.
fn refuse(place: &Place, dir: &Path) -> Result<(), FindError> {
    match crate::trust::untrusted(dir) {
        None => Ok(()),
        Some((at, problem)) => Err(FindError::Refused {
            place: place.describe(),
            dir: at,
            problem,
        }),
    }
}

/// The model `name` in `place`, if it is there (checked as the module
/// docs say).
fn look(place: &Place, name: &str) -> Result<Option<Found>, FindError> {
    match place {
        Place::Bundled => Ok(BUNDLED.iter().find(|b| b.name == name).map(|b| Found {
            name: name.to_owned(),
            origin: Origin::Bundled,
            dir: b.label(),
            bundle: Some(b),
        })),
        Place::Folder(origin, dir) => {
            if *origin == Origin::SearchPath && dir.exists() {
                refuse(place, dir)?;
            }
            let model = dir.join(name);
            if !model.join(FILE_NAME).exists() {
                return Ok(None);
            }
            refuse(place, &model)?;
            Ok(Some(Found {
                name: name.to_owned(),
                origin: *origin,
                dir: model.canonicalize().unwrap_or(model),
                bundle: None,
            }))
        }
    }
}

/// Finds the model `name` for a script in `script_dir` (`None`: no script,
/// as `gtt aircraft check NAME`), as the module docs say.
pub fn find(name: &str, script_dir: Option<&Path>) -> Result<Found, FindError> {
    let places = places(script_dir)?;
    // A name with a separator or a leading '.' is a path, never looked up.
    if crate::paths::name_issue(name).is_none() {
        for p in &places {
            if let Some(f) = look(p, name)? {
                return Ok(f);
            }
        }
    }
    let available = list_in(&places)
        .into_iter()
        .filter_map(|e| e.ok())
        .map(|f| (f.name, f.origin))
        .collect();
    Err(FindError::NotFound {
        name: name.to_owned(),
        searched: places.iter().map(Place::describe).collect(),
        available,
    })
}

/// Every model of every place, in search order (a name found twice: the
/// first is the one flown), and each place refused.
pub fn list(script_dir: Option<&Path>) -> Result<Vec<Result<Found, FindError>>, FindError> {
    Ok(list_in(&places(script_dir)?))
}

fn list_in(places: &[Place]) -> Vec<Result<Found, FindError>> {
    let mut v = Vec::new();
    for p in places {
        match p {
            Place::Bundled => v.extend(BUNDLED.iter().filter_map(|b| look(p, b.name).transpose())),
            Place::Folder(origin, dir) => {
                // An entry refused: none of its folders is listed.
                if *origin == Origin::SearchPath
                    && dir.exists()
                    && let Err(e) = refuse(p, dir)
                {
                    v.push(Err(e));
                    continue;
                }
                let mut names: Vec<String> = std::fs::read_dir(dir)
                    .map(|d| {
                        d.flatten()
                            .map(|e| e.file_name().to_string_lossy().into_owned())
                            .filter(|n| crate::paths::name_issue(n).is_none())
                            .collect()
                    })
                    .unwrap_or_default();
                names.sort();
                v.extend(names.iter().filter_map(|n| look(p, n).transpose()));
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn the_shipped_models_are_built_in_with_their_adaptors() {
        let names: Vec<&str> = BUNDLED.iter().map(|b| b.name).collect();
        assert!(
            names.contains(&"antex_x02") && names.contains(&"c172x"),
            "{names:?}"
        );
        let antex = BUNDLED.iter().find(|b| b.name == "antex_x02").unwrap();
        for f in ["gtt.toml", "antex_x02.xml", "Systems/piccolo_autopilot.xml"] {
            assert!(antex.file(f).is_some_and(|b| !b.is_empty()), "{f}");
        }
        // The bytes are the repository's, byte for byte.
        let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../aircraft/antex_x02");
        for (rel, bytes) in antex.files {
            assert_eq!(std::fs::read(repo.join(rel)).unwrap(), *bytes, "{rel}");
        }
    }

    #[test]
    fn a_wrong_name_lists_the_models_and_suggests_one() {
        let e = find("antex", None).unwrap_err().to_string();
        assert!(
            e.contains("no model \"antex\"")
                && e.contains("antex_x02 (bundled)")
                && e.contains("c172x (bundled)")
                && e.contains("(did you mean \"antex_x02\"?)"),
            "{e}"
        );
    }
}
