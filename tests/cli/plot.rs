//! Figures and maps: written by `gtt fly`, redrawn by `gtt plot`.

use crate::support::{TempDir, run, script, stderr, xmllint};

#[test]
fn fly_draws_the_figures_and_plot_redraws_them() {
    let dir = TempDir::new("plot");
    let s = script("still_target.toml");
    let d = dir.path().to_str().unwrap();
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        d,
        "--plant",
        "kinematic",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "fig07_tracks",
        "fig09_target_wind",
        "fig10_errors",
        "fig11_link",
        "fig12_airspeed_bank",
    ] {
        for ext in ["png", "svg"] {
            let p = dir.path().join(format!("{f}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(
                len > 10_000,
                "{} missing or tiny ({len} bytes)",
                p.display()
            );
        }
    }
    // The kinematic plant has no surfaces: no Fig. 8.
    assert!(!dir.path().join("fig08_surfaces.png").exists());
    let png = std::fs::read(dir.path().join("fig07_tracks.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.path().join("fig10_errors.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("y1 (m)"),
        "{}",
        &svg[..200.min(svg.len())]
    );
    let kml = std::fs::read_to_string(dir.path().join("tracks.kml")).unwrap();
    assert!(
        kml.contains("<name>UAV</name>") && kml.contains("-9.3"),
        "origin longitude in the KML"
    );

    // Redraw from the files alone.
    std::fs::remove_file(dir.path().join("fig07_tracks.png")).unwrap();
    let o = run(&["plot", d]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("fig07_tracks.png").exists());
}

#[test]
fn plot_of_a_folder_without_a_run_is_a_clear_error() {
    let dir = TempDir::new("noplot");
    let o = run(&["plot", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("log.csv") && e.contains("cannot read"), "{e}");
    // The OS error once: the message says it, and is not followed by its
    // cause's own words again.
    assert_eq!(e.matches("os error 2").count(), 1, "{e}");
    let o = run(&["fly", dir.path().join("none.toml").to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.matches("os error 2").count(), 1, "{e}");
}

/// Figures need no system font (a CI container or a cluster node may have
/// none): `gtt plot` in a mount namespace where every system font folder is
/// an empty tmpfs still draws every figure, its text set in the DejaVu Sans
/// built into the binary. Skipped (with a message) where namespaces are not
/// allowed, except under CI.
#[test]
fn figures_are_drawn_with_no_system_font() {
    let dir = TempDir::new("nofont");
    let s = script("still_target.toml");
    let d = dir.path().to_str().unwrap();
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        d,
        "--plant",
        "kinematic",
        "--duration",
        "120",
        "--no-figures",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let hide = "for f in /usr/share/fonts /usr/local/share/fonts /usr/share/texmf/fonts; do \
                [ -d $f ] && mount -t tmpfs none $f; done; \
                test ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf || exit 97; \
                exec \"$0\" plot \"$1\"";
    let o = std::process::Command::new("unshare")
        .args(["-m", "--propagation", "private", "sh", "-c", hide])
        .arg(env!("CARGO_BIN_EXE_gtt"))
        .arg(d)
        .env_remove("GTT_PLOT_FONT")
        .output();
    let o = match o {
        Ok(o) if o.status.code() != Some(1) || !stderr(&o).contains("unshare") => o,
        other => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI must allow mount namespaces: {other:?}"
            );
            eprintln!("skipped: no mount namespace here ({other:?})");
            return;
        }
    };
    assert_ne!(o.status.code(), Some(97), "the fonts were not hidden");
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["fig07_tracks", "fig10_errors", "fig12_airspeed_bank"] {
        let len = std::fs::metadata(dir.path().join(format!("{f}.png")))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 10_000, "{f}.png missing or tiny ({len} bytes)");
    }
}

/// `tracks.kml` is KML 2.2 with Google's `gx` extension, valid against
/// both schemas (OGC's `ogckml22.xsd` and Google's `kml22gx.xsd`, as
/// `scripts/provision-test-tools.sh` fetches them, checked with xmllint),
/// and time-stamped: a `when` for every track point, in order, so a
/// viewer's time slider plays the flight. A broken copy must fail the
/// check. Without the schemas the check skips with a message, except
/// under CI.
/// The mapped flight's length, s (`--duration`), under an hour.
const MAP_S: u32 = 100;

#[test]
fn the_map_is_valid_kml_with_timed_tracks() {
    let dir = TempDir::new("kml");
    let s = script("paper_flight_test.toml");
    let d = dir.path().to_str().unwrap();
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        d,
        "--plant",
        "kinematic",
        "--duration",
        &MAP_S.to_string(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let kml_path = dir.path().join("tracks.kml");
    let kml = std::fs::read_to_string(&kml_path).unwrap();
    let uav = gtt_analysis::kml::track_points(&kml, "UAV");
    // One point per log row: MAP_S at the script's log rate, both ends
    // (1001), under the map's 5000 points, so all kept.
    let rate = gtt_sim::scenario::load(&s).unwrap().log_rate_hz;
    let rows = (f64::from(MAP_S) * rate).round() as usize + 1;
    assert!(
        rows < gtt_analysis::kml::MAX_MAP_POINTS,
        "the flight must fit the map unthinned"
    );
    assert_eq!(uav.len(), rows, "{MAP_S} s at {rate} Hz, all kept");
    let whens: Vec<&str> = kml
        .split("<Placemark><name>UAV</name>")
        .nth(1)
        .unwrap()
        .split("</Placemark>")
        .next()
        .unwrap()
        .split("<when>")
        .skip(1)
        .map(|w| w.split("</when>").next().unwrap())
        .collect();
    assert_eq!(whens.len(), uav.len());
    assert_eq!(whens[0], "2000-01-01T00:00:00.000Z");
    assert_eq!(
        whens[rows - 1],
        format!("2000-01-01T00:{:02}:{:02}.000Z", MAP_S / 60, MAP_S % 60)
    );
    assert!(
        whens.windows(2).all(|w| w[0] < w[1]),
        "time stamps in order"
    );
    // The paper flight flies 200 m above its ground (elevation 0 here).
    assert!(
        uav.iter().all(|p| (p[2] - 200.0).abs() < 1.0),
        "{:?}",
        uav[0]
    );
    for name in [
        "lost-comm loiter point",
        "ground station (origin)",
        "Target",
    ] {
        assert!(kml.contains(&format!("<name>{name}</name>")), "{name}");
    }
    let xsd = "kml/schemas/kml22gx.xsd";
    let check = |file: &std::path::Path| xmllint(file, &[xsd]).map(|mut o| o.remove(0));
    let Some(o) = check(&kml_path) else { return };
    assert!(o.status.success(), "{}", stderr(&o));
    let broken = dir.path().join("broken.kml");
    std::fs::write(
        &broken,
        kml.replacen(
            "<altitudeMode>absolute</altitudeMode>",
            "<altitudeMode>aloft</altitudeMode>",
            1,
        ),
    )
    .unwrap();
    assert!(
        !check(&broken).is_some_and(|o| o.status.success()),
        "a broken copy passed"
    );
}

/// A log that cannot be drawn (a header without rows, or time running
/// backwards) is bad input (exit 2) named with its file and row, not a
/// panic or an empty figure.
#[test]
fn plot_of_an_empty_or_time_reversed_log_is_bad_input() {
    let dir = TempDir::new("badlog");
    let s = script("still_target.toml");
    let d = dir.path().to_str().unwrap();
    let o = run(&[
        "fly",
        s.to_str().unwrap(),
        "--out",
        d,
        "--plant",
        "ideal",
        "--duration",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let log = dir.path().join("log.csv");
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let header = lines.remove(0);

    std::fs::write(&log, format!("{header}\n")).unwrap();
    let o = run(&["plot", d]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("log.csv:1") && e.contains("no rows"), "{e}");
    assert!(!e.contains("panicked"), "{e}");

    lines.reverse();
    std::fs::write(&log, format!("{header}\n{}\n", lines.join("\n"))).unwrap();
    let o = run(&["plot", d]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("log.csv:3") && e.contains("t_s"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
}
