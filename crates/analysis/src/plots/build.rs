//! A run's figure from its specification: the spec's columns taken from
//! the run's data, its labels and title filled in.

use gtt_sim::records::camera::CameraSummary;
use gtt_sim::records::summary::{Frame, Summary};
use gtt_sim::records::surfaces::limits_of;

use super::camera::CameraFigure;
use super::colors::{GREEN, PURPLE, RED};
use super::columns::Column;
use super::figure::Figure;
use super::legs::LegSpan;
use super::run_data::RunData;
use super::series::{Panel, Rule, Series};
use super::spec::{ErrorBound, FigureSpec, Kind, LineSpec, Needs, PanelSpec, Rules, Style};
use super::stack::Stack;
use super::title::fill;
use super::tracks::Tracks;

/// Points on each circle about the target.
const CIRCLE_SEGMENTS: u32 = 72;

/// `spec` drawn from the run's `data`, or `None` where the run lacks what
/// the figure needs.
pub(super) fn figure(
    spec: &FigureSpec,
    data: &RunData,
    summary: &Summary,
    legs: &[LegSpan],
) -> Option<Figure> {
    let has_what_it_needs = match spec.needs {
        Needs::Nothing => true,
        Needs::Column(c) => data.has(c),
        Needs::Camera => summary.camera.is_some(),
    };
    if !has_what_it_needs {
        return None;
    }
    let title = fill(spec.title, summary);
    Some(match spec.kind {
        Kind::Stack { x_label, panels } => Figure::Stack(Stack {
            title,
            x_label: x_label.into(),
            panels: panels.iter().map(|p| panel(p, data, summary)).collect(),
            legs: legs.to_vec(),
        }),
        Kind::Tracks {
            x_label,
            y_label,
            instants,
        } => Figure::Tracks(Tracks {
            title,
            x_label,
            y_label,
            uav: data.uav.clone(),
            target: data.target.clone(),
            circles: circles(&data.target, &summary.frame, instants),
        }),
        Kind::Camera { image, bars } => {
            Figure::Camera(camera(data, summary.camera.as_ref()?, title, (image, bars)))
        }
    })
}

/// A panel of the spec's lines that the run has, with its reference
/// lines.
fn panel(spec: &PanelSpec, data: &RunData, summary: &Summary) -> Panel {
    let mut p = Panel::of(spec.y_label, spec.lines.iter().map(|l| line(l, data)));
    p.rules = rules(spec.rules, summary);
    p.y_range = spec.y_range;
    p
}

/// The reference lines `rules` stands for in the run of `summary`.
fn rules(rules: Rules, summary: &Summary) -> Vec<Rule> {
    let both = |v: f64| vec![-v, v];
    match rules {
        Rules::None => Vec::new(),
        Rules::SurfaceLimits(ch) => {
            let l = limits_of(&summary.frame)[ch as usize];
            let travel = l.travel.map(|t| Rule {
                label: format!("travel limit ±{t}°"),
                color: RED,
                at: both(t),
                vertical: false,
            });
            let linear = l.linear.map(|t| Rule {
                label: format!("end of linear range ±{t}°"),
                color: PURPLE,
                at: both(t),
                vertical: false,
            });
            travel.into_iter().chain(linear).collect()
        }
        Rules::Convergence(bound) => {
            let c = &summary.convergence;
            let (v, unit) = match bound {
                ErrorBound::Y1 => (c.y1_bound_m, " m"),
                ErrorBound::PsiTilde => (c.psi_tilde_bound_rad.to_degrees(), "°"),
            };
            let at = c.time_s.map(|t| Rule {
                label: format!("converged at {t:.1} s"),
                color: GREEN,
                at: vec![t],
                vertical: true,
            });
            let band = Rule {
                label: format!(
                    "convergence bound ±{}{unit} (both errors, {} s)",
                    round(v),
                    round(c.hold_s)
                ),
                color: PURPLE,
                at: both(v),
                vertical: false,
            };
            at.into_iter().chain([band]).collect()
        }
    }
}

/// `v` to at most two decimals, as a label shows it.
fn round(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// A line of the spec, in its style, if the run has its column; a
/// surface's label says which samples it is drawn from.
fn line(spec: &LineSpec, data: &RunData) -> Option<Series> {
    let mut s = data.line(spec.column, spec.label, spec.color)?;
    if matches!(
        spec.column,
        Column::Aileron | Column::Elevator | Column::Rudder
    ) {
        s.label = format!("{} ({})", spec.label, data.surfaces_from);
    }
    match spec.style {
        Style::Line => {}
        Style::Dots => s.dots = true,
        Style::Wrapped(period) => s.wrap = Some(period),
    }
    Some(s)
}

/// The circle of the frame's radius about the target at `instants`
/// instants, the first and the last of the track among them.
fn circles(target: &[(f64, f64)], frame: &Frame, instants: usize) -> Vec<Vec<(f64, f64)>> {
    let gaps = instants.saturating_sub(1).max(1);
    (0..instants)
        .filter_map(|k| target.get(k * target.len().saturating_sub(1) / gaps))
        .map(|&(e, n)| {
            (0..=CIRCLE_SEGMENTS)
                .map(|i| {
                    let a = f64::from(i) * std::f64::consts::TAU / f64::from(CIRCLE_SEGMENTS);
                    (e + frame.radius_m * a.sin(), n + frame.radius_m * a.cos())
                })
                .collect()
        })
        .collect()
}

/// The camera figure: the pixel track grouped by leg (in the order the
/// legs first appear), and the in-view fractions of the legs that have
/// one.
fn camera(
    data: &RunData,
    c: &CameraSummary,
    title: String,
    (image_labels, bar_labels): ((&'static str, &'static str), (&'static str, &'static str)),
) -> CameraFigure {
    let mut track: Vec<(usize, Vec<(f64, f64)>)> = Vec::new();
    for &(leg, u, v) in &data.pixels {
        match track.iter_mut().find(|(l, _)| *l == leg) {
            Some((_, pts)) => pts.push((u, v)),
            None => track.push((leg, vec![(u, v)])),
        }
    }
    let in_view = c
        .legs
        .iter()
        .filter_map(|l| {
            let whole = l.whole_leg?.in_view_fraction;
            Some((
                l.leg,
                whole,
                l.after_convergence.map(|a| a.in_view_fraction),
            ))
        })
        .collect();
    CameraFigure {
        title,
        image_labels,
        bar_labels,
        image_px: (f64::from(c.image_px[0]), f64::from(c.image_px[1])),
        track,
        in_view,
    }
}
