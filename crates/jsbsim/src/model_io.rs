//! A model file without its file outputs and sockets.
//!
//! JSBSim's `FGFDMExec::LoadModel` (src/FGFDMExec.cpp in JSBSim's
//! sources) reads three kinds of direct children of `<fdm_config>` that
//! reach outside the process: `<output>` (through `FGOutput::Load`: a
//! CSV or tabular file created at load, whatever its `name`, a TCP or UDP
//! socket, or a FlightGear socket; its `file=` attribute loads more of
//! them from another file), `<input>` (through `FGInput::Load`: a TCP or
//! UDP socket listening on its `port`) and `<child>` (a second FDM loaded
//! from the aircraft folder, whose own outputs would be read from a file
//! gtt has not composed). `FGFDMExec::disable_output` only stops an
//! output's rows; the file is already created or truncated by then.
//!
//! Two writable properties also write files, in the working folder, when
//! anything sets them: `simulation/do_linearization` (a Scicoslab
//! `<aircraft>_lin.sce`) and `simulation/write-state-file` (an
//! `initfile.<t>.xml`). A flight-control component's `<output>` can set
//! either on every step, so a file that names one is refused
//! ([`refuse_unsafe`]), however the name is spelt (character references
//! included). So is a `file="…"` attribute, on any element, that is
//! absolute or has a `..` component: JSBSim would load that file from
//! outside the composed entry, unchecked.
//!
//! So gtt removes every `<output>` and `<input>` child of the root before
//! JSBSim reads the model (each replaced by a comment saying so) and
//! refuses a model with a `<child>`. The same names deeper in the file
//! (a flight-control component's `<input>` and `<output>` properties)
//! are the model's own wiring and stay.

use std::path::Path;

use quick_xml::events::Event;
use quick_xml::reader::Reader;

use crate::error::BridgeError;

/// `xml` (the model file at `path`) without its root's `<output>` and
/// `<input>` children, and the offset of its closing `</fdm_config>` in
/// the text returned.
pub fn without_io(xml: &str, path: &Path) -> Result<(String, usize), BridgeError> {
    let fail = |problem: String| BridgeError::Compose {
        file: path.to_owned(),
        problem,
    };
    let mut reader = Reader::from_str(xml);
    let mut depth = 0usize;
    let mut cut: Vec<(usize, usize, String)> = Vec::new();
    let at = |r: &Reader<&[u8]>| usize::try_from(r.buffer_position()).unwrap_or(usize::MAX);
    loop {
        let before = at(&reader);
        let event = reader.read_event().map_err(|e| {
            fail(format!(
                "not well-formed XML at byte {}: {e}",
                reader.error_position()
            ))
        })?;
        match event {
            Event::Start(e) | Event::Empty(e)
                if depth == 0 && e.name().as_ref() != b"fdm_config" =>
            {
                return Err(fail(format!(
                    "the root element is <{}>, not <fdm_config>: not a JSBSim model file",
                    String::from_utf8_lossy(e.name().as_ref())
                )));
            }
            Event::Start(e) if depth == 1 && is_io(e.name().as_ref()) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                reader
                    .read_to_end(e.name())
                    .map_err(|err| fail(format!("<{name}> at byte {before}: {err}")))?;
                cut.push((before, at(&reader), name));
            }
            Event::Empty(e) if depth == 1 && is_io(e.name().as_ref()) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                cut.push((before, at(&reader), name));
            }
            Event::Start(e) | Event::Empty(e) if depth == 1 && e.name().as_ref() == b"child" => {
                return Err(fail(format!(
                    "a <child> element at byte {before}: gtt flies one model, and a child \
                     model's outputs and sockets would not be removed; remove the element"
                )));
            }
            // Expat (JSBSim's parser) expands internal entities, so an
            // entity could hold an `<output>` this scan would not see.
            Event::DocType(d) if d.windows(7).any(|w| w.eq_ignore_ascii_case(b"!ENTITY")) => {
                return Err(fail(
                    "an <!ENTITY> declaration: gtt reads the model as JSBSim will, \
                     and an entity could hide an <output>; write its text in place"
                        .into(),
                ));
            }
            Event::Start(_) => depth += 1,
            Event::End(_) if depth == 1 => return Ok(splice(xml, &cut, before)),
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Eof => {
                return Err(fail(
                    "no <fdm_config> element: not a JSBSim model file".into(),
                ));
            }
            _ => {}
        }
    }
}

/// The leaf names of JSBSim's properties that write a file when set.
const WRITERS: [&str; 2] = ["do_linearization", "write-state-file"];

/// Refuses a model's file (`bytes`, read from `path`) that names a
/// property writing a file when set, or whose `file="…"` attribute (on
/// any element: JSBSim's `FGModelLoader` loads one on systems, engines,
/// thrusters, aerodynamics and more) reaches outside the model's folders.
///
/// The names are looked for in the bytes as they are, in the bytes with
/// character references and the predefined entities decoded, and, for a
/// file that parses, in each element's text as Expat hands it to JSBSim
/// (comments dropped, references resolved) and in each attribute's value:
/// `write-state-fil&#x65;` is the same property to JSBSim.
pub fn refuse_unsafe(bytes: &[u8], path: &Path) -> Result<(), BridgeError> {
    refuse_writer_in(&String::from_utf8_lossy(bytes), path, "")?;
    refuse_writer_in(&decode_refs(bytes), path, "")?;
    scan_xml(bytes, path)
}

/// Refuses `text` if it names a writing property; `at` says where.
fn refuse_writer_in(text: &str, path: &Path, at: &str) -> Result<(), BridgeError> {
    match WRITERS.iter().find(|w| text.contains(*w)) {
        Some(w) => Err(BridgeError::Compose {
            file: path.to_owned(),
            problem: format!(
                "names JSBSim's `simulation/{w}`{at}, which writes a file in the working \
                 folder whenever it is set; a model flown by gtt writes no file"
            ),
        }),
        None => Ok(()),
    }
}

/// `bytes` with every `&#N;`, `&#xN;` and predefined entity replaced by
/// its character (anything else left as it is).
fn decode_refs(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut out = String::with_capacity(text.len());
    let mut rest: &str = &text;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        let name = rest[1..].find(';').map(|j| &rest[1..=j]);
        match name.and_then(resolve_ref) {
            Some(c) => {
                out.push_str(&c);
                rest = &rest[name.map_or(0, str::len) + 2..];
            }
            None => {
                out.push('&');
                rest = &rest[1..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// The text of the reference `&name;` (`#N`, `#xN`, or a predefined
/// entity); `None` for any other.
fn resolve_ref(name: &str) -> Option<String> {
    let code = match name.strip_prefix('#') {
        Some(n) => match n.strip_prefix('x').or_else(|| n.strip_prefix('X')) {
            Some(h) => u32::from_str_radix(h, 16).ok(),
            None => n.parse().ok(),
        },
        None => return quick_xml::escape::resolve_predefined_entity(name).map(str::to_owned),
    };
    code.and_then(char::from_u32).map(String::from)
}

/// The structural scan of [`refuse_unsafe`]. A file that does not parse
/// is refused if JSBSim would read it as XML (its name ends `.xml`; it
/// would refuse it too), else left to the byte scans (a model folder may
/// hold notes and data files).
fn scan_xml(bytes: &[u8], path: &Path) -> Result<(), BridgeError> {
    let fail = |problem: String| BridgeError::Compose {
        file: path.to_owned(),
        problem,
    };
    let xml = path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("xml"));
    let mut reader = Reader::from_reader(bytes);
    let mut text = String::new();
    loop {
        let before = reader.buffer_position();
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) if xml => {
                return Err(fail(format!(
                    "not well-formed XML at byte {}: {e}",
                    reader.error_position()
                )));
            }
            Err(_) => return Ok(()),
        };
        let flush = |text: &mut String| {
            let at = format!(" (in the text before byte {before})");
            refuse_writer_in(&std::mem::take(text), path, &at)
        };
        match event {
            Event::Start(e) | Event::Empty(e) => {
                flush(&mut text)?;
                check_attributes(&e, before, path)?;
            }
            Event::End(_) => flush(&mut text)?,
            Event::Text(t) => text.push_str(&String::from_utf8_lossy(&t)),
            Event::CData(t) => text.push_str(&String::from_utf8_lossy(&t)),
            Event::GeneralRef(r) => {
                let name = String::from_utf8_lossy(&r).into_owned();
                match resolve_ref(&name) {
                    Some(c) => text.push_str(&c),
                    None => {
                        return Err(fail(format!(
                            "the reference `&{name};` at byte {before}: gtt reads the model \
                             as JSBSim will, and an entity could hide a property; write its \
                             text in place"
                        )));
                    }
                }
            }
            Event::Eof => return flush(&mut text),
            _ => {}
        }
    }
}

/// Refuses an element (at byte `at` of `path`) whose attribute values
/// name a writing property, or whose `file` attribute is not a plain
/// relative name inside the model's folders.
fn check_attributes(
    e: &quick_xml::events::BytesStart<'_>,
    at: u64,
    path: &Path,
) -> Result<(), BridgeError> {
    let element = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let fail = |problem: String| BridgeError::Compose {
        file: path.to_owned(),
        problem: format!("<{element}> at byte {at}: {problem}"),
    };
    for a in e.attributes() {
        let a = a.map_err(|err| fail(err.to_string()))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| fail(format!("attribute `{key}`: {err}")))?;
        let at = format!(" (attribute `{key}` of <{element}> at byte {at})");
        refuse_writer_in(&value, path, &at)?;
        if key == "file" && !plain_relative(&value) {
            return Err(fail(format!(
                "file=\"{value}\" is not a plain relative name: JSBSim would load a file \
                 outside the model's folders, which gtt has not checked; name a file of the \
                 model's folder (no `..`, not absolute)"
            )));
        }
    }
    Ok(())
}

/// A relative path with no `..` component (spaces around it ignored).
fn plain_relative(value: &str) -> bool {
    use std::path::Component;
    Path::new(value.trim())
        .components()
        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
}

fn is_io(name: &[u8]) -> bool {
    name == b"output" || name == b"input"
}

/// `xml` with each cut range replaced by a comment, and where `end` (an
/// offset in `xml`) falls in the result.
fn splice(xml: &str, cut: &[(usize, usize, String)], end: usize) -> (String, usize) {
    let mut out = String::with_capacity(xml.len());
    let mut from = 0;
    for (a, b, name) in cut {
        out.push_str(&xml[from..*a]);
        out.push_str(&format!(
            "<!-- <{name}> removed by gtt: a model flown by gtt writes no file and opens no socket -->"
        ));
        from = *b;
    }
    let shift = out.len() as isize - from as isize;
    out.push_str(&xml[from..]);
    (out, (end as isize + shift) as usize)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn root_outputs_and_sockets_go_and_component_wiring_stays() {
        let xml = "<?xml version=\"1.0\"?>\n<fdm_config name=\"m\">\n\
            <flight_control><channel><summer><input>a</input><output>b</output></summer>\
            </channel></flight_control>\n\
            <input port=\"1137\"/>\n\
            <output name=\"/abs/x.csv\" type=\"CSV\"><property>b</property></output>\n\
            <output file=\"more.xml\"/>\n\
            <!-- <output> in a comment --></fdm_config>\n";
        let (text, end) = without_io(xml, Path::new("m.xml")).unwrap();
        assert!(
            !text.contains("1137") && !text.contains("/abs/x.csv"),
            "{text}"
        );
        assert!(!text.contains("more.xml"), "{text}");
        assert!(
            text.contains("<input>a</input><output>b</output>"),
            "{text}"
        );
        assert_eq!(text.matches("removed by gtt").count(), 3, "{text}");
        assert!(text[end..].starts_with("</fdm_config>"), "{}", &text[end..]);
    }

    #[test]
    fn a_property_that_writes_a_file_is_refused() {
        let text = b"<fcs_function><output> simulation/do_linearization </output></fcs_function>";
        let e = refuse_unsafe(text, Path::new("s.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("s.xml") && e.contains("do_linearization"), "{e}");
        assert!(
            refuse_unsafe(
                b"<output>simulation/write-state-file</output>",
                Path::new("s.xml")
            )
            .is_err()
        );
        assert!(
            refuse_unsafe(b"<output>fcs/elevator-pos-rad</output>", Path::new("s.xml")).is_ok()
        );
    }

    /// Character references, predefined entities and a comment splitting
    /// the name are what Expat resolves or drops: the property is the same.
    #[test]
    fn a_writing_property_spelt_with_references_is_refused() {
        for text in [
            "<output>simulation/write-state-fil&#x65;</output>",
            "<output>simulation/do_&#108;inearization</output>",
            "<output>simulation/do_lin<!-- -->earization</output>",
            "<output>simulation/write-st&#97;te-file</output>",
            "<switch name=\"simulation/do_&#X6C;inearization\"/>",
        ] {
            let e = refuse_unsafe(text.as_bytes(), Path::new("s.xml"));
            let e = e.map_err(|e| e.to_string()).expect_err(text);
            assert!(
                e.contains("s.xml") && e.contains("simulation/"),
                "{text}: {e}"
            );
        }
        assert!(refuse_unsafe(b"<output>fcs/a&amp;b</output>", Path::new("s.xml")).is_ok());
    }

    /// A `file` attribute on any element must name a file of the model's
    /// folders: `..` and absolute paths are refused, naming the file, the
    /// element and the attribute.
    #[test]
    fn a_file_attribute_outside_the_model_is_refused() {
        for text in [
            "<fdm_config><system file=\"../../../../tmp/trial/evilsys\"/></fdm_config>",
            "<fdm_config><engine file=\"/tmp/evil\"/></fdm_config>",
            "<fdm_config><thruster file=\"a/&#46;&#46;/../x\"/></fdm_config>",
            "<fdm_config><aerodynamics file=\" ../x\"/></fdm_config>",
        ] {
            let e = refuse_unsafe(text.as_bytes(), Path::new("m.xml"));
            let e = e.map_err(|e| e.to_string()).expect_err(text);
            assert!(
                e.contains("m.xml") && e.contains("file=") && e.contains("plain relative"),
                "{text}: {e}"
            );
        }
        let ok = "<fdm_config><system file=\"gtt_inner_loop\"/><engine file=\"Systems/e.xml\"/></fdm_config>";
        assert!(refuse_unsafe(ok.as_bytes(), Path::new("m.xml")).is_ok());
    }

    #[test]
    fn a_child_model_and_a_file_of_another_kind_are_refused() {
        let e = without_io(
            "<fdm_config><child name=\"x\"/></fdm_config>",
            Path::new("m.xml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("m.xml") && e.contains("<child>"), "{e}");
        let e = without_io(
            "<!DOCTYPE fdm_config [<!ENTITY o \"<output name='/x'/>\">]><fdm_config>&o;</fdm_config>",
            Path::new("m.xml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("<!ENTITY>"), "{e}");
        let e = without_io("<system/>", Path::new("s.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not <fdm_config>"), "{e}");
        let e = without_io("<fdm_config><output>", Path::new("b.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("b.xml"), "{e}");
    }
}
