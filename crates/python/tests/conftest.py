"""Shared paths: the repository, its fixtures and the `panhead` program the bindings are
compared with (PANHEAD_BIN, else target/release or target/debug)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "tests" / "fixtures"
WAVELET_FIXTURES = ROOT / "crates" / "wavelet" / "tests" / "fixtures"


def _program():
    env = os.environ.get("PANHEAD_BIN")
    if env:
        return pathlib.Path(env)
    for build in ("release", "debug"):
        p = ROOT / "target" / build / "panhead"
        if p.is_file():
            return p
    return None


@pytest.fixture(scope="session")
def panhead_cli():
    """Runs the `panhead` program; skips (with why) where none is built."""
    program = _program()
    if program is None or not program.is_file():
        pytest.skip("no panhead program to compare with: build it (cargo build) or set PANHEAD_BIN")

    def run(*args):
        r = subprocess.run([str(program), *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 0, f"panhead {' '.join(map(str, args))}: {r.stderr}"
        return r

    return run
