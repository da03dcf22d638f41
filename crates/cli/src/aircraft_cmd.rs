//! `gtt aircraft check MODEL`: a model's validation flights, for any
//! JSBSim model with an adaptor ([`gtt_jsbsim::validation`]); `gtt
//! aircraft list`: the models found by name, and where
//! ([`gtt_sim::aircraft::catalog`]).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gtt_jsbsim::validation::{Condition, Report, check as validate};
use gtt_sim::aircraft::adaptor::{Vehicle, is_model_path};
use gtt_sim::aircraft::catalog;

use crate::exit;

pub const HELP: &str =
    "The flights (each calm, in a 3 m/s wind, in light Milspec turbulence), started as
`gtt fly` starts the model: trim at the cruise airspeed; a slow deceleration to the stall; full
throttle to the maximum level speed; a bank step to the orbit bank; that orbit held 120 s; an
airspeed step. The model-specific bounds (cruise, stall and maximum speeds, trim ranges) come
from the [validation] section of the model's gtt.toml; the others are the check's own (see
aircraft/README.md). Exit codes: 0 every bound met, 1 a bound missed (each named), 2 bad input
(no such model, no [validation] section, a flight that cannot start).

MODEL is a name (`gtt aircraft list` shows them) or a model folder's path, as
`./my_models/my_uav` (with its gtt.toml).

Example:
  gtt aircraft check antex_x02 --out runs/antex_x02-check";

pub const LIST_HELP: &str = "A model named in a script (model = \"NAME\") is looked for, in order:
in a folder NAME beside the script; in each folder of GTT_AIRCRAFT_PATH (absolute folders
separated by ':'), as ENTRY/NAME; among the models built into gtt. The first found is flown.
A folder another user could change (not yours or root's, or writable by others, or under a
folder others can write that is not sticky) is refused, naming it. Lists every model found,
in that order, with where it comes from and its folder; a name found twice is flown from the
first, and the later ones are marked shadowed. Exit codes: 0 listed, 2 a folder refused or a
relative GTT_AIRCRAFT_PATH entry.

Examples:
  gtt aircraft list
  gtt aircraft list scripts/paper_flight_test.toml";

#[derive(clap::Subcommand)]
pub enum AircraftCommand {
    /// Fly MODEL's validation flights; print the table, write
    /// DIR/validation.md and DIR/validation.json; exit 1 naming each
    /// bound missed.
    #[command(after_help = HELP)]
    Check {
        /// A model: a name (`gtt aircraft list` shows them), or a model
        /// folder's path (with its gtt.toml).
        model: String,
        /// Output folder (default runs/aircraft-check-MODEL).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// List the models gtt finds by name, and where: beside SCRIPT (if
    /// given), in GTT_AIRCRAFT_PATH, built in.
    #[command(after_help = LIST_HELP)]
    List {
        /// A script: its folder is searched first, as when it is flown.
        script: Option<PathBuf>,
    },
}

/// Runs the subcommand; returns the exit code.
pub fn run(c: AircraftCommand) -> u8 {
    match c {
        AircraftCommand::Check { model, out } => check(&model, out.as_deref()),
        AircraftCommand::List { script } => list(script.as_deref()),
    }
}

/// Prints every model found (name, origin, folder); refused folders on
/// stderr, exit 2.
fn list(script: Option<&Path>) -> u8 {
    let dir = script.map(|s| s.parent().unwrap_or(Path::new("")));
    let found = match catalog::list(dir) {
        Ok(f) => f,
        Err(e) => return exit::error(e, exit::USAGE),
    };
    let mut seen = std::collections::BTreeSet::new();
    let mut refused = 0;
    outln!("{:<24}  {:<18}  folder", "model", "origin");
    for f in found {
        match f {
            Ok(f) => {
                let shadowed = if seen.insert(f.name.clone()) {
                    ""
                } else {
                    "  (shadowed: an earlier one is flown)"
                };
                outln!(
                    "{:<24}  {:<18}  {}{shadowed}",
                    f.name,
                    f.origin.to_string(),
                    f.dir.display()
                );
            }
            Err(e) => {
                refused += 1;
                eprintln!("refused: {e}");
            }
        }
    }
    if refused == 0 { exit::OK } else { exit::USAGE }
}

/// Runs the check and reports; returns the exit code.
fn check(model: &str, out: Option<&Path>) -> u8 {
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let resolved = if is_model_path(model) {
        Vehicle::resolve_from(model, &cwd)
    } else {
        Vehicle::resolve(model)
    };
    let vehicle = match resolved {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: model {model:?}: {e}");
            return exit::USAGE;
        }
    };
    let report = match validate(&vehicle) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return exit::USAGE;
        }
    };
    let out = out.map_or_else(
        || PathBuf::from(format!("runs/aircraft-check-{}", vehicle.model)),
        Path::to_path_buf,
    );
    outln!("{}", table(&report));
    if let Err(e) = write(&report, &vehicle, &out) {
        eprintln!("error: {}", gtt_sim::located::chain(e.as_ref()));
        return exit::FAILED;
    }
    let failed: Vec<_> = report.failed().collect();
    for c in &failed {
        eprintln!(
            "missed: {} ({}): {} not in {}",
            c.metric,
            c.condition.name(),
            c.value
                .map_or("never reached".into(), |v| format!("{v:.3}")),
            c.bound
        );
    }
    outln!(
        "{}: {} checks, {} missed; wrote {} and {}",
        report.model,
        report.checks.len(),
        failed.len(),
        out.join("validation.md").display(),
        out.join("validation.json").display()
    );
    if failed.is_empty() {
        exit::OK
    } else {
        exit::FAILED
    }
}

/// The table for a terminal: a row per check, a column per condition.
fn table(r: &Report) -> String {
    let rows = r.rows();
    let w = rows
        .iter()
        .map(|(m, _)| m.chars().count())
        .max()
        .unwrap_or(10);
    let mut s = format!("{:<w$}  {:<26}", "check", "bound");
    for c in Condition::ALL {
        s.push_str(&format!("  {:>22}", c.name()));
    }
    for (metric, bound) in rows {
        s.push_str(&format!("\n{metric:<w$}  {bound:<26}"));
        for c in Condition::ALL {
            let cell = match r.get(metric, c) {
                None => "–".to_owned(),
                Some(ch) => ch.cell("{} MISSED"),
            };
            s.push_str(&format!("  {cell:>22}"));
        }
    }
    s
}

fn write(r: &Report, v: &Vehicle, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    use gtt_lab::escape::markdown::{code, text};
    // The model's name and folders are the user's: text and code spans.
    let md = format!(
        "# Validation of {}\n\nModel folder {}, adaptor {}, jsbsim {}; flown by `gtt aircraft \
         check` (gtt {}).\n\n{}\n{} checks, {} missed.\n",
        text(&r.model),
        code(&v.dir.display().to_string()),
        code(&v.adaptor_path.display().to_string()),
        gtt_jsbsim::env::JSBSIM_VERSION,
        env!("CARGO_PKG_VERSION"),
        r.markdown(),
        r.checks.len(),
        r.failed().count()
    );
    gtt_sim::files::write_atomic(&out.join("validation.md"), md.as_bytes())?;
    let mut json = serde_json::to_string_pretty(r)?;
    json.push('\n');
    gtt_sim::files::write_atomic(&out.join("validation.json"), json.as_bytes())?;
    Ok(())
}
