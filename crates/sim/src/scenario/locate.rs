//! Maps field paths (`target.leg[2].speed_mps`) to places in the script's
//! text and back, so that every error can name its line and column.

use std::ops::Range;

use toml_edit::{Document, Item};

/// One step of a field path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Seg<'p> {
    Key(&'p str),
    Index(usize),
}

fn segments(path: &str) -> Vec<Seg<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Seg::Key(key));
        }
        for idx in rest.split('[').filter(|s| !s.is_empty()) {
            if let Ok(i) = idx.trim_end_matches(']').parse() {
                out.push(Seg::Index(i));
            }
        }
    }
    out
}

/// The script's text with its TOML structure, when it parses.
pub(crate) struct Locator<'a> {
    text: &'a str,
    doc: Option<Document<&'a str>>,
}

impl<'a> Locator<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        Self {
            text,
            doc: Document::parse(text).ok(),
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub(crate) fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..self.text.floor_char_boundary(offset)];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }

    /// The span of the value at `path`, or of the deepest enclosing key or
    /// table present in the file (a defaulted field is not in the file).
    pub(crate) fn span_of(&self, path: &str) -> Option<Range<usize>> {
        let doc = self.doc.as_ref()?;
        let mut item: &Item = doc.as_item();
        let mut best: Option<Range<usize>> = None;
        for seg in segments(path) {
            let next = match seg {
                Seg::Key(k) => {
                    let Some(t) = item.as_table_like() else { break };
                    let Some((key, value)) = t.get_key_value(k) else {
                        break;
                    };
                    best = key.span().or(best);
                    value
                }
                Seg::Index(i) => match item {
                    Item::ArrayOfTables(a) => match a.get(i) {
                        Some(t) => {
                            best = t.span().or(best);
                            // Tables inside an array have no Item wrapper:
                            // descend through their entries by hand.
                            return self.span_in_table(t, path, best);
                        }
                        None => break,
                    },
                    Item::Value(v) => match v.as_array().and_then(|a| a.get(i)) {
                        Some(v) => {
                            best = v.span().or(best);
                            break;
                        }
                        None => break,
                    },
                    _ => break,
                },
            };
            item = next;
            if let Some(s) = item.span() {
                best = Some(s);
            }
        }
        best
    }

    /// Continues [`span_of`](Self::span_of) inside an element of an array of
    /// tables: the remaining path after the element's index.
    fn span_in_table(
        &self,
        table: &toml_edit::Table,
        path: &str,
        best: Option<Range<usize>>,
    ) -> Option<Range<usize>> {
        // The remainder is the part after the first `]`.
        let rest = path
            .split_once(']')
            .map(|(_, r)| r.trim_start_matches('.'))?;
        if rest.is_empty() {
            return best;
        }
        let mut best = best;
        let mut current: &dyn toml_edit::TableLike = table;
        for seg in segments(rest) {
            let Seg::Key(k) = seg else { break };
            let Some((key, value)) = current.get_key_value(k) else {
                break;
            };
            best = key.span().or(best);
            if let Some(s) = value.span() {
                best = Some(s);
            }
            match value.as_table_like() {
                Some(t) => current = t,
                None => break,
            }
        }
        best
    }

    /// The dotted path of the deepest key whose key or value contains the
    /// byte `offset`.
    pub(crate) fn path_at(&self, offset: usize) -> Option<String> {
        let doc = self.doc.as_ref()?;
        let mut found = None;
        walk(doc.as_table(), String::new(), offset, &mut found);
        found
    }
}

fn contains(span: Option<Range<usize>>, offset: usize) -> bool {
    span.is_some_and(|s| s.start <= offset && offset < s.end.max(s.start + 1))
}

fn walk(
    table: &dyn toml_edit::TableLike,
    prefix: String,
    offset: usize,
    found: &mut Option<String>,
) {
    for (k, item) in table.iter() {
        let path = if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        };
        let key_span = table.get_key_value(k).and_then(|(key, _)| key.span());
        if contains(key_span, offset) || contains(item.span(), offset) {
            *found = Some(path.clone());
        }
        match item {
            Item::Table(t) => walk(t, path, offset, found),
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    if contains(t.span(), offset) {
                        *found = Some(p.clone());
                    }
                    walk(t, p, offset, found);
                }
            }
            Item::Value(v) => {
                if let Some(t) = v.as_inline_table() {
                    walk(t, path, offset, found);
                }
            }
            Item::None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "a = 1\n[b]\nc = \"x\"\n[[d]]\ne = 2.0\n[[d]]\ne = 3.5\nf = { g = 4 }\n";

    #[test]
    fn finds_spans_of_nested_paths() {
        let l = Locator::new(TEXT);
        let (line, col) = l.line_col(l.span_of("b.c").unwrap().start);
        assert_eq!((line, col), (3, 5));
        let (line, _) = l.line_col(l.span_of("d[1].e").unwrap().start);
        assert_eq!(line, 7);
        let (line, _) = l.line_col(l.span_of("d[1].f.g").unwrap().start);
        assert_eq!(line, 8);
        // A missing field falls back to its table.
        let (line, _) = l.line_col(l.span_of("d[0].missing").unwrap().start);
        assert_eq!(line, 4);
    }

    #[test]
    fn finds_path_at_offset() {
        let l = Locator::new(TEXT);
        let off = TEXT.find("3.5").unwrap();
        assert_eq!(l.path_at(off).as_deref(), Some("d[1].e"));
        let off = TEXT.find("\"x\"").unwrap();
        assert_eq!(l.path_at(off).as_deref(), Some("b.c"));
    }
}
