# Benchmark: 1000 robots, 50 tasks, seeded random layout.
name: r1000-t50
description: 'Benchmark: 1000 robots, 50 tasks, seeded random layout.'
seed: 1
tick_limit: 3000
law: T+Low_E
world: {width: 4500, height: 3000}
robots:
  count: 1000
  radius: 10
  step: 10
  comm_range: 6000
  battery: {distribution: normal, mean: 90, std: 10}
  layout:
    random:
      x: [20, 1350.0]
      y: [20, 2980]
      spacing: 30
tasks:
- id: 1
  center: [1800, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 2
  center: [2109, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 3
  center: [2419, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 4
  center: [2728, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 5
  center: [3038, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 6
  center: [3347, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 7
  center: [3656, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 8
  center: [3966, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 9
  center: [4275, 300]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 10
  center: [1800, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 11
  center: [2109, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 12
  center: [2419, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 13
  center: [2728, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 14
  center: [3038, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 15
  center: [3347, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 16
  center: [3656, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 17
  center: [3966, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 18
  center: [4275, 780]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 19
  center: [1800, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 20
  center: [2109, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 21
  center: [2419, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 22
  center: [2728, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 23
  center: [3038, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 24
  center: [3347, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 25
  center: [3656, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 26
  center: [3966, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 27
  center: [4275, 1260]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 28
  center: [1800, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 29
  center: [2109, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 30
  center: [2419, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 31
  center: [2728, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 32
  center: [3038, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 33
  center: [3347, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 34
  center: [3656, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 35
  center: [3966, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 36
  center: [4275, 1740]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 37
  center: [1800, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 38
  center: [2109, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 39
  center: [2419, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 40
  center: [2728, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 41
  center: [3038, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 42
  center: [3347, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 43
  center: [3656, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 44
  center: [3966, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 45
  center: [4275, 2220]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 46
  center: [1800, 2700]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 47
  center: [2109, 2700]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 48
  center: [2419, 2700]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 49
  center: [2728, 2700]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 50
  center: [3038, 2700]
  radius: 80
  duration: 50
  release: {tick: 5}
