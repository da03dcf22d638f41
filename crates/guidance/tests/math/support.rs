//! A closed loop of the seed's kinematics (ideal plant) with a target that
//! accelerates and turns, integrated by RK4, for the closed-loop tests.

use gtt_guidance::{
    GroundSpeedModel, MovingPathLaw, MovingPathTerms, TargetKinematics, TrackingInput,
};

/// The closed-loop state: UAV (x, y, ψ), target (x_r, y_r, |v_r|, ψ_r) and
/// the integral I = ∫ (g₁/g₂) ψ̃² dt.
#[derive(Debug, Clone, Copy)]
pub struct LoopState {
    pub x: f64,
    pub y: f64,
    pub psi: f64,
    pub xr: f64,
    pub yr: f64,
    pub vr: f64,
    pub psir: f64,
    pub integral: f64,
}

/// Constant parts of the loop: airspeed, wind, target speed rate and course
/// rate.
#[derive(Debug, Clone, Copy)]
pub struct LoopEnv {
    pub airspeed: f64,
    pub wind_n: f64,
    pub wind_e: f64,
    pub target_accel: f64,
    pub target_turn: f64,
}

pub fn input(s: &LoopState, env: &LoopEnv) -> TrackingInput {
    TrackingInput {
        uav_n_m: s.x,
        uav_e_m: s.y,
        course_rad: s.psi,
        airspeed_mps: env.airspeed,
        wind_n_mps: env.wind_n,
        wind_e_mps: env.wind_e,
        target: TargetKinematics {
            n_m: s.xr,
            e_m: s.yr,
            vn_mps: s.vr * s.psir.cos(),
            ve_mps: s.vr * s.psir.sin(),
            speed_rate_mps2: env.target_accel,
            course_rate_rps: env.target_turn,
        },
    }
}

/// Which course rate the UAV follows: the law's raw ψ̇ (the seed's
/// kinematics, for the identity) or the bank-limited one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    Raw,
    BankLimited,
}

fn deriv(
    law: &MovingPathLaw,
    model: GroundSpeedModel,
    s: &LoopState,
    env: &LoopEnv,
    turn: Turn,
) -> (LoopState, MovingPathTerms) {
    let t = law.evaluate(&input(s, env)).expect("finite inputs");
    let (v_t, _, _) = model.ground_speed(s.psi, env.airspeed, env.wind_n, env.wind_e);
    let psidot = match turn {
        Turn::Raw => t.psidot_cmd_rps,
        Turn::BankLimited => t.bank_cmd_rad.tan() * law.params().gravity_mps2 / env.airspeed,
    };
    let g = law.params();
    (
        LoopState {
            x: v_t * s.psi.cos(),
            y: v_t * s.psi.sin(),
            psi: psidot,
            xr: s.vr * s.psir.cos(),
            yr: s.vr * s.psir.sin(),
            vr: env.target_accel,
            psir: env.target_turn,
            integral: g.g1 / g.g2 * t.psi_tilde_rad * t.psi_tilde_rad,
        },
        t,
    )
}

fn axpy(s: &LoopState, k: &LoopState, h: f64) -> LoopState {
    LoopState {
        x: s.x + h * k.x,
        y: s.y + h * k.y,
        psi: s.psi + h * k.psi,
        xr: s.xr + h * k.xr,
        yr: s.yr + h * k.yr,
        vr: s.vr + h * k.vr,
        psir: s.psir + h * k.psir,
        integral: s.integral + h * k.integral,
    }
}

/// One RK4 step; returns the new state and the terms at the step's start.
pub fn rk4_step(
    law: &MovingPathLaw,
    s: &LoopState,
    env: &LoopEnv,
    dt: f64,
    turn: Turn,
) -> (LoopState, MovingPathTerms) {
    let model = law.params().ground_speed;
    let (k1, terms) = deriv(law, model, s, env, turn);
    let (k2, _) = deriv(law, model, &axpy(s, &k1, dt / 2.0), env, turn);
    let (k3, _) = deriv(law, model, &axpy(s, &k2, dt / 2.0), env, turn);
    let (k4, _) = deriv(law, model, &axpy(s, &k3, dt), env, turn);
    let mut out = *s;
    for (o, (a, (b, (c, d)))) in [
        (&mut out.x, (k1.x, (k2.x, (k3.x, k4.x)))),
        (&mut out.y, (k1.y, (k2.y, (k3.y, k4.y)))),
        (&mut out.psi, (k1.psi, (k2.psi, (k3.psi, k4.psi)))),
        (&mut out.xr, (k1.xr, (k2.xr, (k3.xr, k4.xr)))),
        (&mut out.yr, (k1.yr, (k2.yr, (k3.yr, k4.yr)))),
        (&mut out.vr, (k1.vr, (k2.vr, (k3.vr, k4.vr)))),
        (&mut out.psir, (k1.psir, (k2.psir, (k3.psir, k4.psir)))),
        (
            &mut out.integral,
            (k1.integral, (k2.integral, (k3.integral, k4.integral))),
        ),
    ] {
        *o += dt / 6.0 * (a + 2.0 * b + 2.0 * c + d);
    }
    (out, terms)
}

/// Deterministic cases: gtt's generator (xoshiro256++ seeded by
/// SplitMix64, `gtt_sim::rng`), so that the closed-loop cases are the same
/// on every run.
pub struct Cases(rand_xoshiro::Xoshiro256PlusPlus);

impl Cases {
    pub fn new(seed: u64) -> Self {
        use rand_core::SeedableRng;
        Self(rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        use rand_core::RngCore;
        let u = (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}
