"""The Python side of gtt's JSBSim bridge.

Embedded in the gtt binary and imported once per process. It keeps to what
must happen in Python: building an FGFDMExec with its paths, routing
JSBSim's log records into a buffer the Rust side drains into its errors,
and the bare stepping loop the benchmark compares against.
"""

import os

import jsbsim


class CaptureLogger(jsbsim.FGLogger):
    """Collects JSBSim's log records instead of printing them."""

    def __init__(self):
        super().__init__()
        self.records = []
        self._level = None
        self._parts = []

    def set_level(self, level):
        self._level = level
        self._parts = []

    def file_location(self, filename, line):
        self._parts.append(f"{filename}:{line}: ")

    def message(self, text):
        self._parts.append(text)

    def format(self, fmt):
        pass

    def flush(self):
        text = "".join(self._parts).strip()
        if text:
            self.records.append((str(self._level), text))
        self._parts = []
        # Keep memory bounded over long runs.
        if len(self.records) > 1000:
            del self.records[:500]

    def drain(self):
        out, self.records = self.records, []
        return out


LOGGER = CaptureLogger()
jsbsim.set_logger(LOGGER)
# Silence the start-up banner of every FGFDMExec.
jsbsim.FGJSBBase().debug_lvl = 0


def make_fdm(root_dir, aircraft_path, engine_path, systems_path):
    """An FGFDMExec rooted at root_dir, with its search paths relative to it."""
    if not os.path.isdir(root_dir):
        raise FileNotFoundError(f"JSBSim root directory {root_dir!r} does not exist")
    fdm = jsbsim.FGFDMExec(root_dir)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(aircraft_path)
    fdm.set_engine_path(engine_path)
    fdm.set_systems_path(systems_path)
    # Stops the rows of any output a caller adds later; it does not stop a
    # model's <output> from creating its file at load, which is why gtt
    # removes those from the model it composes (crates/jsbsim/src/model_io.rs).
    fdm.disable_output()
    return fdm


def catalog(fdm):
    """Every property name of the loaded model (without the access flags)."""
    return [entry.split(" ")[0] for entry in fdm.get_property_catalog()]


def bare_loop(fdm, steps):
    """The bare Python stepping loop the bridge is measured against."""
    run = fdm.run
    for _ in range(steps):
        if not run():
            return False
    return True


def stock_root_dir():
    """The jsbsim package's data folder (aircraft/, engine/, systems/).

    jsbsim.get_default_root_dir() searches the base interpreter's site
    directories, which do not include a venv added at run time; the data
    sits beside the package itself.
    """
    here = os.path.dirname(os.path.abspath(jsbsim.__file__))
    if not os.path.isdir(os.path.join(here, "aircraft")):
        raise FileNotFoundError(f"the jsbsim package at {here!r} has no aircraft/ folder")
    return here
