//! Relative links made of percent-encoded path segments.

/// `s` as one URL path segment: every byte but RFC 3986's unreserved ones
/// (ASCII letters, digits, `-`, `.`, `_`, `~`) percent-encoded, so that a
/// segment can hold no '/', '?', '#' or ':' (no scheme, no query).
pub fn segment(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~') {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// A link relative to the page, down the folders `segments` (the last one
/// the file), each percent-encoded; `None` if any is empty, `.` or `..`
/// (which a browser resolves, even percent-encoded, to this folder or the
/// one above: a link from a report stays inside the report's folder).
/// It never starts with a scheme (`javascript:`): a ':' is encoded.
pub fn relative(segments: &[&str]) -> Option<String> {
    if segments.is_empty() || segments.iter().any(|s| matches!(*s, "" | "." | "..")) {
        return None;
    }
    Some(
        segments
            .iter()
            .map(|s| segment(s))
            .collect::<Vec<_>>()
            .join("/"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_is_percent_encoded_and_a_link_stays_below() {
        assert_eq!(segment("paper_flight-1.5~"), "paper_flight-1.5~");
        assert_eq!(
            segment("javascript:alert(document.cookie)"),
            "javascript%3Aalert%28document.cookie%29"
        );
        assert_eq!(segment("a/b?c#d é"), "a%2Fb%3Fc%23d%20%C3%A9");
        assert_eq!(
            relative(&["case", "report.html"]).as_deref(),
            Some("case/report.html")
        );
        let js = relative(&["javascript:alert(1)", "report.html"]).unwrap();
        assert!(!js.contains(':') && js.ends_with("/report.html"), "{js}");
        for bad in [&[][..], &[""], &["..", "x"], &["a", ".", "x"]] {
            assert_eq!(relative(bad), None, "{bad:?}");
        }
    }
}
