//! `log.csv` as other tools read it (regression: 4–8 float columns were
//! written as whole numbers in every row of a run, so pandas read them as
//! int64; course and heading were wrapped differently).
//!
//! Every float column holds a float literal (or nothing) in every row, on
//! every plant; course and heading are both in (−π, π]; and where pandas
//! is installed, it reads every float column as float64.

use std::process::Command;

use crate::support::{TempDir, run, script, stderr};

/// The columns that are not floats: flags, names and an index.
const NOT_FLOAT: [&str; 5] = [
    "link_up",
    "watchdog_state",
    "guard",
    "target_leg",
    "bank_saturated",
];

/// The flight's length, s (`--duration`), shorter than the script's.
const DURATION_S: u32 = 200;

fn fly(plant: &str, dir: &TempDir) -> std::path::PathBuf {
    let out = dir.path().join(plant);
    let o = run(&[
        "fly",
        script("paper_flight_test.toml").to_str().unwrap(),
        "--plant",
        plant,
        "--duration",
        &DURATION_S.to_string(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    out.join("log.csv")
}

#[test]
fn log_float_columns_are_floats_in_every_row_on_every_plant() {
    let dir = TempDir::new("logfile");
    for plant in ["ideal", "kinematic", "jsbsim"] {
        let path = fly(plant, &dir);
        let mut rdr = csv::Reader::from_path(&path).unwrap();
        let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_owned).collect();
        assert_eq!(header, gtt_sim::records::log::columns(), "{plant}: header");
        let (course, heading) = (
            header.iter().position(|c| c == "course_rad").unwrap(),
            header.iter().position(|c| c == "heading_rad").unwrap(),
        );
        let mut rows = 0;
        for rec in rdr.records() {
            let rec = rec.unwrap();
            rows += 1;
            for (name, cell) in header.iter().zip(rec.iter()) {
                if NOT_FLOAT.contains(&name.as_str()) || cell.is_empty() {
                    continue;
                }
                assert!(
                    cell.contains('.')
                        || cell.contains('e')
                        || cell.contains("inf")
                        || cell == "NaN",
                    "{plant}: column {name} holds {cell:?}, not a float literal"
                );
                assert!(cell.parse::<f64>().is_ok(), "{plant}: {name} = {cell:?}");
            }
            for k in [course, heading] {
                let a: f64 = rec[k].parse().unwrap();
                assert!(
                    a > -std::f64::consts::PI && a <= std::f64::consts::PI,
                    "{plant}: {} = {a} outside (-pi, pi]",
                    header[k]
                );
            }
        }
        // Every row was read: one per 1/log_rate_hz (the script's) over the
        // flight, both ends included.
        let rate = gtt_sim::scenario::load(&script("paper_flight_test.toml"))
            .unwrap()
            .log_rate_hz;
        let want = (f64::from(DURATION_S) * rate).round() as usize + 1;
        assert_eq!(rows, want, "{plant}: {DURATION_S} s at {rate} Hz");
        pandas_reads_floats(&path, &header);
    }
}

/// pandas, where the machine has it (from the hash-pinned lock in
/// target/test-tools/venv, else python3's): every float column is float64.
fn pandas_reads_floats(path: &std::path::Path, header: &[String]) {
    let venv = crate::support::repo().join("target/test-tools/venv/bin/python");
    let python = if venv.is_file() {
        venv.into_os_string()
    } else {
        "python3".into()
    };
    let probe = Command::new(&python).args(["-c", "import pandas"]).output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!(
            "note: pandas is not installed for {}; its dtype check is skipped (scripts/provision-test-tools.sh installs it)",
            python.to_string_lossy()
        );
        return;
    }
    let code = format!(
        "import pandas, sys\nd = pandas.read_csv({:?})\nprint('\\n'.join(f'{{c}} {{t}}' for c, t in d.dtypes.items()))",
        path.display().to_string()
    );
    let o = Command::new(&python).args(["-c", &code]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for line in text.lines() {
        let (col, dtype) = line.split_once(' ').unwrap();
        if NOT_FLOAT.contains(&col) {
            continue;
        }
        assert!(header.iter().any(|h| h == col));
        assert_eq!(dtype, "float64", "pandas reads {col} as {dtype}");
    }
}
