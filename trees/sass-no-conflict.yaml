# The paper's "no conflict" case: the SASS tree of trees/sass.yaml with routing done
# without negotiation. Selection and formation negotiate as in the default tree; in
# routing a robot sends no route and hears none (no communication cost): it steps
# toward its goal around the robots it senses, and a fixed convention (keep right
# around a robot in the way) decides who yields. The world's safety guard still
# prevents overlaps.
format: 1
main: Robot
description: SASS without conflict handling in routing (the paper's no-conflict case).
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
                  critical_battery: 0.0,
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
                      remap: {goal: "{goal}"}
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
                              queue: "{queue}", plan: "{plan}"}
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
          ports: {plan: "{plan}", task: "{task}", group: "{group}"}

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
                              level: "{level}", queue: "{queue}", plan: "{plan}"}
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
          ports: {plan: "{plan}", queue: "{queue}", tasks: "{tasks}", task: "{task}",
                  goal: "{goal}"}

  Routing:
    description: Straight to the goal around sensed robots; no route is exchanged.
    ports: {goal: "in: formation vertex"}
    root:
      type: Selector
      name: routing
      params: {memory: false}
      children:
        - {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
        - type: SuccessIsRunning
          name: every_tick
          children:
            - {type: ExecuteRouteLocally, name: execute, ports: {goal: "{goal}"}}
