# Broken on purpose: a flow mapping that is never closed (YAML syntax error).
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: false}
      children:
        - type: HoldPosition
          name: hold
          ports: {stage: basic, task: "{task}"
        - {type: Idle, name: upgrade}
