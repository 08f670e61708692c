"""Shared helpers of the Python tests: the repository's data, and the `handeye` command to compare with."""
import os
import shutil
import subprocess

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")


def data(*parts):
    return os.path.join(DATA, *parts)


@pytest.fixture(scope="session")
def cli():
    """The `handeye` command: $HANDEYE_BIN, else the one `cargo test` or `cargo build` left in target/."""
    for candidate in [os.environ.get("HANDEYE_BIN"), os.path.join(ROOT, "target", "debug", "handeye"),
                      os.path.join(ROOT, "target", "release", "handeye"), shutil.which("handeye")]:
        if candidate and os.path.exists(candidate):
            return candidate
    pytest.skip("no handeye binary: set HANDEYE_BIN or run `cargo build -p handeye-cli` first")


def run(cli, *args):
    out = subprocess.run([cli, *args], capture_output=True, text=True)
    return out.returncode, out.stdout, out.stderr


def rotation_error_deg(a, b):
    r = a[:3, :3].T @ b[:3, :3]
    return np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))
