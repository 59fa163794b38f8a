# Broken on purpose: Patrol contains Search, which contains Patrol again.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: SubTree, name: patrol, tree: Patrol}
  Patrol:
    root:
      type: Sequence
      name: patrol
      params: {memory: true}
      children:
        - {type: Idle, name: wait}
        - {type: SubTree, name: search, tree: Search}
  Search:
    root:
      type: Selector
      name: search
      params: {memory: false}
      children:
        - {type: MoveApart, name: apart}
        - {type: SubTree, name: again, tree: Patrol}
