"""Tests run from the repository root, where the scenario paths are."""

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
TEST1 = "scenarios/test1_large_motion.toml"


@pytest.fixture(autouse=True)
def at_repo_root(monkeypatch):
    monkeypatch.chdir(REPO)


def cli_binary():
    """The CLI built from this checkout (release), for comparing with it; None if not built."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    path = target / "release" / "vs6d-sim"
    return str(path) if path.exists() else shutil.which("vs6d-sim")
