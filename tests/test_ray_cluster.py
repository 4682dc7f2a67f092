"""The ray executor on a Ray cluster of four nodes on this machine (a head that runs no trials and
three one-CPU nodes, all on 127.0.0.1): trials spread over the nodes, a node killed mid-sweep and
the sweep completing, and every trial's record back in the driver's results directory, where
``clt show``, ``clt replay`` and ``clt report`` read it as after a local sweep."""

from __future__ import annotations

import re
import subprocess
import sys
import threading

import pytest

from harness import PROJECT_ROOT
from harness.config import load_config
from harness.experiment.ray_executor import import_ray
from harness.experiment.store import ResultStore
from harness.experiment.sweep import grid, run_sweep
from test_scheduler import kill_mid_sweep, parent_of
from test_sweep import RAY, small, stored

NODE = {"num_cpus": 1, "node_ip_address": "127.0.0.1", "object_store_memory": 80 * 2**20}
GRID = "grid: {maps: [low], tasks: [oak sign, lava], construals: [none, direct], seeds: [3]}"


def clt(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness", "--log-level", "WARNING", *args], capture_output=True,
                          text=True, cwd=PROJECT_ROOT, timeout=300)


pytestmark = RAY


@pytest.fixture(scope="module")
def cluster():
    import_ray(local=True)                 # every node's servers on 127.0.0.1 only
    from ray.cluster_utils import Cluster

    c = Cluster(initialize_head=True, enable_token_auth=False,
                head_node_args={**NODE, "num_cpus": 0, "include_dashboard": False})
    nodes = [c.add_node(**NODE) for _ in range(3)]
    yield c, nodes
    c.shutdown()


def raylet_pid(node) -> int:
    from ray._private import ray_constants

    return node.all_processes[ray_constants.PROCESS_TYPE_RAYLET][0].process.pid


def node_running(pid: int, nodes: list):
    """The cluster node whose raylet ``pid`` descends from, or None."""
    raylets = {raylet_pid(n): n for n in nodes}
    while pid > 1:
        if pid in raylets:
            return raylets[pid]
        pid = parent_of(pid)
    return None


@pytest.fixture(scope="module")
def swept(cluster, tmp_path_factory):
    """A sweep on the cluster, one of whose nodes is killed (with the worker on it) once a trial is stored."""
    c, nodes = cluster
    tmp = tmp_path_factory.mktemp("cluster")
    cfg = load_config(small(tmp, GRID, f"experiment: {{ray_address: '{c.address}', record: trials}}"))
    out = tmp / "out"
    result: dict = {}
    sweep = threading.Thread(target=lambda: result.update(s=run_sweep(cfg, out, workers=2, executor="ray")),
                             daemon=True)
    sweep.start()

    def kill_node(mocks: list[int]):
        busy = [n for n in (node_running(pid, nodes) for pid in mocks) if n is not None]
        if busy:
            c.remove_node(busy[0], allow_graceful=False)     # its raylet, and with it the worker and its mock
        return busy[0] if busy else None

    killed = kill_mid_sweep(out, sweep, 1, kill_node)
    sweep.join(600)
    assert killed is not None and not sweep.is_alive()
    return cfg, out, result["s"], killed


def test_trials_spread_over_the_nodes_and_a_killed_node_does_not_stop_the_sweep(swept):
    cfg, out, summary, killed = swept
    total = len(grid(cfg))
    assert summary.done == total and summary.errors == 0
    rows = stored(out)
    assert len(rows) == total and all(v[0] == "done" for v in rows.values())
    assert max(v[1] for v in rows.values()) == 2                # the killed node's trial ran again elsewhere
    assert len(summary.nodes) >= 2 and sum(summary.nodes.values()) == total


def test_every_record_comes_back_to_the_driver_for_show_replay_and_report(swept):
    _, out, _, _ = swept
    with ResultStore(out, readonly=True) as store:
        rows = {(r["task"], r["construal"]): r for r in store.rows()}
    records = sorted((out / r["record"]) for r in rows.values())
    assert sorted((out / "records").iterdir()) == records and all(p.stat().st_size > 0 for p in records)
    failed = next(r for r in rows.values() if r["result"] == "failure")
    shown = clt("show", str(out / failed["record"]))
    assert shown.returncode == 0, shown.stderr
    assert "run 1: plan" in shown.stdout and failed["task"] in shown.stdout
    replayed = clt("replay", str(out / rows[("oak sign", "none")]["record"]))
    assert replayed.returncode == 0, replayed.stdout + replayed.stderr
    assert re.search(r"summary: (\d+) mission\(s\) replayed, \1 identical, 0 diverged", replayed.stdout)
    report = clt("report", str(out))
    assert report.returncode == 0, report.stderr
    text = (out / "report" / "report.md").read_text(encoding="utf-8")
    links = re.findall(r"^- \[small: (.*?)\]\((failed/[^)]+\.png)\)$", text, flags=re.M)
    assert sorted(what for what, _ in links) == sorted(f"{r['task']} / {r['construal']} / low / seed 3"
                                                       for r in rows.values() if r["result"] == "failure")
    assert all((out / "report" / link).read_bytes()[:4] == b"\x89PNG" for _, link in links)
