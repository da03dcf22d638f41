//! Both tracks as KML, for map viewers.

use std::fmt::Write as _;
use std::path::Path;

use gtt_sim::records::log::{LogRow, read_rows};
use gtt_sim::records::summary::{Frame, Summary};
use gtt_sim::world::geo::LocalFrame;

use crate::decimate::Every;
use crate::runlog::RunLogError;

/// Why a KML file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum KmlError {
    /// The log could not be read.
    #[error(transparent)]
    Log(#[from] RunLogError),
    /// The file could not be written.
    #[error("writing {}: {source}", file.display())]
    Io {
        /// The file.
        file: std::path::PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Points kept of each track on the map: each is a time stamp and a
/// coordinate (about 85 bytes), so two tracks stay under 1 MB of KML for
/// any run (a 10 Hz log of the 820 s paper flight is kept every 0.16 s).
pub const MAX_MAP_POINTS: usize = 5_000;

/// Writes the UAV's track (absolute altitude) and the target's (on the
/// ground) of the run whose log is `log` as KML at `path`, at most
/// [`MAX_MAP_POINTS`] points each.
pub fn write(log: &Path, summary: &Summary, path: &Path) -> Result<(), KmlError> {
    let expected = (summary.simulated_s * summary.log_rate_hz).ceil() as usize + 1;
    let mut rows = Every::new(expected, MAX_MAP_POINTS);
    for r in read_rows(log)? {
        rows.push(r?);
    }
    let text = to_string(&rows.into_points(), &summary.frame, &summary.scenario);
    gtt_sim::files::write_atomic(path, text.as_bytes()).map_err(|e| KmlError::Io {
        file: path.to_owned(),
        source: e.reason,
    })
}

/// The instant a run's t = 0 is given on the map's time line: flights
/// have no calendar date, and a fixed one keeps the file reproducible.
pub const EPOCH: &str = "2000-01-01T00:00:00Z";

/// `t_s` after [`EPOCH`], as KML's `dateTime` (UTC, milliseconds).
fn when(t_s: f64) -> String {
    let epoch = chrono::DateTime::parse_from_rfc3339(EPOCH)
        .map(|d| d.with_timezone(&chrono::Utc))
        .unwrap_or_default();
    let ms = (t_s * 1000.0).round() as i64;
    (epoch + chrono::Duration::milliseconds(ms))
        .format("%Y-%m-%dT%H:%M:%S%.3fZ")
        .to_string()
}

/// A run's frame on the map: local metres (north, east, height above the
/// ground) to (longitude, latitude, absolute altitude).
struct MapFrame<'a> {
    local: LocalFrame,
    frame: &'a Frame,
}

impl<'a> MapFrame<'a> {
    fn new(frame: &'a Frame) -> Self {
        let local = LocalFrame::new(
            frame.origin_lat_deg,
            frame.origin_lon_deg,
            frame.ground_elevation_m,
        );
        Self { local, frame }
    }

    /// (longitude, latitude, absolute altitude) of a local point.
    fn geo(&self, n: f64, e: f64, above: f64) -> (f64, f64, f64) {
        let (lat, lon) = self.local.to_degrees(n, e, above);
        (lon, lat, self.frame.ground_elevation_m + above)
    }

    /// A `gx:Track`'s body: every row's time, then its position `pos`.
    fn track(&self, valid: &[&LogRow], pos: fn(&LogRow) -> (f64, f64, f64)) -> String {
        let mut s = String::new();
        for r in valid {
            let _ = writeln!(s, "<when>{}</when>", when(r.t_s));
        }
        for r in valid {
            let (n, e, above) = pos(r);
            let (lon, lat, h) = self.geo(n, e, above);
            let _ = writeln!(s, "<gx:coord>{lon:.7} {lat:.7} {h:.1}</gx:coord>");
        }
        s
    }

    /// The coordinates of a circle of radius `r` about (`n0`, `e0`).
    fn ring(&self, n0: f64, e0: f64, above: f64, r: f64) -> String {
        let mut s = String::new();
        for i in 0..=72 {
            let a = f64::from(i) * std::f64::consts::TAU / 72.0;
            let (lon, lat, h) = self.geo(n0 + r * a.cos(), e0 + r * a.sin(), above);
            let _ = write!(s, "{lon:.7},{lat:.7},{h:.1} ");
        }
        s
    }

    /// The coordinates of a point on the ground.
    fn point(&self, n: f64, e: f64) -> String {
        let (lon, lat, _) = self.geo(n, e, 0.0);
        format!("{lon:.7},{lat:.7},0")
    }

    /// The circle about the target at six instants, each a Placemark
    /// shown at its time.
    fn circles(&self, valid: &[&LogRow]) -> String {
        let mut circles = String::new();
        for k in 0..6 {
            let Some(r) = valid.get(k * valid.len().saturating_sub(1) / 5) else {
                continue;
            };
            let _ = writeln!(
                circles,
                "    <Placemark><name>t = {:.0} s</name><TimeStamp><when>{}</when></TimeStamp>\
                 <styleUrl>#circle</styleUrl><LineString><altitudeMode>absolute</altitudeMode>\
                 <coordinates>{}</coordinates></LineString></Placemark>",
                r.t_s,
                when(r.t_s),
                self.ring(r.target_n_m, r.target_e_m, r.alt_m, self.frame.radius_m)
            );
        }
        circles
    }
}

/// `t` with XML's special characters escaped.
fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The KML text of these rows (KML 2.2 with Google's `gx` extension):
/// the UAV's and the target's time-stamped tracks (`gx:Track`, so a
/// viewer's time slider plays the flight; flight time from [`EPOCH`]),
/// the circle about the target at six instants (each shown at its time),
/// the lost-comm loiter point and circle, and the ground station at the
/// origin. Altitudes are absolute: the script's ground elevation plus the
/// height above it, so a viewer's own terrain does not move the track.
pub fn to_string(rows: &[LogRow], frame: &Frame, name: &str) -> String {
    let map = MapFrame::new(frame);
    let valid: Vec<&LogRow> = rows
        .iter()
        .filter(|r| {
            [r.uav_n_m, r.uav_e_m, r.target_n_m, r.target_e_m, r.alt_m]
                .iter()
                .all(|v| v.is_finite())
        })
        .collect();
    let alt0 = valid.first().map_or(0.0, |r| r.alt_m);
    let [ln, le, lr] = frame.lost_comm;
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2" xmlns:gx="http://www.google.com/kml/ext/2.2">
<Document>
  <name>{name}</name>
  <description>Flight time from {EPOCH} (t = 0 of the run); altitudes are the script's ground elevation ({ground:.1} m) plus the height above it.</description>
  <Style id="uav"><LineStyle><color>ffff7f00</color><width>2</width></LineStyle></Style>
  <Style id="target"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>
  <Style id="circle"><LineStyle><color>ff999999</color><width>1</width></LineStyle></Style>
  <Placemark><name>UAV</name><styleUrl>#uav</styleUrl>
    <gx:Track><altitudeMode>absolute</altitudeMode>
{uav}    </gx:Track></Placemark>
  <Placemark><name>Target</name><styleUrl>#target</styleUrl>
    <gx:Track><altitudeMode>clampToGround</altitudeMode>
{target}    </gx:Track></Placemark>
  <Folder><name>circle about the target (R = {radius} m)</name>
{circles}  </Folder>
  <Placemark><name>lost-comm loiter point</name><Point><altitudeMode>clampToGround</altitudeMode><coordinates>{lost}</coordinates></Point></Placemark>
  <Placemark><name>lost-comm loiter circle (R = {lr} m)</name><styleUrl>#circle</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>{loiter}</coordinates></LineString></Placemark>
  <Placemark><name>ground station (origin)</name><Point><altitudeMode>clampToGround</altitudeMode><coordinates>{station}</coordinates></Point></Placemark>
</Document>
</kml>
"#,
        name = escape(name),
        ground = frame.ground_elevation_m,
        uav = map.track(&valid, |r| (r.uav_n_m, r.uav_e_m, r.alt_m)),
        target = map.track(&valid, |r| (r.target_n_m, r.target_e_m, 0.0)),
        radius = frame.radius_m,
        lost = map.point(ln, le),
        loiter = map.ring(ln, le, alt0, lr.max(1.0)),
        circles = map.circles(&valid),
        station = map.point(0.0, 0.0),
    )
}

/// The `gx:coord` points (longitude, latitude, altitude) of the track of
/// the Placemark named `placemark` in a KML text [`to_string`] wrote.
pub fn track_points(kml: &str, placemark: &str) -> Vec<[f64; 3]> {
    let Some(start) = kml.find(&format!("<name>{placemark}</name>")) else {
        return Vec::new();
    };
    let body = &kml[start..];
    let body = &body[..body.find("</Placemark>").unwrap_or(body.len())];
    body.split("<gx:coord>")
        .skip(1)
        .filter_map(|c| {
            let v: Vec<f64> = c
                .split("</gx:coord>")
                .next()?
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (v.len() == 3).then(|| [v[0], v[1], v[2]])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kml_has_both_timed_tracks_at_the_origin() {
        let rows = [
            LogRow {
                t_s: 0.0,
                alt_m: 200.0,
                target_n_m: 10.0,
                ..Default::default()
            },
            LogRow {
                t_s: 1.0,
                uav_n_m: 1852.0,
                alt_m: 200.0,
                target_n_m: 20.0,
                ..Default::default()
            },
        ];
        let frame = Frame {
            origin_lat_deg: 45.0,
            origin_lon_deg: 7.0,
            ground_elevation_m: 100.0,
            radius_m: 200.0,
            bank_limit_deg: 25.0,
            model: "m".into(),
            surfaces: Default::default(),
            lost_comm: [0.0; 3],
        };
        let k = to_string(&rows, &frame, "a<b");
        assert!(k.contains("<name>a&lt;b</name>"));
        let uav = track_points(&k, "UAV");
        assert_eq!(uav.len(), 2, "{k}");
        assert_eq!(
            uav[0].map(f64::to_bits),
            [7.0, 45.0, 300.0].map(f64::to_bits)
        );
        // 1852 m north is one minute of latitude (to 0.2 %).
        assert!(
            (uav[1][1] - 45.0 - 1.0 / 60.0).abs() < 0.002 / 60.0,
            "{:?}",
            uav[1]
        );
        let target = track_points(&k, "Target");
        assert_eq!(target.len(), 2);
        assert!(
            (target[0][2] - 100.0).abs() < 1e-9,
            "on the ground: {:?}",
            target[0]
        );
        // Time stamps from the epoch, one per point.
        assert!(k.contains("<when>2000-01-01T00:00:00.000Z</when>"));
        assert!(k.contains("<when>2000-01-01T00:00:01.000Z</when>"));
        assert_eq!(k.matches("<when>").count(), 4 + 6);
        assert_eq!(when(90_061.5), "2000-01-02T01:01:01.500Z");
    }
}
