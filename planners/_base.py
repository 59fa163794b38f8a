"""What every built-in planner shares: declared parameters checked once, at construction.

A planner's ``__init__`` only validates and stores its keyword parameters (as scikit-learn's
estimators do), so a scenario file with a misspelt or mistyped parameter fails when it is
loaded, not at the first tick. The formation planners also share the conversion of a
request into coordinate arrays.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from sass_bt.planning.api import FormationRequest, Infeasible, Parameter, check_parameters


class PlannerBase:
    """Stores the keyword parameters declared in ``PARAMETERS``, after checking them.

    Subclasses set ``ID``, ``KIND`` and ``PARAMETERS`` and may override :meth:`_check` to
    validate values (raise ``ValueError`` through :meth:`_invalid`).
    """

    ID: ClassVar[str]
    KIND: ClassVar[str]
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        names = [parameter.name for parameter in cls.PARAMETERS]
        if len(set(names)) != len(names):
            raise TypeError(f"{cls.__name__}: duplicate parameter names in {names}")
        for parameter in cls.PARAMETERS:
            parameter.convert(parameter.default, owner=cls.__name__)

    def __init__(self, **params: Any) -> None:
        given = check_parameters(self._owner(), self.PARAMETERS, params)
        self._params: dict[str, Any] = {
            p.name: given[p.name] if p.name in given else p.convert(p.default, owner=self._owner())
            for p in self.PARAMETERS
        }
        self._check()

    @property
    def params(self) -> dict[str, Any]:
        """The parameter values, defaults filled in (a copy)."""
        return dict(self._params)

    def __repr__(self) -> str:
        inner = ", ".join(f"{name}={value!r}" for name, value in self._params.items())
        return f"{type(self).__name__}({inner})"

    def _owner(self) -> str:
        return f"planner {getattr(type(self), 'ID', type(self).__name__)!r}"

    def _check(self) -> None:
        """Validate parameter values; the default accepts every well-typed value."""

    def _invalid(self, name: str, message: str) -> ValueError:
        return ValueError(
            f"{self._owner()}: parameter {name!r} = {self._params[name]!r}: {message}"
        )


def formation_arrays(request: FormationRequest) -> tuple[np.ndarray, np.ndarray] | Infeasible:
    """``(positions, vertices)`` as ``(n, 2)`` float arrays, or why the request is unusable."""
    n_robots, n_vertices = len(request.robots), len(request.vertices)
    if n_robots != n_vertices:
        return Infeasible(
            f"formation of task {request.task.id} needs one vertex per robot: "
            f"{n_robots} robots, {n_vertices} vertices"
        )
    positions = np.array([robot.position for robot in request.robots], dtype=float)
    vertices = np.array(request.vertices, dtype=float)
    positions = positions.reshape(n_robots, 2)
    vertices = vertices.reshape(n_vertices, 2)
    if not (np.isfinite(positions).all() and np.isfinite(vertices).all()):
        return Infeasible(f"formation of task {request.task.id}: non-finite coordinates")
    return positions, vertices


def distance_matrix(positions: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """``D[k, v]`` = Euclidean distance of ``positions[k]`` to ``vertices[v]``."""
    delta = positions[:, None, :] - vertices[None, :, :]
    return np.asarray(np.hypot(delta[..., 0], delta[..., 1]))
