"""``drina bench`` and ``drina reproduce`` on a Dask LocalCluster of two worker processes: rows, files, faults, bad input."""

from __future__ import annotations

import csv
import functools
import json
import logging
import os
import signal
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from distributed import Client, LocalCluster

from drina.bench import cluster as dask_side
from drina.bench.report import read_csv
from drina.bench.runner import RUN_FIELDS, BenchPlan, Task, run_child
from drina.bench.specs import parse_spec
from drina.cli import EXIT_BAD_INPUT, main
from drina.reproduce import CSV_COLUMNS, run_all, run_on_cluster

BENCH = ["bench", "open-space", "--planners", "fast", "--time-limit", "10", "-q"]
#: Columns that are the same in every run of the fast engine on one scenario, wherever it runs.
SAME = ("scenario", "planner", "family", "name", "options", "status", "solved", "expansions", "generated",
        "module_travel", "paper_g", "path_states", "solution_length", "verified", "lower_bound", "travel_ratio")


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    # the compiled kernels into numba's disk cache first: on a fresh install the workers' first runs would
    # compile them at once, slowly, and be killed at their limit (as a user is told to plan once per host)
    from drina.search.fast import warm_up

    warm_up()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as lc, Client(lc, set_as_default=False) as c:
        c.wait_for_workers(2, timeout=120)
        yield c


def _workers(client: Client) -> set[str]:
    return set(client.scheduler_info()["workers"])


def test_bench_on_two_workers_gives_the_local_rows_and_the_worker(client: Client, tmp_path: Path) -> None:
    address = client.scheduler.address
    assert main([*BENCH, "--reps", "2", "--out", str(tmp_path / "dask"), "--dask", address]) == 0
    assert main([*BENCH, "--reps", "1", "--out", str(tmp_path / "local")]) == 0
    remote, local = read_csv(tmp_path / "dask" / "results.csv"), read_csv(tmp_path / "local" / "results.csv")
    assert tuple(remote[0]) == tuple(local[0]) == RUN_FIELDS
    assert [r["rep"] for r in remote] == ["0", "1"]
    assert local[0]["worker"] == "" and local[0]["status"] == "solved"
    for r in remote:
        assert {k: r[k] for k in SAME} == {k: local[0][k] for k in SAME}
        assert float(r["peak_rss_mb"]) > 5 and float(r["time_s"]) > 0
    assert {r["worker"] for r in remote} == _workers(client)  # one run on each worker
    meta = json.loads((tmp_path / "dask" / "meta.json").read_text())
    assert meta["dask"]["scheduler"] == address and meta["dask"]["workers"] == 2
    assert f"--dask {address}" in meta["command"]


def test_reproduce_on_the_cluster_from_the_environment(client: Client, tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(dask_side.DASK_ENV, client.scheduler.address)
    out = tmp_path / "dask"
    argv = ["reproduce", "--out", str(out), "--cases", "paper-fig6-n2", "--methods", "drina,baseline"]
    assert main(argv) == 0
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert [(r["case"], r["method"], r["status"], r["valid"]) for r in rows] == [
        ("paper-fig6-n2", "drina", "solved", "true"), ("paper-fig6-n2", "baseline", "solved", "true")]
    assert {r["worker"] for r in rows} <= _workers(client) and all(r["worker"] for r in rows)
    for r in rows:
        assert (out / r["figure"]).stat().st_size > 1000
    local = run_all(["paper-fig6-n2"], tmp_path / "local", methods=("drina", "baseline"), jobs=1, figures=False)
    for r in local:  # the same plans as a local run
        here = json.loads((tmp_path / "local" / r.plan).read_text())
        there = json.loads((out / r.plan).read_text())
        assert r.worker == "" and here["states"] == there["states"]


def kill_worker_once(marker: Path, task: Task) -> Any:
    """A run whose first attempt, anywhere, kills the worker process that runs it."""
    if not marker.exists():
        marker.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return run_child(task)


def kill_worker_always(task: Task) -> Any:
    """A run that kills every worker that tries it."""
    os.kill(os.getpid(), signal.SIGKILL)


def _bench(reps: int) -> BenchPlan:
    return BenchPlan(["open-space"], [parse_spec("fast")], reps=reps, time_limit=10.0)


def _variables(client: Client, settle: float = 10.0) -> list[str]:
    """The Dask Variables left on the scheduler, once a deletion sent (Variable.delete does not wait) has landed."""
    import time

    deadline = time.monotonic() + settle
    while True:
        left = client.run_on_scheduler(lambda dask_scheduler: list(dask_scheduler.extensions["variables"].variables))
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.1)


def test_a_run_whose_worker_dies_is_retried_once_elsewhere(client: Client, tmp_path: Path) -> None:
    seen: list[tuple[int, int]] = []
    run = functools.partial(kill_worker_once, tmp_path / "killed")
    rows = dask_side.run_bench_dask(_bench(2), client, run=run, on_run=lambda i, n, row: seen.append((i, n)))
    assert seen == [(1, 2), (2, 2)]
    assert [(r["rep"], r["status"]) for r in rows] == [(0, "solved"), (1, "solved")]
    retried = [r for r in rows if "retried" in r["message"]]
    assert len(retried) == 1 and "died during the run" in retried[0]["message"]
    assert all(r["worker"].startswith("tcp://") for r in rows)
    assert _variables(client) == []


def test_a_run_that_kills_every_worker_is_a_crash_and_the_sweep_ends(client: Client) -> None:
    rows = dask_side.run_bench_dask(_bench(1), client, run=kill_worker_always)
    assert len(rows) == 1
    r = rows[0]
    assert (r["status"], r["solved"]) == ("crash", False)
    assert "died during the run 2 times" in r["message"] and r["worker"].startswith("tcp://")
    assert _variables(client) == []
    client.wait_for_workers(2, timeout=120)  # the nanny restarts the killed workers


def kill_worker_always_job(*args: Any) -> Any:
    """A reproduce job that kills every worker that tries it."""
    os.kill(os.getpid(), signal.SIGKILL)


def test_a_reproduce_job_that_kills_every_worker_gives_crash_rows(client: Client, tmp_path: Path) -> None:
    todo = [("paper-fig6-n2", ("baseline", "baseline-energy"))]
    results = list(run_on_cluster(client, todo, tmp_path, None, False, job=kill_worker_always_job))
    assert [(r.case, r.method, r.status, r.solved) for r in results] == [
        ("paper-fig6-n2", "baseline", "crash", False), ("paper-fig6-n2", "baseline-energy", "crash", False)]
    assert all("died during the run 2 times" in r.message and r.worker.startswith("tcp://") for r in results)
    client.wait_for_workers(2, timeout=120)


def test_a_scenario_file_goes_to_the_workers_as_its_absolute_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "case.yaml").write_text("x")
    monkeypatch.chdir(tmp_path)
    assert dask_side.portable(Task("case.yaml", "fast", 0, 1, 1.0)).scenario == str(tmp_path.resolve() / "case.yaml")
    assert dask_side.portable(Task("open-space", "fast", 0, 1, 1.0)).scenario == "open-space"  # a shipped name


class _Erred:
    """A future that ended with ``exc``, as ``as_completed`` hands it over."""

    status = "error"

    def __init__(self, exc: BaseException) -> None:
        self._exc = exc

    def exception(self) -> BaseException:
        return self._exc


def test_the_schedulers_killed_worker_is_a_crash_and_other_errors_are_errors() -> None:
    from distributed import KilledWorker

    last = type("WorkerState", (), {"address": "tcp://10.0.0.7:40331"})()
    fin = dask_side._finished(3, _Erred(KilledWorker("drina-x-3", last, 1)))
    assert (fin.index, fin.ok, fin.crashed, fin.worker) == (3, False, True, "tcp://10.0.0.7:40331")
    assert "2 attempts" in fin.error and fin.error.startswith("crash:")
    row = dask_side.bench_row(Task("open-space", "fast", 0, 1, 10.0), parse_spec("fast"), fin, 100.0, "open-space")
    assert (row["status"], row["solved"], row["worker"], row["time_s"]) == ("crash", False, "tcp://10.0.0.7:40331", "")
    fin = dask_side._finished(0, _Erred(ModuleNotFoundError("No module named 'drina'")))
    assert (fin.ok, fin.crashed) == (False, False) and "No module named" in fin.error
    row = dask_side.bench_row(Task("open-space", "fast", 0, 1, 10.0), parse_spec("fast"), fin, 100.0, "open-space")
    assert row["status"] == "error" and row["worker"] == ""
    lost = _Erred(RuntimeError("never read"))
    lost.status = "cancelled"  # the scheduler was lost
    fin = dask_side._finished(1, lost)
    assert (fin.ok, fin.crashed) == (False, False) and "cancelled" in fin.error and "scheduler" in fin.error


def test_address_from_the_option_or_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(dask_side.DASK_ENV, "tcp://10.0.0.5:8786")
    assert dask_side.dask_address(None) == "tcp://10.0.0.5:8786"
    assert dask_side.dask_address("tcp://a:1") == "tcp://a:1"
    assert dask_side.dask_address("") is None  # --dask '' runs locally whatever the environment says
    monkeypatch.delenv(dask_side.DASK_ENV)
    assert dask_side.dask_address(None) is None


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:9", "not an address::", "foo://host:1", "WORKER"])
@pytest.mark.parametrize("command", ["bench", "reproduce"])
def test_no_scheduler_is_one_line_and_exit_2(address: str, command: str, client: Client, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    monkeypatch.setattr(dask_side, "CONNECT_TIMEOUT", 1.0)
    if address == "WORKER":
        address = sorted(_workers(client))[0]
    argv = [*BENCH] if command == "bench" else ["reproduce", "--cases", "paper-fig6-n2"]
    assert main([*argv, "--out", str(tmp_path / "o"), "--dask", address]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("drina: error: --dask: ") and address in err
    assert not (tmp_path / "o").exists()


def test_without_the_extra_it_is_one_line_and_exit_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                    capsys: pytest.CaptureFixture) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed raises ImportError
    assert main([*BENCH, "--out", str(tmp_path / "o"), "--dask", "tcp://127.0.0.1:8786"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'drina[dask]'" in err
