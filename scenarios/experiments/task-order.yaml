# SPEC §7 "task-order": the static case with the task priorities re-ranked (123: T1 first,
# 231: T2 first, then T3, then T1; 321), the distance matrix against CATA_U, both with
# Low_E as in the paper's Low_E^{123} labels; ten trials.
format: 1
name: task-order
description: "Task priority orders 123, 231, 321: distance matrix vs CATA_U (Low_E)"
scenario: scenarios/static.yaml
seeds: {start: 1, count: 10}
sweep:
  law: Low_E
  task_order: ["123", "231", "321"]
  formation: [distance-matrix, cata-u]
  label: "{formation} {task_order}"
figures:
  - name: conflicts
    title: "Task orders: our per-stage conflicts"
    metrics: [conflicts.total]
    x: task_order
    group: formation
    ylabel: "conflicts (all stages)"
  - name: routing-waits
    title: "Task orders: conflicts, the paper's measure (robot-ticks held still)"
    metrics: [conflicts.paper]
    x: task_order
    group: formation
    ylabel: robot-ticks
  - name: energy
    title: "Task orders: total energy"
    metrics: [energy.total]
    x: task_order
    group: formation
    ylabel: "energy consumed (battery %, sum over robots)"
