# docs/model.md §8 "Measured effect": the paper's static scenario, each cell one change
# on top of the cell before it, from our former model (A) to the authors' system (E).
# Changes 1-2 (one sort key, exact batteries, idle only when held) are in every cell;
# their own effect is measured against the former model in docs/model.md.
#   A  former routing: priority-stop-go (detours), proposals within reach, time base
#      dt 0.1 s (release at tick 50, durations 400/100/100), formation gap 3 px
#   B  A + the authors' routing: paper-stop-go, one mover per conflict set
#   C  B + every robot in every routing round: 3 + 5 exchanges charged per round
#   D  C + one tick = one routing round (0.4 s): release at tick 12, durations 100/25/25
#   E  D + formation circles widened only where seated discs would touch (the scenario)
format: 1
name: fidelity-static
description: "Static scenario: the authors' system, one change at a time"
scenario: scenarios/static.yaml
seeds: {start: 1, count: 5}
sweep:
  - law: [Low_E, High_E, T+Low_E, T+High_E]
    routing: priority-stop-go
    set.negotiation.routing_round: local
    set.world.formation_gap: 3
    set.world.dt: 0.1
    set.tasks: [[{id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}},
                 {id: 2, center: [1200, 700], radius: 100, duration: 100, release: {tick: 50}},
                 {id: 3, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}]]
    label: "A {law}"
  - law: [Low_E, High_E, T+Low_E, T+High_E]
    set.negotiation.routing_round: local
    set.world.formation_gap: 3
    set.world.dt: 0.1
    set.tasks: [[{id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}},
                 {id: 2, center: [1200, 700], radius: 100, duration: 100, release: {tick: 50}},
                 {id: 3, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}]]
    label: "B {law}"
  - law: [Low_E, High_E, T+Low_E, T+High_E]
    set.world.formation_gap: 3
    set.world.dt: 0.1
    set.tasks: [[{id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}},
                 {id: 2, center: [1200, 700], radius: 100, duration: 100, release: {tick: 50}},
                 {id: 3, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}]]
    label: "C {law}"
  - {law: [Low_E, High_E, T+Low_E, T+High_E], set.world.formation_gap: 3, label: "D {law}"}
  - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "E {law}"}
figures:
  - name: conflicts
    title: "Static: the paper's conflict measure, one change at a time"
    metrics: [conflicts.paper]
    ylabel: "robot-ticks held still"
  - name: energy
    title: "Static: energy and its communication part, one change at a time"
    metrics: [energy.total, energy.communication]
    ylabel: "energy consumed (battery %, sum over robots)"
