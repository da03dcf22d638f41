//! Reading a script: parse, validate, and report every problem with its
//! place in the file.

use std::path::Path;

use super::Scenario;
use super::validate::validate;
use crate::aircraft::adaptor::{ResolveError, Vehicle};
use crate::located::{LoadError, locate_issues, parse_located};

/// Reads and validates a script. Paths inside it (`track_csv`,
/// `latency_csv`) are resolved against the script's folder; the scenario's
/// name defaults to the file's stem.
pub fn load(path: &Path) -> Result<Scenario, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        file: path.to_owned(),
        source,
    })?;
    let mut scenario = parse_str(&text, path)?;
    if scenario.name.is_none() {
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        // The stem stands in for `name` and becomes a folder the same way.
        if let Some(m) = stem.as_deref().and_then(crate::paths::name_issue) {
            let why = format!("the script has no `name`, and its file's stem {m}; add a `name`");
            return Err(locate_issues(&text, path, vec![("name".to_owned(), why)]));
        }
        scenario.name = stem;
    }
    Ok(scenario)
}

/// Parses and validates script text; `file` names it in errors and anchors
/// relative paths.
pub fn parse_str(text: &str, file: &Path) -> Result<Scenario, LoadError> {
    let mut scenario: Scenario = parse_located(text, file)?;
    let base = file.parent().unwrap_or(Path::new(""));
    for p in [
        &mut scenario.target.track_csv,
        &mut scenario.link.latency_csv,
    ]
    .into_iter()
    .flatten()
    {
        if p.is_relative() {
            *p = base.join(&*p);
        }
    }
    if let crate::ground::laws::LawSpec::External(e) = &mut scenario.guidance.law {
        base.clone_into(&mut e.folder);
    }
    let mut issues = validate(&scenario);
    issues.extend(super::validate::given(&scenario, text));
    if !issues.is_empty() {
        return Err(locate_issues(text, file, issues));
    }
    scenario.vehicle = Some(
        Vehicle::resolve_from(&scenario.aircraft.model, base)
            .map_err(|e| model_error(e, &scenario.aircraft.model, text, file))?,
    );
    if !scenario.allow_infeasible {
        let infeasible = super::feasible::infeasible(&scenario);
        if !infeasible.is_empty() {
            return Err(locate_issues(text, file, infeasible));
        }
    }
    Ok(scenario)
}

/// A model that cannot be resolved, as an error of the script's
/// `aircraft.model` (the adaptor's own errors name its file and stay so).
fn model_error(e: ResolveError, model: &str, text: &str, file: &Path) -> LoadError {
    let at_model =
        |why: String| locate_issues(text, file, vec![("aircraft.model".to_owned(), why)]);
    match e {
        ResolveError::Find(f) => at_model(f.to_string()),
        ResolveError::Load(LoadError::Io {
            file: adaptor,
            source,
        }) if source.kind() != std::io::ErrorKind::NotFound => at_model(format!(
            "cannot read its adaptor {}: {source}",
            adaptor.display()
        )),
        ResolveError::Load(LoadError::Io { file: adaptor, .. }) => at_model(format!(
            "{model:?}: no model adaptor {} (a model folder's path, relative to the script, \
             with its gtt.toml; or a model's name: `gtt aircraft list` shows them)",
            adaptor.display()
        )),
        ResolveError::Load(other) => other,
    }
}

/// `s`, read from `text` (the script `file`), flown for `duration_s`
/// instead of its own (`gtt fly --duration`, a suite case's or a sweep's
/// `duration_s`): refused, located at the script's own field, when the
/// file's `[metrics]` then asks for more than the shorter flight has (a
/// `settle_s` at or past its end leaves the `after_settling` statistics
/// nothing to measure), as the same script with that `duration_s` written
/// in it would be.
pub fn with_duration(
    mut s: Scenario,
    text: &str,
    file: &Path,
    duration_s: f64,
) -> Result<Scenario, LoadError> {
    s.duration_s = duration_s;
    let issues: Vec<_> = super::validate::given(&s, text)
        .into_iter()
        .map(|(field, msg)| {
            (
                field,
                format!("{msg} (the flight is shortened to {duration_s} s)"),
            )
        })
        .collect();
    if issues.is_empty() {
        Ok(s)
    } else {
        Err(locate_issues(text, file, issues))
    }
}
