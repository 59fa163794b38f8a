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
        - type: PlanFormation
          name: plan
          ports: {data: "{data}", tasks: "{tasks}", task: "{task}", planner: cata_u,
                  queue: "{queue}", plan: "{plan}"}
