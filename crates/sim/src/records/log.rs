//! The run log, `log.csv`: one typed row per log tick, written as the run
//! goes (so an interrupted run keeps what it had) and read back by the same
//! type through the `csv` crate. A column exists in one place: a field of
//! [`LogRow`].
//!
//! Conventions of the file: every float column is written as a float in
//! every row (`1.0`, never `1`), an absent value as an empty cell; angles
//! in radians, wrapped into (−π, π] (course, heading, the target's course
//! and its estimate alike); `link_up` and `bank_saturated` are `1` or `0`;
//! `watchdog_state` and `guard` are names.

use std::io::{self, Write};
use std::path::Path;

use gtt_guidance::Guards;
use serde::{Deserialize, Serialize};

use crate::aircraft::plant::Surfaces;
use crate::aircraft::watchdog::WatchdogState;
use crate::csvin::CsvError;

/// One log row.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LogRow {
    /// Simulation time, s.
    pub t_s: f64,
    /// UAV north, m.
    pub uav_n_m: f64,
    /// UAV east, m.
    pub uav_e_m: f64,
    /// Altitude above the origin's ground, m.
    pub alt_m: f64,
    /// Course over ground, rad.
    pub course_rad: f64,
    /// Heading, rad.
    pub heading_rad: f64,
    /// Calibrated airspeed (what the autopilot holds), m/s.
    pub airspeed_cas_mps: f64,
    /// True airspeed (what the law is told), m/s.
    pub airspeed_tas_mps: f64,
    /// Ground speed, m/s.
    pub ground_speed_mps: f64,
    /// Bank, rad.
    pub bank_rad: f64,
    /// Bank reference applied onboard, rad.
    pub bank_cmd_rad: f64,
    /// Calibrated airspeed reference applied onboard, m/s.
    pub airspeed_cmd_mps: f64,
    /// Target north (truth), m.
    pub target_n_m: f64,
    /// Target east (truth), m.
    pub target_e_m: f64,
    /// Target speed (truth), m/s.
    pub target_speed_mps: f64,
    /// Target course (truth), rad.
    pub target_course_rad: f64,
    /// Wind toward north (truth), m/s.
    pub wind_n_mps: f64,
    /// Wind toward east (truth), m/s.
    pub wind_e_mps: f64,
    /// Cross-track error y₁ from the truth, m (empty where undefined).
    pub y1_m: Option<f64>,
    /// Course error ψ̃ from the truth, rad (empty where undefined).
    pub psi_tilde_rad: Option<f64>,
    /// Age of the applied command's telemetry when the command arrived, s.
    pub link_latency_s: Option<f64>,
    /// 1 while the watchdog is `normal`.
    #[serde(with = "bit")]
    pub link_up: bool,
    /// Watchdog state.
    pub watchdog_state: WatchdogState,
    /// Guards of the latest law evaluation.
    pub guard: Guards,
    /// Aileron, rad (plants with surfaces).
    pub aileron_rad: Option<f64>,
    /// Elevator, rad.
    pub elevator_rad: Option<f64>,
    /// Rudder, rad.
    pub rudder_rad: Option<f64>,
    /// Throttle, 0–1.
    pub throttle: Option<f64>,
    /// Target leg index.
    pub target_leg: usize,
    /// Onboard wind estimate toward north, m/s.
    pub wind_est_n_mps: f64,
    /// Onboard wind estimate toward east, m/s.
    pub wind_est_e_mps: f64,
    /// Ground station's estimate of the target: north, m.
    pub target_est_n_m: Option<f64>,
    /// … east, m.
    pub target_est_e_m: Option<f64>,
    /// … speed, m/s.
    pub target_est_speed_mps: Option<f64>,
    /// … course, rad.
    pub target_est_course_rad: Option<f64>,
    /// Latest commanded course rate at the ground station, rad/s.
    pub psidot_cmd_rps: Option<f64>,
    /// Whether the applied bank reference is at the bank limit.
    #[serde(with = "bit")]
    pub bank_saturated: bool,
    /// Altitude reference applied onboard, m above the origin's ground.
    pub altitude_cmd_m: f64,
    /// UAV geodetic latitude, deg (the plant's own).
    pub uav_lat_deg: f64,
    /// UAV longitude, deg, in (−180, 180].
    pub uav_lon_deg: f64,
    /// With a camera: 1 while the target is in the image, else 0 (empty
    /// without a camera).
    #[serde(default)]
    pub cam_in_view: Option<u8>,
    /// The target's pixel column (0 at the image's left edge), px, when it
    /// is in front of the camera.
    #[serde(default)]
    pub cam_u_px: Option<f64>,
    /// Its pixel row (0 at the top), px.
    #[serde(default)]
    pub cam_v_px: Option<f64>,
    /// Gimbal pan, rad (0 forward, positive right).
    #[serde(default)]
    pub cam_pan_rad: Option<f64>,
    /// Gimbal tilt below the airframe's horizon, rad.
    #[serde(default)]
    pub cam_tilt_rad: Option<f64>,
    /// Slant range from the camera to the target, m.
    #[serde(default)]
    pub cam_range_m: Option<f64>,
    /// The ground station's geolocation of the target (from the camera's
    /// pixels): north, m.
    #[serde(default)]
    pub geo_n_m: Option<f64>,
    /// … east, m.
    #[serde(default)]
    pub geo_e_m: Option<f64>,
}

impl LogRow {
    /// The surfaces and throttle, if the plant has them.
    pub fn surfaces(&self) -> Option<Surfaces> {
        Some(Surfaces {
            aileron_rad: self.aileron_rad?,
            elevator_rad: self.elevator_rad?,
            rudder_rad: self.rudder_rad?,
            throttle: self.throttle?,
        })
    }

    /// Sets the four surface columns (all empty for `None`).
    pub fn set_surfaces(&mut self, s: Option<Surfaces>) {
        self.aileron_rad = s.map(|s| s.aileron_rad);
        self.elevator_rad = s.map(|s| s.elevator_rad);
        self.rudder_rad = s.map(|s| s.rudder_rad);
        self.throttle = s.map(|s| s.throttle);
    }
}

/// `bool` as `1` / `0`.
mod bit {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*v))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        match u8::deserialize(d)? {
            0 => Ok(false),
            1 => Ok(true),
            n => Err(serde::de::Error::custom(format!(
                "expected 0 or 1, got {n}"
            ))),
        }
    }
}

/// One reference written into the autopilot (`commands.csv`): when, and
/// all three references then in force. A log cannot replay a flight (the
/// references change between its rows); this file can.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CommandRow {
    /// Simulation time of the plant step at which the references were
    /// written (on the 6-DOF plant: JSBSim's clock reads the replay
    /// recipe's `flight_start_s` plus this), s.
    pub t_s: f64,
    /// Bank reference, rad.
    pub bank_cmd_rad: f64,
    /// Calibrated airspeed reference, m/s.
    pub airspeed_cmd_mps: f64,
    /// Altitude reference above the origin's ground, m.
    pub altitude_cmd_m: f64,
}

/// Where command rows go.
pub trait CommandSink {
    /// Records one row.
    fn record(&mut self, row: &CommandRow) -> io::Result<()>;
    /// Flushes buffered rows.
    fn flush(&mut self) -> io::Result<()>;
}

/// Writes command rows as CSV.
pub struct CsvCommands<W: Write> {
    out: csv::Writer<W>,
}

impl<W: Write> CsvCommands<W> {
    /// Commands written to `out`.
    pub fn new(out: W) -> Self {
        Self {
            out: csv::WriterBuilder::new()
                .quote_style(csv::QuoteStyle::Never)
                .from_writer(out),
        }
    }

    /// The writer back, flushed.
    pub fn into_inner(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }
}

impl<W: Write> CommandSink for CsvCommands<W> {
    fn record(&mut self, row: &CommandRow) -> io::Result<()> {
        self.out.serialize(row).map_err(to_io)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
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
pub struct CsvLog<W: Write> {
    out: csv::Writer<W>,
    rows: usize,
}

fn to_io(e: csv::Error) -> io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => io::Error::other(format!("{other:?}")),
    }
}

impl<W: Write> CsvLog<W> {
    /// A log writing to `out`; the header goes with the first row.
    pub fn new(out: W) -> io::Result<Self> {
        Ok(Self {
            // No cell of a row needs quoting (numbers and names without
            // commas), so the writer need not scan for it.
            out: csv::WriterBuilder::new()
                .quote_style(csv::QuoteStyle::Never)
                .buffer_capacity(1 << 16)
                .from_writer(out),
            rows: 0,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The writer back, flushed.
    pub fn into_inner(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }
}

impl<W: Write> LogSink for CsvLog<W> {
    fn record(&mut self, r: &LogRow) -> io::Result<()> {
        self.out.serialize(r).map_err(to_io)?;
        self.rows += 1;
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// The column names of `log.csv`, in file order.
pub fn columns() -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Serializing a default row into memory cannot fail.
    let _ = w.serialize(LogRow::default());
    let bytes = w.into_inner().unwrap_or_default();
    let text = String::from_utf8_lossy(&bytes);
    text.lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_owned)
        .collect()
}

/// Reads a log's rows in order, one at a time (constant memory). A last
/// row cut short (a run killed mid-write) ends the iteration without an
/// error; any other malformed row is an error naming its line.
pub fn read_rows(path: &Path) -> Result<RowReader, CsvError> {
    let file = std::fs::File::open(path).map_err(|source| CsvError::Io {
        file: path.to_owned(),
        source,
    })?;
    let len = file.metadata().map(|m| m.len()).unwrap_or(0);
    // Only a file without its final newline can end in a row cut short;
    // a bad last row of a complete file is as bad as any other.
    let unterminated = last_byte(path).is_some_and(|b| b != b'\n');
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(io::BufReader::with_capacity(1 << 16, file));
    let headers = rdr
        .headers()
        .map_err(|e| CsvError::from_csv(path, &e))?
        .clone();
    if headers.is_empty() || headers.get(0) != Some("t_s") {
        return Err(CsvError::Format {
            file: path.to_owned(),
            line: 1,
            message: "no `t_s` first column: not a gtt log".into(),
        });
    }
    Ok(RowReader {
        path: path.to_owned(),
        rdr,
        headers,
        record: csv::StringRecord::new(),
        len,
        unterminated,
        done: false,
    })
}

/// The last byte of the file at `path`, if it has one.
fn last_byte(path: &Path) -> Option<u8> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = std::fs::File::open(path).ok()?;
    f.seek(SeekFrom::End(-1)).ok()?;
    let mut b = [0u8; 1];
    f.read_exact(&mut b).ok()?;
    Some(b[0])
}

/// An iterator over a log's rows ([`read_rows`]).
pub struct RowReader {
    path: std::path::PathBuf,
    rdr: csv::Reader<io::BufReader<std::fs::File>>,
    headers: csv::StringRecord,
    record: csv::StringRecord,
    len: u64,
    /// Whether the file lacks its final newline.
    unterminated: bool,
    done: bool,
}

impl Iterator for RowReader {
    type Item = Result<LogRow, CsvError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.rdr.read_record(&mut self.record) {
            Ok(false) => {
                self.done = true;
                None
            }
            Ok(true) => {
                let line = self.record.position().map_or(0, |p| p.line() as usize);
                // The last line of a file without its final newline is a row
                // cut short by a killed run.
                let at_end = self.unterminated && self.rdr.position().byte() >= self.len;
                if self.record.len() != self.headers.len() {
                    self.done = true;
                    return if at_end {
                        None
                    } else {
                        Some(Err(CsvError::Format {
                            file: self.path.clone(),
                            line,
                            message: format!(
                                "{} cells, the header has {}",
                                self.record.len(),
                                self.headers.len()
                            ),
                        }))
                    };
                }
                match self.record.deserialize::<LogRow>(Some(&self.headers)) {
                    Ok(row) => Some(Ok(row)),
                    Err(_) if at_end => {
                        self.done = true;
                        None
                    }
                    Err(e) => {
                        self.done = true;
                        Some(Err(CsvError::from_csv(&self.path, &e)))
                    }
                }
            }
            Err(e) => {
                self.done = true;
                Some(Err(CsvError::from_csv(&self.path, &e)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row() -> LogRow {
        LogRow {
            t_s: 0.1,
            uav_n_m: 2.0,
            y1_m: Some(-1.5),
            aileron_rad: Some(0.01),
            ..Default::default()
        }
    }

    #[test]
    fn rows_round_trip_and_floats_stay_floats() {
        let mut log = CsvLog::new(Vec::new()).unwrap();
        log.record(&row()).unwrap();
        log.record(&LogRow::default()).unwrap();
        let text = String::from_utf8(log.into_inner().unwrap()).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap();
        assert_eq!(header.split(',').count(), columns().len());
        assert!(header.starts_with("t_s,uav_n_m,uav_e_m,alt_m,"), "{header}");
        let first = lines.next().unwrap();
        assert!(first.starts_with("0.1,2.0,0.0,0.0,"), "{first}");
        let second = lines.next().unwrap();
        assert!(second.starts_with("0.0,0.0,"), "{second}");
        let dir = std::env::temp_dir().join(format!("gtt-log-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("log.csv");
        std::fs::write(&p, &text).unwrap();
        let back: Vec<LogRow> = read_rows(&p).unwrap().map(Result::unwrap).collect();
        assert_eq!(back, vec![row(), LogRow::default()]);
        // A row cut short at the end is dropped; one in the middle is an
        // error naming its line.
        std::fs::write(&p, format!("{text}0.2,1.0,3")).unwrap();
        assert_eq!(read_rows(&p).unwrap().count(), 2);
        let mut cut: Vec<&str> = text.lines().collect();
        cut.insert(2, "0.15,1.0");
        std::fs::write(&p, cut.join("\n") + "\n").unwrap();
        let err = read_rows(&p).unwrap().find_map(Result::err).unwrap();
        assert!(err.to_string().contains("log.csv:3:"), "{err}");
        // A bad last row of a complete file (its newline written) was not
        // cut short: an error like any other.
        let mut rows: Vec<String> = text.lines().map(str::to_owned).collect();
        rows[2] = rows[2].replacen("0.0", "oops", 1);
        let bad_last = rows.join("\n") + "\n";
        std::fs::write(&p, &bad_last).unwrap();
        let err = read_rows(&p).unwrap().find_map(Result::err).unwrap();
        assert!(err.to_string().contains("log.csv:3:"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
