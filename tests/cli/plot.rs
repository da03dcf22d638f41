//! Figures and maps: written by `gtt fly`, redrawn by `gtt plot`.

use crate::support::{TempDir, run, script, stderr};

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
}
