"""gtt.fly on the kinematic plant: the command line's flight, files and
log, from Python."""

from __future__ import annotations

import json
import subprocess

import pandas as pd
import pytest

import gtt
from conftest import PAPER

# The log's columns that are not floats (crates/sim/src/records/log.rs):
# 1/0 flags, an index, and names.
INTS = {"link_up", "bank_saturated", "target_leg"}
NAMES = {"watchdog_state", "guard"}


def test_a_flight_gives_the_cli_s_log_and_summary_byte_for_byte(gtt_bin, tmp_path):
    run = gtt.fly(PAPER, plant="kinematic", out=tmp_path / "py")
    cli = subprocess.run(
        [gtt_bin, "fly", PAPER, "--plant", "kinematic", "--out", tmp_path / "cli", "--no-figures"],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stderr
    for name in ["log.csv", "commands.csv", "summary.json", "script-as-flown.toml"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert run.out == tmp_path / "py"
    assert run.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert run.stop == "completed" and run.summary["complete"]


def test_the_log_has_log_csv_s_columns_and_dtypes(tmp_path):
    run = gtt.fly(PAPER, plant="kinematic", out=tmp_path / "run")
    from_file = pd.read_csv(tmp_path / "run" / "log.csv")
    pd.testing.assert_frame_equal(run.log, from_file)
    assert len(run.log) == 8201  # 820 s at 10 Hz, both ends
    for column, dtype in run.log.dtypes.items():
        if column in INTS:
            assert dtype == "int64", column
        elif column in NAMES:
            assert not pd.api.types.is_numeric_dtype(dtype), column
        else:
            assert dtype == "float64", column
    pd.testing.assert_frame_equal(run.commands, pd.read_csv(tmp_path / "run" / "commands.csv"))


def test_without_out_nothing_is_kept_and_the_seed_and_plant_are_overridden():
    s = gtt.load(PAPER).with_({"duration_s": 40.0})
    a = gtt.fly(s, plant="ideal", seed=3)
    assert a.out is None
    assert (a.summary["plant"], a.summary["seed"]) == ("ideal", 3)
    assert a.log["t_s"].iloc[-1] == 40.0


def test_a_folder_in_use_is_refused_unless_forced(tmp_path):
    s = gtt.load(PAPER).with_({"duration_s": 10.0})
    gtt.fly(s, plant="kinematic", out=tmp_path)
    with pytest.raises(ValueError, match="not empty; pass force=True"):
        gtt.fly(s, plant="kinematic", out=tmp_path)
    assert gtt.fly(s, plant="kinematic", out=tmp_path, force=True).stop == "completed"


def test_a_plant_that_is_none_is_refused_with_the_nearest():
    with pytest.raises(ValueError, match='did you mean "kinematic"'):
        gtt.fly(PAPER, plant="kinematc")
