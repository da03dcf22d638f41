"""gtt from Python: fly the testbed's scripts, read their logs as DataFrames.

The same code as the ``gtt`` command line, loaded into your own Python:
:func:`load` reads and checks a script as ``gtt fly`` does, ``with_`` sets
fields by path, :func:`fly` flies it on a plant (JSBSim's 6-DOF model by
default, imported from this interpreter's pinned ``jsbsim``) and gives a
:class:`Run`: ``summary`` (``summary.json``), ``log`` (``log.csv`` as a
pandas DataFrame), ``commands`` (``commands.csv``) and ``out`` (the run
folder, when one was asked for). :mod:`gtt.laws` evaluates the registered
laws.

>>> import gtt
>>> script = gtt.load(gtt.PROJECT_DIR / "scripts" / "paper_flight_test.toml")
>>> run = gtt.fly(script.with_({"duration_s": 60.0}), plant="kinematic")
>>> run.summary["complete"], len(run.log), str(run.log["y1_m"].dtype)
(True, 601, 'float64')
"""

from __future__ import annotations

import io
import json
import os
import pathlib
from typing import Any, Callable, NamedTuple

from gtt import _gtt, laws
from gtt._errors import FlightError, Interrupted, ScriptError, ScriptIssue
from gtt._gtt import LawInput, Script

__all__ = [
    "PROJECT_DIR",
    "PLANTS",
    "Command",
    "LawInput",
    "FlightError",
    "Interrupted",
    "Run",
    "Script",
    "ScriptError",
    "ScriptIssue",
    "fly",
    "laws",
    "load",
]

__version__: str = _gtt.__version__

#: The gtt project folder (``aircraft/``, ``scripts/``): where the models a
#: script names are found (``GTT_PROJECT_DIR`` overrides it).
PROJECT_DIR: pathlib.Path = pathlib.Path(_gtt.project_dir())

#: The plants a flight can use, the default first.
PLANTS: tuple[str, ...] = tuple(_gtt.plant_names())


def load(path: str | os.PathLike[str]) -> Script:
    """The script at ``path``, read and checked as ``gtt fly`` checks it.

    Every problem is a :class:`ScriptError` naming the file, line, column
    and field, with what is allowed; a missing file is a
    :class:`FileNotFoundError`. ``script.with_({path: value, ...})`` gives
    a new script with fields set by their dotted paths, checked the same
    way (a problem in a field it set names the value set).

    >>> import gtt
    >>> s = gtt.load(gtt.PROJECT_DIR / "scripts" / "paper_flight_test.toml")
    >>> s.name, s.law, s.duration_s
    ('paper_flight_test', 'moving-path', 820.0)
    >>> s.with_({"guidance.g1": 0.3, "wind.speed_mps": 6}).overrides
    [('guidance.g1', '0.3'), ('wind.speed_mps', '6.0')]
    >>> s.with_({"guidance.g1": -1.0})
    Traceback (most recent call last):
    ...
    gtt.ScriptError: ...paper_flight_test.toml:...: field `guidance.g1`: ... (set by with_: guidance.g1 = -1.0)
    """
    return _gtt.load(os.fspath(path))


class Command(NamedTuple):
    """What a law written in Python returns: the bank reference, and
    optionally an airspeed reference and the course rate it stands for.

    ``bank_cmd_rad`` must be finite and within the script's
    ``guidance.bank_limit_deg``; ``airspeed_mps`` (calibrated, the one the
    autopilot holds) in [5, 80] m/s, or ``None`` to keep the one in force;
    ``psidot_cmd_rps`` is logged as the law's course-rate command
    (``None``: the coordinated turn's, g·tan(bank)/V with V the airspeed
    given); ``bank_saturated`` whether the law clipped the bank (``None``:
    whether it is at the limit). A command outside these stops the flight,
    naming the time and the value.
    """

    bank_cmd_rad: float
    airspeed_mps: float | None = None
    psidot_cmd_rps: float | None = None
    bank_saturated: bool | None = None


class Run:
    """A flown script: what ``gtt fly`` writes, in memory.

    ``summary`` is ``summary.json`` as a dict; ``log`` and ``commands`` are
    ``log.csv`` and ``commands.csv`` as pandas DataFrames (read on first
    use, with the columns and dtypes pandas reads from the files: every
    float column float64, ``link_up`` and ``bank_saturated`` 1/0 ints,
    ``watchdog_state`` and ``guard`` names); ``out`` is the run folder if
    the flight was asked to write one, else ``None``.
    """

    def __init__(self, flown: dict[str, Any]) -> None:
        self.summary: dict[str, Any] = json.loads(flown["summary"])
        out = flown["out"]
        self.out: pathlib.Path | None = None if out is None else pathlib.Path(out)
        #: ``"completed"``, ``"interrupted"`` or ``"failed"``.
        self.stop: str = flown["stop"]
        #: Simulation time the flight reached, s.
        self.t_s: float = flown["t_s"]
        self._log_csv: bytes = flown["log"]
        self._commands_csv: bytes = flown["commands"]
        self._log: Any = None
        self._commands: Any = None

    @property
    def log(self) -> Any:
        """``log.csv`` as a pandas DataFrame, one row per log tick."""
        if self._log is None:
            import pandas as pd

            self._log = pd.read_csv(io.BytesIO(self._log_csv))
        return self._log

    @property
    def commands(self) -> Any:
        """``commands.csv`` as a pandas DataFrame: every change of the
        references written into the autopilot."""
        if self._commands is None:
            import pandas as pd

            self._commands = pd.read_csv(io.BytesIO(self._commands_csv))
        return self._commands

    def __repr__(self) -> str:
        where = f", out={str(self.out)!r}" if self.out else ""
        return f"<gtt.Run {self.summary.get('scenario')!r} on {self.summary.get('plant')}: {self.stop} at t = {self.t_s:.1f} s{where}>"


def fly(
    script: Script | str | os.PathLike[str],
    plant: str | None = None,
    seed: int | None = None,
    out: str | os.PathLike[str] | None = None,
    law: Callable[[LawInput], Command | tuple[float, float | None]] | None = None,
    *,
    force: bool = False,
) -> Run:
    """Flies ``script`` as ``gtt fly`` does and gives the :class:`Run`.

    ``plant`` overrides the script's (``None``: the script's, else
    ``"jsbsim"``, as on the command line; :data:`PLANTS` lists them),
    ``seed`` its seed. With ``out`` the run folder is written as ``gtt fly
    --out`` writes it, less the figures (``gtt plot OUT`` draws them); a
    folder that is not empty is refused unless ``force``.

    ``law`` flies a law written in Python in place of the script's: a
    callable of a :class:`LawInput` (the time and the state the built-in
    laws receive, at the same instants, on the ground or onboard as the
    script's ``guidance.placement`` says) returning a :class:`Command` (or
    a ``(bank_cmd_rad, airspeed_mps)`` pair). Its exception stops the
    flight and raises :class:`FlightError` with the Python traceback (the
    exception is its ``__cause__``), the log and summary kept; a NaN, an
    infinite or an out-of-range command is refused the same way, with the
    time and the value.

    Ctrl-C (SIGINT, the notebook's interrupt) stops the flight at its next
    event, as on the command line, and raises :class:`Interrupted` with the
    run flown so far (log and summary kept, and written to ``out``). A
    flight that fails once started raises :class:`FlightError` with its
    run; bad input raises :class:`ScriptError` or :class:`ValueError`.

    >>> import gtt
    >>> s = gtt.load(gtt.PROJECT_DIR / "scripts" / "paper_flight_test.toml")
    >>> run = gtt.fly(s.with_({"duration_s": 30.0}), plant="kinematic", seed=7)
    >>> run.summary["seed"], run.summary["plant"], run.out is None
    (7, 'kinematic', True)
    >>> list(run.commands.columns)
    ['t_s', 'bank_cmd_rad', 'airspeed_cmd_mps', 'altitude_cmd_m']

    A law of your own, here a constant 10° bank:

    >>> import math
    >>> circle = gtt.fly(s.with_({"duration_s": 30.0}), plant="kinematic",
    ...                  law=lambda state: gtt.Command(math.radians(10.0)))
    >>> round(math.degrees(circle.log["bank_cmd_rad"].iloc[-1]), 6)
    10.0
    >>> gtt.fly(s.with_({"duration_s": 30.0}), plant="kinematic", law=lambda state: (math.nan, None))
    Traceback (most recent call last):
    ...
    gtt.FlightError: the run failed at t = ... s: the law `<lambda>` failed at t = ... s: bank command NaN rad refused: ...
    """
    if not isinstance(script, Script):
        script = load(script)
    flown = _gtt.fly(script, plant, seed, None if out is None else os.fspath(out), force, law)
    run = Run(flown)
    kept = "the log and summary of what ran are kept" + (f" in {run.out}" if run.out else "")
    if flown["stop"] == "interrupted":
        signal = flown["signal"]
        message = f"{run.summary.get('stop_reason') or 'interrupted'}; {kept}"
        if isinstance(signal, KeyboardInterrupt) or signal is None:
            raise Interrupted(message, run) from signal
        raise FlightError(message, run) from signal
    if flown["stop"] == "failed":
        message = f"the run failed at t = {run.t_s:.2f} s: {flown['message']}; {kept}"
        raise FlightError(message, run) from flown["raised"]
    if flown["cut"]:
        raise FlightError(f"a write failed during the run (see above); {kept}", run)
    return run
