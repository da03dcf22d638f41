//! A suite file: its cases and agreements, read and checked, and the
//! flights they make.

use gtt_sim::located::{Quote, did_you_mean};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use gtt_sim::field_path::FieldPath;
use gtt_sim::records::summary::Summary;
use serde::Deserialize;

use crate::error::{Context, Result};
use crate::pool::{Job, Outcome};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
/// A suite file read and checked: its cases, then its agreements.
pub struct Suite {
    #[serde(default)]
    pub(super) case: Vec<Case>,
    #[serde(default)]
    pub(super) agreement: Vec<Agreement>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Case {
    pub(super) name: String,
    pub(super) script: PathBuf,
    #[serde(default)]
    pub(super) plant: Option<String>,
    #[serde(default)]
    pub(super) duration_s: Option<f64>,
    /// Bounds that state what the aircraft and the law can do (derived,
    /// with their derivation in the suite's comments).
    #[serde(default, deserialize_with = "gtt_sim::located::exactly_map")]
    pub(super) physical: BTreeMap<String, [f64; 2]>,
    /// Bounds that guard against change (a measured figure plus a margin).
    /// `bounds` is the older name.
    #[serde(
        default,
        alias = "bounds",
        deserialize_with = "gtt_sim::located::exactly_map"
    )]
    pub(super) regression: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    pub(super) golden: Option<GoldenRef>,
}

/// The two kinds of bound, as suites, reports and JUnit name them.
pub(super) const BOUND_KINDS: [&str; 2] = ["physical", "regression"];
impl Case {
    /// The bounds of each kind, physical first.
    pub(super) fn bounds(&self) -> [(&'static str, &BTreeMap<String, [f64; 2]>); 2] {
        [
            (BOUND_KINDS[0], &self.physical),
            (BOUND_KINDS[1], &self.regression),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GoldenRef {
    pub(super) dir: PathBuf,
    pub(super) tolerance: PathBuf,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Agreement {
    pub(super) name: String,
    pub(super) script: PathBuf,
    pub(super) horizon_s: f64,
    pub(super) max_distance_m: f64,
}

/// Issues found in a suite file: (field, message).
type Issues = Vec<(String, String)>;

impl Suite {
    /// Reads and checks the suite at `path`; its paths are relative to it.
    /// Every issue is reported at once, located in the file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading suite {}", path.display()))?;
        let mut suite: Suite = gtt_sim::scenario::parse_located(&text, path)?;
        let base = path.parent().unwrap_or(Path::new("")).to_owned();
        let mut issues = Vec::new();
        let mut names = BTreeSet::new();
        for (i, c) in suite.case.iter_mut().enumerate() {
            check_case(i, c, &base, &mut names, &mut issues);
        }
        for (i, a) in suite.agreement.iter_mut().enumerate() {
            check_agreement(i, a, &base, &mut names, &mut issues);
        }
        if suite.case.is_empty() && suite.agreement.is_empty() {
            issues.push((
                "case".into(),
                "the suite has no [[case]] and no [[agreement]]".into(),
            ));
        }
        if issues.is_empty() {
            Ok(suite)
        } else {
            Err(gtt_sim::scenario::locate_issues(&text, path, issues).into())
        }
    }

    /// The flights of the suite into `out`: each case's, then each
    /// agreement's kinematic and 6-DOF pair.
    pub(super) fn jobs(&self, out: &Path) -> Vec<Job> {
        let mut jobs = Vec::new();
        for c in &self.case {
            jobs.push(Job::fly(
                &c.script,
                out.join(&c.name),
                c.plant.as_deref(),
                c.duration_s,
                true,
            ));
        }
        for g in &self.agreement {
            for plant in ["kinematic", "jsbsim"] {
                jobs.push(Job::fly(
                    &g.script,
                    out.join(format!("{}-{plant}", g.name)),
                    Some(plant),
                    Some(g.horizon_s),
                    true,
                ));
            }
        }
        jobs
    }
}

/// Case `i`'s paths made relative to the suite's folder `base`, and its
/// issues.
fn check_case(
    i: usize,
    c: &mut Case,
    base: &Path,
    names: &mut BTreeSet<String>,
    issues: &mut Issues,
) {
    script_and_name(
        &format!("case[{i}]"),
        &mut c.script,
        &c.name,
        base,
        names,
        issues,
    );
    if let Some(p) = &c.plant
        && let Err(msg) = crate::plants::find(p)
    {
        issues.push((format!("case[{i}].plant"), msg));
    }
    if let Some(d) = c.duration_s
        && (!d.is_finite() || d <= 0.0 || d > 86_400.0)
    {
        issues.push((
            format!("case[{i}].duration_s"),
            format!("= {d}: must be in (0, 86400] s"),
        ));
    }
    for (kind, bounds) in c.bounds() {
        for (k, [lo, hi]) in bounds {
            if let Some(msg) = bound_issue(k, *lo, *hi) {
                issues.push((format!("case[{i}].{kind}"), msg));
            }
        }
    }
    if let Some(g) = &mut c.golden {
        g.dir = base.join(&g.dir);
        g.tolerance = base.join(&g.tolerance);
        // Refused when the suite is read, not after the case has flown.
        if !g.dir.join(gtt_analysis::golden::PROFILE_FILE).is_file() {
            issues.push((
                format!("case[{i}].golden.dir"),
                format!(
                    "{}: no golden profile there (a folder `gtt golden` wrote, with its {})",
                    g.dir.display(),
                    gtt_analysis::golden::PROFILE_FILE
                ),
            ));
        }
        if !g.tolerance.is_file() {
            issues.push((
                format!("case[{i}].golden.tolerance"),
                format!("file not found: {}", g.tolerance.display()),
            ));
        }
    }
}

/// What a case and an agreement share, at `at` (`case[i]`, `agreement[i]`):
/// its script made relative to the suite's folder `base` (an issue if it
/// is not a file), its name a path component
/// ([`gtt_sim::paths::name_issue`]) unique among `names`.
fn script_and_name(
    at: &str,
    script: &mut PathBuf,
    name: &str,
    base: &Path,
    names: &mut BTreeSet<String>,
    issues: &mut Issues,
) {
    *script = base.join(&*script);
    if !script.is_file() {
        issues.push((
            format!("{at}.script"),
            format!("file not found: {}", script.display()),
        ));
    }
    // The name is the run's folder in --out (an agreement's with
    // `-kinematic` and `-jsbsim` added) and a heading in the reports.
    if let Some(m) = gtt_sim::paths::name_issue(name) {
        issues.push((format!("{at}.name"), m));
    } else if !names.insert(name.to_owned()) {
        issues.push((
            format!("{at}.name"),
            format!("{name:?} is used twice; names must be unique"),
        ));
    }
}

/// Agreement `i`'s script made relative to the suite's folder `base`, and
/// its issues.
fn check_agreement(
    i: usize,
    a: &mut Agreement,
    base: &Path,
    names: &mut BTreeSet<String>,
    issues: &mut Issues,
) {
    script_and_name(
        &format!("agreement[{i}]"),
        &mut a.script,
        &a.name,
        base,
        names,
        issues,
    );
    if !a.horizon_s.is_finite() || a.horizon_s <= 0.0 {
        issues.push((
            format!("agreement[{i}].horizon_s"),
            format!("= {}: must be > 0 s", a.horizon_s),
        ));
    }
    if !a.max_distance_m.is_finite() || a.max_distance_m <= 0.0 {
        issues.push((
            format!("agreement[{i}].max_distance_m"),
            format!("= {}: must be > 0 m", a.max_distance_m),
        ));
    }
}

/// What is wrong with the bound `key = [lo, hi]`, if anything: limits
/// not finite or crossed, or a key no summary has (with the nearest one).
fn bound_issue(k: &str, lo: f64, hi: f64) -> Option<String> {
    if !lo.is_finite() || !hi.is_finite() || lo > hi {
        return Some(format!(
            "{k:?} = [{lo}, {hi}]: both finite, min not above max"
        ));
    }
    match FieldPath::parse(k) {
        Err(e) => Some(e.to_string()),
        Ok(p) if !Summary::has_numeric_key(&p) => {
            let keys = Summary::numeric_keys();
            let nearest = did_you_mean(k, keys.iter().map(String::as_str), Quote::Key);
            Some(format!(
                "`{k}` is not a number in any summary.json{nearest}; \
                 the keys are the numeric ones of a run's summary.json"
            ))
        }
        Ok(_) => None,
    }
}

/// A suite's flights flown: what its checks and reports are made of.
pub(super) struct Flown<'a> {
    pub(super) name: String,
    pub(super) out: &'a Path,
    pub(super) suite: &'a Suite,
    pub(super) jobs: &'a [Job],
    pub(super) results: &'a [Outcome],
    pub(super) started: SystemTime,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_needs_ordered_finite_limits_on_a_summary_number() {
        assert_eq!(bound_issue("convergence.time_s", 0.0, 10.0), None);
        assert!(bound_issue("convergence.time_s", 2.0, 1.0).is_some());
        assert!(bound_issue("convergence.time_s", 0.0, f64::NAN).is_some());
        let e = bound_issue("convergence.time", 0.0, 1.0).unwrap();
        assert!(e.contains("did you mean `convergence.time_s`?"), "{e}");
    }

    /// Every issue of a suite is reported at once, by field.
    #[test]
    fn a_suite_names_each_issue() {
        let dir = std::env::temp_dir().join(format!("gtt-lab-suite-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("suite.toml");
        std::fs::write(
            &path,
            "[[case]]\nname = \"a\"\nscript = \"nope.toml\"\nduration_s = -1\n\
             [case.golden]\ndir = \"no_golden\"\ntolerance = \"no_tolerance.toml\"\n\
             [[agreement]]\nname = \"a\"\nscript = \"nope.toml\"\nhorizon_s = 0\nmax_distance_m = 1\n",
        )
        .unwrap();
        let e = Suite::load(&path).unwrap_err().to_string();
        for field in [
            "case[0].script",
            "case[0].duration_s",
            "case[0].golden.dir",
            "case[0].golden.tolerance",
            "agreement[0].name",
            "agreement[0].horizon_s",
        ] {
            assert!(e.contains(field), "{field} in {e}");
        }
        std::fs::write(&path, "").unwrap();
        let e = Suite::load(&path).unwrap_err().to_string();
        assert!(e.contains("no [[case]] and no [[agreement]]"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
