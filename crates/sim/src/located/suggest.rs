//! "Did you mean …?": the one place a misspelt name (a field, a law, a
//! plant, a summary key) gets the nearest known one suggested.

/// How close (Jaro–Winkler similarity, 0–1) a known name must be to be
/// suggested. 0.8 catches a dropped, doubled or swapped letter in names of
/// four letters or more (`orbt` → `orbit` scores 0.95, `radius` →
/// `radius_m` 0.95) without proposing an unrelated name (`lgvf` against
/// `orbit` scores 0).
pub const SIMILARITY: f64 = 0.8;

/// How the suggestion is quoted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quote {
    /// A key or field, as `` `radius_m` ``.
    Key,
    /// A string value, as `"orbit"`.
    Value,
}

/// The known name nearest to `given`, if it is close enough.
pub fn nearest<'a>(given: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known
        .into_iter()
        .map(|k| (strsim::jaro_winkler(given, k), k))
        .filter(|(score, _)| *score > SIMILARITY)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

/// `" (did you mean `x`?)"` for the nearest known name, or `""`.
pub fn did_you_mean<'a>(given: &str, known: impl IntoIterator<Item = &'a str>, q: Quote) -> String {
    nearest(given, known).map_or_else(String::new, |k| match q {
        Quote::Key => format!(" (did you mean `{k}`?)"),
        Quote::Value => format!(" (did you mean {k:?}?)"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_names_are_suggested_and_far_ones_not() {
        let laws = ["moving-path", "lgvf", "orbit"];
        assert_eq!(nearest("orbt", laws), Some("orbit"));
        assert_eq!(nearest("movingpath", laws), Some("moving-path"));
        assert_eq!(nearest("pursuit", laws), None);
        assert_eq!(
            did_you_mean("radius", ["radius_m", "direction"], Quote::Key),
            " (did you mean `radius_m`?)"
        );
        assert_eq!(
            did_you_mean("kinematc", ["jsbsim", "kinematic"], Quote::Value),
            " (did you mean \"kinematic\"?)"
        );
        assert_eq!(did_you_mean("zzz", ["jsbsim"], Quote::Value), "");
    }
}
