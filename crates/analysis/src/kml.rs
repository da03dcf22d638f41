//! Both tracks as KML, for map viewers.

use std::fmt::Write as _;
use std::path::Path;

use gtt_sim::geo::LocalFrame;
use gtt_sim::log::{LogRow, read_rows};
use gtt_sim::summary::{Frame, Summary};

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

/// Points kept of each track on the map: under 1 MB of KML for any run.
pub const MAX_MAP_POINTS: usize = 15_000;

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
        source: e.source,
    })
}

/// The KML text of these rows.
pub fn to_string(rows: &[LogRow], frame: &Frame, name: &str) -> String {
    let local = LocalFrame::new(
        frame.origin_lat_deg,
        frame.origin_lon_deg,
        frame.ground_elevation_m,
    );
    let coords = |pos: fn(&LogRow) -> (f64, f64), alt: Option<fn(&LogRow) -> f64>| {
        let mut s = String::new();
        for r in rows {
            let (n, e) = pos(r);
            if !(n.is_finite() && e.is_finite()) {
                continue;
            }
            let above = alt.map_or(0.0, |a| a(r));
            let (lat, lon) = local.to_degrees(n, e, above);
            let h = frame.ground_elevation_m + above;
            let _ = write!(s, "{lon:.7},{lat:.7},{h:.1} ");
        }
        s
    };
    let esc = |t: &str| {
        t.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2">
<Document>
  <name>{name}</name>
  <Style id="uav"><LineStyle><color>ffff7f00</color><width>2</width></LineStyle></Style>
  <Style id="target"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>
  <Placemark><name>UAV</name><styleUrl>#uav</styleUrl>
    <LineString><altitudeMode>absolute</altitudeMode><coordinates>{uav}</coordinates></LineString></Placemark>
  <Placemark><name>Target</name><styleUrl>#target</styleUrl>
    <LineString><altitudeMode>clampToGround</altitudeMode><coordinates>{target}</coordinates></LineString></Placemark>
</Document>
</kml>
"#,
        name = esc(name),
        uav = coords(|r| (r.uav_n_m, r.uav_e_m), Some(|r| r.alt_m)),
        target = coords(|r| (r.target_n_m, r.target_e_m), None),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kml_has_both_tracks_at_the_origin() {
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
        };
        let k = to_string(&rows, &frame, "a<b");
        assert!(k.contains("<name>a&lt;b</name>"));
        assert!(k.contains("7.0000000,45.0000000,300.0 "), "{k}");
        // 1852 m north is one minute of latitude (to 0.2 %).
        assert!(k.contains("7.0000000,45.0166"), "{k}");
        assert_eq!(k.matches("<LineString>").count(), 2);
    }
}
