"""Wall time of the 6-DOF paper flight three ways, for BENCHMARKS.md:
`gtt fly` (the CLI, --no-figures since gtt.fly draws none), gtt.fly with
the script's law, and gtt.fly with the moving-path law written in Python
(moving_path.py). Each repetition is a fresh process, timed from outside,
so interpreter start and jsbsim's import count for both sides; the
variants alternate so that the machine's load falls on each alike.

    python tests/python/bench_fly.py [--reps 3] [--gtt target/release/gtt]
"""

from __future__ import annotations

import argparse
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
PAPER = REPO / "scripts" / "paper_flight_test.toml"

CHILD = """
import sys
sys.path.insert(0, {here!r})
import gtt
from test_pylaw import PORT
law = PORT if sys.argv[1] == "python" else None
gtt.fly({paper!r}, out=sys.argv[2], force=True, law=law)
"""


def timed(cmd: list[str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system) of one run of `cmd`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--gtt", default=str(REPO / "target" / "release" / "gtt"))
    a = ap.parse_args()
    out = pathlib.Path(tempfile.mkdtemp())
    child = CHILD.format(here=str(HERE), paper=str(PAPER))
    variants = {
        "cli": [a.gtt, "fly", str(PAPER), "--out", str(out / "cli"), "--force", "--no-figures"],
        "gtt.fly": [sys.executable, "-c", child, "builtin", str(out / "py")],
        "gtt.fly, Python law": [sys.executable, "-c", child, "python", str(out / "law")],
    }
    runs: dict[str, list[tuple[float, float]]] = {k: [] for k in variants}
    for _ in range(a.reps):
        for k, cmd in variants.items():
            runs[k].append(timed(cmd))
    for i, what in enumerate(["wall", "CPU"]):
        med = {k: statistics.median(r[i] for r in v) for k, v in runs.items()}
        for k, v in runs.items():
            print(f"{what:>4} {k:>20}: median {med[k]:.2f} s of {', '.join(f'{r[i]:.2f}' for r in v)}")
        cli, py, law = med.values()
        print(f"{what:>4}: gtt.fly vs CLI {100 * (py / cli - 1):+.1f} %; Python law vs gtt.fly {100 * (law / py - 1):+.1f} %")


if __name__ == "__main__":
    main()
