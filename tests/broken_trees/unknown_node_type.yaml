# Broken on purpose: 'PerceiveWrld' is not a node type (did you mean 'PerceiveWorld'?).
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: false}
      children:
        - type: PerceiveWrld
          name: perceive
        - {type: Idle, name: upgrade}
