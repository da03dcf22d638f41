//! The seed's own kinematics (its Eq. 4 with θ = 0, Eq. 31, Eq. 46): the
//! course turns at g tan φ_cmd / U₀ the instant the command arrives, and the
//! ground speed is the law's ground-speed model. For proofs and tests.

use gtt_guidance::GroundSpeedModel;
use gtt_guidance::angle::wrap_pi;

use super::held::{Held, STEP_S};
use super::{
    AutopilotCommand, Environment, Plant, PlantError, PlantState, StepSample, check_finite,
};
use crate::scenario::Scenario;

/// The ideal plant.
#[derive(Debug, Clone)]
pub struct IdealPlant {
    model: GroundSpeedModel,
    gravity: f64,
    n: f64,
    e: f64,
    course: f64,
    held: Held,
}

impl IdealPlant {
    /// Starts at the script's initial state; the initial heading is taken
    /// as the initial course.
    pub fn new(s: &Scenario) -> Self {
        let a = &s.aircraft;
        Self {
            model: s.guidance.factory().yardstick_ground_speed(),
            gravity: gtt_guidance::law::STANDARD_GRAVITY_MPS2,
            n: a.north_m,
            e: a.east_m,
            course: wrap_pi(a.heading_deg.to_radians()),
            held: Held::new(s),
        }
    }

    /// The true airspeed of the commanded calibrated airspeed at the held
    /// altitude (ISA).
    fn tas(&self) -> f64 {
        self.held.cmd.airspeed_mps * self.held.tas_per_cas
    }

    fn ground_speed(&self, course: f64) -> f64 {
        let (v, _, _) =
            self.model
                .ground_speed(course, self.tas(), self.held.wind[0], self.held.wind[1]);
        v.max(0.0)
    }
}

impl Plant for IdealPlant {
    fn name(&self) -> &'static str {
        "ideal"
    }

    fn step_s(&self) -> f64 {
        STEP_S
    }

    fn state(&self) -> PlantState {
        let v = self.ground_speed(self.course);
        let (lat_deg, lon_deg) = self.held.frame.to_degrees(self.n, self.e, self.held.alt);
        PlantState {
            n_m: self.n,
            e_m: self.e,
            lat_deg,
            lon_deg,
            alt_m: self.held.alt,
            course_rad: self.course,
            heading_rad: self.course,
            cas_mps: self.held.cmd.airspeed_mps,
            tas_mps: self.tas(),
            ground_speed_mps: v,
            bank_rad: self.held.cmd.bank_rad,
            pitch_rad: 0.0,
            // The seed's kinematics have no heading: the air data are
            // whatever makes the onboard estimate the true wind.
            air_velocity_ne_mps: [
                v * self.course.cos() - self.held.wind[0],
                v * self.course.sin() - self.held.wind[1],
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
        let rate = self.gravity * self.held.cmd.bank_rad.tan() / self.tas();
        for _ in 0..steps {
            // ψ̇ constant over the step: exact arc for the course; RK4 on the
            // position (V_t varies with ψ through the wind).
            let h = STEP_S;
            let f = |c: f64| {
                let v = self.ground_speed(c);
                (v * c.cos(), v * c.sin())
            };
            let c0 = self.course;
            let (k1, k2, k3, k4) = (
                f(c0),
                f(c0 + 0.5 * h * rate),
                f(c0 + 0.5 * h * rate),
                f(c0 + h * rate),
            );
            self.n += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            self.e += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            self.course = wrap_pi(c0 + h * rate);
            self.held.stepped(self.held.cmd.bank_rad, trace);
        }
        check_finite(
            "ideal",
            self.held.t_s,
            &[("north", self.n), ("east", self.e), ("course", self.course)],
        )
    }
}
