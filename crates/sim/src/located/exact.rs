//! Fixed-length arrays read strictly. serde's own `[T; N]` reads the first
//! N elements of a TOML array and never looks at the rest, so
//! `attitude_bias_deg = [1, 2, 3, 4]` would fly as `[1, 2, 3]` and a bound
//! `[0, 1, 2]` would judge as `[0, 1]`: these read the whole array and
//! refuse any other length, at the array's place in the file. Use them
//! with `#[serde(deserialize_with = "…")]`.

use std::collections::BTreeMap;

use serde::de::{self, Deserialize, Deserializer};

/// `[T; N]` read from an array of exactly N elements.
struct Exactly<T, const N: usize>([T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exactly<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v: Vec<T> = Vec::deserialize(d)?;
        let n = v.len();
        v.try_into().map(Exactly).map_err(|_: Vec<T>| {
            de::Error::custom(format!(
                "expected an array of exactly {N} elements, found {n}"
            ))
        })
    }
}

/// A `[T; N]` field: exactly N elements.
pub fn exactly<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Exactly::<T, N>::deserialize(d).map(|e| e.0)
}

/// An `Option<[T; N]>` field (with `#[serde(default)]`): exactly N
/// elements when given.
pub fn exactly_opt<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<Exactly<T, N>>::deserialize(d).map(|o| o.map(|e| e.0))
}

/// A table of `[T; N]` (`physical = { y1_m = [0, 30] }`): each exactly N
/// elements.
pub fn exactly_map<'de, D, T, const N: usize>(d: D) -> Result<BTreeMap<String, [T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    BTreeMap::<String, Exactly<T, N>>::deserialize(d)
        .map(|m| m.into_iter().map(|(k, e)| (k, e.0)).collect())
}

/// A table field (`[wind]`, `[target.gps]`) read only from a table. serde
/// reads a struct from an array too, field by field in declaration order,
/// so `wind = [1]` would fly as `speed_mps = 1` and `origin = [38, -9]`
/// as a latitude and longitude: refused here, as any other wrong type.
pub fn table<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    match toml::Value::deserialize(d)? {
        toml::Value::Table(t) => crate::scenario::from_table(t),
        other => Err(de::Error::custom(format!(
            "invalid type: {}, expected a table",
            other.type_str()
        ))),
    }
}

/// An optional table field (with `#[serde(default)]`), as [`table`].
pub fn table_opt<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    table(d).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    struct S {
        #[serde(deserialize_with = "exactly")]
        a: [f64; 3],
        #[serde(default, deserialize_with = "exactly_opt")]
        b: Option<[f64; 2]>,
        #[serde(default, deserialize_with = "exactly_map")]
        c: BTreeMap<String, [f64; 2]>,
    }

    fn parse(text: &str) -> Result<S, String> {
        crate::located::parse_located::<S>(text, std::path::Path::new("t.toml"))
            .map_err(|e| e.to_string())
    }

    #[test]
    fn only_the_exact_length_is_accepted() {
        let s = parse("a = [1, 2, 3]\nb = [4, 5]\nc = { x = [0, 1] }\n").unwrap();
        assert_eq!(
            (s.a, s.b, s.c["x"]),
            ([1.0, 2.0, 3.0], Some([4.0, 5.0]), [0.0, 1.0])
        );
        for (text, line, field) in [
            ("a = [1, 2, 3, 4]\n", 1, "a"),
            ("a = [1, 2]\n", 1, "a"),
            ("a = [1, 2, 3]\nb = [1, 2, 3]\n", 2, "b"),
            ("a = [1, 2, 3]\n[c]\nx = [0, 1, 2]\n", 3, "c.x"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(
                e.contains(&format!("t.toml:{line}:"))
                    && e.contains(&format!("field `{field}`"))
                    && e.contains("exactly"),
                "{text:?}: {e}"
            );
        }
    }
}
