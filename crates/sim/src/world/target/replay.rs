//! Replay of a recorded track: positions interpolated linearly between
//! rows; velocity constant on each segment; speed and course rates from
//! differences between neighbouring segments.

use std::path::Path;

use gtt_guidance::angle::wrap_pi;

use super::{TargetError, TargetMotion, TargetState};
use crate::csvin::{ColumnRange, CsvError, TIME_S, read_numeric};

/// A track's position: as the script's `target.north_m` and `east_m`,
/// within 1000 km of the origin (the flat-earth frame's reach; a fix
/// farther is in another frame or unit).
const POSITION_M: [ColumnRange; 2] = [
    ColumnRange {
        column: "north_m",
        min: -1e6,
        max: 1e6,
        unit: "m",
        why: "as target.north_m",
    },
    ColumnRange {
        column: "east_m",
        min: -1e6,
        max: 1e6,
        unit: "m",
        why: "as target.east_m",
    },
];

/// The fastest a replayed ground target may move between two rows, m/s
/// (216 km/h: faster than any road vehicle a 10 kg UAV tracks, slower
/// than any units slip such as degrees read as metres).
pub const MAX_TRACK_SPEED_MPS: f64 = 60.0;

/// A CSV error of the track file as the target's.
fn track_error(e: CsvError) -> TargetError {
    match e {
        CsvError::Io { file, source } => TargetError::Io { file, source },
        CsvError::Format {
            file,
            line,
            message,
        } => TargetError::Track {
            file,
            line,
            message,
        },
    }
}

/// The largest leg number a track may give (a day's drive in legs of a
/// minute or more).
const MAX_LEG: f64 = 1000.0;

#[derive(Debug, Clone, Copy)]
struct Row {
    t: f64,
    n: f64,
    e: f64,
    leg: usize,
}

/// A target replaying a CSV track (`t_s,north_m,east_m`, optional `leg`).
/// Before the first row it waits at the first position; after the last it
/// stays at the last.
#[derive(Debug, Clone)]
pub struct ReplayMotion {
    rows: Vec<Row>,
    t: f64,
    seg: usize,
}

impl ReplayMotion {
    /// Reads a track file.
    pub fn from_csv(path: &Path) -> Result<Self, TargetError> {
        let table =
            read_numeric(path, &["t_s", "north_m", "east_m"], &["leg"]).map_err(track_error)?;
        let mut rows = Vec::with_capacity(table.rows.len());
        for (line, v) in &table.rows {
            let leg = if v[3].is_nan() { 0.0 } else { v[3] };
            // Legs number the track's parts for the summary's per-leg
            // statistics: a few, not an index that would size a table.
            if !(0.0..=MAX_LEG).contains(&leg) || leg.fract() != 0.0 {
                return Err(TargetError::Track {
                    file: path.to_owned(),
                    line: *line,
                    message: format!("column `leg`: {leg} is not an integer in [0, {MAX_LEG}]"),
                });
            }
            if let Some(prev) = rows.last().map(|r: &Row| r.t)
                && v[0] <= prev
            {
                return Err(TargetError::Track {
                    file: path.to_owned(),
                    line: *line,
                    message: format!(
                        "column `t_s`: {} does not increase (previous row {prev})",
                        v[0]
                    ),
                });
            }
            if let Some(prev) = rows.last() {
                let speed = (v[1] - prev.n).hypot(v[2] - prev.e) / (v[0] - prev.t);
                if speed.is_nan() || speed > MAX_TRACK_SPEED_MPS {
                    return Err(TargetError::Track {
                        file: path.to_owned(),
                        line: *line,
                        message: format!(
                            "the target would move at {speed:.3e} m/s from the previous row \
                             (t = {} s) to this one; a ground target's track is refused above \
                             {MAX_TRACK_SPEED_MPS} m/s (a units slip or a bad fix?)",
                            prev.t
                        ),
                    });
                }
            }
            let in_range =
                |range: &ColumnRange, v: f64| range.check(path, *line, v).map_err(track_error);
            in_range(&TIME_S, v[0])?;
            in_range(&POSITION_M[0], v[1])?;
            in_range(&POSITION_M[1], v[2])?;
            rows.push(Row {
                t: v[0],
                n: v[1],
                e: v[2],
                leg: leg as usize,
            });
        }
        if rows.is_empty() {
            return Err(TargetError::Track {
                file: path.to_owned(),
                line: 1,
                message: "no rows: a track needs at least one `t_s,north_m,east_m` row".into(),
            });
        }
        Ok(Self {
            rows,
            t: 0.0,
            seg: 0,
        })
    }

    /// The track's positions (north, east), m, in order: its road.
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.rows.iter().map(|r| [r.n, r.e]).collect()
    }

    /// Velocity (north, east) of segment k (rows k → k+1), or zero outside.
    fn seg_velocity(&self, k: usize) -> (f64, f64) {
        match (self.rows.get(k), self.rows.get(k + 1)) {
            (Some(a), Some(b)) => {
                let dt = b.t - a.t;
                ((b.n - a.n) / dt, (b.e - a.e) / dt)
            }
            _ => (0.0, 0.0),
        }
    }

    fn seg_mid(&self, k: usize) -> f64 {
        0.5 * (self.rows[k].t + self.rows[k + 1].t)
    }
}

impl TargetMotion for ReplayMotion {
    fn state(&self) -> TargetState {
        let first = self.rows[0];
        let last = self.rows[self.rows.len() - 1];
        if self.rows.len() < 2 || self.t <= first.t || self.t >= last.t {
            let r = if self.t >= last.t { last } else { first };
            return TargetState {
                n_m: r.n,
                e_m: r.e,
                leg: r.leg,
                ..Default::default()
            };
        }
        let k = self.seg;
        let (a, b) = (self.rows[k], self.rows[k + 1]);
        let f = (self.t - a.t) / (b.t - a.t);
        let (vn, ve) = self.seg_velocity(k);
        let speed = vn.hypot(ve);
        let course = ve.atan2(vn);
        // Rates from the neighbouring segment the target is heading into
        // (second half) or coming from (first half).
        let other = if f >= 0.5 { k + 1 } else { k.wrapping_sub(1) };
        let (speed_rate, course_rate) = if other != usize::MAX && other + 1 < self.rows.len() {
            let (on, oe) = self.seg_velocity(other);
            let dt = self.seg_mid(other) - self.seg_mid(k);
            let ospeed = on.hypot(oe);
            let dcourse = if speed > 0.1 && ospeed > 0.1 {
                wrap_pi(oe.atan2(on) - course)
            } else {
                0.0
            };
            ((ospeed - speed) / dt, dcourse / dt)
        } else {
            (0.0, 0.0)
        };
        TargetState {
            n_m: a.n + f * (b.n - a.n),
            e_m: a.e + f * (b.e - a.e),
            speed_mps: speed,
            course_rad: course,
            speed_rate_mps2: speed_rate,
            course_rate_rps: course_rate,
            leg: a.leg,
        }
    }

    fn advance(&mut self, dt_s: f64) {
        self.t += dt_s;
        while self.seg + 2 < self.rows.len() && self.t >= self.rows[self.seg + 1].t {
            self.seg += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_rejects_bad_files() {
        let dir = std::env::temp_dir().join(format!("gtt-replay-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("good.csv");
        std::fs::write(&good, "t_s,north_m,east_m\n0,0,0\n10,100,0\n20,100,100\n").unwrap();
        let mut m = ReplayMotion::from_csv(&good).unwrap();
        m.advance(5.0);
        let s = m.state();
        assert!((s.n_m - 50.0).abs() < 1e-12 && (s.speed_mps - 10.0).abs() < 1e-12);
        m.advance(10.0);
        let s = m.state();
        assert!((s.e_m - 50.0).abs() < 1e-12);
        assert!((s.course_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);

        let bad = dir.join("bad.csv");
        std::fs::write(&bad, "t_s,north_m,east_m\n0,0,0\n0,1,x\n").unwrap();
        let msg = ReplayMotion::from_csv(&bad).unwrap_err().to_string();
        assert!(msg.contains("bad.csv:3") && msg.contains("east_m"), "{msg}");
        std::fs::write(&bad, "t_s,north_m\n0,0\n").unwrap();
        let msg = ReplayMotion::from_csv(&bad).unwrap_err().to_string();
        assert!(msg.contains("missing column `east_m`"), "{msg}");
        std::fs::write(&bad, "t_s,north_m,east_m\n5,0,0\n4,1,1\n").unwrap();
        let msg = ReplayMotion::from_csv(&bad).unwrap_err().to_string();
        assert!(msg.contains("does not increase"), "{msg}");
    }
}
