"""The planner conformance suite, importable by third parties (scikit-learn's ``check_estimator``).

    from sass_bt.testing import parametrize_with_checks

The suite lives in :mod:`sass_bt.planning.conformance`; this is its public name.
"""

from .planning.conformance import (
    BUDGET_ROBOTS,
    CHECKS,
    OVERLAP_TOL,
    SEED,
    TIME_BUDGET,
    Check,
    PlannerCheckError,
    budget_request,
    check_planner,
    failures,
    infeasible_requests,
    parametrize_with_checks,
    plan_problems,
    sample_requests,
)

__all__ = [
    "BUDGET_ROBOTS",
    "CHECKS",
    "OVERLAP_TOL",
    "SEED",
    "TIME_BUDGET",
    "Check",
    "PlannerCheckError",
    "budget_request",
    "check_planner",
    "failures",
    "infeasible_requests",
    "parametrize_with_checks",
    "plan_problems",
    "sample_requests",
]
