"""The world: robot state as arrays, tasks and their release rules, execution and energy.

The world owns the physics and the books; robots only read it through their
:class:`~sass_bt.sim.robot.RobotInterface` and act on it through commands.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any

import numpy as np

from .. import geometry
from ..scenario.schema import Scenario, TaskSpec


class TaskStatus(enum.Enum):
    PENDING = "pending"
    ACTIVE = "active"
    DONE = "done"


@dataclasses.dataclass
class TaskState:
    spec: TaskSpec
    status: TaskStatus = TaskStatus.PENDING
    released_at: int | None = None
    formed_ticks: int = 0
    completed_at: int | None = None
    first_formed_at: int | None = None


@dataclasses.dataclass
class Ledger:
    """Energy books per robot: every percent that leaves a battery is written here."""

    move: np.ndarray
    idle: np.ndarray
    """Standing still without a goal (waiting for a task, deliberating, standing by)."""
    comm: np.ndarray
    distance: np.ndarray
    comm_rounds: np.ndarray
    charged: np.ndarray
    held: np.ndarray
    """Standing still short of the goal: held by routing (the paper's "non-moving status")."""
    performing: np.ndarray
    """Seated on the goal, performing the task (``energy.performing`` a tick)."""
    held_ticks: np.ndarray
    """Ticks held still short of the goal: the authors' conflict measure."""

    @classmethod
    def zeros(cls, n: int) -> Ledger:
        return cls(
            move=np.zeros(n),
            idle=np.zeros(n),
            comm=np.zeros(n),
            distance=np.zeros(n),
            comm_rounds=np.zeros(n, dtype=np.int64),
            charged=np.zeros(n),
            held=np.zeros(n),
            performing=np.zeros(n),
            held_ticks=np.zeros(n, dtype=np.int64),
        )


class World:
    """Robot arrays (index ``k`` is robot id ``k + 1``), tasks, the clock and the books."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        n = scenario.n_robots
        self.n = n
        self.ids = np.arange(1, n + 1)
        self.position = scenario.positions.astype(float).copy()
        self.battery = scenario.batteries.astype(float).copy()
        self.initial_battery = self.battery.copy()
        self.radius = scenario.radius.astype(float).copy()
        self.step_length = scenario.step.astype(float).copy()
        self.comm_range = np.full(n, scenario.comm.range)
        self.capabilities = scenario.capabilities
        self.alive = np.ones(n, dtype=bool)
        self.died_at = np.full(n, -1, dtype=np.int64)
        self.tasks = {t.id: TaskState(t) for t in scenario.tasks}
        self.tick = 0
        self.ledger = Ledger.zeros(n)
        self.costs = scenario.energy
        self.last_step = np.zeros((n, 2))
        self.safety_holds = 0
        self.goal = np.full((n, 2), np.nan)
        self.assigned = np.zeros(n, dtype=np.int64)  # task id per robot, 0 = none
        self.stalled = np.zeros(n, dtype=np.int64)  # ticks held still short of the goal
        self.charging = np.zeros(n, dtype=bool)  # asked to charge this tick
        self.seated = np.zeros(n, dtype=bool)  # on the vertex of a task it completed
        self._failures = {(f.tick, f.robot - 1) for f in scenario.failures}

    # ------------------------------------------------------------------ tasks

    def active_tasks(self) -> list[TaskState]:
        return [t for t in self.tasks.values() if t.status is TaskStatus.ACTIVE]

    def release_tasks(self) -> bool:
        """Release the tasks due at this tick; True if anything changed."""
        changed = False
        for t in self.tasks.values():
            if t.status is not TaskStatus.PENDING:
                continue
            spec = t.spec
            due = spec.release_tick is not None and self.tick >= spec.release_tick
            if spec.release_after is not None:
                due = self.tasks[spec.release_after].status is TaskStatus.DONE and (
                    spec.release_tick is None or self.tick >= spec.release_tick
                )
            if due:
                t.status = TaskStatus.ACTIVE
                t.released_at = self.tick
                changed = True
        return changed

    def mission_done(self) -> bool:
        return all(t.status is TaskStatus.DONE for t in self.tasks.values())

    def advance_tasks(self, tol: float = 1e-6) -> bool:
        """Run the timer of every task whose formation is complete; True if one finished."""
        active = self.active_tasks()
        if not active:
            return False
        if self.n > _FEW_ROBOTS:
            return self._advance(active, tol)
        finished = False
        assigned, alive = self.assigned.tolist(), self.alive.tolist()
        position, goal = self.position.tolist(), self.goal.tolist()
        for t in active:
            task = t.spec.id
            members = [k for k, a in enumerate(assigned) if a == task and alive[k]]
            if len(members) < t.spec.min_robots:
                continue
            # The norm of each row of position − goal, as in _advance: sqrt(x*x + y*y).
            if not all(_near(position[k], goal[k], tol) for k in members):
                continue
            finished |= self._form(t, members)
            for k in members if t.status is TaskStatus.DONE else ():
                assigned[k] = 0
        return finished

    def _advance(self, active: list[TaskState], tol: float) -> bool:
        """:meth:`advance_tasks` on arrays (for many robots)."""
        finished = False
        for t in active:
            members = np.flatnonzero((self.assigned == t.spec.id) & self.alive)
            if len(members) < t.spec.min_robots:
                continue
            at_goal = np.linalg.norm(self.position[members] - self.goal[members], axis=1)
            if not np.all(at_goal < tol):
                continue
            finished |= self._form(t, members)
        return finished

    def _form(self, t: TaskState, members: Any) -> bool:
        """One more tick of a complete formation; True if that finished the task."""
        if t.first_formed_at is None:
            t.first_formed_at = self.tick
        t.formed_ticks += 1
        if t.formed_ticks < t.spec.duration:
            return False
        t.status = TaskStatus.DONE
        t.completed_at = self.tick
        self.assigned[members] = 0
        self.goal[members] = np.nan
        self.seated[members] = True
        return True

    # ------------------------------------------------------------------ energy

    def _spend(self, k: int, amount: float, book: np.ndarray) -> float:
        paid = min(amount, self.battery[k])
        self.battery[k] -= paid
        book[k] += paid
        if self.battery[k] <= 0.0 and self.alive[k]:
            self.battery[k] = 0.0
            self.kill(k)
        return paid

    def _spend_all(self, idx: np.ndarray, amount: Any, book: np.ndarray) -> None:
        """:meth:`_spend` for live robots ``idx`` (distinct), ``amount`` each or one for all."""
        if len(idx) == 0:
            return
        paid = np.minimum(amount, self.battery[idx])
        self.battery[idx] -= paid
        book[idx] += paid
        for k in idx[self.battery[idx] <= 0.0].tolist():
            self.battery[k] = 0.0
            self.kill(k)

    def charge_comm(self, idx: np.ndarray, rounds: np.ndarray) -> None:
        """Charge communication rounds to robots ``idx`` (0.01 % a round by default)."""
        cost = self.costs.comm_round
        idx, rounds = np.asarray(idx), np.asarray(rounds)
        if not _distinct(idx):  # a robot twice: it pays in turn
            for k, r in zip(idx.tolist(), rounds.tolist(), strict=True):
                if r <= 0 or not self.alive[k]:
                    continue
                self.ledger.comm_rounds[k] += r
                self._spend(k, cost * r, self.ledger.comm)
            return
        pay = (rounds > 0) & self.alive[idx]
        idx, rounds = idx[pay], rounds[pay]
        self.ledger.comm_rounds[idx] += rounds
        self._spend_all(idx, cost * rounds.astype(float), self.ledger.comm)

    def kill(self, k: int) -> None:
        self.alive[k] = False
        self.died_at[k] = self.tick

    def apply_failures(self) -> bool:
        hit = [k for (t, k) in self._failures if t == self.tick and self.alive[k]]
        for k in hit:
            self.kill(k)
        return bool(hit)

    # ------------------------------------------------------------------ execution

    def short_of_goal(self, tol: float = 1e-6) -> np.ndarray:
        """Which robots have a goal they do not stand on (farther than ``tol``)."""
        has_goal = ~np.isnan(self.goal[:, 0])
        return has_goal & (np.linalg.norm(self.position - np.nan_to_num(self.goal), axis=1) > tol)

    def execute(self, commands: np.ndarray) -> np.ndarray:
        """Apply every robot's commanded step after the safety guard; charge move/idle.

        The guard is the safety need acting below every plan: a step that would bring two
        discs into contact is replaced by a stop. Returns the executed steps.
        """
        if commands.dtype == np.float64 and _goals_whole(self.goal):
            return self._execute_lean(commands)
        return self._execute_arrays(commands)

    def _execute_arrays(self, commands: np.ndarray) -> np.ndarray:
        """:meth:`execute` on arrays (for many robots)."""
        steps = np.where(self.alive[:, None], commands, 0.0)
        lengths = np.linalg.norm(steps, axis=1)
        too_long = lengths > self.step_length + 1e-9
        if np.any(too_long):
            steps[too_long] *= (self.step_length[too_long] / lengths[too_long])[:, None]
        steps, held = geometry.resolve_safety(self.position, steps, self.radius)
        self.safety_holds += int(np.count_nonzero(held))
        self.position += steps
        dist = np.linalg.norm(steps, axis=1)
        self.ledger.distance += dist
        moving = dist > 0
        has_goal = ~np.isnan(self.goal[:, 0])
        off_goal = self.short_of_goal()
        return self._settle(steps, dist, moving, off_goal, has_goal)

    def _execute_lean(self, commands: np.ndarray) -> np.ndarray:
        """:meth:`_execute_arrays` without numpy's functions written in Python (``norm``,
        ``any``, ``flatnonzero``, ``nan_to_num``), whose own cost is most of a tick's for a
        few robots: the same IEEE operations element by element (a row's norm is
        ``sqrt(x*x + y*y)``; with every goal row finite or all NaN, the distance to a
        goal of NaN is NaN, never above the tolerance, as ``has_goal`` makes it there)."""
        alive, limit = self.alive, self.step_length
        steps = np.where(alive[:, None], commands, 0.0)
        x, y = steps[:, 0], steps[:, 1]
        lengths = np.sqrt(x * x + y * y)
        too_long = lengths > limit + 1e-9
        if too_long.any():
            steps[too_long] *= (limit[too_long] / lengths[too_long])[:, None]
        steps, held = geometry.resolve_safety(self.position, steps, self.radius)
        self.safety_holds += int(np.count_nonzero(held))
        self.position += steps
        x, y = steps[:, 0], steps[:, 1]
        dist = np.sqrt(x * x + y * y)
        self.ledger.distance += dist
        moving = dist > 0
        gap = self.position - self.goal
        x, y = gap[:, 0], gap[:, 1]
        off_goal = np.sqrt(x * x + y * y) > 1e-6
        has_goal = self.goal[:, 0] == self.goal[:, 0]
        return self._settle(steps, dist, moving, off_goal, has_goal)

    def _settle(
        self,
        steps: np.ndarray,
        dist: np.ndarray,
        moving: np.ndarray,
        off_goal: np.ndarray,
        has_goal: np.ndarray,
    ) -> np.ndarray:
        """The books of a tick's executed ``steps``: move, held, performing or idle,
        charging, seats and stall counts; returns the steps."""
        led, costs, alive = self.ledger, self.costs, self.alive
        # Each live robot pays for exactly one of these this tick (what _spend does for one
        # robot, for all of a kind at once: the same IEEE operations element by element).
        still = alive & ~moving
        held_now = still & off_goal
        waiting = still & ~off_goal
        busy = has_goal | self.seated
        mover = (alive & moving).nonzero()[0]
        self._spend_all(mover, costs.move * dist[mover] / self.step_length[mover], led.move)
        led.held_ticks[held_now] += 1
        self._spend_all(held_now.nonzero()[0], costs.idle, led.held)
        self._spend_all((waiting & busy).nonzero()[0], costs.performing, led.performing)
        self._spend_all((waiting & ~busy).nonzero()[0], costs.idle, led.idle)
        if self.charging.any():
            for k in (self.charging & self.alive & ~moving).nonzero()[0].tolist():
                gain = min(self.costs.charge_rate, 100.0 - self.battery[k])
                self.battery[k] += gain
                self.ledger.charged[k] += gain
            self.charging[:] = False
        self.last_step = steps
        self.seated &= ~moving & ~has_goal
        self.stalled = np.where(off_goal & ~moving & self.alive, self.stalled + 1, 0)
        return steps


_FEW_ROBOTS = 48
"""Up to this many robots, the world's tick runs on Python floats."""


def _near(p: list[float], g: list[float], tol: float) -> bool:
    """Whether ``p`` lies within ``tol`` of ``g``, as ``np.linalg.norm`` of ``p − g``."""
    dx, dy = p[0] - g[0], p[1] - g[1]
    return math.sqrt(dx * dx + dy * dy) < tol


def _distinct(idx: np.ndarray) -> bool:
    """Whether no index repeats: a set of Python ints where ``np.unique``'s sort would cost
    more than the few robots of an exchange."""
    if idx.dtype.kind in "iu" and len(idx) <= _FEW_ROBOTS:
        ids = idx.tolist()
        return len(set(ids)) == len(ids)
    return len(np.unique(idx)) == len(idx)


def _goals_whole(goal: np.ndarray) -> bool:
    """Whether every goal row is finite or all NaN (no goal), where ``short_of_goal``'s
    ``nan_to_num`` changes nothing that :meth:`World._execute_lean` reads."""
    if len(goal) > _FEW_ROBOTS:
        finite, nan = np.isfinite(goal), np.isnan(goal)
        return bool(((finite[:, 0] & finite[:, 1]) | (nan[:, 0] & nan[:, 1])).all())
    for gx, gy in goal.tolist():
        if not (math.isfinite(gx) and math.isfinite(gy)) and not (gx != gx and gy != gy):
            return False
    return True
