//! PX4's NPFG and ArduPlane's L1 loiter against their closed forms: the
//! coordinated-turn bank on the circle, NPFG's bearing feasibility and its
//! run-away mitigation in wind above the airspeed, L1's lateral
//! acceleration 2V²/L₁ sin η, the rates they use against finite
//! differences, and their convergence on a still target.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

use gtt_guidance::angle::wrap_pi;
use gtt_guidance::frame::FrameKinematics;
use gtt_guidance::npfg::{AIRSPEED_BUFFER_MPS, bearing_feasibility, ref_air_velocity};
use gtt_guidance::vec2::V2;
use gtt_guidance::{
    CircleFrame, Direction, L1Law, L1Params, NpfgLaw, NpfgParams, TargetKinematics, TrackingInput,
    TrackingLaw,
};

use crate::support::Cases;

const G: f64 = 9.80665;

fn npfg(r: f64, direction: Direction, frame: CircleFrame) -> NpfgLaw {
    let mut p = NpfgParams::new(r, direction, frame);
    p.bank_limit_rad = 1.5; // compare the formulas themselves, unclipped
    NpfgLaw::new(p).unwrap()
}

fn l1(r: f64, direction: Direction, frame: CircleFrame) -> L1Law {
    let mut p = L1Params::new(r, direction, frame);
    p.bank_limit_rad = 1.5;
    L1Law::new(p).unwrap()
}

/// The four new laws (both forms of each) for radius `r`.
fn all(r: f64, direction: Direction) -> [(&'static str, Box<dyn TrackingLaw>); 4] {
    [
        ("npfg", Box::new(npfg(r, direction, CircleFrame::Loiter))),
        (
            "npfg-moving",
            Box::new(npfg(r, direction, CircleFrame::Moving)),
        ),
        ("l1", Box::new(l1(r, direction, CircleFrame::Loiter))),
        ("l1-moving", Box::new(l1(r, direction, CircleFrame::Moving))),
    ]
}

fn direction(k: usize) -> Direction {
    if k.is_multiple_of(2) {
        Direction::Cw
    } else {
        Direction::Ccw
    }
}

/// On the circle of a still target in calm air, flying its tangent in the
/// commanded direction, every form of both laws banks the coordinated
/// turn of the circle, d·atan(V²/(gR)), on 500 random states.
#[test]
fn on_the_circle_both_laws_bank_the_circles_coordinated_turn() {
    let mut rng = Cases::new(2801);
    for k in 0..500 {
        let dir = direction(k);
        let d = dir.sign();
        let r = rng.uniform(80.0, 800.0);
        let v = rng.uniform(12.0, 30.0);
        let lam = rng.uniform(-PI, PI);
        let input = TrackingInput {
            uav_n_m: r * lam.cos(),
            uav_e_m: r * lam.sin(),
            course_rad: lam + d * FRAC_PI_2,
            airspeed_mps: v,
            ..Default::default()
        };
        let want = d * (v * v / (G * r)).atan();
        for (name, law) in all(r, dir) {
            let c = law.command(&input).unwrap();
            assert!(
                (c.bank_cmd_rad - want).abs() < 1e-9,
                "{name} state {k}: bank {} against atan(V²/gR) = {want}",
                c.bank_cmd_rad
            );
            assert!(
                (c.psidot_cmd_rps - d * v / r).abs() < 1e-9,
                "{name} state {k}"
            );
        }
    }
}

/// The feasibility function's closed form: sin²(π/2 · sat((V_a − c)/ΔV))
/// with c the crosswind where the wind has no component against the
/// bearing, the whole wind speed where it has; 1 in calm air, ½ with the
/// crosswind ΔV/2 below the airspeed, 0 with a headwind at the airspeed.
#[test]
fn npfg_bearing_feasibility_is_its_closed_form() {
    let buffer = AIRSPEED_BUFFER_MPS;
    assert_eq!(buffer, 1.5);
    assert_eq!(bearing_feasibility(0.0, 0.0, 18.0, 0.0), 1.0);
    let half = bearing_feasibility(18.0 - buffer / 2.0, 0.5, 18.0, 18.0);
    assert!((half - 0.5).abs() < 1e-12, "{half}");
    assert_eq!(bearing_feasibility(0.0, -18.0, 18.0, 18.0), 0.0);
    let mut rng = Cases::new(2802);
    for k in 0..1000 {
        let va = rng.uniform(10.0, 30.0);
        let ws = rng.uniform(0.0, 1.5 * va);
        let (wd, bd) = (rng.uniform(-PI, PI), rng.uniform(-PI, PI));
        let w = V2::from_angle(wd).scale(ws);
        let b = V2::from_angle(bd);
        let c = if w.dot(b) < 0.0 { ws } else { w.cross(b).abs() };
        let x = ((va - c) / buffer).clamp(0.0, 1.0);
        let want = (FRAC_PI_2 * x).sin().powi(2);
        let got = bearing_feasibility(w.cross(b), w.dot(b), va, ws);
        assert!((got - want).abs() < 1e-12, "case {k}: {got} against {want}");
    }
}

/// In wind above the airspeed, wherever the bearing cannot be flown the
/// air-velocity reference heads into the wind (its component along the
/// wind is negative), and straight into it where the bearing is upwind;
/// where it can be flown it is the wind triangle (ground velocity along
/// the bearing).
#[test]
fn npfg_reference_heads_into_a_wind_above_the_airspeed() {
    let mut rng = Cases::new(2803);
    let (mut infeasible, mut feasible) = (0, 0);
    for k in 0..2000 {
        let va = rng.uniform(10.0, 30.0);
        let ws = va * rng.uniform(1.05, 2.0);
        let w = V2::from_angle(rng.uniform(-PI, PI)).scale(ws);
        let b = V2::from_angle(rng.uniform(-PI, PI));
        let r = ref_air_velocity(w, b, va);
        assert!(
            (r.norm() - va).abs() < 1e-9,
            "case {k}: |v_ref| {}",
            r.norm()
        );
        let flyable = w.cross(b).abs() < va && w.dot(b) > 0.0;
        if flyable {
            let g = r + w;
            assert!(g.cross(b).abs() < 1e-9 && g.dot(b) > 0.0, "case {k}");
            feasible += 1;
        } else {
            assert!(r.dot(w) < 0.0, "case {k}: the reference runs with the wind");
            infeasible += 1;
        }
    }
    assert!(
        infeasible > 500 && feasible > 100,
        "{infeasible} {feasible}"
    );
    let w = V2::new(0.0, 25.0);
    let r = ref_air_velocity(w, V2::new(0.0, -1.0), 18.0);
    assert!((r.n).abs() < 1e-12 && (r.e + 18.0).abs() < 1e-12, "{r:?}");
}

/// No run-away: flown by heading (the air velocity along it plus a wind
/// 1.3 times the airspeed) from downwind of the loiter, NPFG turns the
/// aircraft into the wind and holds it there, so it is carried away at the
/// least ground speed the airspeed allows, |w| − V_a.
#[test]
fn npfg_does_not_run_away_in_wind_above_the_airspeed() {
    for (frame, heading0) in [(CircleFrame::Loiter, 0.3), (CircleFrame::Moving, 2.8)] {
        let law = NpfgLaw::new(NpfgParams::new(200.0, Direction::Cw, frame)).unwrap();
        let va = 18.0;
        let w = V2::new(0.0, 1.3 * va); // toward the east
        let (mut p, mut h) = (V2::new(100.0, 600.0), heading0);
        let dt = 0.02;
        for _ in 0..(240.0 / dt) as usize {
            let gv = V2::from_angle(h).scale(va) + w;
            let k = FrameKinematics {
                pos: p,
                ground_vel: gv,
                wind: w,
            };
            let a = law.guide(&k).lateral_accel_mps2;
            let bank = (a / G).atan().clamp(-0.44, 0.44);
            h += dt * G * bank.tan() / va;
            p = p + gv.scale(dt);
        }
        let into_wind = V2::from_angle(h).dot(V2::new(0.0, -1.0));
        let drift = (V2::from_angle(h).scale(va) + w).norm();
        assert!(
            into_wind > 0.999,
            "{frame:?}: heading · upwind = {into_wind}"
        );
        assert!(
            (drift - 0.3 * va).abs() < 0.1,
            "{frame:?}: drift {drift} m/s"
        );
    }
}

/// L1's capture demand is Park, Deyst and How's a = 2V²/L₁ sin η at
/// ζ = 1/√2 (and ArduPilot's 4ζ²V²/L₁ sin η at its default ζ = 0.75), with
/// L₁ = ζTV/π and η the angle from the ground velocity to the line to the
/// centre, on 1000 random states outside the circle, both forms (the
/// moving form on the velocity relative to a moving target).
#[test]
fn l1_capture_is_parks_lateral_acceleration() {
    let mut rng = Cases::new(2804);
    let mut captured = 0;
    for k in 0..1000 {
        let dir = direction(k);
        let r = rng.uniform(80.0, 500.0);
        let zeta = if k % 3 == 0 { 0.75 } else { FRAC_1_SQRT_2 };
        let frame = if k % 4 < 2 {
            CircleFrame::Loiter
        } else {
            CircleFrame::Moving
        };
        let mut p = L1Params::new(r, dir, frame);
        p.damping = zeta;
        p.period_s = rng.uniform(8.0, 25.0);
        let law = L1Law::new(p).unwrap();
        let rho = r * rng.uniform(1.2, 10.0);
        let lam = rng.uniform(-PI, PI);
        let pos = V2::from_angle(lam).scale(rho);
        let v = V2::from_angle(rng.uniform(-PI, PI)).scale(rng.uniform(8.0, 30.0));
        let t = law.loiter(&FrameKinematics {
            pos,
            ground_vel: v,
            wind: V2::default(),
        });
        let speed = v.norm();
        let l1_dist = zeta * p.period_s * speed / PI;
        let eta = wrap_pi((-pos.e).atan2(-pos.n) - v.angle());
        let eta = eta.clamp(-FRAC_PI_2, FRAC_PI_2);
        let want = 4.0 * zeta * zeta * speed * speed / l1_dist * eta.sin();
        if zeta == FRAC_1_SQRT_2 {
            let park = 2.0 * speed * speed / l1_dist * eta.sin();
            assert!((want - park).abs() <= 1e-9 * park.abs().max(1.0));
        }
        assert!((t.l1_dist_m - l1_dist).abs() < 1e-9 * l1_dist, "state {k}");
        assert!(
            (t.lat_acc_capture_mps2 - want).abs() <= 1e-9 * want.abs().max(1e-3),
            "state {k}: capture {} against {want}",
            t.lat_acc_capture_mps2
        );
        if !t.circling {
            assert_eq!(t.lat_acc_mps2, t.lat_acc_capture_mps2);
            captured += 1;
        }
    }
    assert!(captured > 200, "capture flown in {captured} states only");
}

/// A random UAV and a moving target, and the input at time `h` with both
/// moved along their velocities (the UAV along its course at the wind
/// triangle's ground speed).
struct Motion {
    pos: V2,
    course: f64,
    va: f64,
    wind: V2,
    target_vel: V2,
}

impl Motion {
    fn random(rng: &mut Cases, r: f64) -> Self {
        let va = rng.uniform(14.0, 30.0);
        Self {
            pos: V2::from_angle(rng.uniform(-PI, PI)).scale(r * rng.uniform(0.2, 4.0)),
            course: rng.uniform(-PI, PI),
            va,
            wind: V2::from_angle(rng.uniform(-PI, PI)).scale(rng.uniform(0.0, 0.4 * va)),
            target_vel: V2::from_angle(rng.uniform(-PI, PI)).scale(rng.uniform(0.0, 0.6 * va)),
        }
    }

    fn ground_speed(&self) -> f64 {
        let (c, w) = (V2::from_angle(self.course), self.wind);
        let w_n = c.cross(w);
        w.dot(c) + (self.va * self.va - w_n * w_n).sqrt()
    }

    fn at(&self, h: f64) -> TrackingInput {
        let uav = self.pos + V2::from_angle(self.course).scale(self.ground_speed() * h);
        let tgt = self.target_vel.scale(h);
        TrackingInput {
            uav_n_m: uav.n,
            uav_e_m: uav.e,
            course_rad: self.course,
            airspeed_mps: self.va,
            wind_n_mps: self.wind.n,
            wind_e_mps: self.wind.e,
            target: TargetKinematics {
                n_m: tgt.n,
                e_m: tgt.e,
                vn_mps: self.target_vel.n,
                ve_mps: self.target_vel.e,
                ..Default::default()
            },
        }
    }

    fn range(&self, h: f64) -> f64 {
        let i = self.at(h);
        (i.uav_n_m - i.target.n_m).hypot(i.uav_e_m - i.target.e_m)
    }

    fn bearing(&self, h: f64) -> f64 {
        let i = self.at(h);
        (i.uav_e_m - i.target.e_m).atan2(i.uav_n_m - i.target.n_m)
    }
}

/// The rates the moving forms steer with are the true rates of the
/// motion relative to a moving target in wind: L1's radial velocity is
/// the range's rate and NPFG's path-frame rate is the rate at which the
/// circle's tangent turns (where the UAV moves along it), both against
/// central differences over ±1 ms, on 1000 random states.
#[test]
fn moving_forms_steer_with_the_relative_motions_true_rates() {
    let mut rng = Cases::new(2805);
    let mut turning = 0;
    for k in 0..1000 {
        let dir = direction(k);
        let r = rng.uniform(100.0, 500.0);
        let m = Motion::random(&mut rng, r);
        let mut guards = gtt_guidance::Guards::NONE;
        let kin = FrameKinematics::of(&m.at(0.0), CircleFrame::Moving, &mut guards);
        let h = 1e-3;
        let range_rate = (m.range(h) - m.range(-h)) / (2.0 * h);
        let t = l1(r, dir, CircleFrame::Moving).loiter(&kin);
        assert!(
            (t.radial_rate_mps - range_rate).abs() < 1e-6 * (1.0 + range_rate.abs()),
            "state {k}: L1 radial rate {} against {range_rate}",
            t.radial_rate_mps
        );
        let n = npfg(r, dir, CircleFrame::Moving).guide(&kin);
        let turn = wrap_pi(m.bearing(h) - m.bearing(-h)) / (2.0 * h);
        // The tangent turns with the bearing from the centre; NPFG counts
        // the rate only while the UAV moves forward along the tangent.
        let forward = dir.sign() * turn > 0.0;
        let want = if forward { turn } else { 0.0 };
        if forward {
            turning += 1;
        }
        assert!(
            (n.path_frame_rate_rps - want).abs() < 1e-6 * (1.0 + want.abs()),
            "state {k}: NPFG path-frame rate {} against {want}",
            n.path_frame_rate_rps
        );
    }
    assert!(turning > 300, "{turning}");
}

/// Flies `law` for `seconds` at 18 m/s in calm air around a still target
/// (course rate from the bank, RK2 at 20 ms); returns the range and the
/// bank at the end.
fn fly_still(law: &dyn TrackingLaw, start: (f64, f64, f64), seconds: f64) -> (f64, f64) {
    let (mut x, mut y, mut psi) = start;
    let v = 18.0;
    let dt = 0.02;
    let bank = |x: f64, y: f64, psi: f64| {
        let input = TrackingInput {
            uav_n_m: x,
            uav_e_m: y,
            course_rad: psi,
            airspeed_mps: v,
            ..Default::default()
        };
        law.command(&input).unwrap().bank_cmd_rad
    };
    for _ in 0..(seconds / dt) as usize {
        let r1 = G * bank(x, y, psi).tan() / v;
        let (xm, ym, pm) = (
            x + 0.5 * dt * v * psi.cos(),
            y + 0.5 * dt * v * psi.sin(),
            psi + 0.5 * dt * r1,
        );
        let r2 = G * bank(xm, ym, pm).tan() / v;
        x += dt * v * pm.cos();
        y += dt * v * pm.sin();
        psi += dt * r2;
    }
    (x.hypot(y), bank(x, y, psi))
}

/// Every form, both directions, from far away and from inside the
/// circle, with the sources' gains and a 25° bank limit: on a still
/// target in calm air the UAV settles on the 200 m circle to 1 m with the
/// steady bank atan(V²/(gR)) to 0.01 rad.
#[test]
fn both_laws_settle_on_a_still_targets_circle_at_the_steady_bank() {
    let want = (18.0f64 * 18.0 / (G * 200.0)).atan();
    for dir in [Direction::Cw, Direction::Ccw] {
        let laws: [(&str, Box<dyn TrackingLaw>); 4] = [
            (
                "npfg",
                Box::new(NpfgLaw::new(NpfgParams::new(200.0, dir, CircleFrame::Loiter)).unwrap()),
            ),
            (
                "npfg-moving",
                Box::new(NpfgLaw::new(NpfgParams::new(200.0, dir, CircleFrame::Moving)).unwrap()),
            ),
            (
                "l1",
                Box::new(L1Law::new(L1Params::new(200.0, dir, CircleFrame::Loiter)).unwrap()),
            ),
            (
                "l1-moving",
                Box::new(L1Law::new(L1Params::new(200.0, dir, CircleFrame::Moving)).unwrap()),
            ),
        ];
        for (name, law) in &laws {
            for start in [
                (-2000.0, 300.0, 0.0),
                (30.0, -20.0, 1.0),
                (800.0, 900.0, 2.5),
            ] {
                let (rho, bank) = fly_still(law.as_ref(), start, 900.0);
                assert!(
                    (rho - 200.0).abs() < 1.0,
                    "{name} {dir:?} from {start:?}: range {rho:.2} m"
                );
                assert!(
                    (bank - dir.sign() * want).abs() < 0.01,
                    "{name} {dir:?} from {start:?}: bank {bank:.4} against {want:.4}"
                );
            }
        }
    }
}
