"""A series and the shooting experiment from Python: the CLI's --json, as dicts, and
interruptible by Ctrl-C. HYMAS_BINARY names a `hymas` binary to compare with (.ci/run sets
it to the one the tests built)."""

import subprocess
import sys
import time

import pytest

import hymas
from clitool import cli


def test_a_series_is_the_clis_series(tmp_path):
    ours = hymas.series(4, "hymas", "simple", seed=5, minutes=0.5)
    assert ours["matches"] == 4
    theirs = cli("match", "--series", "4", "--seed", "5", "--minutes", "0.5", "--json")
    # The per-match lists come as NumPy columns, the rest as the CLI's JSON.
    by_match = ours.pop("by_match")
    assert by_match["seed"].tolist() == [5, 6, 7, 8]
    assert by_match["blue_goals"].dtype.kind == "i"
    for key, records in (("by_match", theirs["by_match"]), ("blue_shots_by_match", theirs["blue_shots_by_match"])):
        column = by_match if key == "by_match" else ours.pop(key)
        assert {k: v.tolist() for k, v in column.items()} == {k: [r[k] for r in records] for k in records[0]}
        theirs.pop(key)
    assert ours == theirs
    # Blue's goals per match average to the series' mean.
    assert by_match["blue_goals"].mean() == pytest.approx(theirs["blue_goals"]["mean"])


def test_the_experiment_is_the_clis_experiment(tmp_path):
    ours = hymas.shoot.reproduce(seed=2, db=tmp_path / "ours.db", eval_trials=100)
    assert set(ours["policies"]) == {"random", "rbf-paper", "center", "gap", "rbf-success"}
    theirs = cli(
        "shoot", "reproduce", "--seed", "2", "--eval-trials", "100", "--json",
        "--db", str(tmp_path / "theirs.db"), "--figures", str(tmp_path / "figures"),
    )
    assert ours == theirs


class Still:
    """A team that never moves."""

    def play(self, view):
        return {number: (0.0, 0.0) for number, *_ in view["robots"]}


def test_a_python_team_plays_a_series_match_by_match_as_hymas_match_plays_each():
    ours = hymas.series(3, blue=Still(), yellow="simple", seed=11, minutes=0.25)
    assert ours["blue"] == "external" and ours["matches"] == 3
    by_match = ours["by_match"]
    assert by_match["seed"].tolist() == [11, 12, 13]
    for k, seed in enumerate(by_match["seed"]):
        single = hymas.match(blue=Still(), yellow="simple", seed=int(seed), minutes=0.25)
        assert by_match["yellow_goals"][k] == single["yellow"]["goals"]
        assert by_match["blue_goals"][k] == single["blue"]["goals"] == 0
    # A still team concedes: simple scores on it.
    assert by_match["yellow_goals"].sum() > 0
    assert ours["yellow_goals"]["mean"] == pytest.approx(by_match["yellow_goals"].mean())


def test_bad_arguments_are_refused_by_name():
    with pytest.raises(ValueError, match="1 to 10000"):
        hymas.series(0)
    with pytest.raises(ValueError, match="1 to 10000"):
        hymas.series(0, blue=Still())
    with pytest.raises(ValueError, match="a series side is"):
        hymas.series(2, blue="external")
    with pytest.raises(ValueError, match="not both"):
        hymas.series(2, blue=Still(), yellow=Still())
    with pytest.raises(ValueError, match="report 1 is of seed 3, not 4"):
        report = hymas._hymas.match_json("simple", "simple", 3, 0.1)
        hymas._hymas.series_of_json([report, report], "simple", "simple", seed=3, minutes=0.1)
    with pytest.raises(ValueError, match="eval_trials"):
        hymas.shoot.reproduce(eval_trials=0)


def test_a_database_that_cannot_be_opened_is_an_os_error_naming_it(tmp_path):
    corrupt = tmp_path / "corrupt.db"
    corrupt.write_bytes(b"this is not an SQLite database" * 100)
    with pytest.raises(OSError, match="corrupt.db"):
        hymas.shoot.reproduce(db=corrupt, eval_trials=10)
    assert corrupt.read_bytes().startswith(b"this is not")


@pytest.mark.parametrize("call", ["hymas.series(2000)", "hymas.shoot.reproduce(eval_trials=100000)"])
def test_ctrl_c_stops_long_work_between_units(call):
    script = (
        "import os, signal, threading, hymas\n"
        "threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        f"{call}\n"
    )
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "KeyboardInterrupt" in done.stderr, done.stderr
    assert time.monotonic() - start < 15


def test_the_experiments_steps_one_by_one(tmp_path):
    db = tmp_path / "steps.db"
    collected = hymas.shoot.collect(db, seed=3, trials=300)
    assert collected["trials"] == 300 and collected["experiment"] == 1
    trained = hymas.shoot.train(db, "rbf-success", seed=3, out=tmp_path / "model.json")
    assert trained["experiment"] == 1 and (tmp_path / "model.json").exists()
    scored = hymas.shoot.evaluate(db, "rbf-success", model=tmp_path / "model.json", seed=3, trials=60)
    assert scored["trials"] == 60 and scored["experiment"] == 2
    centre = hymas.shoot.evaluate(db, "center", seed=3, trials=60)
    assert centre["experiment"] == 3
    with pytest.raises(ValueError, match="needs"):
        hymas.shoot.evaluate(db, "rbf-paper", seed=3, trials=10)
    with pytest.raises(ValueError, match="learns nothing"):
        hymas.shoot.train(db, "center")
