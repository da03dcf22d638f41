//! A figure's title from its template: `{key}`s filled in from the run's
//! summary.

use gtt_sim::records::summary::Summary;

/// The value of `key` for the run of `summary`, if it has one.
fn value(key: &str, summary: &Summary) -> Option<String> {
    let camera = summary.camera.as_ref();
    Some(match key {
        "scenario" => summary.scenario.clone(),
        "radius_m" => summary.frame.radius_m.to_string(),
        "image_w" => camera?.image_px[0].to_string(),
        "image_h" => camera?.image_px[1].to_string(),
        "hfov_deg" => camera?.hfov_deg.to_string(),
        _ => return None,
    })
}

/// `template` with each `{key}` replaced by its value, in one pass (a
/// value is never searched for keys); an unknown key stays as written.
pub(super) fn fill(template: &str, summary: &Summary) -> String {
    let mut out = String::with_capacity(template.len() + 32);
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else {
            out.push_str(&rest[open..]);
            return out;
        };
        match value(&after[..close], summary) {
            Some(v) => out.push_str(&v),
            None => out.push_str(&rest[open..=open + 1 + close]),
        }
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_filled_once_and_unknown_ones_kept() {
        let mut s = Summary::example();
        s.scenario = "a {radius_m} b".into();
        s.frame.radius_m = 150.0;
        assert_eq!(
            fill("{scenario}: R = {radius_m} m {nope} {", &s),
            "a {radius_m} b: R = 150 m {nope} {"
        );
        s.camera = None;
        assert_eq!(fill("{image_w}", &s), "{image_w}");
    }
}
