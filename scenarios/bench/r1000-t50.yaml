# Benchmark: 1000 robots, 50 tasks, seeded random layout.
name: r1000-t50
description: 'Benchmark: 1000 robots, 50 tasks, seeded random layout.'
seed: 1
tick_limit: 3000
law: T+Low_E
world: {width: 9000, height: 5400}
robots:
  count: 1000
  radius: 10
  step: 10
  comm_range: 11000
  battery: {distribution: normal, mean: 90, std: 10}
  layout:
    random:
      x: [20, 2700.0]
      y: [20, 5380]
      spacing: 30
tasks:
- id: 1
  center: [3600, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 2
  center: [4219, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 3
  center: [4838, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 4
  center: [5456, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 5
  center: [6075, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 6
  center: [6694, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 7
  center: [7312, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 8
  center: [7931, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 9
  center: [8550, 540]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 10
  center: [3600, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 11
  center: [4219, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 12
  center: [4838, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 13
  center: [5456, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 14
  center: [6075, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 15
  center: [6694, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 16
  center: [7312, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 17
  center: [7931, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 18
  center: [8550, 1404]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 19
  center: [3600, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 20
  center: [4219, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 21
  center: [4838, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 22
  center: [5456, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 23
  center: [6075, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 24
  center: [6694, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 25
  center: [7312, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 26
  center: [7931, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 27
  center: [8550, 2268]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 28
  center: [3600, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 29
  center: [4219, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 30
  center: [4838, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 31
  center: [5456, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 32
  center: [6075, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 33
  center: [6694, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 34
  center: [7312, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 35
  center: [7931, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 36
  center: [8550, 3132]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 37
  center: [3600, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 38
  center: [4219, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 39
  center: [4838, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 40
  center: [5456, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 41
  center: [6075, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 42
  center: [6694, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 43
  center: [7312, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 44
  center: [7931, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 45
  center: [8550, 3996]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 46
  center: [3600, 4860]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 47
  center: [4219, 4860]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 48
  center: [4838, 4860]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 49
  center: [5456, 4860]
  radius: 80
  duration: 50
  release: {tick: 5}
- id: 50
  center: [6075, 4860]
  radius: 80
  duration: 50
  release: {tick: 5}
