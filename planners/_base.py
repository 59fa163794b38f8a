"""What every built-in planner shares: declared parameters checked once, at construction.

A planner's ``__init__`` only validates and stores its keyword parameters (as scikit-learn's
estimators do), so a scenario file with a misspelt or mistyped parameter fails when it is
loaded, not at the first tick. The formation planners also share the conversion of a
request into coordinate arrays.
"""

from __future__ import annotations

import difflib
from typing import Any, ClassVar

import numpy as np

from sass_bt.planning.api import FormationRequest, Infeasible, Parameter


def _coerce(owner: str, parameter: Parameter, value: Any) -> Any:
    """``value`` as ``parameter.type``, or a TypeError naming planner, parameter and type.

    An ``int`` is accepted (and converted) where a ``float`` is declared; a ``bool`` is never
    accepted as a number, although Python would let it pass as an ``int``.
    """
    kind = parameter.type
    if value is None and parameter.default is None:
        return None  # "derive it from the request", where the parameter says so
    is_number = isinstance(value, int | float) and not isinstance(value, bool)
    if kind is float and is_number:
        return float(value)
    if isinstance(value, kind) and (is_number or kind not in (int, float)):
        return value
    raise TypeError(
        f"{owner}: parameter {parameter.name!r} expects {kind.__name__}, "
        f"got {type(value).__name__} {value!r}"
    )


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
            _coerce(cls.__name__, parameter, parameter.default)

    def __init__(self, **params: Any) -> None:
        declared = {parameter.name: parameter for parameter in self.PARAMETERS}
        for name in params:
            if name not in declared:
                known = ", ".join(repr(key) for key in declared) or "none"
                close = difflib.get_close_matches(name, list(declared), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise TypeError(
                    f"{self._owner()}: unknown parameter {name!r}{hint}; known parameters: {known}"
                )
        self._params: dict[str, Any] = {
            name: _coerce(self._owner(), parameter, params.get(name, parameter.default))
            for name, parameter in declared.items()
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
