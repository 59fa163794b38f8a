# The static case with 20 % of all messages lost.
# Canvas 1500 x 900 px, y grows downwards; one tick is a 0.1 s cycle; step 10 px.
name: lossy-20
description: Yang & Parasuraman, static task assignment, 20 robots + 3 tasks.
seed: 1
tick_limit: 3000
law: T+Low_E
tree: trees/sass.yaml
planners: {selection: linear-partition, formation: distance-matrix, routing: priority-stop-go}
world: {width: 1500, height: 900, dt: 0.1}
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[55, 447], [127, 465], [139, 710], [57, 311], [125, 325], [124, 103], [132, 626],
              [56, 677], [58, 527], [118, 382], [59, 380], [57, 758], [131, 245], [58, 235],
              [121, 163], [63, 98], [127, 546], [54, 606], [131, 778], [66, 165]]
energy: {move: 0.1, idle: 0.04, comm_round: 0.01, performing: 0.04}
comm: {loss: 0.2, max_rounds: 50, patience: 6}
tasks:
  - {id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}}
  - {id: 2, center: [1200, 700], radius: 100, duration: 100, release: {tick: 50}}
  - {id: 3, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}
