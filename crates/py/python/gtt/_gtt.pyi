"""Types of gtt._gtt, the compiled half of the gtt package (crates/py/src).
Users call it through gtt (python/gtt/__init__.py) and gtt.laws."""

import os
import pathlib
from typing import Any

__version__: str

class Script:
    """A flight script, read and checked as ``gtt fly`` checks it."""

    def with_(self, overrides: dict[str, bool | int | float | str]) -> Script:
        """A new script with each dotted field path of ``overrides`` set,
        checked again (``gtt.ScriptError`` names a value it set)."""
    @property
    def path(self) -> pathlib.Path:
        """The script's file, absolute."""
    @property
    def text(self) -> str:
        """The script as flown (the file's text with the overrides set)."""
    @property
    def name(self) -> str:
        """Its name (the run folder's default name)."""
    @property
    def plant(self) -> str | None:
        """The plant it names, if it names one."""
    @property
    def duration_s(self) -> float:
        """Its duration, s."""
    @property
    def seed(self) -> int:
        """The seed of every random process."""
    @property
    def law(self) -> str:
        """The registered law it flies (``guidance.law``)."""
    @property
    def overrides(self) -> list[tuple[str, str]]:
        """Every field set by ``with_``, with its value as TOML writes it."""

class LawInput:
    """What a law written in Python receives at one evaluation: the
    simulation time and the state the built-in laws read, named as
    ``gtt.laws.STATE_FIELDS`` (SI units, radians)."""

    t_s: float
    x_m: float
    y_m: float
    course_rad: float
    airspeed_mps: float
    wind_n_mps: float
    wind_e_mps: float
    target_n_m: float
    target_e_m: float
    target_vn_mps: float
    target_ve_mps: float
    target_accel_mps2: float
    target_course_rate_rps: float
    def state(self) -> dict[str, float]:
        """The state fields as a dict (``gtt.laws.evaluate``'s inputs)."""

def load(path: str | os.PathLike[str]) -> Script: ...
def fly(
    script: Script,
    plant: str | None = None,
    seed: int | None = None,
    out: str | None = None,
    force: bool = False,
    law: Any = None,
) -> dict[str, Any]: ...
def evaluate_law(name: str, inputs: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]: ...
def law_names() -> list[str]: ...
def state_fields() -> list[str]: ...
def project_dir() -> pathlib.Path: ...
def plant_names() -> list[str]: ...
