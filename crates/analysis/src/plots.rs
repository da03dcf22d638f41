//! The seed's figures from a run log, as PNG and SVG:
//!
//! | file | the seed's | shows |
//! |---|---|---|
//! | `fig07_tracks` | Fig. 7 | north–east tracks of UAV and target, the circle at six instants |
//! | `fig08_surfaces` | Fig. 8 | aileron, elevator, rudder |
//! | `fig09_target_wind` | Fig. 9 | target speed and wind speed, truth and estimate |
//! | `fig10_errors` | Fig. 10 | y₁ and ψ̃ |
//! | `fig11_link` | Fig. 11 | link latency and losses |
//! | `fig12_airspeed_bank` | Fig. 12 | airspeed and bank, reference and actual |
//! | `fig13_camera` | — | with a camera: the target's pixel track in the image, coloured by leg, and the fraction of frames with it in view per leg |
//! | `fig14_geolocation` | — | with a camera: the geolocation error at the ground station, slant range, and the target in view |
//!
//! Text is set in DejaVu Sans 2.37, built into the binary (the `dejavu`
//! crate; the fonts' licence is Bitstream Vera's, which allows
//! redistribution and embedding), so no system font is needed on any
//! platform; `GTT_PLOT_FONT` names another TrueType file to use instead.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use gtt_sim::log::{LogRow, read_rows};
use gtt_sim::summary::{Frame, Summary};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::decimate::{Every, MinMax};
use crate::runlog::{RunLog, RunLogError};

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// No usable font.
    #[error("no font for plot text: {0}")]
    Font(String),
    /// The log could not be read.
    #[error(transparent)]
    Log(#[from] RunLogError),
    /// Drawing or writing a file failed.
    #[error("drawing {}: {message}", file.display())]
    Draw {
        /// The figure file.
        file: PathBuf,
        /// What failed.
        message: String,
    },
}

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

fn ensure_font() -> Result<(), PlotError> {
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

/// One line (or set of points) of a panel.
struct Series {
    label: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
    dots: bool,
    /// The period of a wrapped angle (360 for ψ̃ in (−180°, 180°]): the
    /// line is broken where it wraps instead of drawn across the panel.
    wrap: Option<f64>,
}

/// `points` cut into runs that each stay on one side of a wrap: a jump of
/// more than half the period between neighbours is a wrap, not motion.
fn unwrapped_runs(points: &[(f64, f64)], period: Option<f64>) -> Vec<&[(f64, f64)]> {
    let Some(p) = period else {
        return vec![points];
    };
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..points.len() {
        if (points[i].1 - points[i - 1].1).abs() > 0.5 * p {
            runs.push(&points[start..i]);
            start = i;
        }
    }
    runs.push(&points[start..]);
    runs.retain(|r| !r.is_empty());
    runs
}

/// A target leg's time span, for the shading of time-series figures.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LegSpan {
    leg: usize,
    start_s: f64,
    end_s: f64,
}

/// The corner of a panel whose quarter holds the fewest of its points:
/// where the legend covers the least data.
fn quiet_corner(
    points: impl Iterator<Item = (f64, f64)>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    // The legend box spans about a third of the width and of the height.
    let (xl, xr) = (x0 + (x1 - x0) / 3.0, x1 - (x1 - x0) / 3.0);
    let (yb, yt) = (y0 + (y1 - y0) / 3.0, y1 - (y1 - y0) / 3.0);
    let mut n = [0usize; 4]; // upper right, upper left, lower right, lower left
    for (x, y) in points {
        let (right, left, top, bottom) = (x >= xr, x <= xl, y >= yt, y <= yb);
        n[0] += usize::from(right && top);
        n[1] += usize::from(left && top);
        n[2] += usize::from(right && bottom);
        n[3] += usize::from(left && bottom);
    }
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    // The first of the emptiest, upper right preferred.
    let best = (0..4).min_by_key(|&k| (n[k], k)).unwrap_or(0);
    corners[best].clone()
}

impl Series {
    /// A line of `points`, or `None` where there are none to draw.
    fn line(label: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Option<Self> {
        (!points.is_empty()).then(|| Self {
            label: label.to_owned(),
            color,
            points,
            dots: false,
            wrap: None,
        })
    }
}

/// One stacked panel of a time-series figure.
struct Panel {
    y_label: String,
    series: Vec<Series>,
}

impl Panel {
    /// A panel of the series that have data; absent columns drop out.
    fn of(y_label: &str, series: impl IntoIterator<Item = Option<Series>>) -> Self {
        Self {
            y_label: y_label.to_owned(),
            series: series.into_iter().flatten().collect(),
        }
    }
}

enum Figure {
    Time {
        title: String,
        x_label: String,
        panels: Vec<Panel>,
        /// Target legs to shade and label (time-series figures of a run).
        legs: Vec<LegSpan>,
    },
    Tracks {
        title: String,
        uav: Vec<(f64, f64)>,
        target: Vec<(f64, f64)>,
        circles: Vec<Vec<(f64, f64)>>,
    },
    /// Trade-off fronts, side by side.
    Fronts {
        title: String,
        panels: Vec<FrontPanel>,
    },
    /// The camera's image with the target's pixel track, and the in-view
    /// fraction per leg.
    Camera(CameraFigure),
}

/// What [`Figure::Camera`] draws.
struct CameraFigure {
    title: String,
    image_px: (f64, f64),
    /// Pixel track points per leg.
    track: Vec<(usize, Vec<(f64, f64)>)>,
    /// Per leg: its index, the fraction in view over the leg and after
    /// convergence.
    in_view: Vec<(usize, f64, Option<f64>)>,
}

/// One trade-off panel of [`write_fronts`]: every evaluation, those that
/// broke a constraint, the front, and marked points (the defaults, the
/// chosen one).
#[derive(Debug, Clone, Default)]
pub struct FrontPanel {
    /// The x axis's label (a tracking figure).
    pub x_label: String,
    /// The y axis's label (a wear or energy figure).
    pub y_label: String,
    /// Evaluations that met every constraint.
    pub feasible: Vec<(f64, f64)>,
    /// Evaluations that broke one.
    pub infeasible: Vec<(f64, f64)>,
    /// The front, along x.
    pub front: Vec<(f64, f64)>,
    /// Labelled marks.
    pub marks: Vec<(String, (f64, f64))>,
}

/// A chart's legend, in the corner of its data with the fewest points.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    points: impl Iterator<Item = (f64, f64)>,
    (x, y): ((f64, f64), (f64, f64)),
    font_px: u32,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    legend_at(chart, quiet_corner(points, x, y), font_px)
}

/// A chart's legend at `position`.
fn legend_at<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    position: SeriesLabelPosition,
    font_px: u32,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_px))
        .draw()
        .map_err(|err| err.to_string())
}

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREEN_: RGBColor = RGBColor(44, 160, 44);
const RED_: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(150, 150, 150);

/// Time bins per figure: two per pixel column of the 1200 px figures.
const BINS: usize = 2400;
/// Points kept of each track (UAV, target) on the plane and the map.
pub const MAX_TRACK_POINTS: usize = 20_000;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// A time series of the figures: its name and how to read it off a row.
type Extract = fn(&LogRow) -> Option<f64>;

/// Every time series the figures draw, read in one pass over the log.
const SERIES: [(&str, Extract); 19] = [
    ("aileron", |r| r.aileron_rad.map(|v| v * DEG)),
    ("elevator", |r| r.elevator_rad.map(|v| v * DEG)),
    ("rudder", |r| r.rudder_rad.map(|v| v * DEG)),
    ("target_speed", |r| Some(r.target_speed_mps)),
    ("target_est_speed", |r| r.target_est_speed_mps),
    ("wind", |r| Some(r.wind_n_mps.hypot(r.wind_e_mps))),
    ("wind_est", |r| {
        Some(r.wind_est_n_mps.hypot(r.wind_est_e_mps))
    }),
    ("y1", |r| r.y1_m),
    ("psi_tilde", |r| r.psi_tilde_rad.map(|v| v * DEG)),
    ("latency", |r| r.link_latency_s),
    ("link_up", |r| Some(f64::from(u8::from(r.link_up)))),
    ("airspeed_cmd", |r| Some(r.airspeed_cmd_mps)),
    ("airspeed", |r| Some(r.airspeed_cas_mps)),
    ("airspeed_tas", |r| Some(r.airspeed_tas_mps)),
    ("bank_cmd", |r| Some(r.bank_cmd_rad * DEG)),
    ("bank", |r| Some(r.bank_rad * DEG)),
    ("geo_error", |r| {
        Some((r.geo_n_m? - r.target_n_m).hypot(r.geo_e_m? - r.target_e_m))
    }),
    ("cam_range", |r| r.cam_range_m),
    ("cam_in_view", |r| r.cam_in_view.map(f64::from)),
];

/// What the figures need of a run, gathered in one streaming pass over its
/// log: every series decimated, both tracks subsampled.
struct RunData {
    series: Vec<MinMax>,
    uav: Vec<(f64, f64)>,
    target: Vec<(f64, f64)>,
    /// The target's pixel and leg, in the frames it was in front of the
    /// camera.
    pixels: Vec<(usize, f64, f64)>,
}

impl RunData {
    fn read(log: &Path, summary: &Summary) -> Result<Self, PlotError> {
        let end = summary.simulated_s.max(summary.duration_s.min(1.0));
        let mut series: Vec<MinMax> = SERIES.iter().map(|_| MinMax::new(0.0, end, BINS)).collect();
        let expected = (summary.simulated_s * summary.log_rate_hz).ceil() as usize + 1;
        let mut uav = Every::new(expected, MAX_TRACK_POINTS);
        let mut target = Every::new(expected, MAX_TRACK_POINTS);
        let mut pixels = Every::new(expected, MAX_TRACK_POINTS);
        for row in read_rows(log)? {
            let r = row?;
            for ((_, f), d) in SERIES.iter().zip(&mut series) {
                if let Some(v) = f(&r) {
                    d.push(r.t_s, v);
                }
            }
            uav.push((r.uav_e_m, r.uav_n_m));
            target.push((r.target_e_m, r.target_n_m));
            if let (Some(u), Some(v)) = (r.cam_u_px, r.cam_v_px) {
                pixels.push((r.target_leg, u, v));
            }
        }
        Ok(Self {
            series,
            uav: uav.into_points(),
            target: target.into_points(),
            pixels: pixels.into_points(),
        })
    }

    fn line(&self, id: &str, label: &str, color: RGBColor) -> Option<Series> {
        let i = SERIES.iter().position(|(n, _)| *n == id)?;
        Series::line(label, color, self.series[i].points())
    }
}

/// Fig. 7: the tracks of the UAV and the target, and the circle about the
/// target at six instants.
fn tracks_figure(data: &RunData, frame: &Frame, name: &str) -> Figure {
    // Fig. 7: tracks, east to the right, north up.
    let target = &data.target;
    let circles = (0..6)
        .filter_map(|k| target.get(k * target.len().saturating_sub(1) / 5))
        .map(|&(e, n)| {
            (0..=72)
                .map(|i| {
                    let a = f64::from(i) * std::f64::consts::TAU / 72.0;
                    (e + frame.radius_m * a.sin(), n + frame.radius_m * a.cos())
                })
                .collect()
        })
        .collect();
    Figure::Tracks {
        title: format!(
            "{name}: tracks (cf. seed Fig. 7), circle R = {} m at six instants",
            frame.radius_m
        ),
        uav: data.uav.clone(),
        target: target.clone(),
        circles,
    }
}

/// Fig. 8: the control surfaces, if the plant has them.
fn surfaces_figure(data: &RunData, name: &str, legs: &[LegSpan]) -> Option<Figure> {
    let aileron = data.line("aileron", "aileron (deg)", BLUE_)?;
    Some(Figure::Time {
        x_label: "t (s)".into(),
        legs: legs.to_vec(),
        title: format!("{name}: control surfaces (cf. seed Fig. 8)"),
        panels: vec![
            Panel::of("aileron (deg)", [Some(aileron)]),
            Panel::of(
                "elevator (deg)",
                [data.line("elevator", "elevator (deg)", ORANGE)],
            ),
            Panel::of(
                "rudder (deg)",
                [data.line("rudder", "rudder (deg)", GREEN_)],
            ),
        ],
    })
}

fn figures(
    data: &RunData,
    frame: &Frame,
    name: &str,
    legs: &[LegSpan],
) -> Vec<(&'static str, Figure)> {
    let mut out = vec![("fig07_tracks", tracks_figure(data, frame, name))];
    out.extend(surfaces_figure(data, name, legs).map(|f| ("fig08_surfaces", f)));
    out.push((
        "fig09_target_wind",
        Figure::Time {
            x_label: "t (s)".into(),
            legs: legs.to_vec(),
            title: format!("{name}: target speed and wind (cf. seed Fig. 9)"),
            panels: vec![
                Panel::of(
                    "target speed (m/s)",
                    [
                        data.line("target_speed", "truth", BLUE_),
                        data.line("target_est_speed", "estimate", ORANGE),
                    ],
                ),
                Panel::of(
                    "wind speed (m/s)",
                    [
                        data.line("wind", "truth", BLUE_),
                        data.line("wind_est", "onboard estimate", ORANGE),
                    ],
                ),
            ],
        },
    ));
    out.push((
        "fig10_errors",
        Figure::Time {
            x_label: "t (s)".into(),
            legs: legs.to_vec(),
            title: format!("{name}: cross-track and course errors (cf. seed Fig. 10)"),
            panels: vec![
                Panel::of("y1 (m)", [data.line("y1", "y1", BLUE_)]),
                Panel::of(
                    "psi~ (deg)",
                    [data.line("psi_tilde", "psi~", ORANGE).map(|mut s| {
                        s.wrap = Some(360.0);
                        s
                    })],
                ),
            ],
        },
    ));
    let mut lost = data.line("link_up", "link up (1) / down (0)", RED_);
    if let Some(s) = lost.as_mut() {
        s.dots = true;
    }
    out.push((
        "fig11_link",
        Figure::Time {
            x_label: "t (s)".into(),
            legs: legs.to_vec(),
            title: format!("{name}: link latency and losses (cf. seed Fig. 11)"),
            panels: vec![
                Panel::of(
                    "latency (s)",
                    [data.line("latency", "telemetry-to-command latency", BLUE_)],
                ),
                Panel::of("link up", [lost]),
            ],
        },
    ));
    out.push((
        "fig12_airspeed_bank",
        Figure::Time {
            x_label: "t (s)".into(),
            legs: legs.to_vec(),
            title: format!("{name}: airspeed and bank, reference and actual (cf. seed Fig. 12)"),
            panels: vec![
                Panel::of(
                    "airspeed (m/s)",
                    [
                        data.line("airspeed_cmd", "reference (calibrated)", ORANGE),
                        data.line("airspeed", "calibrated", BLUE_),
                        data.line("airspeed_tas", "true", GREEN_),
                    ],
                ),
                Panel::of(
                    "bank (deg)",
                    [
                        data.line("bank_cmd", "reference", ORANGE),
                        data.line("bank", "actual", BLUE_),
                    ],
                ),
            ],
        },
    ));
    out
}

/// The camera's figures, for a run with one.
fn camera_figures(
    data: &RunData,
    summary: &Summary,
    legs: &[LegSpan],
) -> Vec<(&'static str, Figure)> {
    let Some(c) = &summary.camera else {
        return Vec::new();
    };
    let name = &summary.scenario;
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
    let mut in_view_line = data.line("cam_in_view", "in view (1) / not (0)", RED_);
    if let Some(s) = in_view_line.as_mut() {
        s.dots = true;
    }
    vec![
        (
            "fig13_camera",
            Figure::Camera(CameraFigure {
                title: format!(
                    "{name}: the target in the camera ({}x{} px, {} deg field of view)",
                    c.image_px[0], c.image_px[1], c.hfov_deg
                ),
                image_px: (f64::from(c.image_px[0]), f64::from(c.image_px[1])),
                track,
                in_view,
            }),
        ),
        (
            "fig14_geolocation",
            Figure::Time {
                x_label: "t (s)".into(),
                legs: legs.to_vec(),
                title: format!("{name}: the target located from the camera's pixels"),
                panels: vec![
                    Panel::of(
                        "geolocation error (m)",
                        [data.line("geo_error", "at the ground station", BLUE_)],
                    ),
                    Panel::of(
                        "slant range (m)",
                        [data.line("cam_range", "camera to target", ORANGE)],
                    ),
                    Panel::of("target in view", [in_view_line]),
                ],
            },
        ),
    ]
}

/// The image with the target's pixel track (image rows down, as on a
/// screen), and a bar per leg of the fraction of frames with the target
/// in view.
fn draw_camera<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &CameraFigure,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let root = root.titled(&c.title, ("sans-serif", 22)).map_err(e)?;
    let (left, right) = root.split_horizontally(1000);
    let (w, h) = c.image_px;
    let (mx, my) = (0.15 * w, 0.15 * h);
    let mut chart = ChartBuilder::on(&left)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-mx..w + mx, h + my..-my)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("column (px)")
        .y_desc("row (px, down)")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    chart
        .draw_series([Rectangle::new([(0.0, 0.0), (w, h)], BLACK.stroke_width(2))])
        .map_err(e)?
        .label("image")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    let clip = |(u, v): (f64, f64)| (u.clamp(-mx, w + mx), v.clamp(-my, h + my));
    for (k, (leg, pts)) in c.track.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(clip(*p), 1, color.mix(0.5).filled())),
            )
            .map_err(e)?
            .label(format!("leg {leg}"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    chart
        .draw_series([Cross::new((0.5 * w, 0.5 * h), 8, BLACK.stroke_width(2))])
        .map_err(e)?
        .label("image centre")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    legend_at(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
    draw_in_view_bars(&right, &c.in_view)
}

/// Bars of the in-view fraction per leg: over the leg, and after the
/// tracking converged.
fn draw_in_view_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    in_view: &[(usize, f64, Option<f64>)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let n = in_view.len().max(1) as f64;
    let low = in_view
        .iter()
        .flat_map(|(_, w, a)| [Some(*w), *a])
        .flatten()
        .fold(1.0_f64, f64::min);
    let y0 = (low - 0.05).clamp(0.0, 0.9);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n - 0.5, y0..1.0 + 0.12 * (1.0 - y0))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("target leg")
        .y_desc("fraction of frames in view")
        .x_labels(in_view.len().max(1))
        .x_label_formatter(&|x| format!("{}", x.round()))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    let bar = |k: usize, v: f64, side: f64, color: RGBColor| {
        let x = k as f64 + side;
        Rectangle::new([(x - 0.18, y0), (x + 0.18, v)], color.filled())
    };
    chart
        .draw_series(
            in_view
                .iter()
                .enumerate()
                .map(|(k, (_, w, _))| bar(k, *w, -0.2, BLUE_)),
        )
        .map_err(e)?
        .label("whole leg")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], BLUE_.filled()));
    chart
        .draw_series(
            in_view
                .iter()
                .enumerate()
                .filter_map(|(k, (_, _, a))| Some(bar(k, (*a)?, 0.2, ORANGE))),
        )
        .map_err(e)?
        .label("after convergence")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], ORANGE.filled()));
    legend_at(&mut chart, SeriesLabelPosition::UpperRight, 13)
}

fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |a: f64, b: f64| {
        let d = (b - a).abs().max(1e-6) * 0.05;
        (a - d, b + d)
    };
    (pad(x0, x1), pad(y0, y1))
}

/// One panel of a time-series figure: its mesh, the legs shaded (and
/// labelled if `label_legs`), its series (wrapped angles run by run), and
/// its legend in the corner with the least data.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_label: &str,
    legs: &[LegSpan],
    label_legs: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let ((x0, x1), (y0, y1)) = bounds(panel.series.iter().flat_map(|s| s.points.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    // Every other target leg shaded, each labelled in the top
    // panel, under the data.
    if legs.len() > 1 {
        let shade = RGBColor(225, 225, 235).mix(0.6).filled();
        chart
            .draw_series(
                legs.iter().filter(|l| l.leg % 2 == 1).map(|l| {
                    Rectangle::new([(l.start_s.max(x0), y0), (l.end_s.min(x1), y1)], shade)
                }),
            )
            .map_err(e)?;
        if label_legs {
            let font = ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 110));
            chart
                .draw_series(legs.iter().filter(|l| l.start_s < x1).map(|l| {
                    Text::new(
                        format!("leg {}", l.leg),
                        (l.start_s.max(x0) + 0.005 * (x1 - x0), y1 - 0.02 * (y1 - y0)),
                        font.clone(),
                    )
                }))
                .map_err(e)?;
        }
    }
    for s in &panel.series {
        let color = s.color;
        if s.dots {
            chart
                .draw_series(s.points.iter().map(|p| Circle::new(*p, 1, color.filled())))
                .map_err(e)?
                .label(s.label.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
            continue;
        }
        // A wrapped angle is drawn run by run, never across
        // its wrap; only the first run carries the legend.
        for (i, run) in unwrapped_runs(&s.points, s.wrap).into_iter().enumerate() {
            let drawn = chart
                .draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(2)))
                .map_err(e)?;
            if i == 0 {
                drawn.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }
    }
    if !panel.series.is_empty() {
        legend(
            &mut chart,
            panel.series.iter().flat_map(|s| s.points.iter().copied()),
            ((x0, x1), (y0, y1)),
            13,
        )?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    root.fill(&WHITE).map_err(e)?;
    match fig {
        Figure::Time {
            title,
            x_label,
            panels,
            legs,
        } => {
            let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
            let areas = root.split_evenly((panels.len().max(1), 1));
            for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
                // The legs are labelled in the top panel only.
                draw_panel(area, panel, x_label, legs, k == 0)?;
            }
        }
        Figure::Tracks {
            title,
            uav,
            target,
            circles,
        } => draw_tracks(root, title, (uav, target), circles)?,
        Figure::Fronts { title, panels } => {
            let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
            let areas = root.split_evenly((1, panels.len().max(1)));
            for (area, panel) in areas.iter().zip(panels) {
                draw_front(area, panel)?;
            }
        }
        Figure::Camera(c) => draw_camera(root, c)?,
    }
    root.present().map_err(e)
}

/// A point of a chart, (x, y).
type Point = (f64, f64);

/// Fig. 7: the tracks, east to the right and north up, at equal scales.
fn draw_tracks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    (uav, target): (&[Point], &[Point]),
    circles: &[Vec<Point>],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let ((mut x0, mut x1), (mut y0, mut y1)) = bounds(
        uav.iter()
            .chain(target.iter())
            .chain(circles.iter().flatten())
            .copied(),
    );
    // Equal scales: widen the narrower range to the plot's aspect.
    let (w, h) = root.dim_in_pixel();
    let aspect = f64::from(w.saturating_sub(80)) / f64::from(h.saturating_sub(90)).max(1.0);
    let (dx, dy) = (x1 - x0, y1 - y0);
    if dx / dy < aspect {
        let grow = (dy * aspect - dx) / 2.0;
        x0 -= grow;
        x1 += grow;
    } else {
        let grow = (dx / aspect - dy) / 2.0;
        y0 -= grow;
        y1 += grow;
    }
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("east (m)")
        .y_desc("north (m)")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    for (k, c) in circles.iter().enumerate() {
        let s = chart
            .draw_series(LineSeries::new(c.iter().copied(), GREY.stroke_width(1)))
            .map_err(e)?;
        if k == 0 {
            s.label("circle about the target")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREY));
        }
    }
    chart
        .draw_series(LineSeries::new(
            target.iter().copied(),
            RED_.stroke_width(3),
        ))
        .map_err(e)?
        .label("target")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED_.stroke_width(3)));
    chart
        .draw_series(LineSeries::new(uav.iter().copied(), BLUE_.stroke_width(1)))
        .map_err(e)?
        .label("UAV")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE_.stroke_width(2)));
    if let (Some(u), Some(t)) = (uav.first(), target.first()) {
        chart
            .draw_series([
                Circle::new(*u, 5, BLUE_.filled()),
                Circle::new(*t, 5, RED_.filled()),
            ])
            .map_err(e)?
            .label("start")
            .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
    }
    legend(
        &mut chart,
        uav.iter().chain(target.iter()).copied(),
        ((x0, x1), (y0, y1)),
        14,
    )?;
    Ok(())
}

/// One trade-off panel: the evaluations as dots (hollow where a
/// constraint was broken), the front as a line, the marks as large dots.
fn draw_front<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &FrontPanel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let all = || {
        p.feasible
            .iter()
            .chain(&p.infeasible)
            .chain(p.marks.iter().map(|m| &m.1))
            .copied()
    };
    let ((x0, x1), (y0, y1)) = bounds(all());
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    if !p.infeasible.is_empty() {
        chart
            .draw_series(
                p.infeasible
                    .iter()
                    .map(|q| Circle::new(*q, 3, GREY.stroke_width(1))),
            )
            .map_err(e)?
            .label("broke a constraint")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, GREY.stroke_width(1)));
    }
    chart
        .draw_series(
            p.feasible
                .iter()
                .map(|q| Circle::new(*q, 3, BLUE_.mix(0.6).filled())),
        )
        .map_err(e)?
        .label("evaluations")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE_.filled()));
    chart
        .draw_series(LineSeries::new(
            p.front.iter().copied(),
            BLACK.stroke_width(2),
        ))
        .map_err(e)?
        .label("front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    for (k, (label, q)) in p.marks.iter().enumerate() {
        let color = [RED_, GREEN_, ORANGE][k % 3];
        chart
            .draw_series([Circle::new(*q, 7, color.filled())])
            .map_err(e)?
            .label(label.as_str())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
    }
    legend(&mut chart, all(), ((x0, x1), (y0, y1)), 13)
}

const PALETTE: [RGBColor; 6] = [
    BLUE_,
    ORANGE,
    GREEN_,
    RED_,
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Overlays of several runs' surfaces and bank (time series, and
/// histograms of the deflections), as `compare_timeseries` and
/// `compare_histograms` in PNG and SVG. `shift` aligns each run's time.
pub fn write_overlays(
    runs: &[(&str, &RunLog, f64)],
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let channels: [(&str, Extract); 4] = [
        ("aileron (deg)", |r| r.aileron_rad.map(|v| v * DEG)),
        ("elevator (deg)", |r| r.elevator_rad.map(|v| v * DEG)),
        ("rudder (deg)", |r| r.rudder_rad.map(|v| v * DEG)),
        ("bank (deg)", |r| Some(r.bank_rad * DEG)),
    ];
    let mut time_panels = Vec::new();
    let mut hist_panels = Vec::new();
    for (label, value) in channels {
        let mut ts = Vec::new();
        let mut hs = Vec::new();
        for (k, (name, log, shift)) in runs.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let rows = log.rows();
            let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
                continue;
            };
            let mut d = MinMax::new(first.t_s - shift, last.t_s - shift, BINS);
            // Histogram: 1° bins over ±30°, as a fraction of samples.
            let mut bins = [0usize; 60];
            let mut n = 0usize;
            for r in rows {
                if let Some(v) = value(r).filter(|v| v.is_finite()) {
                    d.push(r.t_s - shift, v);
                    bins[((v + 30.0).floor() as i64).clamp(0, 59) as usize] += 1;
                    n += 1;
                }
            }
            if n == 0 {
                continue;
            }
            hs.push(Series {
                label: (*name).to_owned(),
                color,
                points: bins
                    .iter()
                    .enumerate()
                    .map(|(i, c)| (i as f64 - 29.5, *c as f64 / n as f64))
                    .collect(),
                dots: false,
                wrap: None,
            });
            ts.push(Series {
                label: (*name).to_owned(),
                color,
                points: d.points(),
                dots: false,
                wrap: None,
            });
        }
        time_panels.push(Panel {
            y_label: label.into(),
            series: ts,
        });
        hist_panels.push(Panel {
            y_label: format!("fraction, {label}"),
            series: hs,
        });
    }
    let figs = [
        (
            "compare_timeseries",
            Figure::Time {
                title: "surfaces and bank, runs overlaid".into(),
                x_label: "aligned t (s)".into(),
                panels: time_panels,
                legs: Vec::new(),
            },
        ),
        (
            "compare_histograms",
            Figure::Time {
                title: "deflection histograms (1 deg bins)".into(),
                x_label: "deflection (deg)".into(),
                panels: hist_panels,
                legs: Vec::new(),
            },
        ),
    ];
    let mut written = Vec::new();
    for (stem, fig) in figs {
        let size = (1200, 260 * 4 + 60);
        written.extend(render(&fig, &dir.join(stem), size)?);
    }
    Ok(written)
}

/// Renders `fig` as `stem`.png and `stem`.svg, each drawn under a
/// temporary name and renamed when whole ([`gtt_sim::files`]).
fn render(fig: &Figure, stem: &Path, size: (u32, u32)) -> Result<Vec<PathBuf>, PlotError> {
    let png = stem.with_extension("png");
    let tmp = gtt_sim::files::partial_path(&png);
    let drawn = draw(&BitMapBackend::new(&tmp, size).into_drawing_area(), fig);
    finish(drawn, &tmp, &png)?;
    let svg = stem.with_extension("svg");
    let tmp = gtt_sim::files::partial_path(&svg);
    let drawn = draw(&SVGBackend::new(&tmp, size).into_drawing_area(), fig);
    finish(drawn, &tmp, &svg)?;
    Ok(vec![png, svg])
}

/// Renames a drawn figure to its name, or removes what was drawn of it.
fn finish(drawn: Result<(), String>, tmp: &Path, file: &Path) -> Result<(), PlotError> {
    match drawn {
        Ok(()) if tmp.is_file() => gtt_sim::files::commit(tmp, file).map_err(|e| PlotError::Draw {
            file: file.to_owned(),
            message: e.source.to_string(),
        }),
        other => {
            let _ = std::fs::remove_file(tmp);
            Err(PlotError::Draw {
                file: file.to_owned(),
                message: other
                    .err()
                    .unwrap_or_else(|| "nothing was written".to_owned()),
            })
        }
    }
}

/// One panel of [`write_xy`]: its y label and its labelled (x, y) lines.
pub type XyPanel = (String, Vec<(String, Vec<(f64, f64)>)>);

/// A figure of stacked panels of (x, y) lines, one line per labelled
/// group, as `stem`.png and `stem`.svg (sweep plots).
pub fn write_xy(
    stem: &Path,
    title: &str,
    x_label: &str,
    panels: Vec<XyPanel>,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let n = panels.len().max(1) as u32;
    let fig = Figure::Time {
        title: title.to_owned(),
        x_label: x_label.to_owned(),
        panels: panels
            .into_iter()
            .map(|(y_label, groups)| Panel {
                y_label,
                series: groups
                    .into_iter()
                    .enumerate()
                    .map(|(k, (label, points))| Series {
                        label,
                        color: PALETTE[k % PALETTE.len()],
                        points,
                        dots: false,
                        wrap: None,
                    })
                    .collect(),
            })
            .collect(),
        legs: Vec::new(),
    };
    let size = (1200, 230 * n + 60);
    render(&fig, stem, size)
}

/// Trade-off fronts side by side (`gtt tune`), as `stem`.png and
/// `stem`.svg.
pub fn write_fronts(
    stem: &Path,
    title: &str,
    panels: Vec<FrontPanel>,
) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let n = panels.len().max(1) as u32;
    let fig = Figure::Fronts {
        title: title.to_owned(),
        panels,
    };
    render(&fig, stem, (620 * n, 600))
}

/// Draws every figure of the run whose log is `log` and summary `summary`
/// into `dir` as PNG and SVG; returns the files written. The log is
/// streamed and decimated ([`crate::decimate`]): memory and file sizes do
/// not grow with the flight's length. Figures without data (surfaces on a
/// kinematic plant) are left out.
pub fn write_all(log: &Path, summary: &Summary, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    let data = RunData::read(log, summary)?;
    let mut written = Vec::new();
    let legs: Vec<LegSpan> = summary
        .legs
        .iter()
        .map(|l| LegSpan {
            leg: l.leg,
            start_s: l.start_s,
            end_s: l.end_s,
        })
        .collect();
    let mut all = figures(&data, &summary.frame, &summary.scenario, &legs);
    all.extend(camera_figures(&data, summary, &legs));
    for (stem, fig) in all {
        let size = match fig {
            Figure::Tracks { .. } => (1100, 1000),
            Figure::Camera(_) => (1500, 620),
            Figure::Time { ref panels, .. } => (1200, 260 * panels.len().max(1) as u32 + 60),
            Figure::Fronts { ref panels, .. } => (620 * panels.len().max(1) as u32, 600),
        };
        written.extend(render(&fig, &dir.join(stem), size)?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrapped_angle_is_cut_at_its_wraps_only() {
        let pts = [
            (0.0, 170.0),
            (1.0, 179.0),
            (2.0, -179.0),
            (3.0, -170.0),
            (4.0, 10.0),
        ];
        let runs = unwrapped_runs(&pts, Some(360.0));
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], &pts[..2]);
        // A fast swing of less than half a turn is motion, not a wrap.
        assert_eq!(runs[1], &pts[2..]);
        assert_eq!(unwrapped_runs(&pts, None).len(), 1);
        assert!(unwrapped_runs(&[], Some(360.0)).is_empty());
    }

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        let x = (0.0, 10.0);
        let y = (0.0, 10.0);
        // Data along the top right: the legend goes elsewhere.
        let busy: Vec<(f64, f64)> = (0..100).map(|i| (9.0 + 0.01 * f64::from(i), 9.5)).collect();
        let c = quiet_corner(busy.iter().copied(), x, y);
        assert!(!matches!(c, SeriesLabelPosition::UpperRight), "{c:?}");
        // Data everywhere but the lower left.
        let mut most: Vec<(f64, f64)> = busy.clone();
        most.extend((0..50).map(|i| (0.1 * f64::from(i % 3), 9.0)));
        most.extend((0..50).map(|i| (9.0 + 0.01 * f64::from(i), 0.5)));
        let c = quiet_corner(most.iter().copied(), x, y);
        assert!(matches!(c, SeriesLabelPosition::LowerLeft), "{c:?}");
    }

    /// Drawn: a ψ̃ series that wraps twice is three polylines in the SVG,
    /// none of them crossing the panel; each odd leg is a shaded band.
    #[test]
    fn a_drawn_wrap_is_three_lines_and_legs_are_shaded() {
        ensure_font().unwrap();
        let color = RGBColor(1, 2, 3);
        let points: Vec<(f64, f64)> = (0..300)
            .map(|k| {
                let t = f64::from(k);
                let v = (t * 2.0 + 150.0 + 180.0).rem_euclid(360.0) - 180.0;
                (t, v)
            })
            .collect();
        let fig = Figure::Time {
            title: "t".into(),
            x_label: "t (s)".into(),
            panels: vec![Panel {
                y_label: "psi~ (deg)".into(),
                series: vec![Series {
                    label: "psi~".into(),
                    color,
                    points,
                    dots: false,
                    wrap: Some(360.0),
                }],
            }],
            legs: vec![
                LegSpan {
                    leg: 0,
                    start_s: 0.0,
                    end_s: 100.0,
                },
                LegSpan {
                    leg: 1,
                    start_s: 100.0,
                    end_s: 200.0,
                },
                LegSpan {
                    leg: 2,
                    start_s: 200.0,
                    end_s: 300.0,
                },
            ],
        };
        let dir = std::env::temp_dir().join(format!("gtt-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = render(&fig, &dir.join("wrap"), (800, 400)).unwrap();
        let svg = std::fs::read_to_string(&files[1]).unwrap();
        let lines = svg
            .matches("<polyline")
            .zip(svg.split("<polyline").skip(1))
            .filter(|(_, rest)| {
                rest.split('>')
                    .next()
                    .is_some_and(|tag| tag.contains("#010203"))
            })
            .count();
        // 300 s at 2 deg/s from 150 deg: wraps at t = 15 s and 195 s; the
        // legend's sample line is one more.
        assert_eq!(lines, 3 + 1, "{lines} polylines of the series");
        assert!(
            svg.contains("\nleg 1\n") && svg.contains("\nleg 2\n"),
            "leg labels"
        );
        // One shaded band, for the odd leg 1.
        assert_eq!(svg.matches("fill=\"#E1E1EB\"").count(), 1, "shaded bands");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
