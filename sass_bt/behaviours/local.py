"""Routing without negotiation: what a robot decides from its own sensors alone.

The paper's "no conflict" case. A robot sends no route and hears none: it steps toward its
goal and treats every robot it senses as a disc standing still. Who yields is then decided by
a fixed convention shared by every robot, the routing planner's right-hand detour around a
static disc (two robots meeting head-on both keep right and pass), and the world's safety
guard stops any step that would still bring two discs into contact.
"""

from __future__ import annotations

from py_trees.ports import PortInformation as Port

from ..planning.api import Infeasible, RouteAgent, RoutingPlan, RoutingRequest
from . import ports
from .base import S, SassBehaviour


class ExecuteRouteLocally(SassBehaviour):
    """Execute: plan this tick's step alone, around the robots the robot senses."""

    DESCRIPTION = (
        "Steps toward the goal around every robot it senses, without any communication "
        "(the no-conflict case)."
    )
    PLANNER_KIND = "routing"
    INPUT_PORTS = {
        "goal": Port(tuple, description="goal (x, y)"),
        "planner": Port(str, default_value="", description="routing planner id ('' = scenario's)"),
        "sensing_range": Port(
            float,
            default_value=0.0,
            description="how far the robot looks for others (0 = as far as one tick can matter)",
        ),
    }
    OUTPUT_PORTS = {"activity": ports.ACTIVITY}

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "routing")
        pos = io.position
        gx, gy = self.get_input("goal")
        agent = RouteAgent(
            id=io.id,
            position=(float(pos[0]), float(pos[1])),
            goal=(float(gx), float(gy)),
            radius=io.radius,
            step=io.step_length,
        )
        reach = self.get_input("sensing_range") or 4.0 * (io.radius + io.step_length) + 2.0
        request = RoutingRequest(agents=(agent,), obstacles=io.static_neighbours(reach))
        plan = io.plan("routing", request, self.get_input("planner"))
        if isinstance(plan, Infeasible):
            io.report("infeasible.routing", key=plan.reason)
            io.command((0.0, 0.0))
            return S.SUCCESS
        assert isinstance(plan, RoutingPlan)
        step = plan.steps[0]
        if step == (0.0, 0.0):
            io.report("wait.routing", key=io.id)
        io.command(step)
        return S.SUCCESS
