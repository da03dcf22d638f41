#!/usr/bin/env python3
"""Fly a gtt 6-DOF run again in plain jsbsim, from the files the run wrote.

    python scripts/replay_jsbsim.py RUN_DIR [--sample-hz 10] [--out FILE]

Uses only the jsbsim package (the pinned one: `.venv-jsbsim/bin/python`).
From RUN_DIR it reads:

  replay.json   the FDM's root, paths and model; every property write,
                run_ic and step gtt made to start the aircraft (spin-up,
                trim, autopilot engage, wind pre-roll), in order; the step
                at which the flight's t = 0 falls; the reference properties
                with their units; the wind written during the flight
  commands.csv  every reference written into the autopilot: t_s,
                bank_cmd_rad, airspeed_cmd_mps, altitude_cmd_m (SI)
  summary.json  how long the flight ran

and writes the track (t_s, lat_deg, lon_deg, alt_sl_m) at --sample-hz to
--out (default RUN_DIR/replay_track.csv). At each step of the flight it
writes first the references due then (bank, airspeed, altitude), then the
wind due then, then runs the step: the order gtt writes them in, so the
replayed track is gtt's, bit for bit.
"""

import argparse
import csv
import json
import math
import os
import sys

import jsbsim


def load_fdm(recipe):
    """The FDM of the recipe, its model loaded (as gtt's bridge makes it)."""
    fdm = jsbsim.FGFDMExec(recipe["root_dir"])
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(recipe["aircraft_path"])
    fdm.set_engine_path(recipe["engine_path"])
    fdm.set_systems_path(recipe["systems_path"])
    fdm.disable_output()
    if not fdm.load_model(recipe["model"]):
        sys.exit(f"jsbsim could not load {recipe['model']} from {recipe['root_dir']}")
    return fdm


def play(fdm, entries):
    """Does what the journal entries did."""
    for e in entries:
        op = e["op"]
        if op == "set":
            fdm.set_property_value(e["name"], e["value"])
        elif op == "run_ic":
            fdm.run_ic()
        elif op == "reset":
            fdm.reset_to_initial_conditions(0)
        elif op == "run":
            for _ in range(e["steps"]):
                fdm.run()
        else:
            sys.exit(f"unknown journal entry {op!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--sample-hz", type=float, default=10.0)
    ap.add_argument("--out")
    a = ap.parse_args()
    with open(os.path.join(a.run_dir, "replay.json")) as f:
        recipe = json.load(f)
    if recipe.get("format") != "gtt-jsbsim-replay-1":
        sys.exit(f"{a.run_dir}/replay.json: not a gtt replay recipe")
    if jsbsim.__version__ != recipe["jsbsim"]:
        print(f"note: recipe made with jsbsim {recipe['jsbsim']}, replaying with "
              f"{jsbsim.__version__}: the track may differ", file=sys.stderr)
    with open(os.path.join(a.run_dir, "summary.json")) as f:
        duration = json.load(f)["simulated_s"]
    dt = recipe["dt_s"]
    step_of = lambda t: int(round(t / dt))

    refs = recipe["references"]
    commands = {}
    with open(os.path.join(a.run_dir, "commands.csv")) as f:
        for row in csv.DictReader(f):
            commands.setdefault(step_of(float(row["t_s"])), []).append(
                [(refs[k]["property"], float(row[k]) / refs[k]["to_si"])
                 for k in ("bank_cmd_rad", "airspeed_cmd_mps", "altitude_cmd_m")])
    wind = recipe["wind"]
    winds = {}
    for w in wind["writes"]:
        winds.setdefault(step_of(w["t_s"]), []).append(
            [(p, w[k] / wind["to_si"])
             for p, k in zip(wind["properties"], ("north_mps", "east_mps", "down_mps"))])

    fdm = load_fdm(recipe)
    play(fdm, recipe["start"])
    pos = recipe["position"]
    every = step_of(1.0 / a.sample_hz)
    end = step_of(duration)
    out = a.out or os.path.join(a.run_dir, "replay_track.csv")
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "lat_deg", "lon_deg", "alt_sl_m"])
        for k in range(end + 1):
            if k % every == 0:
                w.writerow([repr(k * dt),
                            repr(math.degrees(fdm.get_property_value(pos["latitude"]))),
                            repr(math.degrees(fdm.get_property_value(pos["longitude"]))),
                            repr(fdm.get_property_value("position/h-sl-ft") * 0.3048)])
            if k == end:
                break
            for writes in commands.get(k, []) + winds.get(k, []):
                for name, value in writes:
                    fdm.set_property_value(name, value)
            fdm.run()
    print(out)


if __name__ == "__main__":
    main()
