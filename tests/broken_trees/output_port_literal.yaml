# Broken on purpose: an output port writes to a key; a literal cannot be written.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: ResetNegotiation, name: reset, ports: {level: 0}}
