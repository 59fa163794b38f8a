# Broken on purpose: there is no format 2 (yet).
format: 2
main: Robot
trees:
  Robot:
    root: {type: Idle, name: upgrade}
