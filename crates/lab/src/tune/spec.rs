//! The tune file: what `gtt tune` flies, what it may change, and what it
//! minimises. Every error is located (file, line, column, field).

use std::path::{Path, PathBuf};

use crate::error::{Context, Result};
use gtt_sim::field_path::FieldPath;
use serde::Deserialize;

use super::cells::{self, Cell, CellSpec};
use super::optim::Solver;
use crate::script::{PValue, check_flyable, derive_script};

/// The tune file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TuneFile {
    #[serde(default)]
    plant: Option<String>,
    #[serde(default)]
    duration_s: Option<f64>,
    budget: usize,
    #[serde(default)]
    solver: Solver,
    #[serde(default)]
    particles: Option<usize>,
    #[serde(default = "one")]
    seed: u64,
    script: Vec<ScriptSpec>,
    #[serde(default)]
    cell: Vec<CellSpec>,
    parameter: Vec<ParamSpec>,
    objective: Vec<Term>,
    #[serde(default)]
    constraint: Vec<ConstraintSpec>,
    #[serde(default)]
    front: FrontSpec,
}

fn one() -> u64 {
    1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptSpec {
    path: PathBuf,
    #[serde(default)]
    seeds: Vec<u64>,
    /// Fields every flight of the script sets (before a cell's and the
    /// tuned parameters), kept in `chosen/`.
    #[serde(default)]
    set: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Fields {
    One(String),
    Many(Vec<String>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// Uniform in the range.
    #[default]
    Linear,
    /// Uniform in the logarithm (a gain over decades).
    Log,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamSpec {
    field: Fields,
    #[serde(deserialize_with = "gtt_sim::located::exactly")]
    range: [f64; 2],
    #[serde(default)]
    scale: Scale,
    #[serde(default)]
    name: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Term {
    metric: String,
    weight: f64,
    #[serde(default)]
    scale: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintSpec {
    metric: String,
    #[serde(default)]
    max: Option<f64>,
    #[serde(default)]
    min: Option<f64>,
    /// At most this times the defaults' value on the same script and seed.
    #[serde(default)]
    max_vs_defaults: Option<f64>,
    /// At least this times the defaults' value on the same script and seed.
    #[serde(default)]
    min_vs_defaults: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrontSpec {
    #[serde(default)]
    tracking: Option<String>,
    #[serde(default)]
    wear: Option<String>,
    #[serde(default)]
    energy: Option<String>,
}

/// One script a candidate is flown on, with its text as read.
#[derive(Debug, Clone)]
pub struct ScriptRef {
    pub path: PathBuf,
    pub text: String,
    /// The file stem: names its flights' folders.
    pub stem: String,
    pub seeds: Vec<u64>,
    /// Its `set`: fields every one of its flights sets.
    pub set: Vec<(String, PValue)>,
}

/// One tuned parameter: the script fields it sets, its range and scale.
#[derive(Debug, Clone)]
pub struct Param {
    pub name: String,
    pub fields: Vec<String>,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
}

impl Param {
    /// The value at `u` in [0, 1] of the range, to 6 significant digits
    /// (scripts stay readable; the value flown is the value recorded).
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let x = match self.scale {
            Scale::Linear => self.lo + u * (self.hi - self.lo),
            Scale::Log => self.lo * (self.hi / self.lo).powf(u),
        };
        format!("{x:.5e}").parse().unwrap_or(x)
    }

    /// Where `x` lies in the range, in [0, 1] (clamped).
    pub fn unit(&self, x: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (x - self.lo) / (self.hi - self.lo),
            Scale::Log => (x / self.lo).ln() / (self.hi / self.lo).ln(),
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.5
        }
    }
}

/// A metric of the objective: `weight · mean / scale`.
#[derive(Debug, Clone)]
pub struct ObjectiveTerm {
    pub metric: String,
    pub weight: f64,
    /// `None`: the defaults' mean, found once they are flown.
    pub scale: Option<f64>,
}

/// A bound every flight of a candidate must meet.
#[derive(Debug, Clone)]
pub struct Constraint {
    pub metric: String,
    /// The bound, or with `relative` the factor of the defaults' value.
    pub bound: Bound,
    /// The bound is `bound` times the defaults' value of the same flight
    /// (the same script and seed): "no worse than the defaults" per case.
    pub relative: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Max(f64),
    Min(f64),
}

impl Bound {
    /// How far `x` is beyond the bound, relative to it (0 when met).
    pub fn violation(self, x: f64) -> f64 {
        let (over, b) = match self {
            Bound::Max(b) => (x - b, b),
            Bound::Min(b) => (b - x, b),
        };
        (over / b.abs().max(1e-9)).max(0.0)
    }

    /// `<= b`, or with `relative` `<= b x defaults`.
    pub fn describe(self, relative: bool) -> String {
        let of = if relative { " x defaults" } else { "" };
        match self {
            Bound::Max(b) => format!("<= {b}{of}"),
            Bound::Min(b) => format!(">= {b}{of}"),
        }
    }

    /// The same kind of bound at `value`.
    pub fn at(self, value: f64) -> Self {
        match self {
            Bound::Max(_) => Bound::Max(value),
            Bound::Min(_) => Bound::Min(value),
        }
    }

    /// The bound's value.
    pub fn value(self) -> f64 {
        match self {
            Bound::Max(b) | Bound::Min(b) => b,
        }
    }
}

/// The metrics a trade-off front is drawn in; `None` where the user named
/// none and the plant's default is decided once the defaults are flown.
#[derive(Debug, Clone, Default)]
pub struct Front {
    pub tracking: Option<String>,
    pub wear: Option<String>,
    pub energy: Option<String>,
}

/// A tune file read and checked.
#[derive(Debug, Clone)]
pub struct Tune {
    pub(crate) file: PathBuf,
    pub(crate) text: String,
    pub(crate) plant: Option<String>,
    pub(crate) duration_s: Option<f64>,
    pub(crate) budget: usize,
    pub(crate) solver: Solver,
    pub(crate) particles: usize,
    pub(crate) seed: u64,
    pub(crate) scripts: Vec<ScriptRef>,
    /// The training cells (one that sets nothing without `[[cell]]`).
    pub(crate) cells: Vec<Cell>,
    pub(crate) params: Vec<Param>,
    pub(crate) objective: Vec<ObjectiveTerm>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) front: Front,
}

impl Tune {
    /// What `gtt tune --check` says of it: its parameters and how much it
    /// would fly.
    pub fn check_line(&self) -> String {
        let per = self.flights_per_evaluation();
        let cells = if self.cells.len() > 1 || !self.cells[0].sets.is_empty() {
            format!(" x {} training cells", self.cells.len())
        } else {
            String::new()
        };
        format!(
            "{}: {} parameters ({}), {} scripts{cells}, {per} flights per evaluation; at most {} flights with the defaults, by {}",
            self.file.display(),
            self.params.len(),
            self.params
                .iter()
                .map(|p| format!("{} in [{}, {}]", p.name, p.lo, p.hi))
                .collect::<Vec<_>>()
                .join(", "),
            self.scripts.len(),
            per * (self.budget + 1),
            self.solver.name()
        )
    }

    /// Flights of one evaluation: every script with each of its seeds in
    /// every cell.
    pub fn flights_per_evaluation(&self) -> usize {
        self.cells.len() * self.scripts.iter().map(|s| s.seeds.len()).sum::<usize>()
    }

    /// The script `s` with its `set`, the fields of `cell` and the
    /// parameters at `values` (none: the script as it is), flown with
    /// `seed` and logging at `log_rate_hz` where given.
    pub fn script(&self, s: &ScriptRef, at: Flight<'_>, name: &str) -> Result<String> {
        let mut sets = flight_sets(s, at.cell, at.seed.map(seed_value).transpose()?);
        if let Some(r) = at.log_rate_hz {
            sets.push(("log_rate_hz".into(), PValue::Num(r)));
        }
        for (p, x) in self.params.iter().zip(at.values.unwrap_or(&[])) {
            sets.extend(p.fields.iter().map(|f| (f.clone(), PValue::Num(*x))));
        }
        Ok(derive_script(&s.text, &s.path, &sets, name)?.to_string())
    }

    /// A parameter's value in the first script with its `set`, if it sets
    /// it.
    pub fn first_script_value(&self, p: &Param) -> Option<f64> {
        let s = self.scripts.first()?;
        let text = self.script(s, Flight::default(), "defaults").ok()?;
        let v: toml::Value = toml::from_str(&text).ok()?;
        let json = serde_json::to_value(v).ok()?;
        FieldPath::parse(p.fields.first()?)
            .ok()?
            .get_json(&json)?
            .as_f64()
    }

    /// Every metric a candidate is judged by: objective, constraints and
    /// the fronts the user named.
    pub fn metrics(&self) -> Vec<String> {
        let mut m: Vec<String> = self
            .objective
            .iter()
            .map(|t| t.metric.clone())
            .chain(self.constraints.iter().map(|c| c.metric.clone()))
            .chain(
                [&self.front.tracking, &self.front.wear, &self.front.energy]
                    .into_iter()
                    .flatten()
                    .cloned(),
            )
            .collect();
        let mut seen = std::collections::HashSet::new();
        m.retain(|x| seen.insert(x.clone()));
        m
    }
}

/// What a flight of a script sets besides the script's `set`: a cell's
/// fields, the parameters' values (none: the script's own), its seed (none:
/// the script's) and its log rate (none: the script's).
#[derive(Debug, Clone, Copy, Default)]
pub struct Flight<'a> {
    pub cell: Option<&'a Cell>,
    pub values: Option<&'a [f64]>,
    pub seed: Option<u64>,
    pub log_rate_hz: Option<f64>,
}

/// The fields a flight of `s` sets before the tuned parameters, in the
/// order set: its seed, the script's `set`, the cell's fields.
fn flight_sets(s: &ScriptRef, cell: Option<&Cell>, seed: Option<i64>) -> Vec<(String, PValue)> {
    // The seed an integer: the script's `seed` is one (a float is refused).
    seed.map(|n| ("seed".to_owned(), PValue::Int(n)))
        .into_iter()
        .chain(s.set.iter().cloned())
        .chain(cell.into_iter().flat_map(|c| c.sets.iter().cloned()))
        .collect()
}

use cells::Issues;

/// The most evaluations a tune may ask for: each flies every script and
/// seed, and the solver holds them all (the same bound as a sweep's runs,
/// `crate::sweep::MAX_RUNS`).
pub const MAX_EVALUATIONS: usize = crate::sweep::MAX_RUNS;

/// The plant, duration, solver, swarm and budget; returns the swarm's size.
fn check_search(f: &TuneFile, issues: &mut Issues) -> usize {
    let mut issue = |field: String, message: String| issues.push((field, message));
    if let Some(p) = &f.plant
        && let Err(m) = crate::plants::find(p)
    {
        issue("plant".into(), m);
    }
    if let Some(d) = f.duration_s
        && !(d > 0.0 && d <= 86_400.0)
    {
        issue("duration_s".into(), format!("{d}: must be in (0, 86400] s"));
    }
    let particles = f
        .particles
        .unwrap_or_else(|| (4 + 2 * f.parameter.len()).max(8));
    if f.solver == Solver::ParticleSwarm && f.particles.is_some_and(|n| n < 2) {
        issue(
            "particles".into(),
            "a swarm needs at least 2 particles".into(),
        );
    }
    if f.solver == Solver::NelderMead && f.particles.is_some() {
        issue(
            "particles".into(),
            "only the particle swarm has particles; remove it or set solver = \"particle-swarm\""
                .into(),
        );
    }
    if f.budget > MAX_EVALUATIONS {
        issue(
            "budget".into(),
            format!("{}: at most {MAX_EVALUATIONS} evaluations", f.budget),
        );
    }
    if particles > MAX_EVALUATIONS / 2 {
        issue(
            "particles".into(),
            format!(
                "{particles}: at most {} (two rounds within the budget's limit)",
                MAX_EVALUATIONS / 2
            ),
        );
    }
    let least = match f.solver {
        Solver::ParticleSwarm => particles.saturating_mul(2),
        Solver::NelderMead => f.parameter.len() + 2,
    };
    if f.budget < least {
        issue(
            "budget".into(),
            format!(
                "{}: the {} needs at least {least} evaluations ({})",
                f.budget,
                f.solver.name(),
                match f.solver {
                    Solver::ParticleSwarm => "two rounds of its swarm",
                    Solver::NelderMead => "its first simplex and one step",
                }
            ),
        );
    }

    particles
}

/// The scripts, read, each with its seeds (its own if none are given) and
/// its `set`; `tag` is the longest a cell adds to a flight's name.
fn read_scripts(f: &TuneFile, dir: &Path, tag: &str, issues: &mut Issues) -> Vec<ScriptRef> {
    let mut set_issues = Issues::new();
    let mut issue = |field: String, message: String| issues.push((field, message));
    let mut scripts = Vec::new();
    if f.script.is_empty() {
        issue(
            "script".into(),
            "a tune needs at least one [[script]]".into(),
        );
    }
    for (i, s) in f.script.iter().enumerate() {
        let p = dir.join(&s.path);
        match std::fs::read_to_string(&p) {
            Err(e) => issue(
                format!("script[{i}].path"),
                format!("cannot read {}: {e}", p.display()),
            ),
            Ok(text) => {
                let seeds = if s.seeds.is_empty() {
                    match gtt_sim::scenario::parse_str(&text, &p) {
                        Ok(sc) => vec![sc.seed],
                        Err(e) => {
                            issue(format!("script[{i}].path"), e.to_string());
                            continue;
                        }
                    }
                } else {
                    s.seeds.clone()
                };
                if let Some(big) = seeds.iter().find(|&&n| seed_value(n).is_err()) {
                    issue(
                        format!("script[{i}].seeds"),
                        format!("{big}: a seed is at most {} (a TOML integer)", i64::MAX),
                    );
                }
                let stem = p
                    .file_stem()
                    .map(|x| x.to_string_lossy().into_owned())
                    .unwrap_or_else(|| format!("script{i}"));
                if let Some(m) = stem_issue(&stem, tag, &seeds) {
                    issue(format!("script[{i}].path"), m);
                } else if scripts.iter().any(|r: &ScriptRef| r.stem == stem) {
                    issue(
                        format!("script[{i}].path"),
                        format!(
                            "a second script named {stem:?}: its flights' folders would clash; rename one"
                        ),
                    );
                }
                let set = cells::flatten_set(&s.set, &format!("script[{i}].set"), &mut set_issues);
                scripts.push(ScriptRef {
                    path: p,
                    text,
                    stem,
                    seeds,
                    set,
                });
            }
        }
    }
    issues.extend(set_issues);

    scripts
}

/// Why a script's file stem cannot name its flights, if it cannot: it is
/// their folders' name (`evals/ID/STEM-sSEED`, `chosen/STEM.toml`) and,
/// with the evaluation and seed, each flight's `name`, so both follow
/// [`gtt_sim::paths::name_issue`] (the longest flight name is the
/// defaults' with the largest seed).
fn stem_issue(stem: &str, tag: &str, seeds: &[u64]) -> Option<String> {
    if let Some(m) = gtt_sim::paths::name_issue(stem) {
        return Some(format!("the file's stem {m}; rename the file"));
    }
    let seed = seeds.iter().max().copied().unwrap_or(0);
    let longest = format!("defaults-{stem}{tag}-s{seed}");
    (longest.len() > gtt_sim::paths::NAME_MAX).then(|| {
        format!(
            "the file's stem {stem:?} is too long: its flights' names ({longest:?}) would be \
             longer than {} bytes; rename the file",
            gtt_sim::paths::NAME_MAX
        )
    })
}

/// The parameters: field paths, ranges and scales, each named once.
fn read_params(f: &TuneFile, issues: &mut Issues) -> Vec<Param> {
    let mut issue = |field: String, message: String| issues.push((field, message));
    let mut params = Vec::new();
    if f.parameter.is_empty() {
        issue(
            "parameter".into(),
            "a tune needs at least one [[parameter]]".into(),
        );
    }
    for (i, p) in f.parameter.iter().enumerate() {
        let fields = match &p.field {
            Fields::One(s) => vec![s.clone()],
            Fields::Many(v) => v.clone(),
        };
        if fields.is_empty() {
            issue(format!("parameter[{i}].field"), "names no field".into());
        }
        for fld in &fields {
            if let Err(e) = FieldPath::parse(fld) {
                issue(format!("parameter[{i}].field"), e.to_string());
            }
        }
        let [lo, hi] = p.range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            issue(
                format!("parameter[{i}].range"),
                format!("[{lo}, {hi}]: must be finite with min < max"),
            );
        } else if p.scale == Scale::Log && lo <= 0.0 {
            issue(
                format!("parameter[{i}].range"),
                format!("[{lo}, {hi}]: a log scale needs min > 0"),
            );
        }
        let name = p
            .name
            .clone()
            .or_else(|| fields.last().cloned())
            .unwrap_or_default();
        if params.iter().any(|q: &Param| q.name == name) {
            issue(
                format!("parameter[{i}]"),
                format!("a second parameter named {name:?}; give one a `name`"),
            );
        }
        params.push(Param {
            name,
            fields,
            lo,
            hi,
            scale: p.scale,
        });
    }

    params
}

/// The objective's terms: metric paths, weights and scales.
fn check_objective(f: &TuneFile, issues: &mut Issues) {
    let mut issue = |field: String, message: String| issues.push((field, message));
    if f.objective.is_empty() {
        issue(
            "objective".into(),
            "a tune needs at least one [[objective]] term".into(),
        );
    }
    for (i, t) in f.objective.iter().enumerate() {
        if let Err(e) = FieldPath::parse(&t.metric) {
            issue(format!("objective[{i}].metric"), e.to_string());
        }
        if !(t.weight.is_finite() && t.weight >= 0.0) {
            issue(
                format!("objective[{i}].weight"),
                format!("{}: must be finite and >= 0", t.weight),
            );
        }
        if let Some(s) = t.scale
            && !(s.is_finite() && s > 0.0)
        {
            issue(
                format!("objective[{i}].scale"),
                format!("{s}: must be finite and > 0"),
            );
        }
    }
    if !f.objective.is_empty() && f.objective.iter().all(|t| t.weight == 0.0) {
        issue(
            "objective".into(),
            "every weight is 0: nothing to minimise".into(),
        );
    }
}

/// The constraints (absolute or against the defaults) and the fronts'
/// metric paths.
fn read_constraints(f: &TuneFile, issues: &mut Issues) -> Vec<Constraint> {
    let mut issue = |field: String, message: String| issues.push((field, message));
    let mut constraints = Vec::new();
    for (i, c) in f.constraint.iter().enumerate() {
        if let Err(e) = FieldPath::parse(&c.metric) {
            issue(format!("constraint[{i}].metric"), e.to_string());
        }
        let (bound, relative) = match (c.max, c.min, c.max_vs_defaults, c.min_vs_defaults) {
            (Some(b), None, None, None) if b.is_finite() => (Bound::Max(b), false),
            (None, Some(b), None, None) if b.is_finite() => (Bound::Min(b), false),
            (None, None, Some(f), None) if f.is_finite() && f > 0.0 => (Bound::Max(f), true),
            (None, None, None, Some(f)) if f.is_finite() && f > 0.0 => (Bound::Min(f), true),
            _ => {
                issue(
                    format!("constraint[{i}]"),
                    "needs exactly one of `max = …`, `min = …` (finite), `max_vs_defaults = …` or `min_vs_defaults = …` (a factor > 0 of the defaults' value on the same script and seed)".into(),
                );
                continue;
            }
        };
        constraints.push(Constraint {
            metric: c.metric.clone(),
            bound,
            relative,
        });
    }
    for (k, m) in [
        ("tracking", &f.front.tracking),
        ("wear", &f.front.wear),
        ("energy", &f.front.energy),
    ] {
        if let Some(m) = m
            && let Err(e) = FieldPath::parse(m)
        {
            issue(format!("front.{k}"), e.to_string());
        }
    }

    constraints
}

/// A seed as a TOML integer (at most `i64::MAX`, checked when the tune
/// is read).
fn seed_value(seed: u64) -> Result<i64> {
    i64::try_from(seed).map_err(|_| crate::Error::msg(format!("seed {seed}: at most {}", i64::MAX)))
}

/// Each parameter at both ends of its range and inside it, in each script with its first
/// seed, as its flights will have them: the script checker's word before
/// anything flies. A field the schema takes only as an integer is refused
/// as such: a tune searches a continuous range, so every value it tries
/// there would fail.
fn check_range_ends(
    f: &TuneFile,
    params: &[Param],
    scripts: &[ScriptRef],
    cell: &Cell,
    issues: &mut Issues,
) {
    for (i, p) in params.iter().enumerate() {
        for s in scripts {
            // The ends, and a point between them that is no whole number:
            // a whole-number end set over an integer the script has stays
            // an integer (`field_path`), so the ends alone pass an integer
            // field that the search's first fractional value would fail.
            let inside = p.lo + (p.hi - p.lo) * 0.381_966;
            for end in [p.lo, p.hi, inside] {
                let Err(e) = check_at(f, s, cell, p, PValue::Num(end)) else {
                    continue;
                };
                #[allow(clippy::cast_possible_truncation)]
                let integer = end.abs() < 9e15
                    && check_at(f, s, cell, p, PValue::Int(end.round() as i64)).is_ok();
                let message = if integer {
                    format!(
                        "{} is an integer field in {}: a tune searches a continuous range, \
                         so an integer field cannot be tuned (sweep its values with `gtt sweep`)",
                        p.name,
                        s.path.display()
                    )
                } else {
                    format!(
                        "{} = {end} is refused in {}: {}",
                        p.name,
                        s.path.display(),
                        e.chain().replace('\n', " ")
                    )
                };
                issues.push((format!("parameter[{i}].range"), message));
                if integer {
                    break;
                }
            }
        }
    }
}

/// Script `s` in `cell` with parameter `p` at `value`, set in the order
/// its flights set them ([`Tune::script`]: the parameters last), checked
/// as `gtt fly` will take it.
fn check_at(f: &TuneFile, s: &ScriptRef, cell: &Cell, p: &Param, value: PValue) -> Result<()> {
    let mut sets = flight_sets(s, Some(cell), first_seed(s));
    sets.extend(p.fields.iter().map(|f| (f.clone(), value.clone())));
    check_sets(f, s, &sets)
}

/// The first seed of `s` as a TOML integer, if it has one that is.
fn first_seed(s: &ScriptRef) -> Option<i64> {
    s.seeds.first().and_then(|&n| seed_value(n).ok())
}

/// Script `s` with `sets` set, checked as `gtt fly` will take it: the
/// plant and the track and law checks too, not the schema alone.
fn check_sets(f: &TuneFile, s: &ScriptRef, sets: &[(String, PValue)]) -> Result<()> {
    let doc = derive_script(&s.text, &s.path, sets, "check")?;
    check_flyable(&doc.to_string(), &s.path, f.plant.as_deref(), f.duration_s)
        .map_err(crate::Error::msg)
}

/// Each script's `set` with its first seed, then each value of each
/// `[[cell]]` entry on each script (the other entries at their first
/// value), through the script checker: a field the script refuses is named
/// by the entry that sets it, before anything flies.
fn check_sets_and_cells(f: &TuneFile, scripts: &[ScriptRef], issues: &mut Issues) {
    let said = |s: &ScriptRef, e: crate::Error| {
        format!(
            "refused in {}: {}",
            s.path.display(),
            e.chain().replace('\n', " ")
        )
    };
    for (i, s) in scripts.iter().enumerate() {
        if !s.set.is_empty()
            && let Err(e) = check_sets(f, s, &flight_sets(s, None, first_seed(s)))
        {
            issues.push((
                format!("script[{i}].set"),
                format!("{} {}", cells::describe(&s.set), said(s, e)),
            ));
        }
    }
    if !issues.is_empty() {
        return;
    }
    for (entry, value, cell) in cells::each_value(&f.cell) {
        if let Some((s, e)) = scripts.iter().find_map(|s| {
            check_sets(f, s, &flight_sets(s, Some(&cell), first_seed(s)))
                .err()
                .map(|e| (s, e))
        }) {
            issues.push((
                format!("cell[{entry}].values"),
                format!("{} (with {}) {}", value.cell(), cell.describe(), said(s, e)),
            ));
        }
    }
}

/// Reads and checks a tune file: its scripts must load, every parameter
/// must be settable in every script at both ends of its range (each end
/// flown through the script checker), metrics must be field paths.
pub fn load(path: &Path) -> Result<Tune> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading tune {}", path.display()))?;
    let f: TuneFile = gtt_sim::scenario::parse_located(&text, path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut issues = Issues::new();
    let particles = check_search(&f, &mut issues);
    let cells = cells::grid(&f.cell, &mut issues);
    let tag = cells.last().map(Cell::tag).unwrap_or_default();
    let scripts = read_scripts(&f, dir, &tag, &mut issues);
    let params = read_params(&f, &mut issues);
    check_objective(&f, &mut issues);
    let constraints = read_constraints(&f, &mut issues);
    if issues.is_empty() {
        check_sets_and_cells(&f, &scripts, &mut issues);
    }
    if issues.is_empty() {
        check_range_ends(&f, &params, &scripts, &cells[0], &mut issues);
    }
    if !issues.is_empty() {
        return Err(gtt_sim::scenario::locate_issues(&text, path, issues).into());
    }
    Ok(Tune {
        file: path.to_owned(),
        text,
        plant: f.plant,
        duration_s: f.duration_s,
        budget: f.budget,
        solver: f.solver,
        particles,
        seed: f.seed,
        scripts,
        cells,
        params,
        objective: f
            .objective
            .into_iter()
            .map(|t| ObjectiveTerm {
                metric: t.metric,
                weight: t.weight,
                scale: t.scale,
            })
            .collect(),
        constraints,
        front: Front {
            tracking: f.front.tracking,
            wear: f.front.wear,
            energy: f.front.energy,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn param(lo: f64, hi: f64, scale: Scale) -> Param {
        Param {
            name: "p".into(),
            fields: vec!["guidance.g1".into()],
            lo,
            hi,
            scale,
        }
    }

    #[test]
    fn a_log_range_maps_the_unit_interval_onto_decades() {
        let p = param(1e-5, 1e-3, Scale::Log);
        assert!((p.value(0.0) - 1e-5).abs() < 1e-12);
        assert!((p.value(0.5) - 1e-4).abs() < 1e-10);
        assert!((p.value(1.0) - 1e-3).abs() < 1e-9);
        assert!((p.unit(1e-4) - 0.5).abs() < 1e-9);
        let l = param(0.0, 10.0, Scale::Linear);
        assert!((l.value(0.25) - 2.5).abs() < 1e-12);
        assert!((l.unit(7.5) - 0.75).abs() < 1e-12);
        // Outside the range: clamped, never extrapolated.
        assert!((l.value(1.7) - 10.0).abs() < 1e-12 && l.unit(-3.0) == 0.0);
        // Six significant digits.
        // Exactly the literal: the value written is the value flown.
        assert_eq!(
            param(0.0, 1.0, Scale::Linear).value(1.0 / 3.0).to_bits(),
            0.333333f64.to_bits()
        );
    }

    #[test]
    fn a_violation_is_relative_and_zero_when_met() {
        assert_eq!(Bound::Max(40.0).violation(30.0).to_bits(), 0f64.to_bits());
        assert!((Bound::Max(40.0).violation(50.0) - 0.25).abs() < 1e-12);
        assert!((Bound::Min(0.95).violation(0.76) - 0.2).abs() < 1e-12);
        assert_eq!(Bound::Min(0.95).violation(0.99).to_bits(), 0f64.to_bits());
    }
}
