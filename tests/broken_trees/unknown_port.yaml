# Broken on purpose: IsAtGoal has no port 'gaol' (did you mean 'goal'?).
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Selector
      name: routing
      params: {memory: false}
      children:
        - type: IsAtGoal
          name: at_goal
          ports: {goal: "{goal}",
                  gaol: "{goal}"}
        - {type: Idle, name: wait}
