"""Shared fixtures of the Python tests: the repository, its scripts, and
the gtt binary (whose outputs the package's must equal)."""

from __future__ import annotations

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
PAPER = REPO / "scripts" / "paper_flight_test.toml"
FIXTURES = REPO / "tests" / "fixtures"


def _gtt_binary() -> pathlib.Path | None:
    """`GTT_BIN`, else the release binary of the build this test runs in
    (CARGO_TARGET_DIR or target/), else `gtt` on PATH."""
    if os.environ.get("GTT_BIN"):
        return pathlib.Path(os.environ["GTT_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target")
    for p in (target / "release" / "gtt", target / "debug" / "gtt"):
        if p.is_file():
            return p
    found = shutil.which("gtt")
    return pathlib.Path(found) if found else None


@pytest.fixture(scope="session")
def gtt_bin() -> pathlib.Path:
    """The gtt binary; under CI (CI set) a missing one fails the test."""
    p = _gtt_binary()
    if p is None:
        if os.environ.get("CI"):
            pytest.fail("no gtt binary (set GTT_BIN or build it: cargo build --release)")
        pytest.skip("no gtt binary to compare with (set GTT_BIN)")
    return p
