"""Sweeps on a Dask cluster: ``drina bench --dask ADDRESS`` and ``drina reproduce --dask ADDRESS``.

The runs go to a Dask distributed scheduler (the ``[dask]`` extra,
``pip install 'drina[dask]'``); each is one Dask task, and each task still
plans in a process of its own on its worker (:func:`drina.bench.runner.run_child`
for the bench, started with ``subprocess``: Dask's workers are daemonic), so
peak memory is measured and the time limit is a hard kill as in a local run.
Results stream back as the runs finish (:func:`stream`).

Faults: when a worker dies while it runs a task, the scheduler gives the task
to another worker.  drina allows that once: every attempt first records its
worker in a Dask ``Variable`` named after the run, and a third attempt does
not run but reports the run as crashed (so does the scheduler's
``KilledWorker``, when its ``allowed-failures`` setting is 0 or 1).  Either
way the sweep goes on and ends with one row per run.
"""

from __future__ import annotations

import asyncio
import os
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from drina.errors import InputError

#: The environment variable that gives the scheduler's address when ``--dask`` is not given.
DASK_ENV = "DRINA_DASK"
#: Seconds to wait for the scheduler to answer before giving up (exit code 2).
CONNECT_TIMEOUT = 10.0
#: Attempts per run: the first, and one retry when a worker died during it.
MAX_ATTEMPTS = 2


def dask_address(option: str | None) -> str | None:
    """The scheduler's address: ``--dask``'s value, else ``$DRINA_DASK``; None (a local run) when both are empty."""
    address = option if option is not None else os.environ.get(DASK_ENV, "")
    return address.strip() or None


def connect(address: str) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``, its workers checked; :class:`InputError` if not."""
    try:
        import distributed
    except ImportError:
        raise InputError("needs the [dask] extra: pip install 'drina[dask]'", field="--dask") from None
    try:
        kind = asyncio.run(asyncio.wait_for(_identity(address), CONNECT_TIMEOUT + 1.0))
    except Exception as exc:  # refused, timed out, an unparsable address, not Dask at all: one line, exit code 2
        why = f"no answer within {CONNECT_TIMEOUT:g} s" if isinstance(exc, TimeoutError) else _one_line(exc)
        raise InputError(f"cannot reach the Dask scheduler at {address!r}: {why}", field="--dask") from None
    if kind != "Scheduler":
        raise InputError(f"{address!r} is a Dask {kind}, not a scheduler", field="--dask")
    try:
        client = distributed.Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except Exception as exc:
        raise InputError(f"cannot connect to the Dask scheduler at {address!r}: {_one_line(exc)}", field="--dask") from None
    try:
        client.run(worker_info)
    except Exception as exc:  # a worker without drina would fail every run
        client.close()
        raise InputError(f"a worker of the Dask scheduler at {address!r} cannot run drina: {_one_line(exc)}",
                         field="--dask") from None
    return client


@contextmanager
def open_cluster(option: str | None) -> Iterator[Any]:
    """A client of the scheduler that ``--dask``/``$DRINA_DASK`` names (closed at the end), or None for a local run."""
    address = dask_address(option)
    if address is None:
        yield None
        return
    client = connect(address)
    try:
        yield client
    finally:
        client.close()


async def _identity(address: str) -> str:
    """The type of the Dask server at ``address`` ("Scheduler", "Worker", ...), asked before a Client exists.

    (A ``distributed.Client`` that fails to connect takes another 20 s to give up
    when it is collected, with a traceback; this probe fails fast and quietly.)
    """
    from distributed.core import rpc

    remote = rpc(address, timeout=CONNECT_TIMEOUT)
    try:
        answer = await remote.identity()
    finally:
        await remote.close_rpc()
    return str(answer.get("type", "?")) if isinstance(answer, dict) else "?"


def worker_info() -> dict[str, str]:
    """What a worker runs (called on every worker by :func:`connect`: it fails where drina does not import)."""
    import platform
    import sys

    import drina

    return {"drina": drina.__version__, "python": platform.python_version(), "executable": sys.executable}


def describe(client: Any) -> dict[str, Any]:
    """The scheduler's address and its workers now: address, worker count, threads in all."""
    workers = client.scheduler_info().get("workers", {})
    return {"scheduler": client.scheduler.address, "workers": len(workers),
            "threads": sum(int(w.get("nthreads", 0)) for w in workers.values())}


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text[:300]


# ------------------------------------------------------------------ streaming tasks
@dataclass
class Finished:
    """One task's end: the function's value, or why there is none."""

    index: int
    value: Any = None
    #: the address of the worker that ran it (of the last one that tried, for a crash)
    worker: str = ""
    #: False when the task raised or its workers died; ``error`` then says why
    ok: bool = True
    #: True when the run's workers died (the run is a crash), False when the task itself raised
    crashed: bool = False
    error: str = ""
    #: the workers that died during earlier attempts of this run
    died: tuple[str, ...] = ()

    def retry_note(self) -> str:
        """A line for the run's message when a worker died during an earlier attempt ("" otherwise)."""
        if not self.died or not self.ok:
            return ""
        return f"retried on Dask worker {self.worker}: worker {', '.join(self.died)} died during the run"


def attempt(fn: Callable[..., Any], name: str, args: tuple[Any, ...]) -> dict[str, Any]:
    """On a worker: record this attempt of run ``name``, then run ``fn(*args)``, unless two attempts died already."""
    from distributed import Variable, get_client, get_worker

    me = get_worker().address
    record = Variable(name, client=get_client())
    try:
        before = list(record.get(timeout=0.001))
    except TimeoutError:  # no earlier attempt
        before = []
    if len(before) >= MAX_ATTEMPTS:
        return {"gave_up": True, "died": before, "worker": me}
    record.set([*before, me])
    try:
        value = fn(*args)
    finally:  # not reached when this worker dies: then the record stays for the next attempt
        record.delete()
    return {"value": value, "worker": me, "died": before}


def stream(client: Any, fn: Callable[..., Any], calls: Sequence[tuple[Any, ...]]) -> Iterator[Finished]:
    """Run ``fn(*args)`` for every ``args`` of ``calls`` on the cluster; yield each as it finishes.

    ``fn`` and its arguments must be importable or picklable on the workers.
    Every call ends in exactly one :class:`Finished`, in the order they finish.
    """
    from distributed import Variable, as_completed

    tag = uuid.uuid4().hex[:12]
    names = [f"drina-{tag}-{i}" for i in range(len(calls))]
    futures = {client.submit(attempt, fn, name, tuple(args), key=name, pure=False): i
               for i, (name, args) in enumerate(zip(names, calls))}
    try:
        for fut in as_completed(list(futures), loop=client.loop):
            i = futures.pop(fut)
            fin = _finished(i, fut)
            fut.release()
            if fin.crashed:  # the attempts' record of a run that did not end by itself
                Variable(names[i], client=client).delete()
            yield fin
    finally:
        for fut in futures:  # the caller stopped early (an error, Ctrl-C): cancel the rest
            fut.cancel()


def _finished(i: int, fut: Any) -> Finished:
    from distributed import KilledWorker

    if fut.status == "finished":
        out = fut.result()
        died = tuple(out.get("died", ()))
        if out.get("gave_up"):
            return Finished(i, worker=died[-1] if died else out["worker"], ok=False, crashed=True, died=died,
                            error=f"crash: the Dask worker died during the run {len(died)} times ({', '.join(died)})")
        return Finished(i, out["value"], out["worker"], died=died)
    exc = fut.exception() if fut.status == "error" else None
    if isinstance(exc, KilledWorker):
        last = getattr(exc.last_worker, "address", str(exc.last_worker))
        return Finished(i, worker=last, ok=False, crashed=True,
                        error=f"crash: the Dask worker died during the run ({exc.allowed_failures + 1} attempts, "
                        f"the last on {last})")
    if exc is None:  # cancelled: the scheduler was lost (or cancelled it)
        return Finished(i, ok=False, error=f"the Dask task was {fut.status} (the scheduler was lost, or it cancelled "
                        "the task): the run did not end")
    return Finished(i, ok=False, error=f"{type(exc).__name__} on the cluster: {_one_line(exc)}")


# ------------------------------------------------------------------ drina bench on the cluster
def portable(task: Any) -> Any:
    """The task with a scenario file's absolute path (workers share the files, not the working directory)."""
    path = Path(task.scenario)
    if path.is_file():
        return replace(task, scenario=str(path.resolve()))
    return task


def run_bench_dask(
    bench: Any,
    client: Any,
    *,
    on_run: Callable[[int, int, dict[str, Any]], None] | None = None,
    run: Callable[[Any], Any] | None = None,
) -> list[dict[str, Any]]:
    """:func:`drina.bench.runner.run_bench` on the cluster: one Dask task per run, rows in the local run's order.

    ``run`` (default :func:`~drina.bench.runner.run_child`) turns a task into an
    :class:`~drina.bench.runner.Outcome` on the worker.
    """
    from drina.bench.runner import lower_bounds, run_child

    bounds = lower_bounds(bench)
    tasks = bench.tasks()
    rows: list[dict[str, Any] | None] = [None] * len(tasks)
    calls = [(portable(task),) for task, _ in tasks]
    for done, fin in enumerate(stream(client, run or run_child, calls), 1):
        task, spec = tasks[fin.index]
        row = bench_row(task, spec, fin, bounds[task.scenario], bench.labels.get(task.scenario, ""))
        rows[fin.index] = row
        if on_run is not None:
            on_run(done, len(tasks), row)
    return [r for r in rows if r is not None]


def bench_row(task: Any, spec: Any, fin: Finished, lower_bound: float, label: str) -> dict[str, Any]:
    """The run's CSV row from how its task ended on the cluster (``worker`` filled in)."""
    from drina.bench.runner import Outcome, row_of

    if fin.ok:
        row = row_of(task, spec, fin.value, lower_bound, label)
        note = fin.retry_note()
        if note:
            row["message"] = "; ".join(m for m in (row.get("message"), note) if m)
    else:
        row = row_of(task, spec, Outcome(None, False, 0.0, 0), lower_bound, label)
        row.update(status="crash" if fin.crashed else "error", message=fin.error,
                   time_s="", wall_s="", peak_rss_mb="", plan_mem_mb="")
    row["worker"] = fin.worker
    return row
