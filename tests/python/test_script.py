"""gtt.load and Script.with_: the command line's checks, raised as
gtt.ScriptError with file, line, column, field and message."""

from __future__ import annotations

import subprocess

import pytest

import gtt
from conftest import FIXTURES, PAPER


def test_a_bad_script_is_refused_with_every_problem_located_as_the_cli_does(gtt_bin):
    bad = FIXTURES / "bad_out_of_range.toml"
    with pytest.raises(gtt.ScriptError) as e:
        gtt.load(bad)
    cli = subprocess.run([gtt_bin, "fly", bad], capture_output=True, text=True)
    assert cli.returncode == 2
    cli_lines = [l.strip() for l in cli.stderr.splitlines()[1:] if l.strip()]
    assert [str(i) for i in e.value.issues] == cli_lines
    first = e.value
    assert (first.file, first.line, first.column, first.field) == (str(bad), 3, 14, "duration_s")
    assert first.message == "= -5: must be in (0, 86400] s"
    assert isinstance(first, ValueError)


def test_a_missing_file_is_file_not_found():
    with pytest.raises(FileNotFoundError, match="no_such_script.toml"):
        gtt.load(FIXTURES / "no_such_script.toml")


def test_with_sets_fields_by_path_and_leaves_the_script_as_it_was():
    s = gtt.load(PAPER)
    t = s.with_({"guidance.g1": 0.3, "wind.speed_mps": 6, "target.leg[1].speed_mps": 9.0})
    assert t.overrides == [
        ("guidance.g1", "0.3"),
        ("wind.speed_mps", "6.0"),
        ("target.leg[1].speed_mps", "9.0"),
    ]
    assert "g1 = 0.3" in t.text and "g1 = 0.25" in s.text
    assert s.overrides == [] and t.path == s.path
    # Set twice: the later value holds.
    assert t.with_({"guidance.g1": 0.4}).overrides[-1] == ("guidance.g1", "0.4")


def _line_of(text: str, prefix: str) -> int:
    return next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith(prefix))


def test_a_value_out_of_range_is_located_at_the_field_and_names_the_value_set():
    s = gtt.load(PAPER)
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"guidance.g1": -1.0})
    err = e.value
    assert err.field == "guidance.g1"
    assert err.file == str(PAPER)
    assert err.line == _line_of(PAPER.read_text(), "g1 =")
    assert err.column == 6
    assert err.message.endswith("(set by with_: guidance.g1 = -1.0)"), err.message


def test_an_unknown_field_gets_the_nearest_one_and_a_field_only_with_wrote_has_no_line():
    s = gtt.load(PAPER)
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"guidance.g11": 0.3})
    assert e.value.field == "guidance.g11"
    assert "did you mean `g1`" in e.value.message, e.value.message
    assert (e.value.line, e.value.column) == (None, None)


def test_bad_paths_and_values_are_refused():
    s = gtt.load(PAPER)
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"guidance..g1": 0.3})
    assert e.value.field == "guidance..g1" and "empty key" in e.value.message
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"target.leg[9].speed_mps": 1.0})
    assert "has no element 9" in e.value.message
    with pytest.raises(TypeError, match="guidance.g1"):
        s.with_({"guidance.g1": [0.3]})
    # An integer field given a float is refused as the file would be.
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"seed": 2.5})
    assert e.value.field == "seed"


def test_a_law_name_is_checked_with_the_registry_and_its_fields_with_the_law():
    s = gtt.load(PAPER)
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"guidance.law": "orbitt"})
    assert "unknown law `orbitt`" in str(e.value)
    # Another law does not take the moving-path gains the file sets: the
    # file's own g1 line is named.
    with pytest.raises(gtt.ScriptError) as e:
        s.with_({"guidance.law": "orbit"})
    g1 = next(i for i in e.value.issues if i.field == "guidance.g1")
    assert g1.line == _line_of(PAPER.read_text(), "g1 =") and "law = \"orbit\" takes" in g1.message
    assert s.with_({"guidance.law": "moving-path"}).law == "moving-path"
