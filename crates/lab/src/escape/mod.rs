//! Every user string that reaches a report goes through one of these, for
//! the context it lands in: a case's or a run's name, a message, a folder
//! read from disk. Names are already restricted by
//! [`gtt_sim::paths::name_issue`]; escaping here as well means a report
//! stays inert text whatever reaches it (a folder someone else made, a
//! message quoting a file).
//!
//! - [`html`]: text and quoted attribute values, and relative links;
//! - [`markdown`]: inline text and table cells;
//! - [`url`]: relative links made of percent-encoded path segments.
//!
//! JUnit XML is written with quick-xml, which escapes its text and
//! attributes itself (`crate::junit`).

pub mod html;
pub mod markdown;
pub mod url;
