//! Dotted field paths (`target.leg[2].speed_mps`, `guards.target-outruns`):
//! one parser for every place that names a field of a script or a summary —
//! error locations in scripts, sweep parameters, fidelity bounds, merged
//! sweep tables.

use std::fmt;

/// One step of a path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A key (`speed_mps`).
    Key(String),
    /// An index (`[2]`).
    Index(usize),
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct FieldPath(Vec<Segment>);

/// Why a path could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("field path {path:?}: {message}")]
pub struct FieldPathError {
    /// The text.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl FieldPath {
    /// Parses `a.b[2].c`. Keys are any non-empty text without `.`, `[` or
    /// `]`; indices are decimal.
    pub fn parse(text: &str) -> Result<Self, FieldPathError> {
        let err = |message: &str| FieldPathError {
            path: text.to_owned(),
            message: message.to_owned(),
        };
        if text.is_empty() {
            return Err(err("empty"));
        }
        let mut out = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if key.contains(']') {
                return Err(err("unmatched `]`"));
            }
            if key.is_empty() {
                return Err(err(
                    "empty key (two dots, a leading or trailing dot, or `.[`)",
                ));
            }
            out.push(Segment::Key(key.to_owned()));
            while !rest.is_empty() {
                let close = rest
                    .find(']')
                    .ok_or_else(|| err("`[` without a closing `]`"))?;
                let idx = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| err("an index must be a whole number, as in `leg[2]`"))?;
                out.push(Segment::Index(idx));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(err("text after `]`: expected `.` or `[`"));
                }
            }
        }
        Ok(Self(out))
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// The value at this path in a JSON document.
    pub fn get_json<'a>(&self, v: &'a serde_json::Value) -> Option<&'a serde_json::Value> {
        self.0.iter().try_fold(v, |cur, seg| match seg {
            Segment::Key(k) => cur.get(k.as_str()),
            Segment::Index(i) => cur.get(*i),
        })
    }

    /// The last key of the path (`speed_mps` of `target.leg[0].speed_mps`).
    pub fn last_key(&self) -> Option<&str> {
        self.0.iter().rev().find_map(|s| match s {
            Segment::Key(k) => Some(k.as_str()),
            Segment::Index(_) => None,
        })
    }

    /// This path with `key` appended.
    pub fn child(&self, key: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Segment::Key(key.to_owned()));
        p
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

impl std::str::FromStr for FieldPath {
    type Err = FieldPathError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

/// Why a TOML document could not be edited at a path.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct EditError {
    /// The path.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl FieldPath {
    /// Sets the value at this path in a TOML document, creating missing
    /// tables (not missing array elements). A number replacing an integer
    /// stays an integer when it is whole; an integer replacing a float
    /// becomes a float; a field the document does not set gets the value
    /// as given.
    pub fn set_toml(
        &self,
        doc: &mut toml_edit::DocumentMut,
        value: toml_edit::Value,
    ) -> Result<(), EditError> {
        let err = |message: String| EditError {
            path: self.to_string(),
            message,
        };
        let mut table: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        let segs = &self.0;
        let mut i = 0;
        while i < segs.len() {
            let Segment::Key(key) = &segs[i] else {
                return Err(err("an index must follow a key".into()));
            };
            let index = match segs.get(i + 1) {
                Some(Segment::Index(n)) => Some(*n),
                _ => None,
            };
            let last = i + 1 + usize::from(index.is_some()) == segs.len();
            match (index, last) {
                (None, true) => {
                    // The field's type where the document shows it: a whole
                    // number replacing an integer stays an integer, an
                    // integer replacing a float becomes one (`0` over
                    // `9.0` writes `0.0`, as the script would).
                    let was = table.get(key).and_then(toml_edit::Item::as_value);
                    let was_int = was.is_some_and(toml_edit::Value::is_integer);
                    let was_float = was.is_some_and(toml_edit::Value::is_float);
                    let value = match (value.as_float(), value.as_integer()) {
                        (Some(x), _) if was_int && x.fract() == 0.0 && x.abs() < 9e15 => {
                            toml_edit::Value::from(x as i64)
                        }
                        (_, Some(i)) if was_float => toml_edit::Value::from(i as f64),
                        _ => value,
                    };
                    table.insert(key, toml_edit::Item::Value(value));
                    return Ok(());
                }
                (None, false) => {
                    if table.get(key).is_none() {
                        table.insert(key, toml_edit::Item::Table(toml_edit::Table::new()));
                    }
                    table = table
                        .get_mut(key)
                        .and_then(|it| it.as_table_like_mut())
                        .ok_or_else(|| err(format!("`{key}` is not a table")))?;
                    i += 1;
                }
                (Some(_), true) => return Err(err("cannot set a whole array element".into())),
                (Some(n), false) => {
                    let arr = table
                        .get_mut(key)
                        .and_then(|it| it.as_array_of_tables_mut())
                        .ok_or_else(|| err(format!("`{key}` is not an array of tables")))?;
                    let len = arr.len();
                    table = arr
                        .get_mut(n)
                        .ok_or_else(|| err(format!("`{key}` has no element {n} (it has {len})")))?;
                    i += 2;
                }
            }
        }
        Err(err("empty path".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_keys_indices_and_round_trips() {
        let p = FieldPath::parse("target.leg[12].speed_mps").unwrap();
        assert_eq!(
            p.segments(),
            &[
                Segment::Key("target".into()),
                Segment::Key("leg".into()),
                Segment::Index(12),
                Segment::Key("speed_mps".into()),
            ]
        );
        assert_eq!(p.to_string(), "target.leg[12].speed_mps");
        assert_eq!(p.last_key(), Some("speed_mps"));
        let g = FieldPath::parse("guards.target-outruns").unwrap();
        assert_eq!(g.to_string(), "guards.target-outruns");
        let m = FieldPath::parse("a[0][1]").unwrap();
        assert_eq!(m.to_string(), "a[0][1]");
        for bad in [
            "", "a..b", ".a", "a.", "a.[0]", "a[x]", "a[1", "a]b", "a[0]b",
        ] {
            assert!(FieldPath::parse(bad).is_err(), "{bad:?} should not parse");
        }
    }

    #[test]
    fn reads_json_and_edits_toml() {
        let v: serde_json::Value =
            serde_json::from_str(r#"{"legs":[{"a":1},{"a":2.5}],"g":{"x-y":3}}"#).unwrap();
        let at = |p: &str| FieldPath::parse(p).unwrap().get_json(&v).cloned();
        assert_eq!(at("legs[1].a"), Some(serde_json::json!(2.5)));
        assert_eq!(at("g.x-y"), Some(serde_json::json!(3)));
        assert_eq!(at("legs[2].a"), None);

        let mut doc: toml_edit::DocumentMut = "seed = 1\n[[leg]]\ns = 2.0\n[[leg]]\ns = 3.0\n"
            .parse()
            .unwrap();
        let set = |doc: &mut toml_edit::DocumentMut, p: &str, v: toml_edit::Value| {
            FieldPath::parse(p).unwrap().set_toml(doc, v)
        };
        set(&mut doc, "leg[1].s", 9.5.into()).unwrap();
        set(&mut doc, "seed", 7.0.into()).unwrap();
        set(&mut doc, "guidance.law", "lgvf".into()).unwrap();
        set(&mut doc, "leg[0].s", 4.into()).unwrap();
        set(&mut doc, "link.recovery_packets", 3.into()).unwrap();
        let t = doc.to_string();
        assert!(
            t.contains("s = 9.5") && t.contains("seed = 7\n") && t.contains("law = \"lgvf\""),
            "{t}"
        );
        assert!(
            t.contains("s = 4.0\n") && t.contains("recovery_packets = 3\n"),
            "{t}"
        );
        let e = set(&mut doc, "leg[5].s", 1.0.into()).unwrap_err();
        assert!(e.to_string().contains("no element 5"), "{e}");
        let e = set(&mut doc, "seed.x", 1.0.into()).unwrap_err();
        assert!(e.to_string().contains("`seed` is not a table"), "{e}");
    }
}
