"""Role assignment and RBF networks from Python: the CLI's answers on NumPy arrays."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import hymas
from clitool import cli

EXAMPLE = Path(__file__).parents[2] / "examples" / "roles" / "soccer5.json"


def test_roles_solve_gives_the_clis_report_on_the_example_problem():
    report = hymas.roles.solve(json.loads(EXAMPLE.read_text()))
    assert report == hymas.roles.solve(EXAMPLE.read_text())
    theirs = cli("roles", "solve", "--input", str(EXAMPLE), "--json")
    assert report == theirs


def test_a_malformed_problem_is_a_value_error():
    with pytest.raises(ValueError):
        hymas.roles.solve({"robots": "three"})


def test_an_rbf_network_learns_a_smooth_function_and_survives_its_json(tmp_path):
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, size=(400, 2))
    y = np.sin(2 * x[:, 0]) * np.cos(x[:, 1])
    net = hymas.rbf.fit(x, y, centres=40)
    test = rng.uniform(-1, 1, size=(200, 2))
    error = net.predict(test)[:, 0] - np.sin(2 * test[:, 0]) * np.cos(test[:, 1])
    assert np.sqrt(np.mean(error**2)) < 0.05
    path = tmp_path / "net.json"
    path.write_text(net.to_json())
    assert np.array_equal(hymas.rbf.load(str(path)).predict(test), net.predict(test))
    labels = (x[:, 0] > 0).astype(float)
    classifier = hymas.rbf.fit(x, labels, centres=20, classify=True)
    p = classifier.predict(test)[:, 0]
    assert ((p > 0.5) == (test[:, 0] > 0)).mean() > 0.9
    with pytest.raises(ValueError, match="400 input rows and 3 target rows"):
        hymas.rbf.fit(x, y[:3])


def test_a_recorded_match_reads_back_as_arrays(tmp_path):
    path = tmp_path / "match.jsonl"
    binary = os.environ.get("HYMAS_BINARY")
    if not binary:
        cli("--version")  # fails under CI, skips elsewhere
    subprocess.run([binary, "match", "--minutes", "0.1", "--record", str(path)], check=True, capture_output=True)
    replay = hymas.replay.read(path)
    frames = len(replay["time"])
    assert frames > 100 and np.all(np.diff(replay["time"]) > 0)
    assert replay["ball"].shape == (frames, 4)
    assert replay["robots"].shape == (frames, 10, 6) and len(replay["ids"]) == 10
    assert np.isfinite(replay["robots"]).all() and isinstance(replay["header"], dict)
    broken = tmp_path / "broken.jsonl"
    broken.write_text(path.read_text().splitlines()[0] + "\n{not json}\n{}\n")
    with pytest.raises(ValueError, match="broken.jsonl"):
        hymas.replay.read(broken)
    with pytest.raises(OSError, match="missing.jsonl"):
        hymas.replay.read(tmp_path / "missing.jsonl")
