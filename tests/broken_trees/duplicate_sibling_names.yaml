# Broken on purpose: two children of 'tick' are both called 'wait'.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: Idle, name: wait}
        - {type: MoveApart, name: apart}
        - {type: Idle, name: wait}
