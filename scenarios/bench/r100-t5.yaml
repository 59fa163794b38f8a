# Benchmark: 100 robots, 5 tasks, seeded random layout.
name: r100-t5
description: 'Benchmark: 100 robots, 5 tasks, seeded random layout.'
seed: 1
tick_limit: 3000
law: T+Low_E
world: {width: 3000, height: 1800}
robots:
  count: 100
  radius: 10
  step: 10
  comm_range: 4000
  battery: {distribution: normal, mean: 90, std: 10}
  layout:
    random:
      x: [20, 900.0]
      y: [20, 1780]
      spacing: 30
tasks:
- id: 1
  center: [1200, 180]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 2
  center: [2025, 180]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 3
  center: [2850, 180]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 4
  center: [1200, 1620]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 5
  center: [2025, 1620]
  radius: 80
  duration: 50
  release: {tick: 5}
