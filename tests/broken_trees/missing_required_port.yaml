# Broken on purpose: PerformTask needs its 'tasks' port.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: Idle, name: upgrade}
        - type: PerformTask
          name: perform_task
          ports: {task: "{task}"}
