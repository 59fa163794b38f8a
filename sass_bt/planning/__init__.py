"""The planner API (one protocol per kind), the entry-point registry and the conformance suite."""

from .api import (
    KINDS,
    FormationPlan,
    FormationPlanner,
    FormationRequest,
    Infeasible,
    Parameter,
    Point,
    RobotInfo,
    RouteAgent,
    RoutingPlan,
    RoutingPlanner,
    RoutingRequest,
    SelectionPlan,
    SelectionPlanner,
    SelectionRequest,
    TaskInfo,
)

__all__ = [
    "KINDS",
    "FormationPlan",
    "FormationPlanner",
    "FormationRequest",
    "Infeasible",
    "Parameter",
    "Point",
    "RobotInfo",
    "RouteAgent",
    "RoutingPlan",
    "RoutingPlanner",
    "RoutingRequest",
    "SelectionPlan",
    "SelectionPlanner",
    "SelectionRequest",
    "TaskInfo",
]
