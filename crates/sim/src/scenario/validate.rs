//! Range and consistency checks of a parsed script. Each problem is a field
//! path and a message that says what is allowed.

use super::{EstimatorKind, LossModel, LostCommMode, Scenario, Target};
pub use crate::located::{End, Issues};

use End::{Closed, None as Unbounded, Open};

/// The latest time a script's event may start or last, s: the longest
/// flight `duration_s` allows. A gust or outage later than that never
/// happens, and a leg longer is the rest of any flight.
const MAX_TIME_S: f64 = 86_400.0;

/// `[camera]` and what needs it.
fn camera(s: &Scenario, v: &mut Issues) {
    if let Some(c) = &s.camera {
        v.within("camera", |v| c.check(v));
    }
    let e = &s.target.estimator;
    if e.source == super::EstimateSource::Gps {
        return;
    }
    if s.camera.is_none() {
        v.push(
            "target.estimator.source",
            "locates the target from the camera's pixels: add a [camera] section, or set source = \"gps\"",
        );
    }
    if e.road {
        v.push(
            "target.estimator.road",
            "puts the GPS estimate on the road, which source = \"camera\" or \"fused\" does not fly on: set road = false, or source = \"gps\"",
        );
    }
    for (kind, name) in [
        (super::EstimatorKind::Car, "car"),
        (super::EstimatorKind::ImmTurn, "imm-turn"),
    ] {
        if e.kind == kind {
            v.push(
                "target.estimator.kind",
                format!("= \"{name}\" estimates from the GPS fixes; the geolocation filter of source = \"camera\" or \"fused\" has the models kind = \"imm\" or \"kalman\""),
            );
        }
    }
    if e.kind == super::EstimatorKind::Truth {
        v.push(
            "target.estimator.kind",
            "= \"truth\" knows the target without measuring it: with source = \"camera\" or \"fused\" the geolocation filter needs a model, kind = \"imm\" or \"kalman\"",
        );
    }
}

/// Every problem found in `s`, as (field path, message).
pub(crate) fn validate(s: &Scenario) -> Vec<(String, String)> {
    let mut v = Issues::default();
    // The name becomes the run's folder (`runs/NAME`) and is shown in reports.
    if let Some(m) = s.name.as_deref().and_then(crate::paths::name_issue) {
        v.push("name", m);
    }
    v.range("duration_s", s.duration_s, Open(0.0), Closed(86_400.0), "s");
    v.range(
        "log_rate_hz",
        s.log_rate_hz,
        Open(0.0),
        Closed(1000.0),
        "Hz (and dividing the plant's step rate)",
    );

    v.range(
        "origin.lat_deg",
        s.origin.lat_deg,
        Closed(-89.0),
        Closed(89.0),
        "deg",
    );
    v.range(
        "origin.lon_deg",
        s.origin.lon_deg,
        Closed(-180.0),
        Closed(180.0),
        "deg",
    );
    v.range(
        "origin.ground_elevation_m",
        s.origin.ground_elevation_m,
        Closed(-400.0),
        Closed(8000.0),
        "m",
    );

    aircraft(s, &mut v);
    wind(s, &mut v);
    target(s, &mut v);
    target_sensing(s, &mut v);
    link(s, &mut v);
    link_loss(s, &mut v);
    guidance(s, &mut v);
    camera(s, &mut v);
    metrics(s, &mut v);
    v.into_inner()
}

/// The aircraft: its model, airspeed, altitude, start and response constants.
fn aircraft(s: &Scenario, v: &mut Issues) {
    let a = &s.aircraft;
    if !crate::aircraft::adaptor::is_model_path(&a.model)
        && (a.model.is_empty()
            || !a
                .model
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'))
    {
        v.push(
            "aircraft.model",
            format!(
                "= {:?}: must be a folder name under aircraft/ (letters, digits, '_' and '-') \
                 or a model folder's path (absolute, or relative to the script: `./my_uav`)",
                a.model
            ),
        );
    }
    v.range(
        "aircraft.airspeed_mps",
        a.airspeed_mps,
        Closed(5.0),
        Closed(80.0),
        "m/s",
    );
    v.range(
        "aircraft.altitude_m",
        a.altitude_m,
        Closed(10.0),
        Closed(5000.0),
        "m",
    );
    v.range(
        "aircraft.north_m",
        a.north_m,
        Closed(-1e6),
        Closed(1e6),
        "m",
    );
    v.range("aircraft.east_m", a.east_m, Closed(-1e6), Closed(1e6), "m");
    v.angle("aircraft.heading_deg", a.heading_deg);
    v.range(
        "aircraft.bank_time_constant_s",
        a.bank_time_constant_s,
        Open(0.0),
        Closed(10.0),
        "s",
    );
    v.range(
        "aircraft.max_roll_rate_deg_s",
        a.max_roll_rate_deg_s,
        Open(0.0),
        Closed(360.0),
        "deg/s",
    );
    v.range(
        "aircraft.airspeed_time_constant_s",
        a.airspeed_time_constant_s,
        Open(0.0),
        Closed(60.0),
        "s",
    );
}

/// The air mass: steady wind, turbulence and gusts.
fn wind(s: &Scenario, v: &mut Issues) {
    v.range(
        "wind.speed_mps",
        s.wind.speed_mps,
        Closed(0.0),
        Closed(40.0),
        "m/s",
    );
    v.angle("wind.from_deg", s.wind.from_deg);
    if let Some(t) = &s.wind.turbulence {
        if t.severity > 7 {
            v.push(
                "wind.turbulence.severity",
                format!(
                    "= {}: must be in [0, 7] (3 light, 4 moderate, 6 severe)",
                    t.severity
                ),
            );
        }
        v.range(
            "wind.turbulence.wind_at_20ft_mps",
            t.wind_at_20ft_mps,
            Closed(0.0),
            Closed(40.0),
            "m/s",
        );
    }
    for (i, g) in s.wind.gust.iter().enumerate() {
        let p = format!("wind.gust[{i}]");
        v.range(
            format!("{p}.start_s"),
            g.start_s,
            Closed(0.0),
            Closed(MAX_TIME_S),
            "s",
        );
        if let Some(d) = g.duration_s {
            v.range(
                format!("{p}.duration_s"),
                d,
                Open(0.0),
                Closed(MAX_TIME_S),
                "s",
            );
        }
        v.range(
            format!("{p}.speed_mps"),
            g.speed_mps,
            Closed(0.0),
            Closed(40.0),
            "m/s",
        );
        v.angle(format!("{p}.from_deg"), g.from_deg);
        v.range(
            format!("{p}.down_mps"),
            g.down_mps,
            Closed(-20.0),
            Closed(20.0),
            "m/s",
        );
    }
}

/// The target: its start, motion, GPS and estimator.
fn target(s: &Scenario, v: &mut Issues) {
    target_start(&s.target, v);
    target_motion(&s.target, v);
}

/// The target's start and the limits of its motion.
fn target_start(t: &Target, v: &mut Issues) {
    v.range("target.north_m", t.north_m, Closed(-1e6), Closed(1e6), "m");
    v.range("target.east_m", t.east_m, Closed(-1e6), Closed(1e6), "m");
    v.angle("target.course_deg", t.course_deg);
    v.range(
        "target.speed_mps",
        t.speed_mps,
        Closed(0.0),
        Closed(60.0),
        "m/s",
    );
    v.range(
        "target.turn_rate_deg_s",
        t.turn_rate_deg_s,
        Open(0.0),
        Closed(90.0),
        "deg/s",
    );
    v.range(
        "target.accel_mps2",
        t.accel_mps2,
        Open(0.0),
        Closed(10.0),
        "m/s²",
    );
    v.range(
        "target.capture_radius_m",
        t.capture_radius_m,
        Open(0.0),
        Closed(1000.0),
        "m",
    );
}

/// The target's motion: exactly one kind, and each leg, waypoint or track
/// file sound.
fn target_motion(t: &Target, v: &mut Issues) {
    let motions = [
        !t.leg.is_empty(),
        !t.waypoint.is_empty(),
        t.track_csv.is_some(),
    ];
    if motions.iter().filter(|m| **m).count() != 1 {
        v.push(
            "target",
            "needs exactly one kind of motion: [[target.leg]] tables, [[target.waypoint]] tables, or track_csv",
        );
    }
    for (i, l) in t.leg.iter().enumerate() {
        let p = format!("target.leg[{i}]");
        v.angle(format!("{p}.course_deg"), l.course_deg);
        v.range(
            format!("{p}.speed_mps"),
            l.speed_mps,
            Closed(0.0),
            Closed(60.0),
            "m/s",
        );
        v.range(
            format!("{p}.duration_s"),
            l.duration_s,
            Open(0.0),
            Closed(MAX_TIME_S),
            "s",
        );
    }
    for (i, w) in t.waypoint.iter().enumerate() {
        let p = format!("target.waypoint[{i}]");
        v.range(
            format!("{p}.north_m"),
            w.north_m,
            Closed(-1e6),
            Closed(1e6),
            "m",
        );
        v.range(
            format!("{p}.east_m"),
            w.east_m,
            Closed(-1e6),
            Closed(1e6),
            "m",
        );
        v.range(
            format!("{p}.speed_mps"),
            w.speed_mps,
            Open(0.0),
            Closed(60.0),
            "m/s",
        );
    }
    if let Some(p) = &t.track_csv
        && !p.is_file()
    {
        v.push(
            "target.track_csv",
            format!("file not found: {}", p.display()),
        );
    }
}

/// The target's GPS and the estimator.
fn target_sensing(s: &Scenario, v: &mut Issues) {
    let t = &s.target;
    v.range(
        "target.gps.rate_hz",
        t.gps.rate_hz,
        Open(0.0),
        Closed(100.0),
        "Hz",
    );
    v.range(
        "target.gps.delay_s",
        t.gps.delay_s,
        Closed(0.0),
        Closed(30.0),
        "s",
    );
    v.range(
        "target.gps.noise_m",
        t.gps.noise_m,
        Closed(0.0),
        Closed(100.0),
        "m",
    );
    v.range(
        "target.estimator.jerk_psd",
        t.estimator.jerk_psd,
        Open(0.0),
        Closed(100.0),
        "m²/s⁵",
    );
    v.range(
        "target.estimator.straight_accel_psd",
        t.estimator.straight_accel_psd,
        Open(0.0),
        Closed(10.0),
        "m²/s³",
    );
    v.range(
        "target.estimator.manoeuvre_jerk_psd",
        t.estimator.manoeuvre_jerk_psd,
        Open(0.0),
        Closed(100.0),
        "m²/s⁵",
    );
    v.range(
        "target.estimator.straight_s",
        t.estimator.straight_s,
        Open(0.0),
        Closed(3600.0),
        "s",
    );
    v.range(
        "target.estimator.manoeuvre_s",
        t.estimator.manoeuvre_s,
        Open(0.0),
        Closed(600.0),
        "s",
    );
    car_estimator(t, v);
}

/// The `car` and `imm-turn` estimators' models and limits, and the road.
fn car_estimator(t: &Target, v: &mut Issues) {
    let e = &t.estimator;
    for (field, value, hi, unit) in [
        ("turning_rate_psd", e.turning_rate_psd, 1.0, "rad²/s³"),
        ("turning_speed_psd", e.turning_speed_psd, 100.0, "m²/s⁵"),
        ("turning_accel_psd", e.turning_accel_psd, 10.0, "m²/s³"),
        ("turning_s", e.turning_s, 600.0, "s"),
        ("accel_psd", e.accel_psd, 100.0, "m²/s⁵"),
        ("accel_tau_s", e.accel_tau_s, 60.0, "s"),
        ("turn_rate_psd", e.turn_rate_psd, 1.0, "rad²/s³"),
        ("turn_s", e.turn_s, 600.0, "s"),
        ("accel_limit_mps2", e.accel_limit_mps2, 20.0, "m/s²"),
        ("brake_limit_mps2", e.brake_limit_mps2, 20.0, "m/s²"),
        ("lateral_limit_mps2", e.lateral_limit_mps2, 20.0, "m/s²"),
        ("min_turn_radius_m", e.min_turn_radius_m, 100.0, "m"),
    ] {
        v.range(
            format!("target.estimator.{field}"),
            value,
            Open(0.0),
            Closed(hi),
            unit,
        );
    }
    if e.road && !t.leg.is_empty() {
        v.push(
            "target.estimator.road",
            "needs a road, the target's track_csv or its [[target.waypoint]]s; [[target.leg]]s give only courses: set road = false",
        );
    }
    if e.road && e.kind == EstimatorKind::Truth {
        v.push(
            "target.estimator.road",
            "is not used by kind = \"truth\" (the true target is on its road already): remove it",
        );
    }
}

/// The link, its loss and outages, and the lost-comm loiter.
fn link(s: &Scenario, v: &mut Issues) {
    let l = &s.link;
    v.range("link.rate_hz", l.rate_hz, Open(0.0), Closed(50.0), "Hz");
    v.range(
        "link.latency_s",
        l.latency_s,
        Closed(0.0),
        Closed(30.0),
        "s",
    );
    v.range("link.jitter_s", l.jitter_s, Closed(0.0), Closed(10.0), "s");
    if let Some(p) = &l.latency_csv
        && !p.is_file()
    {
        v.push(
            "link.latency_csv",
            format!("file not found: {}", p.display()),
        );
    }
    v.range("link.hold_s", l.hold_s, Open(0.0), Closed(600.0), "s");
    if !(1..=100).contains(&l.recovery_packets) {
        v.push(
            "link.recovery_packets",
            format!("= {}: must be in [1, 100]", l.recovery_packets),
        );
    }
    let lc = &l.lost_comm;
    v.range(
        "link.lost_comm.north_m",
        lc.north_m,
        Closed(-1e6),
        Closed(1e6),
        "m",
    );
    v.range(
        "link.lost_comm.east_m",
        lc.east_m,
        Closed(-1e6),
        Closed(1e6),
        "m",
    );
    v.range(
        "link.lost_comm.radius_m",
        lc.radius_m,
        Closed(50.0),
        Closed(5000.0),
        "m",
    );
    for (i, o) in l.outage.iter().enumerate() {
        v.range(
            format!("link.outage[{i}].start_s"),
            o.start_s,
            Closed(0.0),
            Closed(MAX_TIME_S),
            "s",
        );
        v.range(
            format!("link.outage[{i}].duration_s"),
            o.duration_s,
            Open(0.0),
            Closed(MAX_TIME_S),
            "s",
        );
    }
}

/// The link's loss model.
fn link_loss(s: &Scenario, v: &mut Issues) {
    let l = &s.link;
    let loss = &l.loss;
    let ge_fields = [
        ("p_good_to_bad", loss.p_good_to_bad),
        ("p_bad_to_good", loss.p_bad_to_good),
        ("loss_good", loss.loss_good),
        ("loss_bad", loss.loss_bad),
    ];
    match loss.model {
        LossModel::None => {
            for (name, val) in ge_fields
                .iter()
                .chain([("probability", loss.probability)].iter())
            {
                if val.is_some() {
                    v.push(format!("link.loss.{name}"), "is not used by model = \"none\"; set model = \"independent\" or \"gilbert-elliott\"");
                }
            }
        }
        LossModel::Independent => {
            match loss.probability {
                Some(p) => v.probability("link.loss.probability", Some(p), Closed(0.0)),
                None => v.push(
                    "link.loss",
                    "model = \"independent\" needs `probability` in [0, 1]",
                ),
            }
            for (name, val) in ge_fields {
                if val.is_some() {
                    v.push(
                        format!("link.loss.{name}"),
                        "is a gilbert-elliott parameter; not used by model = \"independent\"",
                    );
                }
            }
        }
        LossModel::GilbertElliott => {
            if loss.probability.is_some() {
                v.push("link.loss.probability", "is not used by model = \"gilbert-elliott\" (use p_good_to_bad, p_bad_to_good, loss_good, loss_bad)");
            }
            for name in ["p_good_to_bad", "p_bad_to_good"] {
                if ge_fields.iter().any(|(n, val)| *n == name && val.is_none()) {
                    v.push(
                        "link.loss",
                        format!("model = \"gilbert-elliott\" needs `{name}`"),
                    );
                }
            }
            v.probability("link.loss.p_good_to_bad", loss.p_good_to_bad, Closed(0.0));
            v.probability("link.loss.p_bad_to_good", loss.p_bad_to_good, Open(0.0));
            v.probability("link.loss.loss_good", loss.loss_good, Closed(0.0));
            v.probability("link.loss.loss_bad", loss.loss_bad, Closed(0.0));
        }
    }

    v.range(
        "link.lost_comm.horizon_s",
        s.link.lost_comm.horizon_s,
        Open(0.0),
        Closed(3600.0),
        "s",
    );
}

/// The law and its options.
fn guidance(s: &Scenario, v: &mut Issues) {
    v.within("guidance", |v| s.guidance.check(v));
}

/// How the summary judges convergence.
fn metrics(s: &Scenario, v: &mut Issues) {
    let m = &s.metrics;
    v.range(
        "metrics.converge_y1_m",
        m.converge_y1_m,
        Open(0.0),
        Unbounded,
        "m",
    );
    v.range(
        "metrics.converge_psi_deg",
        m.converge_psi_deg,
        Open(0.0),
        Closed(180.0),
        "deg",
    );
    v.range(
        "metrics.converge_hold_s",
        m.converge_hold_s,
        Closed(0.0),
        Unbounded,
        "s",
    );
    v.range("metrics.settle_s", m.settle_s, Closed(0.0), Unbounded, "s");
    v.range(
        "metrics.rate_hz",
        m.rate_hz,
        Open(0.0),
        Closed(1000.0),
        "Hz (and dividing the plant's step rate)",
    );
}

/// Whether the file itself sets the dotted `path` (a default is not set).
fn is_set(given: &toml::Table, path: &str) -> bool {
    let mut keys = path.split('.');
    let Some(first) = keys.next() else {
        return false;
    };
    let mut at = given.get(first);
    for k in keys {
        at = at.and_then(|v| v.as_table()).and_then(|t| t.get(k));
    }
    at.is_some()
}

/// Fields the file sets that the mode it chose never reads, and settings
/// that leave a statistic nothing to measure: each would fly with a
/// meaning the user did not write (a `jitter_s` the trace overrides, a
/// `horizon_s` the fixed-point loiter never reaches). Defaults are not
/// the user's: only fields present in `text` are judged.
pub(crate) fn given(s: &Scenario, text: &str) -> Vec<(String, String)> {
    let given: toml::Table = toml::from_str(text).unwrap_or_default();
    let mut v = Issues::default();
    let mut unused = |fields: &[&str], table: &str, why: &str| {
        for f in fields {
            let path = format!("{table}.{f}");
            if is_set(&given, &path) {
                v.push(path, format!("is not used {why}: remove it"));
            }
        }
    };
    let camera = s.camera.is_some();
    if s.link.latency_csv.is_some() && !camera {
        unused(
            &["latency_s", "jitter_s"],
            "link",
            "with latency_csv (the trace gives every packet's latency; without a [camera] \
             nothing else reads them)",
        );
    }
    target_unused(s, &mut unused);
    if s.link.lost_comm.mode == LostCommMode::FixedPoint {
        unused(
            &["horizon_s"],
            "link.lost_comm",
            "by mode = \"fixed-point\" (the loiter circles its fixed point at once; \
             horizon_s is how long mode = \"predicted-target\" follows the estimate)",
        );
    }
    for (field, value, what) in [
        (
            "settle_s",
            s.metrics.settle_s,
            "`after_settling` statistics",
        ),
        ("converge_hold_s", s.metrics.converge_hold_s, "convergence"),
    ] {
        if is_set(&given, &format!("metrics.{field}")) && value >= s.duration_s {
            v.push(
                format!("metrics.{field}"),
                format!(
                    "= {value} s: must be below duration_s ({} s), or the flight leaves no \
                     samples for its {what}",
                    s.duration_s
                ),
            );
        }
    }
    v.into_inner()
}

/// The target's fields its motion or estimator never reads.
fn target_unused(s: &Scenario, unused: &mut impl FnMut(&[&str], &str, &str)) {
    let t = &s.target;
    if t.track_csv.is_some() {
        unused(
            &[
                "north_m",
                "east_m",
                "course_deg",
                "speed_mps",
                "turn_rate_deg_s",
                "accel_mps2",
                "capture_radius_m",
            ],
            "target",
            "with track_csv (the track gives every position)",
        );
    } else if !t.leg.is_empty() {
        unused(
            &["capture_radius_m"],
            "target",
            "by [[target.leg]] motion (it is a [[target.waypoint]]'s)",
        );
    }
    estimator_unused(s, unused);
}

/// The estimator's fields that its kind never reads.
fn estimator_unused(s: &Scenario, unused: &mut impl FnMut(&[&str], &str, &str)) {
    let t = &s.target;
    let imm = [
        "straight_accel_psd",
        "manoeuvre_jerk_psd",
        "straight_s",
        "manoeuvre_s",
    ];
    let car = [
        "accel_psd",
        "accel_tau_s",
        "turn_rate_psd",
        "turn_s",
        "accel_limit_mps2",
        "brake_limit_mps2",
        "lateral_limit_mps2",
        "min_turn_radius_m",
    ];
    let turning = [
        "turning_rate_psd",
        "turning_speed_psd",
        "turning_accel_psd",
        "turning_s",
    ];
    let e = "target.estimator";
    let theirs = "(they are kind = \"imm-turn\"'s)";
    match t.estimator.kind {
        EstimatorKind::Truth => {
            unused(&imm, e, "by kind = \"truth\" (it knows the target)");
            unused(&car, e, "by kind = \"truth\" (it knows the target)");
            unused(&turning, e, "by kind = \"truth\" (it knows the target)");
        }
        EstimatorKind::Kalman => {
            unused(&imm, e, "by kind = \"kalman\" (they are kind = \"imm\"'s)");
            unused(&car, e, "by kind = \"kalman\" (they are kind = \"car\"'s)");
            unused(&turning, e, &format!("by kind = \"kalman\" {theirs}"));
        }
        EstimatorKind::Imm => {
            unused(&car, e, "by kind = \"imm\" (they are kind = \"car\"'s)");
            unused(&turning, e, &format!("by kind = \"imm\" {theirs}"));
        }
        EstimatorKind::ImmTurn => {
            unused(
                &car,
                e,
                "by kind = \"imm-turn\" (they are kind = \"car\"'s)",
            );
            unused(
                &["manoeuvre_jerk_psd", "manoeuvre_s"],
                e,
                "by kind = \"imm-turn\" (its manoeuvre is a turn, set by the turning_ fields; manoeuvre_jerk_psd and manoeuvre_s are kind = \"imm\"'s)",
            );
        }
        EstimatorKind::Car => {
            unused(
                &["manoeuvre_jerk_psd"],
                e,
                "by kind = \"car\" (its speed change has accel_psd and accel_tau_s; manoeuvre_jerk_psd is kind = \"imm\"'s)",
            );
            unused(&turning, e, &format!("by kind = \"car\" {theirs}"));
        }
    }
    jerk_psd_unused(s, unused);
}

/// `jerk_psd`, where neither the estimator nor a camera reads it.
fn jerk_psd_unused(s: &Scenario, unused: &mut impl FnMut(&[&str], &str, &str)) {
    let t = &s.target;
    let e = "target.estimator";
    // The camera's geolocation filter reads jerk_psd whatever the kind.
    if s.camera.is_none() {
        match t.estimator.kind {
            EstimatorKind::Truth => unused(
                &["jerk_psd"],
                e,
                "by kind = \"truth\" (it knows the target; jerk_psd is kind = \"kalman\"'s and a [camera]'s)",
            ),
            EstimatorKind::Car => unused(
                &["jerk_psd"],
                e,
                "by kind = \"car\" (jerk_psd is kind = \"kalman\"'s and a [camera]'s)",
            ),
            EstimatorKind::Imm => unused(
                &["jerk_psd"],
                e,
                "by kind = \"imm\" (it has straight_accel_psd and manoeuvre_jerk_psd; jerk_psd is kind = \"kalman\"'s and a [camera]'s)",
            ),
            EstimatorKind::ImmTurn => unused(
                &["jerk_psd"],
                e,
                "by kind = \"imm-turn\" (jerk_psd is kind = \"kalman\"'s and a [camera]'s)",
            ),
            EstimatorKind::Kalman => {}
        }
    }
}
