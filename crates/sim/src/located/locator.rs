//! Maps field paths (`target.leg[2].speed_mps`) to places in the script's
//! text and back, so that every error can name its line and column.

use std::ops::Range;

use toml_edit::{Document, Item};

use crate::field_path::{FieldPath, Segment as Seg};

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
        let path = FieldPath::parse(path).ok()?;
        let mut item: &Item = doc.as_item();
        let mut best: Option<Range<usize>> = None;
        let segs = path.segments();
        for (n, seg) in segs.iter().enumerate() {
            let next = match seg {
                Seg::Key(k) => {
                    let k = k.as_str();
                    let Some(t) = item.as_table_like() else { break };
                    let Some((key, value)) = t.get_key_value(k) else {
                        break;
                    };
                    best = key.span().or(best);
                    value
                }
                Seg::Index(i) => match item {
                    Item::ArrayOfTables(a) => match a.get(*i) {
                        Some(t) => {
                            best = t.span().or(best);
                            // Tables inside an array have no Item wrapper:
                            // descend through their entries by hand.
                            return Self::span_in_table(t, &segs[n + 1..], best);
                        }
                        None => break,
                    },
                    Item::Value(v) => match v.as_array().and_then(|a| a.get(*i)) {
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
    /// tables with the path's remaining segments.
    fn span_in_table(
        table: &toml_edit::Table,
        rest: &[Seg],
        best: Option<Range<usize>>,
    ) -> Option<Range<usize>> {
        let mut best = best;
        let mut current: &dyn toml_edit::TableLike = table;
        for seg in rest {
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
