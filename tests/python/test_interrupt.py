"""Ctrl-C during gtt.fly: SIGINT to a Python process flying a long
kinematic flight stops it at once, as on the command line, keeping the log
and the summary of what ran."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time

from conftest import PAPER

CHILD = textwrap.dedent(
    """
    import json, sys, gtt
    s = gtt.load(sys.argv[1]).with_({"duration_s": 86400.0})
    print("flying", flush=True)
    try:
        gtt.fly(s, plant="kinematic", out=sys.argv[2])
    except gtt.Interrupted as e:
        run = e.run
        print(json.dumps({"rows": len(run.log), "t_s": run.t_s, "stop": run.stop,
                          "reason": run.summary["stop_reason"], "message": str(e),
                          "is_keyboard_interrupt": isinstance(e, KeyboardInterrupt)}))
        sys.exit(130)
    print("not interrupted")
    """
)


def test_sigint_stops_the_flight_keeping_log_and_summary(tmp_path):
    out = tmp_path / "run"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(PAPER), str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "flying"
    time.sleep(1.5)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=300)
    assert child.returncode == 130, (stdout, stderr)
    got = json.loads(stdout.strip().splitlines()[-1])
    # Stopped where the signal came, short of the day (which takes about
    # 40 s of wall time here, far more than the 1.5 s it was given).
    assert 0.0 < got["t_s"] < 86400.0
    assert got["stop"] == "interrupted" and got["is_keyboard_interrupt"]
    assert got["reason"].startswith("interrupted by SIGINT at t = ")
    assert str(out) in got["message"]
    # What was logged is kept, whole rows, with its summary.
    lines = (out / "log.csv").read_text().splitlines()
    assert len(lines) - 1 == got["rows"] > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and summary["stop_reason"] == got["reason"]
