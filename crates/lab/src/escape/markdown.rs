//! Text for Markdown (CommonMark with GitHub's tables): headings, table
//! cells, link text.

/// `t` as inline Markdown text that renders as itself: `<`, `>` and `&`
/// as HTML character references (so no raw HTML and no entity), and a
/// backslash before each of `\`, `` ` ``, `[`, `]`, `|`, `*` and `~` (no
/// code span, link, image, table cell end, emphasis or strike-through) and
/// before a `_` that is not inside a word (one inside a word can neither
/// open nor close emphasis, and `paper_flight` stays as it reads). A line
/// break becomes a space: inline text is one line.
pub fn text(t: &str) -> String {
    let chars: Vec<char> = t.chars().collect();
    let mut out = String::with_capacity(t.len());
    for (i, &c) in chars.iter().enumerate() {
        let word = |j: Option<usize>| {
            j.and_then(|j| chars.get(j))
                .is_some_and(|c| c.is_alphanumeric())
        };
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\n' | '\r' => out.push(' '),
            '\\' | '`' | '[' | ']' | '|' | '*' | '~' => {
                out.push('\\');
                out.push(c);
            }
            '_' if !(word(i.checked_sub(1)) && word(Some(i + 1))) => out.push_str("\\_"),
            c => out.push(c),
        }
    }
    out
}

/// `t` as the content of a table cell: [`text`], its line breaks kept as
/// `<br>` (a cell is one line of the table).
pub fn cell(t: &str) -> String {
    t.split('\n').map(text).collect::<Vec<_>>().join("<br>")
}

/// `t` as a code span: fenced by one more backtick than its longest run
/// of backticks, with a space inside each fence where `t` begins or ends
/// with a backtick or a space (CommonMark strips one such space), so
/// that nothing in `t` ends the span; `t` is one line.
pub fn code(t: &str) -> String {
    let t = t.replace(['\n', '\r'], " ");
    let longest = t.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest + 1);
    let pad = if t.starts_with(['`', ' ']) || t.ends_with(['`', ' ']) {
        " "
    } else {
        ""
    };
    format!("{fence}{pad}{t}{pad}{fence}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

    fn events(md: &str) -> Vec<Event<'_>> {
        Parser::new_ext(md, Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH).collect()
    }

    /// The strings that would be markup if they were not escaped.
    const HOSTILE: [&str; 9] = [
        "<script>alert(1)</script>",
        "<img src=x onerror=alert(1)>",
        "a | b | c",
        "`code`",
        "[x](javascript:alert(1))",
        "![i](x.png)",
        "*em* _em_ ~~s~~",
        "&lt;b&gt;",
        "\\|",
    ];

    /// Each hostile string in a heading and in a table row reads back, to
    /// a real Markdown parser, as that text alone: no HTML, link, image,
    /// code or emphasis, and the table keeps its three columns.
    #[test]
    fn hostile_strings_stay_text_and_the_table_its_columns() {
        for h in HOSTILE {
            let md = format!(
                "## {0}\n\n| a | b | c |\n|---|---|---|\n| {1} | x | y |\n",
                text(h),
                cell(h)
            );
            let mut cells: Vec<String> = Vec::new();
            let mut heading = String::new();
            let mut in_heading = None;
            for e in events(&md) {
                match e {
                    Event::Start(Tag::Heading { .. }) => in_heading = Some(true),
                    Event::Start(Tag::TableCell) => {
                        cells.push(String::new());
                        in_heading = Some(false);
                    }
                    Event::End(TagEnd::Heading(_) | TagEnd::TableCell) => in_heading = None,
                    Event::Text(t) => match in_heading {
                        Some(true) => heading.push_str(&t),
                        Some(false) => cells.last_mut().unwrap().push_str(&t),
                        None => panic!("{h}: text {t:?} outside the heading and the table"),
                    },
                    Event::Start(Tag::Table(_) | Tag::TableHead | Tag::TableRow)
                    | Event::End(_) => {}
                    other => panic!("{h}: {other:?} in\n{md}"),
                }
            }
            assert_eq!(heading, h, "{md}");
            assert_eq!(cells, ["a", "b", "c", h, "x", "y"], "{md}");
        }
    }

    #[test]
    fn names_read_as_before_and_cells_keep_their_lines() {
        assert_eq!(text("paper_flight_120s"), "paper_flight_120s");
        assert_eq!(text("convergence.time_s"), "convergence.time_s");
        assert_eq!(text("_x_"), "\\_x\\_");
        assert_eq!(cell("a|b\nc"), "a\\|b<br>c");
        assert_eq!(code("/work/aircraft/c172x"), "`/work/aircraft/c172x`");
    }

    /// A code span holds any text, backticks and markup included, as it is.
    #[test]
    fn a_code_span_holds_its_text_whole() {
        for t in ["/a/b", "a`b", "``x``", "`", "<script>x</script>", " x "] {
            let md = format!("{}\n", code(t));
            let found: Vec<Event<'_>> = events(&md)
                .into_iter()
                .filter(|e| !matches!(e, Event::Start(Tag::Paragraph) | Event::End(_)))
                .collect();
            assert_eq!(found, [Event::Code(t.into())], "{t:?}: {md}");
        }
    }
}
