# Broken on purpose: the Routing tree declares 'goal', not 'gaol'.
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
          tree: Routing
          remap: {goal: "{goal}", gaol: "{goal}"}
  Routing:
    ports: {goal: "in: formation vertex"}
    root: {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
