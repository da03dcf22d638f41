//! A kinematic aircraft: air velocity U along the heading plus the wind,
//! coordinated turn ψ̇ = g tan φ / U, bank following its reference as a
//! first-order lag with a roll-rate limit, calibrated airspeed as a
//! first-order lag toward its reference, altitude held. U is the true
//! airspeed of that calibrated airspeed at the altitude (ISA,
//! [`crate::world::atmosphere`]). Fast, for sweeps.

use gtt_guidance::angle::wrap_pi;

use super::held::{Held, STEP_S};
use super::{
    AutopilotCommand, Environment, Plant, PlantError, PlantState, StepSample, check_finite,
};
use crate::scenario::Scenario;

/// The kinematic plant.
#[derive(Debug, Clone)]
pub struct KinematicPlant {
    gravity: f64,
    bank_tau_s: f64,
    roll_rate_max_rps: f64,
    airspeed_tau_s: f64,
    n: f64,
    e: f64,
    heading: f64,
    bank: f64,
    /// Calibrated airspeed, m/s.
    airspeed: f64,
    held: Held,
}

/// The continuous state integrated by RK4.
#[derive(Debug, Clone, Copy)]
struct X {
    n: f64,
    e: f64,
    heading: f64,
    bank: f64,
    airspeed: f64,
}

impl KinematicPlant {
    /// Starts at the script's initial state, wings level, at the commanded
    /// airspeed, in the script's wind at t = 0.
    pub fn new(s: &Scenario) -> Self {
        let a = &s.aircraft;
        Self {
            gravity: gtt_guidance::law::STANDARD_GRAVITY_MPS2,
            bank_tau_s: a.bank_time_constant_s,
            roll_rate_max_rps: a.max_roll_rate_deg_s.to_radians(),
            airspeed_tau_s: a.airspeed_time_constant_s,
            n: a.north_m,
            e: a.east_m,
            heading: wrap_pi(a.heading_deg.to_radians()),
            bank: 0.0,
            airspeed: a.airspeed_mps,
            held: Held::new(s),
        }
    }

    fn deriv(&self, x: &X) -> X {
        let roll_rate = ((self.held.cmd.bank_rad - x.bank) / self.bank_tau_s)
            .clamp(-self.roll_rate_max_rps, self.roll_rate_max_rps);
        let tas = x.airspeed * self.held.tas_per_cas;
        X {
            n: tas * x.heading.cos() + self.held.wind[0],
            e: tas * x.heading.sin() + self.held.wind[1],
            heading: self.gravity * x.bank.tan() / tas,
            bank: roll_rate,
            airspeed: (self.held.cmd.airspeed_mps - x.airspeed) / self.airspeed_tau_s,
        }
    }

    fn tas(&self) -> f64 {
        self.airspeed * self.held.tas_per_cas
    }

    fn ground_velocity(&self) -> (f64, f64) {
        (
            self.tas() * self.heading.cos() + self.held.wind[0],
            self.tas() * self.heading.sin() + self.held.wind[1],
        )
    }
}

fn axpy(x: &X, k: &X, h: f64) -> X {
    X {
        n: x.n + h * k.n,
        e: x.e + h * k.e,
        heading: x.heading + h * k.heading,
        bank: x.bank + h * k.bank,
        airspeed: x.airspeed + h * k.airspeed,
    }
}

impl Plant for KinematicPlant {
    fn name(&self) -> &'static str {
        "kinematic"
    }

    fn step_s(&self) -> f64 {
        STEP_S
    }

    fn state(&self) -> PlantState {
        let (vn, ve) = self.ground_velocity();
        let (lat_deg, lon_deg) = self.held.frame.to_degrees(self.n, self.e, self.held.alt);
        PlantState {
            n_m: self.n,
            e_m: self.e,
            lat_deg,
            lon_deg,
            alt_m: self.held.alt,
            course_rad: ve.atan2(vn),
            heading_rad: self.heading,
            cas_mps: self.airspeed,
            tas_mps: self.tas(),
            ground_speed_mps: vn.hypot(ve),
            bank_rad: self.bank,
            pitch_rad: 0.0,
            air_velocity_ne_mps: [
                self.tas() * self.heading.cos(),
                self.tas() * self.heading.sin(),
            ],
            air_mass_ne_mps: None,
            surfaces: None,
        }
    }

    fn command(&mut self, cmd: &AutopilotCommand) {
        self.held.command(cmd);
    }

    fn advance(
        &mut self,
        steps: u32,
        env: &Environment,
        trace: &mut Vec<StepSample>,
    ) -> Result<(), PlantError> {
        self.held.begin(env);
        let h = STEP_S;
        for _ in 0..steps {
            let x = X {
                n: self.n,
                e: self.e,
                heading: self.heading,
                bank: self.bank,
                airspeed: self.airspeed,
            };
            let k1 = self.deriv(&x);
            let k2 = self.deriv(&axpy(&x, &k1, 0.5 * h));
            let k3 = self.deriv(&axpy(&x, &k2, 0.5 * h));
            let k4 = self.deriv(&axpy(&x, &k3, h));
            let step = |a: f64, b: f64, c: f64, d: f64| h / 6.0 * (a + 2.0 * b + 2.0 * c + d);
            self.n += step(k1.n, k2.n, k3.n, k4.n);
            self.e += step(k1.e, k2.e, k3.e, k4.e);
            self.heading =
                wrap_pi(self.heading + step(k1.heading, k2.heading, k3.heading, k4.heading));
            self.bank += step(k1.bank, k2.bank, k3.bank, k4.bank);
            self.airspeed += step(k1.airspeed, k2.airspeed, k3.airspeed, k4.airspeed);
            self.held.stepped(self.bank, trace);
        }
        check_finite(
            "kinematic",
            self.held.t_s,
            &[
                ("north", self.n),
                ("east", self.e),
                ("heading", self.heading),
                ("bank", self.bank),
                ("airspeed", self.airspeed),
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario() -> Scenario {
        crate::scenario::parse_str(
            "duration_s = 10\n[aircraft]\nairspeed_mps = 18\naltitude_m = 200\n\
             [target]\n[[target.leg]]\ncourse_deg = 0\nspeed_mps = 0\nduration_s = 10\n\
             [guidance]\nradius_m = 200\n",
            std::path::Path::new("test.toml"),
        )
        .unwrap()
    }

    #[test]
    fn steady_turn_matches_coordinated_turn_radius() {
        let mut p = KinematicPlant::new(&scenario());
        let bank = 20f64.to_radians();
        p.command(&AutopilotCommand {
            bank_rad: bank,
            airspeed_mps: 18.0,
            altitude_m: 200.0,
        });
        let mut trace = Vec::new();
        p.advance(1000, &Environment::default(), &mut trace)
            .unwrap();
        assert_eq!(trace.len(), 1000);
        assert_eq!(trace[999].bank_rad.to_bits(), p.state().bank_rad.to_bits());
        // First-order lag τ = 0.8 s: after 20 s the bank is at its reference.
        assert!((p.state().bank_rad - bank).abs() < 1e-9);
        // 18 m/s calibrated is 18.18 m/s true at 200 m (ISA).
        let v = p.state().tas_mps;
        assert!((v - crate::world::atmosphere::tas_from_cas(18.0, 200.0)).abs() < 1e-12);
        let r = v * v / (9.80665 * bank.tan());
        let period = std::f64::consts::TAU * r / v;
        let steps = (period / STEP_S).round() as u32;
        let s0 = p.state();
        p.advance(steps, &Environment::default(), &mut trace)
            .unwrap();
        let s1 = p.state();
        // One full circle returns to the start (to the step's rounding).
        assert!(
            (s1.n_m - s0.n_m).hypot(s1.e_m - s0.e_m) < v * STEP_S,
            "{s0:?} {s1:?}"
        );
    }

    #[test]
    fn wind_makes_course_differ_from_heading() {
        let mut p = KinematicPlant::new(&scenario());
        p.advance(
            10,
            &Environment {
                wind_ned_mps: [0.0, 5.0, 0.0],
            },
            &mut Vec::new(),
        )
        .unwrap();
        let s = p.state();
        let v = s.tas_mps;
        assert!(s.heading_rad.abs() < 1e-12);
        assert!((s.course_rad - (5.0 / v).atan()).abs() < 1e-12);
        assert!((s.ground_speed_mps - v.hypot(5.0)).abs() < 1e-12);
    }
}
