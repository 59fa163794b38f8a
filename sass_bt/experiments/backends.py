"""Where trials run: local worker processes, or a Dask distributed cluster.

A backend takes the trials still to run and hands each finished record to ``on_done`` in
the calling thread, in whatever order they finish; the runner stores them. Results do not
depend on the backend: a trial is a pure function of its scenario and seed.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import multiprocessing
import os
import signal
import threading
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from ..errors import SassError
from .trial import Trial, error_record, run_trial

OnDone = Callable[[dict[str, Any]], None]
BACKENDS = ("local", "dask")
DEFAULT_WORKERS = 2
WORKER_DIED = "the worker process died while running this trial"


class Backend(Protocol):
    name: str

    def run(self, trials: Sequence[Trial], on_done: OnDone) -> None:
        """Run every trial; call ``on_done(record)`` as each one finishes."""


def make_backend(name: str, *, workers: int | None = None, scheduler: str | None = None) -> Backend:
    count = DEFAULT_WORKERS if workers is None else workers
    if count < 1:
        raise SassError(f"--workers {count}: need at least one worker", fix="use --workers 2")
    if name == "local":
        if scheduler:
            raise SassError("--scheduler needs --backend dask", fix="add --backend dask")
        return LocalBackend(workers=count)
    if name == "dask":
        return DaskBackend(workers=count, scheduler=scheduler)
    from ..errors import did_you_mean

    raise SassError(f"unknown backend '{name}'", fix=did_you_mean(name, BACKENDS))


def _worker_init(parent: int) -> None:
    """Ctrl-C is the parent's to handle; a worker whose parent was killed exits."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch, args=(parent,), daemon=True).start()


def _watch(parent: int) -> None:
    while True:
        time.sleep(1.0)
        try:
            os.kill(parent, 0)
        except ProcessLookupError:
            os._exit(1)  # the run is gone: nobody would store this worker's results
        except PermissionError:
            pass


class LocalBackend:
    """A ``ProcessPoolExecutor`` of ``workers`` fresh processes.

    A trial that kills its worker (a segfault, ``os._exit``) breaks the pool; the trials
    that may have been running then are re-run one at a time, and the one that breaks a
    pool on its own is recorded as an error. The others are not lost.
    """

    name = "local"

    def __init__(self, *, workers: int = DEFAULT_WORKERS) -> None:
        self.workers = workers

    def run(self, trials: Sequence[Trial], on_done: OnDone) -> None:
        queue = list(trials)
        while queue:
            suspects, queue = self._pass(queue, on_done, self.workers)
            for trial in suspects:
                alone, rest = self._pass([trial], on_done, 1)
                if alone or rest:
                    on_done(error_record(trial, WORKER_DIED))

    def _pass(
        self, trials: list[Trial], on_done: OnDone, workers: int
    ) -> tuple[list[Trial], list[Trial]]:
        """Run ``trials``; on a broken pool return (maybe running, not started) trials."""
        context = _context()
        pool = cf.ProcessPoolExecutor(
            max_workers=min(workers, len(trials)),
            mp_context=context,
            initializer=_worker_init,
            initargs=(os.getpid(),),
        )
        futures = {pool.submit(run_trial, t): i for i, t in enumerate(trials)}
        done: set[int] = set()
        broken = False
        try:
            for fut in cf.as_completed(futures):
                exc = fut.exception()
                if isinstance(exc, cf.process.BrokenProcessPool):
                    broken = True
                    continue
                trial = trials[futures[fut]]
                if exc is not None:  # run_trial catches its own; this is e.g. pickling
                    record = error_record(trial, f"{type(exc).__name__}: {exc}".splitlines()[0])
                else:
                    record = fut.result()
                done.add(futures[fut])
                on_done(record)
        except BaseException:
            _stop(pool)
            raise
        if not broken:
            pool.shutdown(wait=True)
            return [], []
        _stop(pool)
        left = [t for i, t in enumerate(trials) if i not in done]
        # The pool hands out work in submission order, at most workers + 1 at a time.
        in_flight = workers + 1
        return left[:in_flight], left[in_flight:]


def warm_local() -> None:
    """Start the local backend's fork server now, so that its import of the simulator runs
    beside the loading of a suite (seconds for the paper's) rather than after it."""
    if _context().get_start_method() == "forkserver":
        from multiprocessing import forkserver

        forkserver.ensure_running()


def _context() -> multiprocessing.context.BaseContext:
    """Fresh interpreters for the workers: forked from a server that imported the
    simulator once (fast, and safe with threads in this process), or spawned."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(
            ["sass_bt.sim.simulation", "sass_bt.experiments.trial", "sass_bt.experiments.metrics"]
        )
        return context
    return multiprocessing.get_context("spawn")


def _stop(pool: cf.ProcessPoolExecutor) -> None:
    """Cancel what has not started and end the worker processes this pool started."""
    processes = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        if proc.is_alive():
            proc.terminate()
    for proc in processes:
        proc.join(timeout=5)


class DaskBackend:
    """Dask distributed: the scheduler at ``scheduler``, or a local cluster on 127.0.0.1."""

    name = "dask"

    def __init__(
        self,
        *,
        workers: int = DEFAULT_WORKERS,
        scheduler: str | None = None,
        connect_timeout: float = 20.0,
    ) -> None:
        self.workers = workers
        self.scheduler = scheduler
        self.connect_timeout = connect_timeout

    def run(self, trials: Sequence[Trial], on_done: OnDone) -> None:
        try:
            from dask.distributed import Client, LocalCluster, as_completed
        except ImportError:
            raise SassError(
                "the dask backend needs dask.distributed",
                fix='install it: pip install "dask[distributed]"',
            ) from None
        cluster = None
        try:
            if self.scheduler:
                client = Client(self.scheduler, timeout=f"{self.connect_timeout}s")
            else:
                cluster = LocalCluster(
                    host="127.0.0.1",
                    n_workers=self.workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # no dashboard, and its health endpoint on a free loopback port, not 8787
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.ERROR,
                )
                client = Client(cluster)
        except OSError as exc:
            if cluster is not None:
                cluster.close()
            raise SassError(
                f"cannot reach the Dask scheduler: {exc}",
                fix="check --scheduler tcp://host:port and that the scheduler runs",
            ) from None
        nonce = uuid.uuid4().hex[:8]
        by_key: dict[str, Trial] = {}
        futures = []
        try:
            for t in trials:
                key = f"sass-trial-{t.trial_id}-{nonce}"
                by_key[key] = t
                futures.append(client.submit(run_trial, t, key=key, pure=False))
            for fut in as_completed(futures):
                trial = by_key[str(fut.key)]
                try:
                    record = fut.result()
                except Exception as exc:  # e.g. KilledWorker: the trial's error, not ours
                    record = error_record(trial, f"{type(exc).__name__}: {exc}".splitlines()[0])
                fut.release()
                on_done(record)
        except BaseException:
            client.cancel(futures)
            raise
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
