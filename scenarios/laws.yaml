# Heterogeneous batteries: 20 robots, 3 tasks, batteries N(90, 30).
# Canvas 1500 x 900 px, y grows downwards; one tick is one routing round (one step of
# 10 px), about 0.4 s of the authors' emulation: 5/30/60 s are ticks 12/75/150.
name: laws
description: "Heterogeneous batteries: 20 robots, 3 tasks, batteries N(90, 30)."
seed: 1
tick_limit: 4000
law: T+Low_E
planners: {routing: paper-stop-go}
world: {dt: 0.4, formation_gap: 0}  # widen a circle only where seated discs would touch
robots:
  radius: 10
  step: 10
  comm_range: 1500
  # A floor of 30 % (the authors' lowest start battery was 31 %): no robot dies before the
  # mission ends, as none did in the authors' runs.
  battery: {distribution: normal, mean: 90, std: 30, min: 30}
  positions: [[55, 447], [127, 465], [139, 710], [57, 311], [125, 325], [124, 103], [132, 626],
              [56, 677], [58, 527], [118, 382], [59, 380], [57, 758], [131, 245], [58, 235],
              [121, 163], [63, 98], [127, 546], [54, 606], [131, 778], [66, 165]]
# The authors' system (docs/model.md): held still costs idle, seated costs performing;
# batteries compared exactly; a law is one sort key; every robot takes part in every
# routing round, one mover per conflict set (planners: routing paper-stop-go).
energy: {move: 0.1, idle: 0.04, comm_round: 0.01, performing: 0.0}
negotiation: {battery_resolution: 0, sort: joint, routing_round: broadcast}
tasks:
  - {id: 1, center: [325, 475], radius: 200, duration: 100, release: {tick: 12}}
  - {id: 2, center: [1200, 700], radius: 100, duration: 25, release: {tick: 12}}
  - {id: 3, center: [1075, 175], radius: 70, duration: 25, release: {tick: 12}}
