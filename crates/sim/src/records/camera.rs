//! What the camera saw, frame by frame, and the summary's figures of it:
//! over the whole run, after the tracking converged, and per target leg.

use serde::{Deserialize, Serialize};

use crate::ground::geolocation::GeoCounts;

/// One frame, as the summary keeps it (24 bytes: a day at 10 Hz is 21 MB).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    /// Time, s.
    pub t_s: f64,
    /// Target leg.
    pub leg: u16,
    /// Whether the target was in the image.
    pub in_view: bool,
    /// Whether the gimbal was held at a stop short of the target.
    pub at_limit: bool,
    /// The target's distance from the image centre, px (in view only).
    pub offset_px: f32,
    /// Slant range, m.
    pub slant_range_m: f32,
    /// Ground sample distance at the target, m/px.
    pub gsd_m: f32,
    /// The ground station's geolocation error, m (NaN before it has one).
    pub geolocation_error_m: f32,
}

/// The figures of a span of frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraFigures {
    /// Frames.
    pub frames: u64,
    /// Fraction of frames with the target in the image.
    pub in_view_fraction: f64,
    /// Fraction of frames with the gimbal held at a stop.
    pub gimbal_limit_fraction: f64,
    /// RMS distance of the target from the image centre, px (frames in
    /// view).
    pub pixel_offset_rms_px: Option<f64>,
    /// Its 95th percentile, px.
    pub pixel_offset_p95_px: Option<f64>,
    /// Mean slant range, m.
    pub slant_range_mean_m: f64,
    /// Largest slant range, m.
    pub slant_range_max_m: f64,
    /// Mean ground sample distance at the target, m/px.
    pub gsd_mean_m: f64,
    /// RMS geolocation error at the ground station, m (frames with an
    /// estimate).
    pub geolocation_rms_m: Option<f64>,
    /// Its 95th percentile, m.
    pub geolocation_p95_m: Option<f64>,
    /// Its largest, m.
    pub geolocation_max_m: Option<f64>,
}

/// The camera's figures of one target leg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LegCamera {
    /// Leg index.
    pub leg: usize,
    /// Over the leg.
    pub whole_leg: Option<CameraFigures>,
    /// Over the leg after convergence.
    pub after_convergence: Option<CameraFigures>,
}

/// `summary.json`'s `camera`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraSummary {
    /// Frames per second.
    pub frame_rate_hz: f64,
    /// The image, px: width and height.
    pub image_px: [u32; 2],
    /// Horizontal field of view, deg.
    pub hfov_deg: f64,
    /// Over the whole run.
    pub whole_run: Option<CameraFigures>,
    /// After the tracking converged.
    pub after_convergence: Option<CameraFigures>,
    /// From `metrics.settle_s` on (the same window for every run).
    #[serde(default)]
    pub after_settling: Option<CameraFigures>,
    /// Per target leg.
    pub legs: Vec<LegCamera>,
    /// Detections sent down (frames with the target in view).
    pub detections_sent: u64,
    /// What the ground's geolocation filter was given and did.
    pub geolocation: GeoCounts,
}

impl CameraSummary {
    /// Every optional part present (the schema of its keys).
    pub fn example() -> Self {
        let f = CameraFigures {
            frames: 0,
            in_view_fraction: 0.0,
            gimbal_limit_fraction: 0.0,
            pixel_offset_rms_px: Some(0.0),
            pixel_offset_p95_px: Some(0.0),
            slant_range_mean_m: 0.0,
            slant_range_max_m: 0.0,
            gsd_mean_m: 0.0,
            geolocation_rms_m: Some(0.0),
            geolocation_p95_m: Some(0.0),
            geolocation_max_m: Some(0.0),
        };
        Self {
            frame_rate_hz: 0.0,
            image_px: [0, 0],
            hfov_deg: 0.0,
            whole_run: Some(f),
            after_convergence: Some(f),
            after_settling: Some(f),
            legs: vec![LegCamera {
                leg: 0,
                whole_leg: Some(f),
                after_convergence: Some(f),
            }],
            detections_sent: 0,
            geolocation: GeoCounts::default(),
        }
    }
}

/// Nearest-rank 95th percentile of `v` (sorted in place), if any.
fn p95(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let k = ((0.95 * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    Some(v[k])
}

fn rms(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt())
}

/// The figures of `frames` (none if empty).
pub fn figures<'a>(frames: impl Iterator<Item = &'a FrameSample>) -> Option<CameraFigures> {
    let (mut n, mut in_view, mut limit) = (0u64, 0u64, 0u64);
    let (mut range_sum, mut range_max, mut gsd_sum) = (0.0, 0.0_f64, 0.0);
    let (mut offsets, mut geo) = (Vec::new(), Vec::new());
    for f in frames {
        n += 1;
        in_view += u64::from(f.in_view);
        limit += u64::from(f.at_limit);
        range_sum += f64::from(f.slant_range_m);
        range_max = range_max.max(f64::from(f.slant_range_m));
        gsd_sum += f64::from(f.gsd_m);
        if f.in_view {
            offsets.push(f64::from(f.offset_px));
        }
        if f.geolocation_error_m.is_finite() {
            geo.push(f64::from(f.geolocation_error_m));
        }
    }
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    Some(CameraFigures {
        frames: n,
        in_view_fraction: in_view as f64 / nf,
        gimbal_limit_fraction: limit as f64 / nf,
        pixel_offset_rms_px: rms(&offsets),
        pixel_offset_p95_px: p95(&mut offsets),
        slant_range_mean_m: range_sum / nf,
        slant_range_max_m: range_max,
        gsd_mean_m: gsd_sum / nf,
        geolocation_rms_m: rms(&geo),
        geolocation_max_m: geo.iter().copied().reduce(f64::max),
        geolocation_p95_m: p95(&mut geo),
    })
}

/// The frames so far.
#[derive(Debug, Clone, Default)]
pub struct CameraLog {
    frames: Vec<FrameSample>,
}

impl CameraLog {
    /// Adds a frame.
    pub fn push(&mut self, f: FrameSample) {
        self.frames.push(f);
    }

    /// The summary, with the tracking's convergence time if it converged
    /// and the start of the settled window.
    pub fn summary(
        &self,
        spec: &crate::scenario::Camera,
        (converged_s, settle_s): (Option<f64>, f64),
        detections_sent: u64,
        geolocation: GeoCounts,
    ) -> CameraSummary {
        let after = |f: &&FrameSample| converged_s.is_some_and(|c| f.t_s >= c);
        let legs: std::collections::BTreeSet<u16> = self.frames.iter().map(|f| f.leg).collect();
        CameraSummary {
            frame_rate_hz: spec.frame_rate_hz,
            image_px: [spec.width_px, spec.height_px],
            hfov_deg: spec.hfov_deg,
            whole_run: figures(self.frames.iter()),
            after_convergence: figures(self.frames.iter().filter(after)),
            after_settling: figures(self.frames.iter().filter(|f| f.t_s >= settle_s)),
            legs: legs
                .into_iter()
                .map(|leg| {
                    let of = |f: &&FrameSample| f.leg == leg;
                    LegCamera {
                        leg: usize::from(leg),
                        whole_leg: figures(self.frames.iter().filter(of)),
                        after_convergence: figures(self.frames.iter().filter(of).filter(after)),
                    }
                })
                .collect(),
            detections_sent,
            geolocation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, leg: u16, in_view: bool, err: f32) -> FrameSample {
        FrameSample {
            t_s: t,
            leg,
            in_view,
            at_limit: !in_view,
            offset_px: if in_view { 3.0 } else { f32::NAN },
            slant_range_m: 300.0,
            gsd_m: 0.3,
            geolocation_error_m: err,
        }
    }

    #[test]
    fn fractions_and_errors_are_counted_over_their_span() {
        let mut log = CameraLog::default();
        for k in 0..100 {
            let t = f64::from(k);
            log.push(frame(
                t,
                u16::from(k >= 50),
                k % 10 != 0,
                if k < 5 { f32::NAN } else { 4.0 },
            ));
        }
        let spec: crate::scenario::Camera = toml::from_str("").unwrap();
        let s = log.summary(&spec, (Some(50.0), 80.0), 90, GeoCounts::default());
        assert_eq!(s.after_settling.unwrap().frames, 20);
        assert_eq!(s.image_px, [1280, 720]);
        let w = s.whole_run.unwrap();
        assert_eq!(w.frames, 100);
        assert!((w.in_view_fraction - 0.9).abs() < 1e-12);
        assert!((w.gimbal_limit_fraction - 0.1).abs() < 1e-12);
        assert_eq!(w.pixel_offset_rms_px, Some(3.0));
        assert_eq!(w.geolocation_rms_m, Some(4.0));
        let a = s.after_convergence.unwrap();
        assert_eq!(a.frames, 50);
        assert_eq!(s.legs.len(), 2);
        assert_eq!(s.legs[0].after_convergence, None);
        assert_eq!(s.legs[1].whole_leg.unwrap().frames, 50);
    }
}
