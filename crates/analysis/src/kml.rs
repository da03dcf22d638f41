//! Both tracks as KML, for map viewers.

use std::fmt::Write as _;
use std::path::Path;

use gtt_sim::geo::ne_to_geodetic;
use gtt_sim::summary::Frame;

use crate::runlog::RunLog;

/// Writes the UAV's track (absolute altitude) and the target's (on the
/// ground) as KML; points every `every`-th row.
pub fn write(log: &RunLog, frame: &Frame, name: &str, path: &Path) -> std::io::Result<()> {
    std::fs::write(path, to_string(log, frame, name, 5))
}

/// The KML text.
pub fn to_string(log: &RunLog, frame: &Frame, name: &str, every: usize) -> String {
    let coords = |n: &str, e: &str, alt: Option<&str>| {
        let mut s = String::new();
        let (Some(n), Some(e)) = (log.col(n), log.col(e)) else {
            return s;
        };
        let a = alt.and_then(|a| log.col(a));
        for i in (0..log.len()).step_by(every.max(1)) {
            if !(n[i].is_finite() && e[i].is_finite()) {
                continue;
            }
            let (lat, lon) = ne_to_geodetic(frame.origin_lat_deg, frame.origin_lon_deg, n[i], e[i]);
            let h = a.map_or(0.0, |a| frame.ground_elevation_m + a[i]);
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
        uav = coords("uav_n_m", "uav_e_m", Some("alt_m")),
        target = coords("target_n_m", "target_e_m", None),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kml_has_both_tracks_at_the_origin() {
        let log = RunLog::parse(
            "t_s,uav_n_m,uav_e_m,alt_m,target_n_m,target_e_m\n0,0,0,200,10,0\n1,1852,0,200,20,0\n",
            Path::new("x"),
        )
        .unwrap();
        let frame = Frame {
            origin_lat_deg: 45.0,
            origin_lon_deg: 7.0,
            ground_elevation_m: 100.0,
            radius_m: 200.0,
            bank_limit_deg: 25.0,
        };
        let k = to_string(&log, &frame, "a<b", 1);
        assert!(k.contains("<name>a&lt;b</name>"));
        assert!(k.contains("7.0000000,45.0000000,300.0 "), "{k}");
        // 1852 m north is one minute of latitude (to 0.2 %).
        assert!(k.contains("7.0000000,45.0166"), "{k}");
        assert_eq!(k.matches("<LineString>").count(), 2);
    }
}
