#!/usr/bin/env python3
"""The seed's moving-path law as an external gtt law, in the standard library.

gtt starts this program for a flight whose script says

    [guidance]
    law = "external"
    command = ["python3", "moving_path.py"]
    params = { g1 = 0.25, g2 = 3e-5 }

and speaks to it one JSON line each way per evaluation, after a handshake
(docs/schemas/external-law.schema.json). The law is computed as
crates/guidance/src/moving_path.rs computes it, operation for operation, so
the commands are the built-in law's; only the elementary functions (sin,
cos, atan, atan2, asin, hypot) come from the C library here and from the
`libm` crate in gtt, which may differ in the last bit (README.md, "A law in
any language", says how close the flights are).
"""

import json
import math
import sys

PROTOCOL = "gtt-law"
VERSION = 1
NAME = "moving-path.py"

# crates/guidance/src/steer.rs, guard_limits.
OVER_TARGET_FRACTION = 1e-3
MAX_NORMAL_RATIO = 0.99
MIN_ONE_PLUS_GAMMA = 0.2
MIN_GROUND_SPEED_MPS = 1.0
TAU = 2.0 * math.pi
FRAC_PI_2 = math.pi / 2.0


def wrap_pi(a):
    """Angle in (-pi, pi] (crates/guidance/src/angle.rs)."""
    a = math.remainder(a, TAU)
    if a <= -math.pi:
        a += TAU
    return a


def sin_over_x(x):
    if abs(x) < 1e-4:
        return 1.0 - x * x / 6.0
    return math.sin(x) / x


def one_minus_cos_over_x(x):
    if abs(x) < 1e-8:
        return 0.5 * x
    h = math.sin(0.5 * x)
    return 2.0 * h * h / x


def command(g, params, i):
    """One evaluation: the `command` reply's fields for the input `i`."""
    d = 1.0 if g["direction"] == "cw" else -1.0
    r = g["radius_m"]
    g1, g2 = params["g1"], params["g2"]
    guards = []
    t = i["target"]
    vx, vy = t["vn_mps"], t["ve_mps"]
    u0 = i["airspeed_mps"]
    psi = i["course_rad"]
    dx = i["uav_n_m"] - t["n_m"]
    dy = i["uav_e_m"] - t["e_m"]
    rho_raw = math.hypot(dx, dy)
    rho_min = OVER_TARGET_FRACTION * r
    if rho_raw < rho_min:
        guards.append("over-target")
        lam, rho = psi, rho_min
    else:
        lam, rho = math.atan2(dy, dx), rho_raw
    psi_sf = wrap_pi(lam + d * FRAC_PI_2)
    kappa = d / r
    y1 = d * (r - rho_raw)
    one_minus_kappa_y1 = rho / r
    s_sf, c_sf = math.sin(psi_sf), math.cos(psi_sf)
    # The seed's ground speed: V_t = U0 + W_t (Eq. 31-32).
    s, c = math.sin(psi), math.cos(psi)
    w_t = i["wind_n_mps"] * c + i["wind_e_mps"] * s
    w_n = -i["wind_n_mps"] * s + i["wind_e_mps"] * c
    v_t, dvt_dpsi = u0 + w_t, w_n
    ground_speed_guard = v_t < MIN_GROUND_SPEED_MPS
    if ground_speed_guard:
        v_t = max(v_t, MIN_GROUND_SPEED_MPS)
        dvt_dpsi = 0.0
    psibar = wrap_pi(psi - psi_sf)
    v_n = -vx * s_sf + vy * c_sf
    ratio = v_n / v_t
    outruns = abs(ratio) > MAX_NORMAL_RATIO
    if outruns:
        ratio = math.copysign(MAX_NORMAL_RATIO, ratio)
    psibar_d = math.asin(ratio)
    s_root = math.sqrt(1.0 - ratio * ratio)
    v_along = vx * c_sf + vy * s_sf
    sdot = (v_t * math.cos(psibar) - v_along) / one_minus_kappa_y1
    psidot_sf = kappa * sdot
    speed = math.hypot(vx, vy)
    psi_r = math.atan2(vy, vx)
    rel = psi_r - psi_sf
    rho_prime = (
        -psidot_sf * v_along
        + speed * t["course_rate_rps"] * math.cos(rel)
        + t["speed_rate_mps2"] * math.sin(rel)
    )
    p_term = rho_prime / (v_t * s_root)
    gamma = ratio * dvt_dpsi / (v_t * s_root)
    psi_tilde = wrap_pi(psibar - psibar_d)
    cc = vx * s_sf - vy * c_sf
    denom = 1.0 + gamma
    singular = denom < MIN_ONE_PLUS_GAMMA
    if singular:
        denom = MIN_ONE_PLUS_GAMMA
    numer = (
        -g1 * psi_tilde
        + psidot_sf
        + p_term
        - g2 * y1 * cc * one_minus_cos_over_x(psi_tilde)
        - g2 * v_t * y1 * math.cos(psibar_d) * sin_over_x(psi_tilde)
    )
    psidot_cmd = numer / denom
    # Eq. 46, the coordinated turn, held to the bank limit.
    limit = g["bank_limit_rad"]
    bank = math.atan(psidot_cmd * u0 / g["gravity_mps2"])
    saturated = abs(bank) > limit
    if bank > limit:
        bank = limit
    elif bank < -limit:
        bank = -limit
    # Guards in gtt's order (crates/guidance/src/law.rs, Guard::ALL).
    if outruns:
        guards.append("target-outruns")
    if singular:
        guards.append("gamma-singular")
    if ground_speed_guard:
        guards.append("ground-speed")
    return {
        "bank_rad": bank,
        "psidot_rps": psidot_cmd,
        "saturated": saturated,
        "guards": guards,
    }


def send(obj):
    sys.stdout.write(json.dumps(obj, allow_nan=False) + "\n")
    sys.stdout.flush()


def main():
    hello = json.loads(sys.stdin.readline())
    if hello.get("protocol") != PROTOCOL or hello.get("version") != VERSION:
        send({"type": "refuse", "reason": "this law speaks gtt-law version 1"})
        return 1
    params = {"g1": 0.25, "g2": 3e-5}
    unknown = set(hello["params"]) - set(params)
    if unknown:
        send({"type": "refuse", "reason": f"unknown params {sorted(unknown)}: g1, g2"})
        return 1
    params.update(hello["params"])
    g = hello["guidance"]
    send({"type": "accept", "protocol": PROTOCOL, "version": VERSION, "name": NAME})
    for line in sys.stdin:
        msg = json.loads(line)
        if msg["type"] == "bye":
            break
        reply = command(g, params, msg["input"])
        send({"type": "command", "seq": msg["seq"], **reply})
    return 0


if __name__ == "__main__":
    sys.exit(main())
