//! What the sim crate's whole-loop tests share: a repository script,
//! edited, flown to its end on the kinematic plant.

use std::path::{Path, PathBuf};

use gtt_sim::aircraft::plant::KinematicPlant;
use gtt_sim::records::log::NullLog;
use gtt_sim::records::summary::{ErrorStats, Summary};
use gtt_sim::runner::{RunOptions, Stop, run};
use gtt_sim::scenario::parse_str;

/// The repository's root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The errors after settling of `scripts/SCRIPT` with `edit` applied to
/// its TOML, flown kinematically to completion (a run that stops early
/// fails the test).
#[allow(dead_code)] // each test binary uses its own part of the support
pub fn fly_edited(script: &str, edit: impl FnOnce(&mut toml_edit::DocumentMut)) -> ErrorStats {
    fly_edited_summary(script, edit)
        .after_settling
        .expect("settled window")
}

/// The whole summary of `scripts/SCRIPT` with `edit` applied, flown as
/// [`fly_edited`] flies it.
pub fn fly_edited_summary(script: &str, edit: impl FnOnce(&mut toml_edit::DocumentMut)) -> Summary {
    let path = repo().join("scripts").join(script);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    edit(&mut doc);
    let s = parse_str(&doc.to_string(), &path).unwrap();
    let mut plant = KinematicPlant::new(&s);
    let report = run(
        &s,
        &mut plant,
        &mut NullLog::default(),
        RunOptions::default(),
    )
    .unwrap();
    assert!(matches!(report.stop, Stop::Completed), "{:?}", report.stop);
    report.summary
}
