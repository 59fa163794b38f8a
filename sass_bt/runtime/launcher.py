"""Start a whole run on this machine: the world here, one OS process per robot.

Every robot process gets its own process group, so stopping the run (or a test) can end
each of them and their children without touching anything else.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ..scenario.schema import Scenario
from ..sim.simulation import RunResult
from .world import WorldNode


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def new_run_id() -> str:
    return f"run-{uuid.uuid4().hex[:10]}"


@dataclasses.dataclass(frozen=True)
class Options:
    """What every process of a run loads the scenario with (passed on their command line)."""

    scenario: Path
    law: str | None = None
    seed: int | None = None
    planners: tuple[str, ...] = ()
    tree: str | None = None

    def args(self) -> list[str]:
        out = [str(self.scenario)]
        if self.law:
            out += ["--law", self.law]
        if self.seed is not None:
            out += ["--seed", str(self.seed)]
        for item in self.planners:
            out += ["--planner", item]
        if self.tree:
            out += ["--tree", self.tree]
        return out


def robot_command(
    options: Options,
    robot: int,
    *,
    run: str,
    connect: str,
    round_timeout: float,
    record_tree: bool = False,
) -> list[str]:
    """The command line of robot ``robot``'s process (``sass launch robot``)."""
    cmd = [sys.executable, "-m", "sass_bt.cli", "launch", "robot", *options.args()]
    cmd += ["--id", str(robot), "--run", run, "--connect", connect]
    cmd += ["--round-timeout", str(round_timeout)]
    if record_tree:
        cmd.append("--record-tree")
    return cmd


def spawn_robot(cmd: Sequence[str], *, log_path: Path | None = None) -> subprocess.Popen[bytes]:
    """Start one robot process in its own process group (stderr to ``log_path``)."""
    err: Any = subprocess.DEVNULL
    if log_path is not None:
        err = open(log_path, "ab")  # noqa: SIM115 - the child owns it
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    try:
        return subprocess.Popen(
            list(cmd), stdout=subprocess.DEVNULL, stderr=err, start_new_session=True, env=env
        )
    finally:
        if log_path is not None:
            err.close()


def stop_processes(procs: Sequence[subprocess.Popen[bytes]], *, grace: float = 5.0) -> None:
    """Wait for each process to exit; SIGTERM, then SIGKILL, its group if it does not."""
    deadline = time.monotonic() + grace
    for p in procs:
        try:
            p.wait(timeout=max(deadline - time.monotonic(), 0.05))
        except subprocess.TimeoutExpired:
            _signal_group(p, signal.SIGTERM)
    for p in procs:
        try:
            p.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            _signal_group(p, signal.SIGKILL)
            p.wait(timeout=5.0)


def _signal_group(p: subprocess.Popen[bytes], sig: signal.Signals) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(p.pid, sig)


class LocalRun:
    """A run on this machine: the world in this process, each robot a child process.

    ``kill`` and ``restart`` act on one robot's process, as a crash and a reboot would;
    :meth:`close` (or leaving the ``with`` block) ends every process the run started.
    """

    def __init__(
        self,
        scenario: Scenario,
        options: Options,
        *,
        run: str | None = None,
        round_timeout: float = 5.0,
        record_tree: bool = False,
        log_dir: Path | None = None,
        connect: Sequence[str] = (),
    ) -> None:
        self.scenario = scenario
        self.options = options
        self.run_id = run or new_run_id()
        self.endpoint = f"tcp/127.0.0.1:{free_port()}"
        self.round_timeout = round_timeout
        self.record_tree = record_tree
        self.log_dir = log_dir
        self.world = WorldNode(
            scenario,
            run=self.run_id,
            tree=options.tree,
            listen=[self.endpoint],
            connect=connect,
            round_timeout=round_timeout,
            record_tree=record_tree,
        )
        self.procs: dict[int, subprocess.Popen[bytes]] = {}
        self._dead: list[subprocess.Popen[bytes]] = []

    def spawn(self, robot: int) -> subprocess.Popen[bytes]:
        cmd = robot_command(
            self.options,
            robot,
            run=self.run_id,
            connect=self.endpoint,
            round_timeout=self.round_timeout,
            record_tree=self.record_tree,
        )
        log_path = None if self.log_dir is None else self.log_dir / f"robot-{robot}.log"
        proc = spawn_robot(cmd, log_path=log_path)
        self.procs[robot] = proc
        return proc

    def start(self) -> None:
        for rid in range(1, self.scenario.n_robots + 1):
            self.spawn(rid)

    def kill(self, robot: int, sig: signal.Signals = signal.SIGKILL) -> None:
        """Crash robot ``robot``'s process (``kill -9`` by default)."""
        proc = self.procs.pop(robot)
        _signal_group(proc, sig)
        proc.wait(timeout=10.0)
        self._dead.append(proc)

    def restart(self, robot: int) -> subprocess.Popen[bytes]:
        """A new process for robot ``robot``: it says hello and re-joins the run."""
        if robot in self.procs:
            self.kill(robot)
        return self.spawn(robot)

    def run(
        self,
        *,
        join_timeout: float = 120.0,
        on_tick: Callable[[LocalRun], None] | None = None,
    ) -> RunResult:
        self.start()
        return self.world.run(
            join_timeout=join_timeout,
            on_tick=None if on_tick is None else (lambda _world: on_tick(self)),
        )

    def close(self) -> None:
        stop_processes([*self.procs.values(), *self._dead])
        self.procs.clear()

    def __enter__(self) -> LocalRun:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_distributed(
    scenario: Scenario,
    options: Options,
    *,
    run: str | None = None,
    round_timeout: float = 5.0,
    join_timeout: float = 120.0,
    record_tree: bool = False,
    log_dir: Path | None = None,
) -> tuple[RunResult, WorldNode]:
    """Run ``scenario`` with the world in this process and one process per robot."""
    with LocalRun(
        scenario,
        options,
        run=run,
        round_timeout=round_timeout,
        record_tree=record_tree,
        log_dir=log_dir,
    ) as local:
        result = local.run(join_timeout=join_timeout)
    return result, local.world
