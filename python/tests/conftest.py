"""Shared helpers: the Rust command line (`cargo xtask`) as the reference the bindings are
checked against. Set RILD_XTASK to a built xtask binary to skip cargo's own start-up; in CI
(`CI=true`) a missing command line is a failure, not a skip."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def xtask_command() -> list[str] | None:
    exe = os.environ.get("RILD_XTASK")
    if exe:
        return [exe]
    if shutil.which("cargo"):
        return ["cargo", "xtask"]
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs `cargo xtask ARGS…` in the repository and returns its stdout."""
    command = xtask_command()
    if command is None:
        if os.environ.get("CI"):
            pytest.fail("CI needs the Rust command line: set RILD_XTASK or put cargo on PATH")
        pytest.skip("no cargo on PATH and RILD_XTASK unset")

    def run(*args: str) -> str:
        done = subprocess.run([*command, *args], cwd=REPO, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            raise AssertionError(f"xtask {' '.join(args)} failed:\n{done.stderr}")
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args))


#: The extension and the command line are separate builds of the same code (the extension's
#: rild crates at opt-level 3 and with its own feature set, e.g. std against libm math), so
#: their floats may differ in the last digits: measured 2 ulps (a damper energy, a long sum).
#: 1e-12 relative is far tighter than any physical difference and far looser than rounding.
REL = 1e-12


def assert_same(got, want, path="summary"):
    """Equal structure and text; numbers to REL (both NaN/None where one is)."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and set(got) == set(want), path
        for k in want:
            assert_same(got[k], want[k], f"{path}.{k}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), path
        for i, (g, w) in enumerate(zip(got, want)):
            assert_same(g, w, f"{path}[{i}]")
    elif isinstance(want, float) and not isinstance(want, bool):
        assert isinstance(got, (int, float)), path
        assert abs(got - want) <= REL * max(abs(want), abs(got)), f"{path}: {got} != {want}"
    else:
        assert got == want, f"{path}: {got!r} != {want!r}"
