"""gtt.laws.evaluate: every registered law from Python, equal bit for bit
to `gtt law --law NAME`, the golden vectors of a port."""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from gtt import laws

PARAMS = {
    "moving-path": {"radius_m": 200.0, "g1": 0.25, "g2": 3e-5},
    "lgvf": {"radius_m": 200.0, "k_course_rps": 0.5},
    "orbit": {"radius_m": 200.0, "k_orbit": 2.0, "direction": "ccw"},
    "npfg": {"radius_m": 200.0, "npfg_period": 10.0},
    "npfg-moving": {"radius_m": 200.0, "npfg_damping": 0.7},
    "l1": {"radius_m": 200.0, "navl1_period": 17.0},
    "l1-moving": {"radius_m": 200.0, "navl1_damping": 0.75, "direction": "ccw"},
}


def states(n: int = 40) -> dict[str, np.ndarray]:
    """Aircraft around a moving target in wind: a spread of positions,
    courses and speeds (fixed, so the test is the same every run)."""
    rng = np.random.default_rng(12)
    return {
        "x_m": rng.uniform(-900, 900, n),
        "y_m": rng.uniform(-900, 900, n),
        "course_rad": rng.uniform(-math.pi, math.pi, n),
        "airspeed_mps": rng.uniform(15, 25, n),
        "wind_n_mps": rng.uniform(-5, 5, n),
        "wind_e_mps": rng.uniform(-5, 5, n),
        "target_n_m": rng.uniform(-50, 50, n),
        "target_e_m": rng.uniform(-50, 50, n),
        "target_vn_mps": rng.uniform(-8, 8, n),
        "target_ve_mps": rng.uniform(-8, 8, n),
        "target_accel_mps2": rng.uniform(-0.5, 0.5, n),
        "target_course_rate_rps": rng.uniform(-0.05, 0.05, n),
    }


def test_the_law_names_are_the_registry_s():
    assert laws.NAMES == (
        "moving-path",
        "lgvf",
        "orbit",
        "npfg",
        "npfg-moving",
        "l1",
        "l1-moving",
    )
    assert set(PARAMS) == set(laws.NAMES)


@pytest.mark.parametrize("name", sorted(PARAMS))
def test_every_law_equals_gtt_law_bit_for_bit(gtt_bin, name):
    s = states()
    got = laws.evaluate(name, s, PARAMS[name])
    lines = "".join(
        json.dumps({**{k: float(v[i]) for k, v in s.items()}, **PARAMS[name]}) + "\n"
        for i in range(len(s["x_m"]))
    )
    cli = subprocess.run([gtt_bin, "law", "--law", name], input=lines, capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    want = [json.loads(l) for l in cli.stdout.splitlines()]
    assert len(want) == len(s["x_m"])
    for i, w in enumerate(want):
        assert got["psidot_cmd_rps"][i] == w["psidot_cmd_rps"], (name, i)
        assert got["bank_cmd_rad"][i] == w["bank_cmd_rad"], (name, i)
        assert bool(got["bank_saturated"][i]) == w["bank_saturated"], (name, i)
        assert got["guard"][i] == w["guard"], (name, i)


def test_on_the_circle_the_moving_path_law_commands_the_circle_s_turn():
    # North of a still target at R, flying East (cw): ψ̇ = V/R, φ = atan(V²/(gR)).
    s = {k: 0.0 for k in laws.STATE_FIELDS}
    s.update(x_m=200.0, course_rad=math.pi / 2, airspeed_mps=18.0)
    out = laws.evaluate("moving-path", s, PARAMS["moving-path"])
    assert abs(out["psidot_cmd_rps"] - 18.0 / 200.0) < 1e-12
    assert abs(out["bank_cmd_rad"] - math.atan(18.0**2 / (9.80665 * 200.0))) < 1e-12
    assert out["guard"] == "none" and out["bank_saturated"] is False


def test_arrays_give_what_each_element_gives_and_numbers_broadcast():
    s = states(8)
    many = laws.evaluate("lgvf", s, PARAMS["lgvf"])
    for i in range(8):
        one = laws.evaluate("lgvf", {k: float(v[i]) for k, v in s.items()}, PARAMS["lgvf"])
        assert one["bank_cmd_rad"] == many["bank_cmd_rad"][i]
    s["wind_n_mps"] = 0.0  # a number beside arrays
    assert laws.evaluate("lgvf", s, PARAMS["lgvf"])["bank_cmd_rad"].shape == (8,)


def test_bad_names_params_and_states_are_refused_naming_them():
    s = {k: 0.0 for k in laws.STATE_FIELDS}
    s["airspeed_mps"] = 18.0
    with pytest.raises(ValueError, match=r"unknown law `orbitt` \(did you mean \"orbit\"\?\)"):
        laws.evaluate("orbitt", s, {"radius_m": 200.0})
    with pytest.raises(ValueError, match="field `radius_m`"):
        laws.evaluate("orbit", s, {})
    with pytest.raises(ValueError, match="field `g1`: = -1: must be in"):
        laws.evaluate("moving-path", s, {"radius_m": 200.0, "g1": -1.0})
    with pytest.raises(ValueError, match="field `x_m` missing"):
        laws.evaluate("orbit", {k: v for k, v in s.items() if k != "x_m"}, {"radius_m": 200.0})
    with pytest.raises(ValueError, match="unknown field `x`"):
        laws.evaluate("orbit", {**s, "x": 1.0}, {"radius_m": 200.0})
    with pytest.raises(ValueError, match="1-D"):
        laws.evaluate("orbit", {**s, "x_m": np.zeros((2, 2))}, {"radius_m": 200.0})
    with pytest.raises(ValueError, match="index 1"):
        laws.evaluate("orbit", {**s, "x_m": np.array([0.0, np.nan])}, {"radius_m": 200.0})
