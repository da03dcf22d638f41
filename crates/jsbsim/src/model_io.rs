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
//! ([`refuse_writers`]).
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
/// property writing a file when set.
pub fn refuse_writers(bytes: &[u8], path: &Path) -> Result<(), BridgeError> {
    match WRITERS
        .iter()
        .find(|w| bytes.windows(w.len()).any(|b| b == w.as_bytes()))
    {
        Some(w) => Err(BridgeError::Compose {
            file: path.to_owned(),
            problem: format!(
                "names JSBSim's `simulation/{w}`, which writes a file in the working folder \
                 whenever it is set; a model flown by gtt writes no file"
            ),
        }),
        None => Ok(()),
    }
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
        let e = refuse_writers(text, Path::new("s.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("s.xml") && e.contains("do_linearization"), "{e}");
        assert!(
            refuse_writers(
                b"<output>simulation/write-state-file</output>",
                Path::new("s.xml")
            )
            .is_err()
        );
        assert!(
            refuse_writers(b"<output>fcs/elevator-pos-rad</output>", Path::new("s.xml")).is_ok()
        );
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
