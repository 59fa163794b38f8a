# Scale series: 5 robots, 1 task (the single task at (1200, 475), r 200).
# Canvas 1500 x 900 px, y grows downwards; one tick is a 0.1 s cycle; step 10 px.
name: r5-t1
description: "Scale series: 5 robots, 1 task (the single task at (1200, 475), r 200)."
seed: 1
tick_limit: 4000
law: T+Low_E
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[37, 38], [39, 424], [39, 853], [39, 230], [39, 636]]
energy: {move: 0.1, idle: 0.04, comm_round: 0.01}
tasks:
  - {id: 1, center: [1200, 475], radius: 200, duration: 400, release: {tick: 50}}
