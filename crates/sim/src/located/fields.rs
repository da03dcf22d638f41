//! A serde struct's field names, read from its derived `Deserialize`
//! (the schema itself) rather than from an error message's text: the
//! derive hands its `FIELDS` to `Deserializer::deserialize_struct`, and a
//! probe deserializer that only records them is all it takes.

use std::fmt;

use serde::de::{self, Deserialize, Visitor};

/// The field names `T` accepts, in declaration order (empty if `T` is not
/// a struct with named fields).
pub fn fields_of<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    match T::deserialize(Probe) {
        Err(Found::Fields(fields)) => fields,
        _ => &[],
    }
}

/// What the probe found.
#[derive(Debug)]
enum Found {
    Fields(&'static [&'static str]),
    NotAStruct,
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("schema probe")
    }
}

impl std::error::Error for Found {}

impl de::Error for Found {
    fn custom<M: fmt::Display>(_: M) -> Self {
        Found::NotAStruct
    }
}

/// A deserializer that yields no data: it answers every request with what
/// the request revealed.
struct Probe;

impl<'de> de::Deserializer<'de> for Probe {
    type Error = Found;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Found> {
        Err(Found::NotAStruct)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Found> {
        Err(Found::Fields(fields))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize)]
    #[allow(dead_code)]
    struct Spec {
        radius_m: f64,
        #[serde(rename = "law")]
        kind: String,
        #[serde(default)]
        gain: f64,
    }

    #[test]
    fn the_fields_come_from_the_derive() {
        assert_eq!(fields_of::<Spec>(), ["radius_m", "law", "gain"]);
        assert!(fields_of::<f64>().is_empty());
        assert!(fields_of::<Vec<Spec>>().is_empty());
    }
}
