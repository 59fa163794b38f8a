# Broken on purpose: critical_battery is a float, not the word 'low'.
format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: false}
      children:
        - type: AssessNeeds
          name: assess_needs
          ports:
            battery: "{battery}"
            tasks: "{tasks}"
            critical_battery: low
        - {type: Idle, name: upgrade}
