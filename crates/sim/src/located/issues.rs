//! Range and consistency checks of a parsed file: each problem a field
//! path and a message that says what is allowed.

/// An interval end.
#[derive(Clone, Copy)]
pub enum End {
    /// Excluded.
    Open(f64),
    /// Included.
    Closed(f64),
    /// No bound.
    None,
}

/// Problems found, each a field path and a message; [`locate_issues`]
/// turns them into located errors.
///
/// [`locate_issues`]: super::locate_issues
#[derive(Debug, Default)]
pub struct Issues {
    found: Vec<(String, String)>,
    prefix: String,
}

impl Issues {
    /// Records a problem at `path` (relative to the current prefix).
    pub fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        let path = path.into();
        let full = match (self.prefix.is_empty(), path.is_empty()) {
            (true, _) => path,
            (false, true) => self.prefix.clone(),
            (false, false) => format!("{}.{path}", self.prefix),
        };
        self.found.push((full, message.into()));
    }

    /// Runs `f` with paths relative to `prefix` (`"guidance"`).
    pub fn within(&mut self, prefix: &str, f: impl FnOnce(&mut Self)) {
        let scoped = if self.prefix.is_empty() {
            prefix.to_owned()
        } else {
            format!("{}.{prefix}", self.prefix)
        };
        let saved = std::mem::replace(&mut self.prefix, scoped);
        f(self);
        self.prefix = saved;
    }

    /// Checks that `v` is finite and within (lo, hi) with the given ends.
    pub fn range(&mut self, path: impl Into<String>, v: f64, lo: End, hi: End, unit: &str) {
        let path = path.into();
        if !v.is_finite() {
            self.push(path, format!("must be a finite number, got {v}"));
            return;
        }
        let lo_ok = match lo {
            End::Open(l) => v > l,
            End::Closed(l) => v >= l,
            End::None => true,
        };
        let hi_ok = match hi {
            End::Open(h) => v < h,
            End::Closed(h) => v <= h,
            End::None => true,
        };
        if !(lo_ok && hi_ok) {
            let l = match lo {
                End::Open(l) => format!("({l}"),
                End::Closed(l) => format!("[{l}"),
                End::None => "(-inf".to_owned(),
            };
            let h = match hi {
                End::Open(h) => format!("{h})"),
                End::Closed(h) => format!("{h}]"),
                End::None => "inf)".to_owned(),
            };
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            self.push(path, format!("= {v}: must be in {l}, {h}{unit}"));
        }
    }

    /// Checks a direction in degrees: within one turn either way. A larger
    /// one is no direction anyone meant (1e12 degrees has lost every digit
    /// below a turn to rounding).
    pub fn angle(&mut self, path: impl Into<String>, v: f64) {
        self.range(path, v, End::Closed(-360.0), End::Closed(360.0), "deg");
    }

    /// Checks that `v` is finite.
    pub fn finite(&mut self, path: impl Into<String>, v: f64) {
        self.range(path, v, End::None, End::None, "");
    }

    /// Checks a probability, if given: within `lo` and 1 (included).
    pub fn probability(&mut self, path: impl Into<String>, v: Option<f64>, lo: End) {
        if let Some(v) = v {
            self.range(path, v, lo, End::Closed(1.0), "");
        }
    }

    /// Checks a JSBSim property name: non-empty, no spaces.
    pub fn property(&mut self, path: impl Into<String>, name: &str) {
        if name.is_empty() || name.chars().any(char::is_whitespace) {
            self.push(
                path,
                format!("{name:?}: must be a JSBSim property name (`fcs/elevator-pos-rad`)"),
            );
        }
    }

    /// Whether nothing was found.
    pub fn is_empty(&self) -> bool {
        self.found.is_empty()
    }

    /// The problems, as (field path, message).
    pub fn into_inner(self) -> Vec<(String, String)> {
        self.found
    }
}
