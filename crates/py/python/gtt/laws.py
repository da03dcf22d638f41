"""The law library: every registered law, evaluated from Python.

:func:`evaluate` builds the law a script names ``law = NAME`` under
``[guidance]`` from the fields that table would hold (read and
range-checked as a script's are, with the same messages) and evaluates it
on aircraft, wind and target states: the command ``gtt law --law NAME``
gives for each JSON line, the golden vectors to check a port of a law
against. Numbers give numbers; arrays give arrays, evaluated in one call.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import numpy.typing as npt

from gtt import _gtt

#: The registered laws' names (``guidance.law``), in registry order.
NAMES: tuple[str, ...] = tuple(_gtt.law_names())

#: The state fields every law reads: the aircraft's north and east position
#: (``x_m``, ``y_m``), course and true airspeed, the wind, and the target's
#: position, velocity, speed rate and course rate (SI units, radians).
STATE_FIELDS: tuple[str, ...] = tuple(_gtt.state_fields())


def evaluate(
    name: str,
    inputs: Mapping[str, float | npt.ArrayLike],
    params: Mapping[str, bool | int | float | str],
) -> dict[str, Any]:
    """The command of law ``name`` with ``params`` at the states ``inputs``.

    ``inputs`` maps every name of :data:`STATE_FIELDS` to a number or a 1-D
    array (numbers and arrays broadcast together); ``params`` holds the
    fields a script's ``[guidance]`` would: ``radius_m`` (required),
    ``direction`` (``"cw"``), ``bank_limit_deg`` (25) and the law's own.
    Returns ``psidot_cmd_rps`` and ``bank_cmd_rad`` (float64),
    ``bank_saturated`` (bool) and ``guard`` (the guards that acted, by
    name): numbers when every input is a number, else arrays.

    A field the law does not take, or out of its range, is a
    :class:`ValueError` naming it, as is a state outside the law's domain
    (with its index).

    >>> from gtt import laws
    >>> state = dict(x_m=-500.0, y_m=0.0, course_rad=0.0, airspeed_mps=18.0,
    ...              wind_n_mps=0.0, wind_e_mps=0.0, target_n_m=0.0, target_e_m=0.0,
    ...              target_vn_mps=0.0, target_ve_mps=0.0, target_accel_mps2=0.0,
    ...              target_course_rate_rps=0.0)
    >>> laws.evaluate("orbit", state, {"radius_m": 200, "k_orbit": 2})
    {'psidot_cmd_rps': -0.006525166318992637, 'bank_cmd_rad': -0.011976299571410208, 'bank_saturated': False, 'guard': 'none'}

    Over arrays, one command per element:

    >>> import numpy as np
    >>> out = laws.evaluate("orbit", {**state, "x_m": np.array([-500.0, -200.0])},
    ...                     {"radius_m": 200, "k_orbit": 2})
    >>> out["bank_cmd_rad"].shape, out["bank_saturated"].dtype
    ((2,), dtype('bool'))
    >>> laws.evaluate("orbit", state, {"radius_m": 200, "k_orbt": 2})
    Traceback (most recent call last):
    ...
    ValueError: law "orbit": params: field `k_orbt`: unknown field `k_orbt` (did you mean `k_orbit`?)...
    """
    arrays = {k: np.asarray(v, dtype=np.float64) for k, v in inputs.items()}
    for k, a in arrays.items():
        if a.ndim > 1:
            raise ValueError(f"inputs[{k!r}]: a number or a 1-D array, not {a.ndim}-D")
    scalar = all(a.ndim == 0 for a in arrays.values())
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values())) if arrays else ()
    columns = {
        k: np.ascontiguousarray(np.broadcast_to(a, shape if shape else (1,)))
        for k, a in arrays.items()
    }
    out = _gtt.evaluate_law(name, columns, dict(params))
    psidot = np.frombuffer(out["psidot_cmd_rps"], dtype=np.float64).copy()
    bank = np.frombuffer(out["bank_cmd_rad"], dtype=np.float64).copy()
    saturated = np.frombuffer(out["bank_saturated"], dtype=np.uint8).astype(bool)
    guard = np.array(out["guard"], dtype=object)
    if scalar:
        return {
            "psidot_cmd_rps": float(psidot[0]),
            "bank_cmd_rad": float(bank[0]),
            "bank_saturated": bool(saturated[0]),
            "guard": str(guard[0]),
        }
    return {
        "psidot_cmd_rps": psidot,
        "bank_cmd_rad": bank,
        "bank_saturated": saturated,
        "guard": guard,
    }
