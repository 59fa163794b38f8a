# Scale series: 10 robots, 2 tasks (T1 and T3).
# Canvas 1500 x 900 px, y grows downwards; one tick is one routing round (one step of
# 10 px), about 0.4 s of the authors' emulation: 5/30/60 s are ticks 12/75/150.
name: r10-t2
description: "Scale series: 10 robots, 2 tasks (T1 and T3)."
seed: 1
tick_limit: 4000
law: T+Low_E
planners: {routing: paper-stop-go}
world: {dt: 0.4, formation_gap: 0}  # widen a circle only where seated discs would touch
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[35, 60], [42, 750], [46, 649], [46, 540], [38, 466], [45, 400], [42, 338], [42, 252],
              [48, 190], [39, 129]]
# The authors' system (docs/model.md): held still costs idle, seated costs performing;
# batteries compared exactly; a law is one sort key; every robot takes part in every
# routing round, one mover per conflict set (planners: routing paper-stop-go).
energy: {move: 0.1, idle: 0.04, comm_round: 0.01, performing: 0.0}
negotiation: {battery_resolution: 0, sort: joint, routing_round: broadcast}
tasks:
  - {id: 1, center: [325, 475], radius: 200, duration: 100, release: {tick: 12}}
  - {id: 2, center: [1075, 175], radius: 70, duration: 25, release: {tick: 12}}
