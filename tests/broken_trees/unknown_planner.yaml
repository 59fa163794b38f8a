# Broken on purpose: there is no formation planner 'cata_u' (did you mean 'cata-u'?).
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - type: ExecuteFormation
          name: execute
          ports: {ranked: "{ranked}", tasks: "{tasks}", task: "{task}", planner: cata_u,
                  goal: "{goal}"}
