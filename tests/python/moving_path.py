"""The seed's moving-path law written in Python, flown through the package.

The law itself is the external-process reference client's,
examples/external_law/moving_path.py (`command`), which computes it
operation for operation as crates/guidance/src/moving_path.rs does, for
the options the paper flight uses: ``ground_speed = "seed"`` (V_t = U0 +
W_t) and ``turn = "seed"`` (Eq. 46 on the course rate). Here it is only
adapted to a law written in Python: gtt's `LawInput` in, a `Command` out.
So one Python port is proved twice, over a pipe (tests/cli/external_law.rs)
and through the package (tests/python/test_pylaw.py), each flying the
built-in law's log.
"""

from __future__ import annotations

import importlib.util
import math
import pathlib

import gtt

# crates/guidance/src/law.rs, STANDARD_GRAVITY_MPS2.
GRAVITY_MPS2 = 9.80665

_CLIENT = pathlib.Path(__file__).resolve().parents[2] / "examples" / "external_law" / "moving_path.py"
_spec = importlib.util.spec_from_file_location("gtt_external_moving_path", _CLIENT)
client = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(client)


class MovingPath:
    """The law with the script's [guidance] gains, as a gtt law."""

    def __init__(self, radius_m: float, direction: str, g1: float, g2: float, bank_limit_deg: float):
        # The handshake's shared fields and parameters, as the client gets them.
        self.guidance = {
            "radius_m": radius_m,
            "direction": direction,
            "bank_limit_rad": math.radians(bank_limit_deg),
            "gravity_mps2": GRAVITY_MPS2,
        }
        self.params = {"g1": g1, "g2": g2}

    def __call__(self, s: gtt.LawInput) -> gtt.Command:
        # The `evaluate` message's input, from the same numbers.
        i = {
            "uav_n_m": s.x_m,
            "uav_e_m": s.y_m,
            "course_rad": s.course_rad,
            "airspeed_mps": s.airspeed_mps,
            "wind_n_mps": s.wind_n_mps,
            "wind_e_mps": s.wind_e_mps,
            "target": {
                "n_m": s.target_n_m,
                "e_m": s.target_e_m,
                "vn_mps": s.target_vn_mps,
                "ve_mps": s.target_ve_mps,
                "speed_rate_mps2": s.target_accel_mps2,
                "course_rate_rps": s.target_course_rate_rps,
            },
        }
        reply = client.command(self.guidance, self.params, i)
        return gtt.Command(
            bank_cmd_rad=reply["bank_rad"],
            psidot_cmd_rps=reply["psidot_rps"],
            bank_saturated=reply["saturated"],
        )
