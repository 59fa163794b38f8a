# Broken on purpose: a Sequence must say whether it has memory.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      children:
        - {type: Idle, name: upgrade}
