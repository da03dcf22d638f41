//! Every figure of a real run looked at as a picture: a kinematic flight
//! of the paper's script with the camera (`scripts/paper_camera.toml`),
//! and for the surfaces, which a kinematic plant lacks, an envelope of
//! full-rate samples with one-step spikes that a 10 Hz log misses. Each
//! figure is drawn to pixels and held to what the engine says it drew
//! (`geometry.rs`): nothing coloured outside a plot area or a legend,
//! nothing at all outside the charts and the title, no data point under a
//! legend; and the surfaces' peaks are the summary's.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use gtt_sim::aircraft::plant::{KinematicPlant, Surfaces};
use gtt_sim::records::envelope::{Bucket, SurfaceEnvelope};
use gtt_sim::records::log::CsvLog;
use gtt_sim::records::summary::Summary;
use gtt_sim::records::surfaces::{StepSample, SurfaceMeter, limits_of};
use gtt_sim::runner::{RunOptions, run};

use super::build;
use super::catalogue::RUN_FIGURES;
use super::colors::PALETTE;
use super::figure::Figure;
use super::font::ensure_font;
use super::geometry::Layout;
use super::legs;
use super::run_data::RunData;
use super::series::Panel;
use super::writer::{pixels, svg_text};

/// The plant's rate of the synthetic surfaces, Hz.
const RATE_HZ: f64 = 120.0;

/// The kinematic flight's folder and summary, flown once per test binary,
/// with the summary's surfaces replaced by those of [`spiky_surfaces`].
fn flight() -> &'static (PathBuf, Summary, Vec<Bucket>) {
    static RUN: OnceLock<(PathBuf, Summary, Vec<Bucket>)> = OnceLock::new();
    RUN.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let s = gtt_sim::scenario::load(&root.join("scripts/paper_camera.toml")).unwrap();
        let dir = std::env::temp_dir().join(format!("gtt-pictures-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = std::fs::File::create(dir.join("log.csv")).unwrap();
        let mut log = CsvLog::new(std::io::BufWriter::new(file)).unwrap();
        let mut plant = KinematicPlant::new(&s);
        let mut report = run(&s, &mut plant, &mut log, RunOptions::default()).unwrap();
        drop(log);
        let (summary, buckets) = spiky_surfaces(&mut report.summary);
        (dir, summary, buckets)
    })
}

/// Surfaces at 120 Hz over the run: slow swings with a spike one step
/// long every 7.3 s (a 10 Hz log sees one in twelve). Returns the summary
/// with their figures, measured as a run measures them, and their
/// envelope as a run writes it.
fn spiky_surfaces(summary: &mut Summary) -> (Summary, Vec<Bucket>) {
    let mut meter = SurfaceMeter::new(limits_of(&summary.frame), 1.0 / RATE_HZ);
    let mut env = SurfaceEnvelope::new(summary.duration_s);
    let steps = (summary.simulated_s * RATE_HZ) as u64;
    for k in 0..=steps {
        let t = k as f64 / RATE_HZ;
        let spike = if k % 876 == 437 { 0.12 } else { 0.0 };
        let a = 0.03 * (0.05 * t).sin() + spike;
        let s = StepSample {
            bank_rad: 0.0,
            surfaces: Some(Surfaces {
                aileron_rad: a,
                elevator_rad: -0.4 * a,
                rudder_rad: 0.2 * a,
                throttle: 0.5,
            }),
        };
        meter.push(t, 0, &s);
        env.push(t, &s);
    }
    summary.surfaces = meter.summary();
    (summary.clone(), env.buckets().copied().collect())
}

/// Every figure of the flight: (stem, figure, size).
fn figures() -> Vec<(&'static str, Figure, (u32, u32))> {
    ensure_font().unwrap();
    let (dir, summary, buckets) = flight();
    let mut data = RunData::read(&dir.join("log.csv"), summary).unwrap();
    data.use_envelope(buckets, summary);
    let legs = legs::spans(summary);
    RUN_FIGURES
        .iter()
        .map(|spec| {
            let fig = build::figure(spec, &data, summary, &legs)
                .unwrap_or_else(|| panic!("{} not drawn", spec.stem));
            let size = spec.size.pixels(fig.panels());
            (spec.stem, fig, size)
        })
        .collect()
}

/// Whether a pixel is coloured (data, a legend's sample), not black, grey
/// or white (text, axes, the mesh).
fn coloured([r, g, b]: [u8; 3]) -> bool {
    r.max(g).max(b) - r.min(g).min(b) > 24
}

/// The pixels that break the layout's promises, described.
fn strays(rgb: &[u8], (w, h): (u32, u32), layout: &Layout) -> Vec<String> {
    let mut out = Vec::new();
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            let i = 3 * (y as usize * w as usize + x as usize);
            let px = [rgb[i], rgb[i + 1], rgb[i + 2]];
            let inside = |rects: &[super::geometry::Rect]| rects.iter().any(|r| r.contains((x, y)));
            if px == [255, 255, 255] || inside(&layout.plots) || inside(&layout.legends) {
                continue;
            }
            if !inside(&layout.chrome) {
                out.push(format!(
                    "{px:?} at ({x}, {y}) outside every chart and the title"
                ));
            } else if coloured(px) {
                out.push(format!(
                    "coloured {px:?} at ({x}, {y}) outside the plot areas"
                ));
            }
        }
    }
    out
}

/// No figure draws anything coloured outside its plot areas and legends,
/// nor anything at all outside its charts and title (the stray vertical
/// lines a bitmap's thick line drew through the axes at a spike).
#[test]
fn nothing_is_drawn_outside_the_plot_areas() {
    for (stem, fig, size) in figures() {
        let (rgb, layout) = pixels(&fig, size).unwrap();
        assert!(!layout.plots.is_empty(), "{stem}: no plot area reported");
        let strays = strays(&rgb, size, &layout);
        assert!(
            strays.is_empty(),
            "{stem}: {} stray pixels, the first {:?}",
            strays.len(),
            &strays[..strays.len().min(5)]
        );
    }
}

/// The value of the attribute `name` in an SVG element's text.
fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

/// The points of the SVG's lines and dots drawn in a data colour.
fn svg_data_points(svg: &str) -> Vec<(i32, i32)> {
    let data: Vec<String> = PALETTE
        .iter()
        .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
        .collect();
    let mut out = Vec::new();
    for element in svg.split('<').filter(|e| !e.starts_with("text")) {
        let painted = ["stroke", "fill"]
            .iter()
            .filter_map(|a| attr(element, a))
            .any(|p| data.iter().any(|d| d == p));
        if !painted {
            continue;
        }
        let num = |v: &str| v.trim().parse::<f64>().ok().map(|v| v.round() as i32);
        if let Some(points) = attr(element, "points") {
            out.extend(points.split_whitespace().filter_map(|xy| {
                let (x, y) = xy.split_once(',')?;
                Some((num(x)?, num(y)?))
            }));
        } else if let (Some(x), Some(y)) = (attr(element, "cx"), attr(element, "cy")) {
            out.extend(num(x).zip(num(y)));
        }
    }
    out
}

/// The SVGs too: every line and dot in a data colour lies in a plot area
/// or a legend.
#[test]
fn no_svg_line_or_dot_leaves_the_plot_areas() {
    for (stem, fig, size) in figures() {
        let (svg, layout) = svg_text(&fig, size).unwrap();
        let points = svg_data_points(&svg);
        assert!(
            points.len() > 10,
            "{stem}: {} data points found",
            points.len()
        );
        let outside: Vec<_> = points
            .iter()
            .filter(|p| {
                !layout
                    .plots
                    .iter()
                    .chain(&layout.legends)
                    .any(|r| r.contains(**p))
            })
            .collect();
        assert!(
            outside.is_empty(),
            "{stem}: {} points outside, the first {:?}",
            outside.len(),
            &outside[..outside.len().min(5)]
        );
    }
}

/// No data point of any figure lies under a legend's box.
#[test]
fn no_legend_covers_a_data_point() {
    for (stem, fig, size) in figures() {
        let (_, layout) = pixels(&fig, size).unwrap();
        assert!(!layout.legends.is_empty(), "{stem}: no legend reported");
        assert!(!layout.points.is_empty(), "{stem}: no points reported");
        let covered: Vec<_> = layout
            .points
            .iter()
            .filter(|p| layout.legends.iter().any(|l| l.contains(**p)))
            .collect();
        assert!(
            covered.is_empty(),
            "{stem}: {} points under a legend, the first {:?}",
            covered.len(),
            &covered[..covered.len().min(5)]
        );
    }
}

/// The surfaces figure's peaks are the summary's maxima, to within the
/// value of one pixel of its panel, and its lines say what they are drawn
/// from; the travel and linear-range lines are drawn.
#[test]
fn the_surfaces_figure_peaks_at_the_summarys_maximum() {
    let (_, summary, _) = flight();
    let figs = figures();
    let Some((_, Figure::Stack(stack), (_, h))) = figs.iter().find(|f| f.0 == "fig08_surfaces")
    else {
        panic!("no surfaces figure");
    };
    let channels = [
        summary.surfaces.whole_run.aileron,
        summary.surfaces.whole_run.elevator,
        summary.surfaces.whole_run.rudder,
    ];
    let panel_px = f64::from(*h) / stack.panels.len() as f64;
    for (panel, figures) in stack.panels.iter().zip(channels) {
        let max = figures.unwrap().max_abs;
        let peak = peak(panel);
        let (lo, hi) = panel
            .rules
            .iter()
            .flat_map(|r| r.at.iter().copied())
            .fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
        // The panel spans at least the rules, over fewer pixels than its
        // height.
        let pixel = (hi - lo) / panel_px;
        assert!(
            (peak - max).abs() <= pixel,
            "{}: the figure peaks at {peak}, the summary at {max} (a pixel is {pixel})",
            panel.y_label
        );
        assert!(
            panel.series[0].label.contains("every 120 Hz plant step"),
            "{}",
            panel.series[0].label
        );
        let labels: Vec<&str> = panel.rules.iter().map(|r| r.label.as_str()).collect();
        assert!(
            labels.iter().any(|l| l.starts_with("travel limit ±")),
            "{labels:?}"
        );
        assert!(
            labels
                .iter()
                .any(|l| l.starts_with("end of linear range ±")),
            "{labels:?}"
        );
    }
}

/// The greatest |value| a panel's lines draw.
fn peak(panel: &Panel) -> f64 {
    panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1.abs()))
        .fold(0.0, f64::max)
}

/// The errors figure marks the instant the run converged on each panel,
/// with the criterion's bound, and has a close-up at ±50 m of data that
/// goes beyond it.
#[test]
fn the_errors_figure_marks_the_convergence_and_has_a_close_up() {
    let (_, summary, _) = flight();
    let t = summary.convergence.time_s.expect("the flight converges");
    let figs = figures();
    let Some((_, Figure::Stack(stack), _)) = figs.iter().find(|f| f.0 == "fig10_errors") else {
        panic!("no errors figure");
    };
    for p in &stack.panels {
        let marks: Vec<f64> = p
            .rules
            .iter()
            .filter(|r| r.vertical)
            .flat_map(|r| r.at.iter().copied())
            .collect();
        assert_eq!(marks.len(), 1, "{}: {marks:?}", p.y_label);
        assert!(
            (marks[0] - t).abs() < 1e-9,
            "{}: {marks:?} against {t}",
            p.y_label
        );
        assert!(
            p.rules
                .iter()
                .any(|r| r.label.starts_with("convergence bound ±")),
            "{}",
            p.y_label
        );
    }
    let close = stack
        .panels
        .iter()
        .find(|p| p.y_range == Some((-50.0, 50.0)))
        .expect("a ±50 m close-up");
    assert!(peak(close) > 50.0, "the close-up's data starts beyond it");
    // Drawn, its line stays inside (`nothing_is_drawn_outside_the_plot_areas`).
}
