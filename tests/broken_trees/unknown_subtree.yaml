# Broken on purpose: the SubTree names 'Routng', which no tree defines.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - type: SubTree
          name: routing
          tree: Routng
          remap: {goal: "{goal}"}
  Routing:
    ports: {goal: "in: formation vertex"}
    root: {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
