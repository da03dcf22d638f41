//! Where the checkout gtt was built from is (for its git commit and its
//! development Python environment), and the one rule for a user-given
//! name that becomes a path.

use std::path::{Path, PathBuf};

/// The project folder: `GTT_PROJECT_DIR` if set, else the repository this
/// build came from. An installed gtt does not need it to be there: its
/// models are built in (`aircraft::catalog`) and its Python environment
/// is found in the user's data folder.
pub fn project_dir() -> PathBuf {
    std::env::var_os("GTT_PROJECT_DIR")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
            built.canonicalize().unwrap_or(built)
        })
}

/// The longest name [`name_issue`] allows, in bytes (all ASCII): far below
/// any file system's limit of 255, with room for the suffixes gtt adds
/// (`-jsbsim`, `-s12345`, `.partial.png`).
pub const NAME_MAX: usize = 100;

/// What [`name_issue`] allows, as its messages say it.
pub const NAME_ALLOWED: &str = "1 to 100 ASCII letters, digits, '_', '-', '.' or '+', \
     not starting with '.' or '-'";

/// Why `name` cannot be a path component, or `None` if it can.
///
/// The one rule for every user string that becomes a file or folder name
/// (a script's `name`, a suite's case and agreement names, a tune's script
/// stems): it must stay one component inside the output folder, so no
/// separator, no `.`/`..`, no absolute path, nothing empty. A leading '.'
/// would hide the folder (and clash with the temporary `.NAME.partial`
/// files of [`crate::files`]); a leading '-' reads as an option to the
/// shell tools a user runs on it. The character set is the one that is
/// the same on every file system gtt runs on, needs no quoting in a shell,
/// an URL or Markdown, and cannot carry markup into a report.
pub fn name_issue(name: &str) -> Option<String> {
    let ok_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '+');
    let why = if name.is_empty() {
        "is empty".to_owned()
    } else if name.len() > NAME_MAX {
        format!("is {} bytes long", name.len())
    } else if let Some(c) = name.chars().find(|c| !ok_char(*c)) {
        format!("has {c:?}")
    } else if name.starts_with(['.', '-']) {
        format!("starts with {:?}", &name[..1])
    } else {
        return None;
    };
    Some(format!(
        "= {name:?} {why}: it names a folder or file in the output folder, so it must be \
         {NAME_ALLOWED}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_is_one_safe_path_component() {
        for good in [
            "paper_flight_test",
            "c172x-28",
            "a.b+c",
            "R2",
            "x".repeat(100).as_str(),
        ] {
            assert_eq!(name_issue(good), None, "{good}");
        }
        let long = "x".repeat(101);
        for (bad, why) in [
            ("", "is empty"),
            (".", "starts with \".\""),
            ("..", "starts with \".\""),
            ("../../elsewhere", "has '/'"),
            ("/abs/x", "has '/'"),
            ("a\\b", "has '\\\\'"),
            (".hidden", "starts with \".\""),
            ("-rf", "starts with \"-\""),
            ("a b", "has ' '"),
            ("javascript:alert(document.cookie)", "has ':'"),
            ("<script>alert(1)</script>", "has '<'"),
            ("é", "has 'é'"),
            ("a\nb", "has '\\n'"),
            (long.as_str(), "is 101 bytes long"),
        ] {
            let m = name_issue(bad).unwrap_or_else(|| panic!("{bad:?} accepted"));
            assert!(m.contains(why), "{bad:?}: {m}");
            assert!(m.contains(NAME_ALLOWED), "{m}");
        }
    }
}
