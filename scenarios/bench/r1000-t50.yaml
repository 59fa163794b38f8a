# Benchmark: 1000 robots, 50 tasks, seeded random layout.
# Written by `benchmarks/bench.py --write-mission 1000` (scaling_scenario): robots on
# the left, the tasks a grid whose formations never overlap, batteries ten times the
# paper's (docs/model.md, "The benchmark missions").
name: r1000-t50
description: 'Benchmark: 1000 robots, 50 tasks, seeded random layout.'
seed: 1
tick_limit: 3000
law: T+Low_E
energy: {move: 0.01, idle: 0.004, comm_round: 0.001}
world: {width: 5620.0, height: 3000.0}
robots:
  count: 1000
  radius: 10
  step: 10
  comm_range: 11240.0
  battery: {distribution: normal, mean: 90, std: 10}
  layout:
    random:
      x: [20, 1350.0]
      y: [20, 2980.0]
      spacing: 30
tasks:
- id: 1
  center: [1800.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 2
  center: [2240.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 3
  center: [2680.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 4
  center: [3120.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 5
  center: [3560.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 6
  center: [4000.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 7
  center: [4440.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 8
  center: [4880.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 9
  center: [5320.0, 300.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 10
  center: [1800.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 11
  center: [2240.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 12
  center: [2680.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 13
  center: [3120.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 14
  center: [3560.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 15
  center: [4000.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 16
  center: [4440.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 17
  center: [4880.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 18
  center: [5320.0, 780.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 19
  center: [1800.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 20
  center: [2240.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 21
  center: [2680.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 22
  center: [3120.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 23
  center: [3560.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 24
  center: [4000.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 25
  center: [4440.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 26
  center: [4880.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 27
  center: [5320.0, 1260.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 28
  center: [1800.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 29
  center: [2240.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 30
  center: [2680.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 31
  center: [3120.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 32
  center: [3560.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 33
  center: [4000.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 34
  center: [4440.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 35
  center: [4880.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 36
  center: [5320.0, 1740.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 37
  center: [1800.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 38
  center: [2240.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 39
  center: [2680.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 40
  center: [3120.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 41
  center: [3560.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 42
  center: [4000.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 43
  center: [4440.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 44
  center: [4880.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 45
  center: [5320.0, 2220.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 46
  center: [1800.0, 2700.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 47
  center: [2240.0, 2700.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 48
  center: [2680.0, 2700.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 49
  center: [3120.0, 2700.0]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 50
  center: [3560.0, 2700.0]
  radius: 80
  duration: 50
  release: {tick: 5}
