"""The seed's moving-path law re-implemented in Python, operation for
operation as crates/guidance/src/moving_path.rs computes it (`evaluate`,
with the helpers of crates/guidance/src/angle.rs and steer.rs), for the
options the paper flight uses: ``ground_speed = "seed"`` (V_t = U₀ + W_t)
and ``turn = "seed"`` (Eq. 46 on the course rate). A port gtt flies as a
law written in Python (tests/python/test_pylaw.py), to prove that the
boundary hands it what the built-in law gets and flies what it returns.
"""

from __future__ import annotations

import math

import gtt

# crates/guidance/src/steer.rs, guard_limits.
OVER_TARGET_FRACTION = 1e-3
MAX_NORMAL_RATIO = 0.99
MIN_ONE_PLUS_GAMMA = 0.2
MIN_GROUND_SPEED_MPS = 1.0
GRAVITY_MPS2 = 9.80665
TAU = 2.0 * math.pi


def wrap_pi(a: float) -> float:
    a = math.remainder(a, TAU)
    if a <= -math.pi:
        a += TAU
    return a


def sin_over_x(x: float) -> float:
    return 1.0 - x * x / 6.0 if abs(x) < 1e-4 else math.sin(x) / x


def one_minus_cos_over_x(x: float) -> float:
    if abs(x) < 1e-8:
        return 0.5 * x
    h = math.sin(0.5 * x)
    return 2.0 * h * h / x


class MovingPath:
    """The law with the script's [guidance] gains, as a gtt law."""

    def __init__(self, radius_m: float, direction: str, g1: float, g2: float, bank_limit_deg: float):
        self.r, self.g1, self.g2 = radius_m, g1, g2
        self.d = 1.0 if direction == "cw" else -1.0
        self.bank_limit = math.radians(bank_limit_deg)

    def __call__(self, s: gtt.LawInput) -> gtt.Command:
        d, r, g1, g2 = self.d, self.r, self.g1, self.g2
        vx, vy = s.target_vn_mps, s.target_ve_mps
        u0, psi = s.airspeed_mps, s.course_rad
        dx, dy = s.x_m - s.target_n_m, s.y_m - s.target_e_m
        rho_raw = math.hypot(dx, dy)
        rho_min = OVER_TARGET_FRACTION * r
        if rho_raw < rho_min:
            lam, rho = psi, rho_min
        else:
            lam, rho = math.atan2(dy, dx), rho_raw
        psi_sf = wrap_pi(lam + d * (math.pi / 2))
        kappa = d / r
        y1 = d * (r - rho_raw)
        one_minus_kappa_y1 = rho / r
        s_sf, c_sf = math.sin(psi_sf), math.cos(psi_sf)
        # steer.rs, GroundSpeedModel::Paper.
        sp, cp = math.sin(psi), math.cos(psi)
        w_t = s.wind_n_mps * cp + s.wind_e_mps * sp
        w_n = -s.wind_n_mps * sp + s.wind_e_mps * cp
        v_t, dvt_dpsi = u0 + w_t, w_n
        if v_t < MIN_GROUND_SPEED_MPS:
            v_t, dvt_dpsi = max(v_t, MIN_GROUND_SPEED_MPS), 0.0
        psibar = wrap_pi(psi - psi_sf)
        v_n = -vx * s_sf + vy * c_sf
        ratio = v_n / v_t
        if abs(ratio) > MAX_NORMAL_RATIO:
            ratio = math.copysign(MAX_NORMAL_RATIO, ratio)
        psibar_d = math.asin(ratio)
        s_root = math.sqrt(1.0 - ratio * ratio)
        v_along = vx * c_sf + vy * s_sf
        sdot = (v_t * math.cos(psibar) - v_along) / one_minus_kappa_y1
        psidot_sf = kappa * sdot
        speed = math.hypot(vx, vy)
        rel = math.atan2(vy, vx) - psi_sf
        rho_prime = (
            -psidot_sf * v_along
            + speed * s.target_course_rate_rps * math.cos(rel)
            + s.target_accel_mps2 * math.sin(rel)
        )
        p_term = rho_prime / (v_t * s_root)
        gamma = ratio * dvt_dpsi / (v_t * s_root)
        psi_tilde = wrap_pi(psibar - psibar_d)
        c = vx * s_sf - vy * c_sf
        denom = 1.0 + gamma
        if denom < MIN_ONE_PLUS_GAMMA:
            denom = MIN_ONE_PLUS_GAMMA
        numer = (
            -g1 * psi_tilde
            + psidot_sf
            + p_term
            - g2 * y1 * c * one_minus_cos_over_x(psi_tilde)
            - g2 * v_t * y1 * math.cos(psibar_d) * sin_over_x(psi_tilde)
        )
        psidot_cmd = numer / denom
        # steer.rs, coordinated_bank.
        bank = math.atan(psidot_cmd * u0 / GRAVITY_MPS2)
        saturated = abs(bank) > self.bank_limit
        bank = max(-self.bank_limit, min(self.bank_limit, bank))
        return gtt.Command(bank_cmd_rad=bank, psidot_cmd_rps=psidot_cmd, bank_saturated=saturated)
