# Scale series: 10 robots, 2 tasks (T1 and T3).
# Canvas 1500 x 900 px, y grows downwards; one tick is a 0.1 s cycle; step 10 px.
name: r10-t2
description: "Scale series: 10 robots, 2 tasks (T1 and T3)."
seed: 1
tick_limit: 4000
law: T+Low_E
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[35, 60], [42, 750], [46, 649], [46, 540], [38, 466], [45, 400], [42, 338], [42, 252],
              [48, 190], [39, 129]]
energy: {move: 0.1, idle: 0.04, comm_round: 0.01}
tasks:
  - {id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}}
  - {id: 2, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}
