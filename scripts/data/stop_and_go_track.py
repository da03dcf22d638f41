#!/usr/bin/env python3
"""Writes stop_and_go_track.csv: a synthetic car in stop-and-go traffic on a
winding road (generated for the example; not a recording).

Nine times it waits, pulls away at 2-3 m/s^2 to 10-14 m/s, drives a bend
of 45-90 degrees at 6-9 deg/s (left and right in turn, so that the road
winds on without crossing itself), and brakes to a stop at 2.5-3 m/s^2.
Rows every 0.5 s, so that the replay's piecewise-constant velocity
follows each acceleration closely. Run: python3 stop_and_go_track.py
"""

import math
import os

STEP_S = 0.5
# (wait s, pull-away m/s^2, speed m/s, straight before the bend s,
#  bend deg (+ right), bend rate deg/s, straight after s, braking m/s^2)
CYCLES = [
    (10, 2.5, 14, 8, 90, 6, 10, 3.0),
    (15, 3.0, 14, 6, -60, 8, 12, 2.5),
    (12, 2.0, 12, 10, -45, 6, 8, 3.0),
    (20, 2.5, 14, 5, 75, 9, 10, 2.5),
    (8, 3.0, 14, 8, 60, 6, 6, 3.0),
    (15, 2.5, 10, 6, -90, 9, 10, 2.5),
    (12, 3.0, 14, 10, -45, 6, 8, 3.0),
    (18, 2.0, 14, 6, 90, 8, 10, 2.5),
    (10, 2.5, 13, 8, -60, 6, 12, 3.0),
]
TAIL_S = 40


def main():
    t, n, e, course, speed = 0.0, 0.0, 0.0, 0.0, 0.0
    rows = [(t, n, e, 0)]

    def advance(accel, rate_deg, duration, leg):
        nonlocal t, n, e, course, speed
        steps = max(1, round(duration / STEP_S))
        dt = duration / steps
        for _ in range(steps):
            v0 = speed
            speed = max(0.0, speed + accel * dt)
            c0 = course
            course += math.radians(rate_deg) * dt
            vm, cm = 0.5 * (v0 + speed), 0.5 * (c0 + course)
            n += vm * math.cos(cm) * dt
            e += vm * math.sin(cm) * dt
            t += dt
            rows.append((t, n, e, leg))

    for leg, (wait, acc, top, before, bend, rate, after, brake) in enumerate(CYCLES):
        advance(0.0, 0.0, wait, leg)
        advance(acc, 0.0, top / acc, leg)
        advance(0.0, 0.0, before, leg)
        advance(0.0, math.copysign(rate, bend), abs(bend) / rate, leg)
        advance(0.0, 0.0, after, leg)
        advance(-brake, 0.0, top / brake, leg)
        speed = 0.0
    advance(0.0, 0.0, TAIL_S, len(CYCLES) - 1)

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "stop_and_go_track.csv")
    with open(path, "w") as f:
        f.write(
            "# t_s,north_m,east_m,leg: a synthetic car in stop-and-go traffic on a winding road "
            "(written by stop_and_go_track.py; not a recording)\n"
        )
        f.write("t_s,north_m,east_m,leg\n")
        for t_, n_, e_, leg in rows:
            f.write(f"{t_:.2f},{n_:.2f},{e_:.2f},{leg}\n")


if __name__ == "__main__":
    main()
