"""hymas.ray on a real Ray cluster of two nodes on this machine (127.0.0.2 and 127.0.0.3,
one CPU each, ray.cluster_utils.Cluster; never a bare `ray stop`, which ends every Ray
process of the machine): a series split over the nodes is the one machine's, byte for
byte, with parts on both nodes."""

import os

import pytest

import hymas
from clitool import cli_text

# Under CI a missing Ray is a failure, not a skip.
ray = __import__("ray") if os.environ.get("CI") else pytest.importorskip("ray")
import hymas.ray  # noqa: E402


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    from ray.cluster_utils import Cluster

    # Ray's own folder for sessions, sockets and logs, the test's rather than /tmp/ray
    # (RAY_TMPDIR also moves the file naming the current cluster).
    temp = str(tmp_path_factory.mktemp("ray"))
    saved = os.environ.get("RAY_TMPDIR")
    os.environ["RAY_TMPDIR"] = temp
    os.makedirs(os.path.join(temp, "ray"), exist_ok=True)
    cluster = Cluster(
        initialize_head=True,
        head_node_args={"num_cpus": 1, "node_ip_address": "127.0.0.2", "include_dashboard": False, "temp_dir": temp},
    )
    cluster.add_node(num_cpus=1, node_ip_address="127.0.0.3")
    ray.init(address=cluster.address, _node_ip_address="127.0.0.2")
    try:
        yield cluster
    finally:
        ray.shutdown()
        cluster.shutdown()
        if saved is None:
            os.environ.pop("RAY_TMPDIR", None)
        else:
            os.environ["RAY_TMPDIR"] = saved


def test_a_series_over_two_nodes_is_the_one_machines(cluster):
    text, nodes = hymas.ray.series_json(8, "hymas", "simple", seed=7, minutes=0.5, parts=4)
    assert len(set(nodes)) == 2, f"the parts ran on {nodes}"
    one = cli_text("match", "--series", "8", "--seed", "7", "--minutes", "0.5", "--json")
    assert text + "\n" == one
    report = hymas.ray.series(8, "hymas", "simple", seed=7, minutes=0.5, parts=3)
    assert report["by_match"]["seed"].tolist() == list(range(7, 15))
    with pytest.raises(ValueError, match="splits into 1 to 8 parts"):
        hymas.ray.series(8, parts=9)


def test_a_grid_over_two_nodes_is_the_one_machines(cluster, tmp_path):
    grid = tmp_path / "grid.toml"
    grid.write_text('matches = 2\nminutes = 0.2\nseeds = [1, 5]\n[settings]\n"team.switching_bonus" = [0.0, 1.0]\n')
    text, nodes = hymas.ray.sweep_json(grid, parts=4)
    assert len(set(nodes)) == 2, f"the parts ran on {nodes}"
    assert text + "\n" == cli_text("sweep", "run", "--grid", str(grid), "--json")
    rows = hymas.ray.sweep(grid, parts=2)["rows"]
    assert [row["seed"] for row in rows] == [1, 5, 1, 5]
    bad = tmp_path / "bad.toml"
    bad.write_text('matches = 2\n[settings]\n"team.nope" = [1]\n')
    with pytest.raises(ValueError, match="team.nope"):
        hymas.ray.sweep(bad)
