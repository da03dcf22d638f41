"""A law written in Python, flown by gtt.fly(script, law=...): the moving-
path law re-implemented in Python (moving_path.py) flies the built-in law's
log exactly, on the ground and onboard, kinematic and 6-DOF; a broken law
stops the flight naming itself, the time and the value, keeping the log."""

from __future__ import annotations

import json
import math

import pytest

import gtt
from conftest import PAPER
from moving_path import MovingPath

PORT = MovingPath(radius_m=200.0, direction="ccw", g1=0.25, g2=3.0e-5, bank_limit_deg=25.0)


# The script's [guidance] fields, as gtt.laws.evaluate takes them.
PARAMS = {"radius_m": 200.0, "direction": "ccw", "g1": 0.25, "g2": 3.0e-5, "bank_limit_deg": 25.0, "ground_speed": "seed"}


def through_the_package(s: gtt.LawInput) -> gtt.Command:
    """The built-in law's arithmetic (gtt.laws.evaluate), called from a
    Python law: what the boundary adds is only the handing over."""
    o = gtt.laws.evaluate("moving-path", s.state(), PARAMS)
    return gtt.Command(o["bank_cmd_rad"], psidot_cmd_rps=o["psidot_cmd_rps"], bank_saturated=o["bank_saturated"])


def flown(script: gtt.Script, plant: str, tmp_path, law=None):
    name = "builtin" if law is None else law.__class__.__name__
    run = gtt.fly(script, plant=plant, out=tmp_path / name, law=law)
    return run, (tmp_path / name / "log.csv").read_bytes()


CASES = [("kinematic", "ground", None), ("kinematic", "onboard", None), ("jsbsim", "ground", 300.0)]


@pytest.mark.parametrize(("plant", "placement", "duration_s"), CASES)
def test_the_law_through_the_package_flies_the_built_in_log_byte_for_byte(tmp_path, plant, placement, duration_s):
    # Same inputs at the same instants, the same commands flown: log.csv
    # equal to the byte (the 6-DOF flight shortened to 300 s, past the
    # capture and the first two target legs).
    script = gtt.load(PAPER).with_({"guidance.placement": placement, **({"duration_s": duration_s} if duration_s else {})})
    builtin, want = flown(script, plant, tmp_path)
    _, got = flown(script, plant, tmp_path, law=through_the_package)
    assert builtin.stop == "completed" and want.count(b"\n") == len(builtin.log) + 1 > 3000
    assert got == want


@pytest.mark.parametrize(("plant", "placement", "duration_s"), CASES)
def test_the_python_port_flies_the_built_in_log_within_1e_9_m(tmp_path, plant, placement, duration_s):
    # Not byte for byte: Python's math module is the C library's (and
    # CPython's own hypot), gtt-guidance's trigonometry the libm crate's;
    # they differ in the last bit on some arguments (the first course-rate
    # command that differs is at t = 1.2 s, by 2e-15 rad/s), and the loop
    # carries that on at that size.
    script = gtt.load(PAPER).with_({"guidance.placement": placement, **({"duration_s": duration_s} if duration_s else {})})
    a, _ = flown(script, plant, tmp_path)
    b, _ = flown(script, plant, tmp_path, law=PORT)
    assert list(a.log.columns) == list(b.log.columns) and len(a.log) == len(b.log)
    for c in ["uav_n_m", "uav_e_m", "alt_m", "y1_m", "target_est_n_m", "target_est_e_m"]:
        assert (a.log[c] - b.log[c]).abs().max() <= 1e-9, c
    for c in ["course_rad", "bank_rad", "bank_cmd_rad", "psi_tilde_rad"]:
        assert (a.log[c] - b.log[c]).abs().max() <= 1e-12, c
    for c in ["t_s", "link_up", "watchdog_state", "bank_saturated", "target_leg"]:
        assert a.log[c].equals(b.log[c]), c


def test_a_law_that_raises_stops_the_flight_with_its_traceback_keeping_the_log(tmp_path):
    def late_failure(s: gtt.LawInput) -> gtt.Command:
        if s.t_s > 20.0:
            return gtt.Command(1.0 / 0.0)
        return PORT(s)

    with pytest.raises(gtt.FlightError) as e:
        gtt.fly(PAPER, plant="kinematic", out=tmp_path, law=late_failure)
    text = str(e.value)
    assert "the law `test_a_law_that_raises_stops_the_flight_with_its_traceback_keeping_the_log.<locals>.late_failure` failed at t = 20." in text, text
    assert "Traceback (most recent call last)" in text and "ZeroDivisionError: float division by zero" in text
    assert "return gtt.Command(1.0 / 0.0)" in text
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    run = e.value.run
    assert run.stop == "failed" and 20.0 < run.t_s < 21.0
    # What was flown is kept, in memory and on disk.
    assert len(run.log) == len((tmp_path / "log.csv").read_text().splitlines()) - 1 >= 200
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["complete"] is False and "late_failure" in summary["stop_reason"]


@pytest.mark.parametrize(
    ("command", "refused"),
    [
        (gtt.Command(math.nan), "bank command NaN rad refused"),
        (gtt.Command(math.inf), "bank command inf rad refused"),
        (gtt.Command(0.5), "bank command 0.5 rad refused: must be a finite number within the bank limit"),
        (gtt.Command(0.1, airspeed_mps=100.0), "airspeed command 100.0 m/s refused"),
        (gtt.Command(0.1, airspeed_mps=math.nan), "airspeed command NaN m/s refused"),
        (gtt.Command(0.1, psidot_cmd_rps=-math.inf), "course-rate command -inf rad/s refused"),
        ((0.1, "fast"), "returned airspeed_mps = 'fast': not a number"),
        ("left", "returned 'left': expected a gtt.Command or a (bank_cmd_rad, airspeed_mps) pair"),
    ],
)
def test_a_command_that_cannot_be_flown_is_refused_with_the_time_and_the_value(command, refused):
    def broken(s: gtt.LawInput):
        return command if s.t_s >= 5.0 else gtt.Command(0.0)

    with pytest.raises(gtt.FlightError) as e:
        gtt.fly(gtt.load(PAPER).with_({"duration_s": 30.0}), plant="kinematic", law=broken)
    assert "the law `test_a_command_that_cannot_be_flown_is_refused_with_the_time_and_the_value.<locals>.broken` failed at t = 5" in str(e.value)
    assert refused in str(e.value), str(e.value)
    assert e.value.__cause__ is None
    # Logged up to the failure, not beyond its next log tick.
    assert 5.0 <= e.value.run.log["t_s"].iloc[-1] < 5.2


def test_a_law_gets_the_state_and_may_command_the_airspeed():
    seen: list[gtt.LawInput] = []

    def faster(s: gtt.LawInput) -> gtt.Command:
        seen.append(s)
        return gtt.Command(0.0, airspeed_mps=20.0)

    run = gtt.fly(gtt.load(PAPER).with_({"duration_s": 30.0}), plant="kinematic", law=faster)
    assert seen and all(b.t_s > a.t_s for a, b in zip(seen, seen[1:]))
    assert set(seen[0].state()) == set(gtt.laws.STATE_FIELDS)
    assert run.log["airspeed_cmd_mps"].iloc[-1] == 20.0


def test_a_law_that_is_not_callable_is_refused():
    with pytest.raises(TypeError, match="is not callable"):
        gtt.fly(PAPER, plant="kinematic", law=42)
