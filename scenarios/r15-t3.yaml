# Scale series: 15 robots, 3 tasks.
# Canvas 1500 x 900 px, y grows downwards; one tick is a 0.1 s cycle; step 10 px.
name: r15-t3
description: "Scale series: 15 robots, 3 tasks."
seed: 1
tick_limit: 4000
law: T+Low_E
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[36, 88], [88, 272], [39, 298], [85, 719], [89, 127], [34, 170], [35, 684], [80, 462],
              [38, 395], [88, 370], [39, 502], [39, 620], [104, 649], [84, 201], [83, 563]]
energy: {move: 0.1, idle: 0.04, comm_round: 0.01}
tasks:
  - {id: 1, center: [325, 475], radius: 200, duration: 400, release: {tick: 50}}
  - {id: 2, center: [1200, 700], radius: 100, duration: 100, release: {tick: 50}}
  - {id: 3, center: [1075, 175], radius: 70, duration: 100, release: {tick: 50}}
