//! A figure of a run as data: which log columns it draws, on which axes,
//! with which labels, colours and styles, at which size. The catalogue
//! (the `catalogue` module) is a list of these; the engine draws them.

use plotters::style::RGBColor;

use gtt_sim::records::surfaces::SurfaceChannel;

use super::columns::Column;

/// A figure's size in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Size {
    /// Always this size, (width, height).
    Fixed(u32, u32),
    /// `width` wide, `panel` high per stacked panel (one at least) and
    /// `title` more for the title.
    Stacked {
        /// The figure's width.
        width: u32,
        /// Each panel's height.
        panel: u32,
        /// The title's height.
        title: u32,
    },
    /// `panel` wide per panel side by side (one at least), `height` high.
    SideBySide {
        /// Each panel's width.
        panel: u32,
        /// The figure's height.
        height: u32,
    },
}

impl Size {
    /// (width, height) of a figure of `panels` panels.
    pub(super) fn pixels(self, panels: usize) -> (u32, u32) {
        let n = panels.max(1) as u32;
        match self {
            Self::Fixed(w, h) => (w, h),
            Self::Stacked {
                width,
                panel,
                title,
            } => (width, panel * n + title),
            Self::SideBySide { panel, height } => (panel * n, height),
        }
    }
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Style {
    /// Joined.
    Line,
    /// Dots (on/off signals).
    Dots,
    /// Joined, but broken where the angle wraps by this period (deg).
    Wrapped(f64),
}

/// One line of a panel: a column, its legend label, its colour and style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LineSpec {
    pub(super) column: Column,
    pub(super) label: &'static str,
    pub(super) color: RGBColor,
    pub(super) style: Style,
}

impl LineSpec {
    /// A joined line of `column`.
    pub(super) const fn new(column: Column, label: &'static str, color: RGBColor) -> Self {
        Self {
            column,
            label,
            color,
            style: Style::Line,
        }
    }

    /// The same line, drawn in `style`.
    pub(super) const fn drawn(self, style: Style) -> Self {
        Self { style, ..self }
    }
}

/// Reference lines a panel draws, from the run's summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Rules {
    /// None.
    None,
    /// The surface's travel limit and the end of its linear range, both
    /// signs, from the summary's frame (the model's adaptor file).
    SurfaceLimits(SurfaceChannel),
    /// The instant the run converged, and the convergence bound of this
    /// error (y₁ or ψ̃), both signs, from the summary's convergence.
    Convergence(ErrorBound),
}

/// Which of the convergence criterion's bounds a panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum ErrorBound {
    /// |y₁|, m.
    Y1,
    /// |ψ̃|, deg.
    PsiTilde,
}

/// One stacked panel: its y label, its lines (those of columns the log
/// lacks drop out), its reference lines, and a fixed y range for a
/// close-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PanelSpec {
    pub(super) y_label: &'static str,
    pub(super) lines: &'static [LineSpec],
    pub(super) rules: Rules,
    pub(super) y_range: Option<(f64, f64)>,
}

impl PanelSpec {
    /// A panel of `lines` on the data's range, without reference lines.
    pub(super) const fn new(y_label: &'static str, lines: &'static [LineSpec]) -> Self {
        Self {
            y_label,
            lines,
            rules: Rules::None,
            y_range: None,
        }
    }

    /// The same panel with `rules`.
    pub(super) const fn ruled(self, rules: Rules) -> Self {
        Self { rules, ..self }
    }

    /// The same panel on the fixed y range `[lo, hi]`.
    pub(super) const fn close_up(self, lo: f64, hi: f64) -> Self {
        Self {
            y_range: Some((lo, hi)),
            ..self
        }
    }
}

/// What a run must have for a figure to be drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Needs {
    /// Nothing: every run gets the figure.
    Nothing,
    /// Data in this column (the surfaces, which a kinematic plant lacks).
    Column(Column),
    /// A camera.
    Camera,
}

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    /// Stacked panels of time series, the target's legs shaded.
    Stack {
        x_label: &'static str,
        panels: &'static [PanelSpec],
    },
    /// The UAV's and the target's tracks, with the circle about the target
    /// at `instants` instants evenly spread over the run.
    Tracks {
        x_label: &'static str,
        y_label: &'static str,
        instants: usize,
    },
    /// The camera's image with the target's pixel track, and the in-view
    /// fraction per leg; labels (x, y) of each chart.
    Camera {
        image: (&'static str, &'static str),
        bars: (&'static str, &'static str),
    },
}

/// A figure of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FigureSpec {
    /// The file name, without extension.
    pub(super) stem: &'static str,
    /// The title; `{scenario}`, `{radius_m}`, and for a camera
    /// `{image_w}`, `{image_h}` and `{hfov_deg}` are filled in from the
    /// run's summary (the `title` module).
    pub(super) title: &'static str,
    pub(super) needs: Needs,
    pub(super) kind: Kind,
    pub(super) size: Size,
}

/// Stacked panels drawn from data a caller gives (not a run's columns):
/// the file, the title and the x label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StackSpec {
    pub(super) stem: &'static str,
    pub(super) title: &'static str,
    pub(super) x_label: &'static str,
}

/// Several runs overlaid (`gtt compare`): each channel a panel of time
/// series, one line per run, and a panel of its histogram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OverlaySpec {
    /// Each channel's y label and column.
    pub(super) channels: &'static [(&'static str, Column)],
    /// The time series figure.
    pub(super) timeseries: StackSpec,
    /// The histogram figure; its y labels are the channels' after
    /// `hist_y_prefix`.
    pub(super) histograms: StackSpec,
    pub(super) hist_y_prefix: &'static str,
    /// About how many bins each histogram has, of a round width over the
    /// runs' range of the channel.
    pub(super) bins: usize,
    pub(super) size: Size,
}
