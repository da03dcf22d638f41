//! A tune's training cells and a script's fixed fields: what every flight
//! of a candidate sets besides the tuned parameters.
//!
//! A script's `set` fixes fields for all its flights (the law a base
//! script does not name, say, so that the law's own gains can be tuned on
//! it and written into `chosen/`). The `[[cell]]` grid is the set of
//! conditions the gains are judged over, as a sweep's grid: every
//! combination of the values is a cell, and every cell is flown on every
//! script with each of its seeds. Cells are training conditions, not part
//! of what is chosen: `chosen/SCRIPT.toml` has the script's `set` and the
//! tuned values, never a cell's fields.

use serde::Deserialize;

use gtt_sim::field_path::FieldPath;

use crate::script::PValue;

/// The most cells a tune may have: every evaluation flies each of them on
/// every script and seed.
pub const MAX_CELLS: usize = 10_000;

/// `[[cell]]` as written: one field (or several set together) and its
/// values.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CellSpec {
    field: CellFields,
    values: Vec<PValue>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum CellFields {
    One(String),
    Many(Vec<String>),
}

/// One training cell: the fields its flights set, and the label that names
/// their folders.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cell {
    /// `c00`, `c01`, … in the grid's order (the last `[[cell]]` varying
    /// fastest); empty for the one cell of a tune without `[[cell]]`.
    pub label: String,
    pub sets: Vec<(String, PValue)>,
}

impl Cell {
    /// `field = value, …`.
    pub fn describe(&self) -> String {
        describe(&self.sets)
    }

    /// What a flight's folder name gets for this cell: `-c03`, or nothing.
    pub fn tag(&self) -> String {
        if self.label.is_empty() {
            String::new()
        } else {
            format!("-{}", self.label)
        }
    }
}

/// `field = value, …` of `sets`.
pub fn describe(sets: &[(String, PValue)]) -> String {
    sets.iter()
        .map(|(f, v)| format!("{f} = {}", v.cell()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A tune file's problems: (field, message), located when reported.
pub(super) type Issues = Vec<(String, String)>;

/// The fields of each `[[cell]]`, checked: each a field path, each entry
/// with at least one value.
fn cell_fields(specs: &[CellSpec], issues: &mut Issues) -> Vec<Vec<String>> {
    let mut all = Vec::new();
    for (i, c) in specs.iter().enumerate() {
        let fields = match &c.field {
            CellFields::One(s) => vec![s.clone()],
            CellFields::Many(v) => v.clone(),
        };
        if fields.is_empty() {
            issues.push((format!("cell[{i}].field"), "names no field".into()));
        }
        for f in &fields {
            if let Err(e) = FieldPath::parse(f) {
                issues.push((format!("cell[{i}].field"), e.to_string()));
            }
        }
        if c.values.is_empty() {
            issues.push((
                format!("cell[{i}].values"),
                "needs at least one value".into(),
            ));
        }
        all.push(fields);
    }
    all
}

/// Every combination of the `[[cell]]` entries' values, each a cell (one
/// unlabelled cell without any); an issue if there are more than
/// [`MAX_CELLS`].
pub(super) fn grid(specs: &[CellSpec], issues: &mut Issues) -> Vec<Cell> {
    let fields = cell_fields(specs, issues);
    let count = specs
        .iter()
        .try_fold(1usize, |n, c| n.checked_mul(c.values.len()))
        .unwrap_or(usize::MAX);
    if count > MAX_CELLS {
        issues.push((
            "cell".into(),
            format!("{count} cells: at most {MAX_CELLS} (each is flown for every candidate)"),
        ));
    }
    if specs.is_empty() {
        return vec![Cell::default()];
    }
    if count == 0 || count > MAX_CELLS {
        return Vec::new();
    }
    let width = (count - 1).to_string().len().max(2);
    (0..count)
        .map(|k| {
            let mut rest = k;
            let mut sets = Vec::new();
            for (c, f) in specs.iter().zip(&fields).rev() {
                let v = &c.values[rest % c.values.len()];
                rest /= c.values.len();
                sets.splice(0..0, f.iter().map(|f| (f.clone(), v.clone())));
            }
            Cell {
                label: format!("c{k:0width$}"),
                sets,
            }
        })
        .collect()
}

/// Each value of each `[[cell]]` entry alone (the other entries at their
/// first value): `(entry, value, an unlabelled cell)`, so that a value the
/// script refuses is named by its entry.
pub(super) fn each_value(specs: &[CellSpec]) -> Vec<(usize, PValue, Cell)> {
    let mut issues = Issues::new();
    let fields = cell_fields(specs, &mut issues);
    if !issues.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (i, c) in specs.iter().enumerate() {
        for v in &c.values {
            let sets = specs
                .iter()
                .zip(&fields)
                .enumerate()
                .flat_map(|(j, (d, f))| {
                    let at = if j == i { v } else { &d.values[0] };
                    f.iter().map(move |f| (f.clone(), at.clone()))
                })
                .collect();
            out.push((
                i,
                v.clone(),
                Cell {
                    label: String::new(),
                    sets,
                },
            ));
        }
    }
    out
}

/// A script's `set` table as (field path, value) pairs: nested tables
/// (`[script.set]` with `guidance.law = …`) joined into paths, a quoted
/// key (`"target.leg[0].speed_mps"`) kept as the path it spells.
pub(super) fn flatten_set(
    table: &toml::Table,
    at: &str,
    issues: &mut Issues,
) -> Vec<(String, PValue)> {
    let mut out = Vec::new();
    flatten_into(table, "", at, issues, &mut out);
    out
}

fn flatten_into(
    table: &toml::Table,
    prefix: &str,
    at: &str,
    issues: &mut Issues,
    out: &mut Vec<(String, PValue)>,
) {
    for (k, v) in table {
        let path = format!("{prefix}{k}");
        let value = match v {
            toml::Value::Table(t) => {
                flatten_into(t, &format!("{path}."), at, issues, out);
                continue;
            }
            toml::Value::String(s) => PValue::Text(s.clone()),
            toml::Value::Integer(i) => PValue::Int(*i),
            toml::Value::Float(x) => PValue::Num(*x),
            toml::Value::Boolean(b) => PValue::Bool(*b),
            toml::Value::Array(_) | toml::Value::Datetime(_) => {
                issues.push((
                    at.to_owned(),
                    format!("`{path}`: a field is set to a number, a name or true/false"),
                ));
                continue;
            }
        };
        match FieldPath::parse(&path) {
            Ok(_) => out.push((path, value)),
            Err(e) => issues.push((at.to_owned(), e.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specs(text: &str) -> Vec<CellSpec> {
        #[derive(Deserialize)]
        struct F {
            cell: Vec<CellSpec>,
        }
        toml::from_str::<F>(text).unwrap().cell
    }

    /// Every combination once, the last entry fastest, a list of fields
    /// set together, labels wide enough to sort.
    #[test]
    fn the_grid_is_every_combination_labelled_in_order() {
        let s = specs(
            "[[cell]]\nfield = [\"a\", \"b\"]\nvalues = [1.5, 2.5]\n\
             [[cell]]\nfield = \"c\"\nvalues = [\"x\", \"y\", \"z\"]\n",
        );
        let mut issues = Issues::new();
        let g = grid(&s, &mut issues);
        assert!(issues.is_empty(), "{issues:?}");
        let got: Vec<String> = g
            .iter()
            .map(|c| format!("{}: {}", c.label, c.describe()))
            .collect();
        assert_eq!(
            got,
            [
                "c00: a = 1.5, b = 1.5, c = x",
                "c01: a = 1.5, b = 1.5, c = y",
                "c02: a = 1.5, b = 1.5, c = z",
                "c03: a = 2.5, b = 2.5, c = x",
                "c04: a = 2.5, b = 2.5, c = y",
                "c05: a = 2.5, b = 2.5, c = z",
            ]
        );
        assert_eq!(g[4].tag(), "-c04");
        // No [[cell]]: one cell that sets nothing and names no folder.
        let one = grid(&[], &mut issues);
        assert_eq!(one, [Cell::default()]);
        assert_eq!(one[0].tag(), "");
        // Each value alone, the others at their first.
        let each: Vec<String> = each_value(&s)
            .iter()
            .map(|(i, v, c)| format!("{i} {}: {}", v.cell(), c.describe()))
            .collect();
        assert_eq!(
            each,
            [
                "0 1.5: a = 1.5, b = 1.5, c = x",
                "0 2.5: a = 2.5, b = 2.5, c = x",
                "1 x: a = 1.5, b = 1.5, c = x",
                "1 y: a = 1.5, b = 1.5, c = y",
                "1 z: a = 1.5, b = 1.5, c = z",
            ]
        );
    }

    #[test]
    fn a_bad_grid_is_named_by_its_entry() {
        let mut issues = Issues::new();
        let g = grid(
            &specs("[[cell]]\nfield = []\nvalues = [1]\n[[cell]]\nfield = \"a..b\"\nvalues = []\n"),
            &mut issues,
        );
        assert!(g.is_empty());
        let fields: Vec<&str> = issues.iter().map(|i| i.0.as_str()).collect();
        assert_eq!(fields, ["cell[0].field", "cell[1].field", "cell[1].values"]);
        let mut issues = Issues::new();
        let big = format!(
            "[[cell]]\nfield = \"a\"\nvalues = [{}]\n[[cell]]\nfield = \"b\"\nvalues = [{}]\n",
            vec!["1"; 101].join(","),
            vec!["1"; 100].join(",")
        );
        assert!(grid(&specs(&big), &mut issues).is_empty());
        assert_eq!(
            issues,
            [(
                "cell".to_owned(),
                "10100 cells: at most 10000 (each is flown for every candidate)".to_owned()
            )]
        );
    }

    #[test]
    fn a_set_table_is_flattened_into_paths() {
        let t: toml::Table = toml::from_str(
            "\"target.leg[0].speed_mps\" = 2\nguidance.law = \"npfg\"\nguidance.npfg_damping = 0.5\nwind.on = true\nbad = [1]\n",
        )
        .unwrap();
        let mut issues = Issues::new();
        let sets = flatten_set(&t, "script[0].set", &mut issues);
        assert_eq!(
            describe(&sets),
            "guidance.law = npfg, guidance.npfg_damping = 0.5, target.leg[0].speed_mps = 2, wind.on = true"
        );
        assert_eq!(
            issues,
            [(
                "script[0].set".to_owned(),
                "`bad`: a field is set to a number, a name or true/false".to_owned()
            )]
        );
    }
}
