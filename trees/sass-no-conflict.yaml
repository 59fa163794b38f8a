# The paper's "no conflict" case: the SASS tree of sass.yaml with routing done without
# negotiation. Selection and formation negotiate as in the default tree (this file
# includes it); only the Routing tree is replaced. In routing a robot sends no route and
# hears none (no communication cost): it steps toward its goal around the robots it
# senses, and a fixed convention (keep right around a robot in the way) decides who
# yields. The world's safety guard still prevents overlaps.
format: 1
include: sass.yaml
description: SASS without conflict handling in routing (the paper's no-conflict case).
trees:
  Routing:
    description: Straight to the goal around sensed robots; no route is exchanged.
    ports: {self: "in: robot datum (unused: nothing is sent)", goal: "in: formation vertex",
            epoch: "in: plan epoch (unused)"}
    root:
      type: Selector
      name: routing
      params: {memory: false}
      children:
        - {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
        - type: SuccessIsRunning
          name: every_tick
          children:
            - {type: ExecuteRouteLocally, name: execute, ports: {goal: "{goal}"}}
