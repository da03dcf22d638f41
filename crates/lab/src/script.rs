//! A script derived from another: fields set by path, relative paths made
//! absolute, so that it can be written and flown anywhere (a sweep's runs,
//! a tune's candidates).

use std::path::Path;

use gtt_sim::field_path::FieldPath;
use serde::Deserialize;
use toml_edit::{DocumentMut, Value};

use crate::error::{Context, Result};

/// A value a script field is set to: a number, a name or a flag. An
/// integer stays an integer (`seed = 2`, `link.recovery_packets = 3`: the
/// script's schema refuses `2.0` there), a number with a point stays one.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum PValue {
    /// `true` or `false`.
    Bool(bool),
    /// An integer, as written (tried before [`PValue::Num`], so `2` reads
    /// as one).
    Int(i64),
    /// A number.
    Num(f64),
    /// A name.
    Text(String),
}

impl PValue {
    /// The value as a table cell: a number as Rust prints it, a name as it
    /// is.
    pub fn cell(&self) -> String {
        match self {
            PValue::Bool(b) => b.to_string(),
            PValue::Int(i) => i.to_string(),
            PValue::Num(x) => format!("{x}"),
            PValue::Text(t) => t.clone(),
        }
    }

    /// The value as a number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            PValue::Int(i) => Some(*i as f64),
            PValue::Num(x) => Some(*x),
            PValue::Bool(_) | PValue::Text(_) => None,
        }
    }
}

/// The script `base_text` (read from `base_path`) with each `(field,
/// value)` of `sets` set and `name` as its name, ready to be written
/// anywhere: its relative paths (track and latency CSVs, a model folder)
/// are made absolute, since they are relative to the base script.
pub fn derive_script(
    base_text: &str,
    base_path: &Path,
    sets: &[(String, PValue)],
    name: &str,
) -> Result<DocumentMut> {
    let base_dir = base_path
        .parent()
        .unwrap_or(Path::new(""))
        .canonicalize()
        .unwrap_or_default();
    let mut doc: DocumentMut = base_text
        .parse()
        .with_context(|| format!("parsing {}", base_path.display()))?;
    for key in [
        ("target", "track_csv"),
        ("link", "latency_csv"),
        ("aircraft", "model"),
    ] {
        if let Some(p) = doc
            .get(key.0)
            .and_then(|t| t.get(key.1))
            .and_then(|v| v.as_str())
            .map(str::to_owned)
            && Path::new(&p).is_relative()
            // A model named (not a folder path beside the script) stays.
            && (key.0 != "aircraft" || base_dir.join(&p).is_dir())
        {
            doc[key.0][key.1] = toml_edit::value(base_dir.join(p).display().to_string());
        }
    }
    for (f, v) in sets {
        set(&mut doc, f, v).with_context(|| format!("setting {f}"))?;
    }
    doc["name"] = toml_edit::value(name);
    Ok(doc)
}

/// Whether script `text` (its paths relative to `path`) flies as `gtt fly
/// SCRIPT [--plant P] [--duration D]` takes it: the same checks (the
/// script's schema and ranges, the plant's name, the track and latency
/// files, the law's parameters), so that a batch refuses what its flights
/// would, before the first one starts. `Err` is what they say, each
/// problem with its field, on one line.
pub fn check_flyable(
    text: &str,
    path: &Path,
    plant: Option<&str>,
    duration_s: Option<f64>,
) -> std::result::Result<(), String> {
    let mut s = gtt_sim::scenario::parse_str(text, path).map_err(|e| said(&e))?;
    if let Some(d) = duration_s {
        s = gtt_sim::scenario::with_duration(s, text, path, d).map_err(|e| said(&e))?;
    }
    crate::plants::chosen(plant, s.plant.as_deref()).map_err(|m| format!("field `plant`: {m}"))?;
    gtt_sim::runner::preflight(&s).map_err(|e| e.to_string())
}

/// A script's problems on one line, each with its field; a float where the
/// schema takes an integer says how to write one.
fn said(e: &gtt_sim::scenario::LoadError) -> String {
    let hint = |m: &str| {
        let integer = ["expected u", "expected i"].iter().any(|x| m.contains(x));
        if m.contains("floating point") && integer {
            " (an integer field: write the value without a point, 2 not 2.0)"
        } else {
            ""
        }
    };
    match e.errors() {
        [] => e.to_string(),
        errors => errors
            .iter()
            .map(|x| match x.field.as_str() {
                "" => format!("{}{}", x.message, hint(&x.message)),
                f => format!("field `{f}`: {}{}", x.message, hint(&x.message)),
            })
            .collect::<Vec<_>>()
            .join("; "),
    }
}

/// Sets `path` (`a.b[2].c`) in the document to `v`.
fn set(doc: &mut DocumentMut, path: &str, v: &PValue) -> Result<()> {
    let value: Value = match v {
        PValue::Bool(b) => Value::from(*b),
        PValue::Int(i) => Value::from(*i),
        PValue::Num(x) => Value::from(*x),
        PValue::Text(t) => Value::from(t.as_str()),
    };
    FieldPath::parse(path)?.set_toml(doc, value)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_fields_keeping_integers() {
        let mut doc: DocumentMut = "seed = 1\n[target]\nspeed_mps = 1.0\n[[target.leg]]\nspeed_mps = 2.0\n[[target.leg]]\nspeed_mps = 3.0\n"
            .parse()
            .unwrap();
        set(&mut doc, "target.leg[1].speed_mps", &PValue::Num(9.5)).unwrap();
        set(&mut doc, "seed", &PValue::Num(7.0)).unwrap();
        set(&mut doc, "guidance.law", &PValue::Text("lgvf".into())).unwrap();
        set(
            &mut doc,
            "guidance.latency_compensation",
            &PValue::Bool(true),
        )
        .unwrap();
        let t = doc.to_string();
        assert!(
            t.contains("speed_mps = 9.5")
                && t.contains("seed = 7\n")
                && t.contains("law = \"lgvf\"")
                && t.contains("latency_compensation = true"),
            "{t}"
        );
        assert!(
            set(&mut doc, "target.leg[5].speed_mps", &PValue::Num(1.0))
                .unwrap_err()
                .to_string()
                .contains("no element 5")
        );
        assert!(set(&mut doc, "target.leg[x].speed_mps", &PValue::Num(1.0)).is_err());
    }

    /// A relative track file is made absolute (the derived script is
    /// written elsewhere); the name is the run's.
    #[test]
    fn relative_paths_are_made_absolute() {
        let dir = std::env::temp_dir().join(format!("gtt-lab-derive-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let base = dir.join("base.toml");
        let doc = derive_script(
            "name = \"x\"\n[target]\ntrack_csv = \"t.csv\"\n",
            &base,
            &[("seed".into(), PValue::Num(4.0))],
            "r0001",
        )
        .unwrap();
        let t = doc.to_string();
        assert!(
            t.contains("name = \"r0001\"") && t.contains("seed = 4"),
            "{t}"
        );
        let track = doc["target"]["track_csv"].as_str().unwrap();
        assert_eq!(Path::new(track), dir.canonicalize().unwrap().join("t.csv"));
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(PValue::Num(2.5).cell(), "2.5");
        assert_eq!(PValue::Bool(true).cell(), "true");
    }
}
