# docs/model.md §8: heterogeneous batteries N(90, 30) clipped at 1 % (our former rule) or
# floored at 30 % (the laws scenario), under the authors' system.
format: 1
name: fidelity-laws-floor
description: "Laws, batteries N(90, 30): clipped at 1 % vs a 30 % floor"
scenario: scenarios/laws.yaml
seeds: {start: 1, count: 5}
sweep:
  - {law: [Low_E, High_E, T+Low_E, T+High_E], set.robots.battery.min: 1, label: "min 1 {law}"}
  - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "min 30 {law}"}
