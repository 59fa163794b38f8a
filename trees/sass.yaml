# The SASS loop of one robot (Yang & Parasuraman): perceive -> communicate -> plan ->
# negotiate -> agree -> execute, for selection, formation and routing, under the needs
# hierarchy. Every robot of a run ticks its own copy, with its keys under /robot_<id>.
format: 1
main: Robot
description: Default SASS tree with negotiation and conflict handling at every stage.
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: false}
      children:
        - type: PerceiveWorld
          name: perceive
          ports: {task: "{task}", self: "{self}", tasks: "{tasks}", epoch: "{epoch}",
                  battery: "{battery}"}
        - type: AssessNeeds
          name: assess_needs
          ports: {battery: "{battery}", tasks: "{tasks}", task: "{task}",
                  critical_battery: -1.0,
                  safety_met: "{needs/safety}", basic_met: "{needs/basic}",
                  capability_met: "{needs/capability}", teaming_met: "{needs/teaming}"}
        - type: NeedsPriority
          name: needs
          ports: {safety_met: "{needs/safety}", basic_met: "{needs/basic}",
                  capability_met: "{needs/capability}", teaming_met: "{needs/teaming}",
                  active_need: "{needs/active}"}
          children:
            - {type: MoveApart, name: safety}
            - {type: HoldPosition, name: basic, ports: {stage: basic, task: "{task}"}}
            - {type: ReleaseTask, name: capability, ports: {task: "{task}"}}
            - type: RestartOnChange
              name: teaming
              ports: {epoch: "{epoch}"}
              children:
                - type: Sequence
                  name: mission
                  params: {memory: true}
                  children:
                    - type: SubTree
                      name: selection
                      tree: Selection
                      remap: {self: "{self}", tasks: "{tasks}", epoch: "{epoch}",
                              task: "{task}", group: "{group}"}
                    - type: SubTree
                      name: formation
                      tree: Formation
                      remap: {self: "{self}", tasks: "{tasks}", epoch: "{epoch}",
                              task: "{task}", goal: "{goal}"}
                    - type: SubTree
                      name: routing
                      tree: Routing
                      remap: {self: "{self}", goal: "{goal}", epoch: "{epoch}"}
                    - {type: PerformTask, name: perform_task, ports: {tasks: "{tasks}", task: "{task}"}}
            - {type: Idle, name: upgrade}

  Selection:
    ports: {self: "in: robot datum", tasks: "in: released tasks", epoch: "in: plan epoch",
            task: "out: task id", group: "out: group members"}
    root:
      type: Sequence
      name: selection
      params: {memory: true}
      children:
        - {type: ResetNegotiation, name: reset, ports: {level: "{level}"}}
        - type: Selector
          name: negotiation
          params: {memory: true}
          children:
            - type: Retry
              name: until_agreed
              params: {num_failures: 6}
              children:
                - type: Sequence
                  name: attempt
                  params: {memory: true}
                  children:
                    - type: CommunicateState
                      name: communicate
                      ports: {self: "{self}", epoch: "{epoch}", topic: selection,
                              data: "{data}", complete: "{data_complete}"}
                    - type: PlanSelection
                      name: plan
                      ports: {data: "{data}", tasks: "{tasks}", level: "{level}",
                              queue: "{queue}", plan: "{plan}", ranked: "{ranked}"}
                    - type: Negotiate
                      name: negotiate
                      ports: {queue: "{queue}", plan: "{plan}", epoch: "{epoch}",
                              level: "{level}", topic: selection-queue,
                              received: "{received}", complete: "{complete}"}
                    - type: Agree
                      name: agree
                      ports: {queue: "{queue}", plan: "{plan}", received: "{received}",
                              complete: "{complete}", level: "{level}", stage: selection,
                              epoch: "{epoch}", next_level: "{level}"}
            - {type: AdoptOwnPlan, name: adopt_own_plan, ports: {stage: selection}}
        - type: ExecuteSelection
          name: execute
          ports: {ranked: "{ranked}", tasks: "{tasks}", task: "{task}", group: "{group}"}

  Formation:
    ports: {self: "in: robot datum", tasks: "in: released tasks", epoch: "in: plan epoch",
            task: "in: task id", goal: "out: formation vertex"}
    root:
      type: Sequence
      name: formation
      params: {memory: true}
      children:
        - {type: ResetNegotiation, name: reset, ports: {level: "{level}"}}
        - type: Selector
          name: negotiation
          params: {memory: true}
          children:
            - type: Retry
              name: until_agreed
              params: {num_failures: 6}
              children:
                - type: Sequence
                  name: attempt
                  params: {memory: true}
                  children:
                    - type: CommunicateState
                      name: communicate
                      ports: {self: "{self}", epoch: "{epoch}", topic: formation,
                              group: "{task}", data: "{data}", complete: "{data_complete}"}
                    - type: PlanFormation
                      name: plan
                      ports: {data: "{data}", tasks: "{tasks}", task: "{task}",
                              level: "{level}", queue: "{queue}", plan: "{plan}",
                              ranked: "{ranked}"}
                    - type: Negotiate
                      name: negotiate
                      ports: {queue: "{queue}", plan: "{plan}", epoch: "{epoch}",
                              level: "{level}", topic: formation-queue, group: "{task}",
                              received: "{received}", complete: "{complete}"}
                    - type: Agree
                      name: agree
                      ports: {queue: "{queue}", plan: "{plan}", received: "{received}",
                              complete: "{complete}", level: "{level}", stage: formation,
                              epoch: "{epoch}", group: "{task}", next_level: "{level}"}
            - {type: AdoptOwnPlan, name: adopt_own_plan, ports: {stage: formation}}
        - type: ExecuteFormation
          name: execute
          ports: {ranked: "{ranked}", tasks: "{tasks}", task: "{task}", goal: "{goal}"}

  Routing:
    ports: {self: "in: robot datum", goal: "in: formation vertex", epoch: "in: plan epoch"}
    root:
      type: Selector
      name: routing
      params: {memory: false}
      children:
        - {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
        - type: SuccessIsRunning
          name: every_tick
          children:
            - type: Sequence
              name: route_cycle
              params: {memory: true}
              children:
                - type: PlanRoute
                  name: plan
                  ports: {goal: "{goal}", self: "{self}", proposal: "{proposal}"}
                - type: CommunicateRoute
                  name: communicate
                  ports: {proposal: "{proposal}", conflict_set: "{conflict_set}",
                          others: "{others}"}
                - {type: ResetNegotiation, name: reset, ports: {level: "{level}"}}
                - type: Selector
                  name: negotiation
                  params: {memory: true}
                  children:
                    - type: Retry
                      name: until_agreed
                      params: {num_failures: 4}
                      children:
                        - type: Sequence
                          name: attempt
                          params: {memory: true}
                          children:
                            - type: NegotiateRoute
                              name: negotiate
                              ports: {conflict_set: "{conflict_set}", level: "{level}",
                                      queue: "{queue}", received: "{received}",
                                      complete: "{complete}"}
                            - type: Agree
                              name: agree
                              ports: {queue: "{queue}", received: "{received}",
                                      complete: "{complete}", level: "{level}",
                                      stage: routing, epoch: "{epoch}",
                                      next_level: "{level}"}
                    - {type: AdoptOwnPlan, name: adopt_own_plan, ports: {stage: routing}}
                - type: ExecuteRoute
                  name: execute
                  ports: {conflict_set: "{conflict_set}", others: "{others}",
                          queue: "{queue}"}
