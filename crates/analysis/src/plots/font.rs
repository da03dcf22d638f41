//! The figures' font: DejaVu Sans 2.37, built into the binary (the
//! `dejavu` crate; the fonts' licence is Bitstream Vera's, which allows
//! redistribution and embedding), so no system font is needed on any
//! platform; `GTT_PLOT_FONT` names another TrueType file to use instead.

use std::path::PathBuf;
use std::sync::OnceLock;

use plotters::style::FontStyle;

use super::error::PlotError;

/// Where the plot text's font comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FontSource {
    /// DejaVu Sans, built into the binary.
    Embedded,
    /// The TrueType file `GTT_PLOT_FONT` names.
    File(PathBuf),
}

/// The font the figures use: `GTT_PLOT_FONT`'s file if set, else the
/// embedded DejaVu Sans. Never a system path.
pub fn font_source() -> FontSource {
    std::env::var_os("GTT_PLOT_FONT")
        .filter(|v| !v.is_empty())
        .map_or(FontSource::Embedded, |p| FontSource::File(PathBuf::from(p)))
}

/// Registers [`font_source`]'s font as plotters' "sans-serif", once per
/// process; every later call returns the first call's outcome.
pub(super) fn ensure_font() -> Result<(), PlotError> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let (bytes, name): (&'static [u8], String) = match font_source() {
            FontSource::Embedded => (dejavu::sans::regular(), "the embedded DejaVu Sans".into()),
            FontSource::File(p) => {
                let bytes = std::fs::read(&p)
                    .map_err(|e| format!("GTT_PLOT_FONT = {}: {e}", p.display()))?;
                (Box::leak(bytes.into_boxed_slice()), p.display().to_string())
            }
        };
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| format!("{name} is not a TrueType font"))
    })
    .clone()
    .map_err(PlotError::Font)
}
