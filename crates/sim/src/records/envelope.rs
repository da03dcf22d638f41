//! The surfaces' envelope at the plant's own rate (`surfaces.csv`): for
//! each of a fixed number of equal time buckets over the flight, the
//! least and the greatest deflection of aileron, elevator and rudder over
//! every plant step in it. The surfaces figure draws it, so that its peaks
//! are the summary's (measured on the same steps, [`super::surfaces`])
//! and not the 10 Hz log's, which misses the aileron's fastest swings.
//!
//! [`BUCKETS`] buckets whatever the flight's length: a 14-minute flight's
//! are a third of a second wide, a day's 36 s, and the file stays a few
//! hundred kB (two buckets per pixel column of the figure, which draws no
//! finer). Recording it is passive: the plant stage hands it the samples
//! it measures anyway, and nothing it holds reaches the flight.

use std::fmt::Write as _;
use std::path::Path;

use crate::records::surfaces::{StepSample, SurfaceChannel};

/// Buckets over the flight: two per pixel column of the 1200 px figures.
pub const BUCKETS: usize = 2400;

/// The envelope's file in a run folder.
pub const FILE: &str = "surfaces.csv";

/// The channels of the envelope, in its columns' order.
pub const CHANNELS: [SurfaceChannel; 3] = [
    SurfaceChannel::Aileron,
    SurfaceChannel::Elevator,
    SurfaceChannel::Rudder,
];

/// The header of [`FILE`].
const HEADER: &str = "t_start_s,t_end_s,aileron_min_deg,aileron_max_deg,\
                      elevator_min_deg,elevator_max_deg,rudder_min_deg,rudder_max_deg";

/// One bucket: the times of its first and last samples, and each
/// channel's (least, greatest) deflection, deg (`None` for a channel with
/// no finite sample in it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bucket {
    /// The first sample's time, s.
    pub start_s: f64,
    /// The last sample's time, s.
    pub end_s: f64,
    /// Per [`CHANNELS`], (least, greatest), deg.
    pub range_deg: [Option<(f64, f64)>; 3],
}

/// The envelope, built sample by sample in memory that does not grow with
/// the flight.
#[derive(Debug, Clone)]
pub struct SurfaceEnvelope {
    width_s: f64,
    buckets: Vec<Option<Bucket>>,
}

impl SurfaceEnvelope {
    /// [`BUCKETS`] empty buckets over `[0, span_s]` (samples later count
    /// in the last).
    pub fn new(span_s: f64) -> Self {
        Self {
            width_s: (span_s / BUCKETS as f64).max(f64::MIN_POSITIVE),
            buckets: vec![None; BUCKETS],
        }
    }

    /// Adds the step sample at `t_s` (nothing without surfaces; a
    /// non-finite value is skipped as the summary's meters skip it).
    pub fn push(&mut self, t_s: f64, s: &StepSample) {
        if s.surfaces.is_none() || !t_s.is_finite() {
            return;
        }
        let i = ((t_s / self.width_s).floor().max(0.0) as usize).min(BUCKETS - 1);
        let b = self.buckets[i].get_or_insert(Bucket {
            start_s: t_s,
            end_s: t_s,
            range_deg: [None; 3],
        });
        b.start_s = b.start_s.min(t_s);
        b.end_s = b.end_s.max(t_s);
        for (r, ch) in b.range_deg.iter_mut().zip(CHANNELS) {
            let Some(v) = ch
                .value(s)
                .map(|v| v * ch.scale())
                .filter(|v| v.is_finite())
            else {
                continue;
            };
            *r = Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
        }
    }

    /// The buckets that hold samples, in time order.
    pub fn buckets(&self) -> impl Iterator<Item = &Bucket> {
        self.buckets.iter().flatten()
    }

    /// The envelope as [`FILE`]'s text, or `None` without a sample (a
    /// plant without surfaces).
    pub fn to_csv(&self) -> Option<String> {
        let mut out = String::from(HEADER);
        out.push('\n');
        let mut any = false;
        for b in self.buckets() {
            any = true;
            let _ = write!(out, "{},{}", b.start_s, b.end_s);
            for r in b.range_deg {
                match r {
                    Some((lo, hi)) => {
                        let _ = write!(out, ",{lo},{hi}");
                    }
                    None => out.push_str(",,"),
                }
            }
            out.push('\n');
        }
        any.then_some(out)
    }
}

/// Why an envelope file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum EnvelopeError {
    /// The file could not be read.
    #[error("reading {}: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line is not what [`SurfaceEnvelope::to_csv`] writes.
    #[error("{}:{line}: {message}", path.display())]
    Format {
        /// The file.
        path: std::path::PathBuf,
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads the buckets of an envelope file.
pub fn read(path: &Path) -> Result<Vec<Bucket>, EnvelopeError> {
    let text = std::fs::read_to_string(path).map_err(|source| EnvelopeError::Io {
        path: path.to_owned(),
        source,
    })?;
    let fail = |line: usize, message: String| EnvelopeError::Format {
        path: path.to_owned(),
        line,
        message,
    };
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err(fail(1, format!("the header must be {HEADER}")));
    }
    lines
        .enumerate()
        .map(|(i, l)| parse_bucket(l).map_err(|m| fail(i + 2, m)))
        .collect()
}

/// One line of the file as a bucket.
fn parse_bucket(line: &str) -> Result<Bucket, String> {
    let fields: Vec<&str> = line.split(',').collect();
    if fields.len() != 8 {
        return Err(format!("{} fields, where the header has 8", fields.len()));
    }
    let num = |k: usize| -> Result<Option<f64>, String> {
        let f = fields[k];
        if f.is_empty() {
            return Ok(None);
        }
        f.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .map(Some)
            .ok_or_else(|| format!("field {} = {f:?} is not a finite number", k + 1))
    };
    let time = |k: usize| num(k)?.ok_or_else(|| format!("field {} (a time) is empty", k + 1));
    let mut range_deg = [None; 3];
    for (c, r) in range_deg.iter_mut().enumerate() {
        *r = match (num(2 + 2 * c)?, num(3 + 2 * c)?) {
            (Some(lo), Some(hi)) => Some((lo, hi)),
            (None, None) => None,
            _ => return Err(format!("channel {}: one end only", CHANNELS[c].name())),
        };
    }
    Ok(Bucket {
        start_s: time(0)?,
        end_s: time(1)?,
        range_deg,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::plant::Surfaces;
    use crate::records::surfaces::{ChannelLimits, ChannelMeter};

    fn sample(aileron_rad: f64) -> StepSample {
        StepSample {
            bank_rad: 0.0,
            surfaces: Some(Surfaces {
                aileron_rad,
                elevator_rad: -0.5 * aileron_rad,
                rudder_rad: 0.01,
                throttle: 0.5,
            }),
        }
    }

    /// The envelope's extremes are the summary meter's, sample for
    /// sample, through the file; a spike one step long is in it.
    #[test]
    fn the_envelope_keeps_every_steps_extremes_through_its_file() {
        let mut env = SurfaceEnvelope::new(100.0);
        let mut meter = ChannelMeter::new(ChannelLimits::default());
        for k in 0..12_000 {
            let t = f64::from(k) / 120.0;
            let mut a = 0.05 * (t * 3.0).sin();
            if k == 7_777 {
                a = -0.23;
            }
            let s = sample(a);
            env.push(t, &s);
            meter.push(t, a * SurfaceChannel::Aileron.scale());
        }
        env.push(1.0, &StepSample::default());
        let dir = std::env::temp_dir().join(format!("gtt-envelope-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(FILE);
        std::fs::write(&path, env.to_csv().unwrap()).unwrap();
        let read = read(&path).unwrap();
        assert_eq!(read.len(), BUCKETS);
        let peak = read
            .iter()
            .filter_map(|b| b.range_deg[0])
            .map(|(lo, hi)| lo.abs().max(hi.abs()))
            .fold(0.0, f64::max);
        // The same samples, the same arithmetic: equal to the bit.
        assert_eq!(peak.to_bits(), meter.figures().unwrap().max_abs.to_bits());
        assert!(read.windows(2).all(|w| w[0].end_s < w[1].start_s));
        std::fs::write(&path, format!("{HEADER}\n0,1,2,,0,0,0,0\n")).unwrap();
        let e = super::read(&path).unwrap_err().to_string();
        assert!(e.contains(":2: channel aileron: one end only"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
        assert!(SurfaceEnvelope::new(10.0).to_csv().is_none());
    }
}
