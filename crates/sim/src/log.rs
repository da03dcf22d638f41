//! The run log: one row per log tick, written as CSV as the run goes so an
//! interrupted run keeps what it had.

use std::fmt::Write as _;
use std::io::{self, Write};

/// Column names, in file order. The first block is the contract of
/// `log.csv`; columns are only ever appended.
pub const COLUMNS: [&str; 36] = [
    "t_s",
    "uav_n_m",
    "uav_e_m",
    "alt_m",
    "course_rad",
    "heading_rad",
    "airspeed_mps",
    "ground_speed_mps",
    "bank_rad",
    "bank_cmd_rad",
    "airspeed_cmd_mps",
    "target_n_m",
    "target_e_m",
    "target_speed_mps",
    "target_course_rad",
    "wind_n_mps",
    "wind_e_mps",
    "y1_m",
    "psi_tilde_rad",
    "link_latency_s",
    "link_up",
    "watchdog_state",
    "guard",
    "aileron_rad",
    "elevator_rad",
    "rudder_rad",
    "throttle",
    "target_leg",
    "wind_est_n_mps",
    "wind_est_e_mps",
    "target_est_n_m",
    "target_est_e_m",
    "target_est_speed_mps",
    "target_est_course_rad",
    "psidot_cmd_rps",
    "bank_saturated",
];

/// One log row. `None` and NaN are written as empty cells.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogRow {
    /// Simulation time, s.
    pub t_s: f64,
    /// UAV north, m.
    pub uav_n_m: f64,
    /// UAV east, m.
    pub uav_e_m: f64,
    /// Altitude, m.
    pub alt_m: f64,
    /// Course, rad.
    pub course_rad: f64,
    /// Heading, rad.
    pub heading_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Ground speed, m/s.
    pub ground_speed_mps: f64,
    /// Bank, rad.
    pub bank_rad: f64,
    /// Bank reference applied onboard, rad.
    pub bank_cmd_rad: f64,
    /// Airspeed reference applied onboard, m/s.
    pub airspeed_cmd_mps: f64,
    /// Target north (truth), m.
    pub target_n_m: f64,
    /// Target east (truth), m.
    pub target_e_m: f64,
    /// Target speed (truth), m/s.
    pub target_speed_mps: f64,
    /// Target course (truth), rad.
    pub target_course_rad: f64,
    /// Wind north (truth), m/s.
    pub wind_n_mps: f64,
    /// Wind east (truth), m/s.
    pub wind_e_mps: f64,
    /// Cross-track error y₁ from the truth, m.
    pub y1_m: f64,
    /// Course error ψ̃ from the truth, rad.
    pub psi_tilde_rad: f64,
    /// Age of the applied command's telemetry when it arrived, s.
    pub link_latency_s: Option<f64>,
    /// 1 while the watchdog is `normal`.
    pub link_up: bool,
    /// Watchdog state name.
    pub watchdog_state: &'static str,
    /// Guards of the latest law evaluation (`none`, or names joined by `+`).
    pub guard: String,
    /// Surfaces, if the plant has them.
    pub surfaces: Option<crate::plant::Surfaces>,
    /// Target leg index.
    pub target_leg: usize,
    /// Onboard wind estimate north, m/s.
    pub wind_est_n_mps: f64,
    /// Onboard wind estimate east, m/s.
    pub wind_est_e_mps: f64,
    /// Ground station's target estimate, if any.
    pub target_est: Option<gtt_guidance::TargetKinematics>,
    /// Latest commanded course rate at the ground station, rad/s.
    pub psidot_cmd_rps: Option<f64>,
    /// Whether the applied bank reference is at the bank limit.
    pub bank_saturated: bool,
}

/// Where log rows go.
pub trait LogSink {
    /// Records one row.
    fn record(&mut self, row: &LogRow) -> io::Result<()>;
    /// Flushes buffered rows.
    fn flush(&mut self) -> io::Result<()>;
}

/// Discards rows (benchmarks, tests that only need the summary).
#[derive(Debug, Default)]
pub struct NullLog {
    /// Rows seen.
    pub rows: usize,
}

impl LogSink for NullLog {
    fn record(&mut self, _row: &LogRow) -> io::Result<()> {
        self.rows += 1;
        Ok(())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Writes rows as CSV (shortest round-trip float formatting, so the file is
/// exact and identical for identical runs).
#[derive(Debug)]
pub struct CsvLog<W: Write> {
    out: W,
    line: String,
    rows: usize,
}

impl<W: Write> CsvLog<W> {
    /// Writes the header.
    pub fn new(mut out: W) -> io::Result<Self> {
        writeln!(out, "{}", COLUMNS.join(","))?;
        Ok(Self {
            out,
            line: String::with_capacity(512),
            rows: 0,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The writer back.
    pub fn into_inner(self) -> W {
        self.out
    }
}

fn push_f64(line: &mut String, v: f64) {
    if v.is_finite() {
        let mut b = ryu::Buffer::new();
        let s = b.format_finite(v);
        line.push_str(s.strip_suffix(".0").unwrap_or(s));
    }
    line.push(',');
}

fn push_opt(line: &mut String, v: Option<f64>) {
    push_f64(line, v.unwrap_or(f64::NAN));
}

impl<W: Write> LogSink for CsvLog<W> {
    fn record(&mut self, r: &LogRow) -> io::Result<()> {
        let l = &mut self.line;
        l.clear();
        for v in [
            r.t_s,
            r.uav_n_m,
            r.uav_e_m,
            r.alt_m,
            r.course_rad,
            r.heading_rad,
            r.airspeed_mps,
            r.ground_speed_mps,
            r.bank_rad,
            r.bank_cmd_rad,
            r.airspeed_cmd_mps,
            r.target_n_m,
            r.target_e_m,
            r.target_speed_mps,
            r.target_course_rad,
            r.wind_n_mps,
            r.wind_e_mps,
            r.y1_m,
            r.psi_tilde_rad,
        ] {
            push_f64(l, v);
        }
        push_opt(l, r.link_latency_s);
        l.push_str(if r.link_up { "1," } else { "0," });
        l.push_str(r.watchdog_state);
        l.push(',');
        l.push_str(&r.guard);
        l.push(',');
        let s = r.surfaces;
        push_opt(l, s.map(|s| s.aileron_rad));
        push_opt(l, s.map(|s| s.elevator_rad));
        push_opt(l, s.map(|s| s.rudder_rad));
        push_opt(l, s.map(|s| s.throttle));
        // Writing to a String cannot fail.
        let _ = write!(l, "{},", r.target_leg);
        push_f64(l, r.wind_est_n_mps);
        push_f64(l, r.wind_est_e_mps);
        let t = r.target_est;
        push_opt(l, t.map(|t| t.n_m));
        push_opt(l, t.map(|t| t.e_m));
        push_opt(l, t.map(|t| t.vn_mps.hypot(t.ve_mps)));
        push_opt(l, t.map(|t| t.ve_mps.atan2(t.vn_mps)));
        push_opt(l, r.psidot_cmd_rps);
        l.push_str(if r.bank_saturated { "1" } else { "0" });
        l.push('\n');
        self.out.write_all(l.as_bytes())?;
        self.rows += 1;
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_row_have_the_same_width() {
        let mut log = CsvLog::new(Vec::new()).unwrap();
        log.record(&LogRow {
            t_s: 0.1,
            watchdog_state: "normal",
            guard: "none".into(),
            ..Default::default()
        })
        .unwrap();
        let text = String::from_utf8(log.into_inner()).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap();
        let row = lines.next().unwrap();
        assert_eq!(header.split(',').count(), COLUMNS.len());
        assert_eq!(row.split(',').count(), COLUMNS.len(), "{row}");
        assert!(row.starts_with("0.1,0,0,"), "{row}");
    }
}
