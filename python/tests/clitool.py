"""The `hymas` binary the Python tests compare with: HYMAS_BINARY names it (.ci/run sets
it to the one the Rust tests built); without it a comparison skips, and fails under CI."""

import json
import os
import subprocess

import pytest


def cli(*args):
    """What `hymas args` printed, read as JSON."""
    return json.loads(cli_text(*args))


def cli_text(*args):
    """What `hymas args` printed."""
    binary = os.environ.get("HYMAS_BINARY")
    if not binary:
        if os.environ.get("CI"):
            pytest.fail("HYMAS_BINARY is not set: the comparison with the CLI needs a hymas binary")
        pytest.skip("HYMAS_BINARY is not set (a hymas binary, e.g. target/release/hymas)")
    done = subprocess.run([binary, *args], check=True, capture_output=True, text=True)
    return done.stdout
