//! Text for HTML: element content and quoted attribute values, and links.

/// `t` as HTML text, safe as element content and as the value of an
/// attribute quoted with `"` or `'`: `&`, `<`, `>`, `"` and `'` become
/// character references, so `t` can open no element, close no attribute
/// and start no entity.
pub fn text(t: &str) -> String {
    let mut out = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The value of an `href` or `src` attribute to a file below the page's
/// folder ([`super::url::relative`], then [`text`]); `None` if a segment
/// would leave the folder.
pub fn href(segments: &[&str]) -> Option<String> {
    super::url::relative(segments).map(|u| text(&u))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use html5gum::{Token, Tokenizer};

    /// Strings that would be markup, a link's scheme or an attribute's end
    /// if they were not escaped.
    pub(crate) const HOSTILE: [&str; 7] = [
        "<script>alert(1)</script>",
        "<img src=x onerror=alert(1)>",
        "javascript:alert(document.cookie)",
        "\" onmouseover=\"alert(1)",
        "' onfocus='alert(1)",
        "&lt;b&gt;&amp;",
        "../../elsewhere",
    ];

    /// The start tags of `page` as a real HTML tokenizer reads them: each
    /// name with its attributes (name, value).
    pub(crate) fn tags(page: &str) -> Vec<(String, Vec<(String, String)>)> {
        let s = |h: &[u8]| String::from_utf8_lossy(h).into_owned();
        Tokenizer::new(page)
            .flatten()
            .filter_map(|t| match t {
                Token::StartTag(t) => Some((
                    s(&t.name),
                    t.attributes
                        .iter()
                        .map(|(k, v)| (s(k), s(v)))
                        .collect::<Vec<_>>(),
                )),
                _ => None,
            })
            .collect()
    }

    /// The text of `page` as the tokenizer reads it (references decoded).
    pub(crate) fn texts(page: &str) -> String {
        Tokenizer::new(page)
            .flatten()
            .filter_map(|t| match t {
                Token::String(s) => Some(String::from_utf8_lossy(&s).into_owned()),
                _ => None,
            })
            .collect()
    }

    /// Each hostile string, escaped into text and into both kinds of quoted
    /// attribute, is read back as that text and that value: no element,
    /// no attribute came from it.
    #[test]
    fn hostile_strings_stay_text_and_attribute_values() {
        for h in HOSTILE {
            let page = format!(
                "<p title=\"{0}\" lang='{0}'>{0}</p><a href=\"{1}\">x</a>",
                text(h),
                href(&["run", h]).unwrap_or_default()
            );
            let found = tags(&page);
            assert_eq!(found.len(), 2, "{h}: {found:?}");
            let (p, a) = (&found[0], &found[1]);
            assert_eq!(p.0, "p");
            assert_eq!(
                p.1,
                [
                    ("lang".into(), h.to_owned()),
                    ("title".into(), h.to_owned())
                ],
                "{h}"
            );
            assert_eq!(a.0, "a");
            assert_eq!(a.1.len(), 1, "{h}: {a:?}");
            let link = &a.1[0].1;
            assert!(
                link.is_empty() || (link.starts_with("run/") && !link.contains(':')),
                "{h}: {link}"
            );
            assert_eq!(texts(&page), format!("{h}x"), "{h}");
        }
    }
}
