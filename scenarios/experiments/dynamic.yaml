# SPEC §7 "dynamic": the nine rows of the paper's Table II. Tasks 1+1+1 (released by time at
# 5 / 30 / 60 s), 1+2 and 2+1; the four laws on 1+1+1 with conflict handling,
# T+Low_E on the others, and T+Low_E on all three without conflict handling
# (trees/sass-no-conflict.yaml). Energy consumed per robot, max / min / mean; ten trials.
format: 1
name: dynamic
description: "Dynamic task assignment (the paper's Table II)"
seeds: {start: 1, count: 10}
sweep:
  - {scenario: scenarios/dynamic-1-1-1.yaml, law: [High_E, Low_E, T+High_E, T+Low_E],
     conflict_handling: true, label: "1+1+1 {law} conflict"}
  - {scenario: [scenarios/dynamic-1-2.yaml], law: T+Low_E, conflict_handling: true,
     label: "1+2 {law} conflict"}
  - {scenario: [scenarios/dynamic-2-1.yaml], law: T+Low_E, conflict_handling: true,
     label: "2+1 {law} conflict"}
  - {scenario: scenarios/dynamic-1-1-1.yaml, law: T+Low_E, conflict_handling: false,
     label: "1+1+1 {law} no-conflict"}
  - {scenario: scenarios/dynamic-1-2.yaml, law: T+Low_E, conflict_handling: false,
     label: "1+2 {law} no-conflict"}
  - {scenario: scenarios/dynamic-2-1.yaml, law: T+Low_E, conflict_handling: false,
     label: "2+1 {law} no-conflict"}
figures:
  - name: table-ii
    kind: table
    title: "Dynamic tasks: energy consumed per robot (battery %)"
    metrics: [consumed.max, consumed.min, consumed.mean]
    legend: {consumed.max: Max, consumed.min: Min, consumed.mean: Mean}
  - name: consumed
    title: "Dynamic tasks: energy consumed per robot"
    metrics: [consumed.max, consumed.min, consumed.mean]
    ylabel: "battery % consumed per robot"
    legend: {consumed.max: max, consumed.min: min, consumed.mean: mean}
  - name: conflicts
    title: "Dynamic tasks: conflict frequency"
    metrics: [conflicts.paper, conflicts.total]
    ylabel: count
    legend: {conflicts.paper: "conflicts, the paper's measure (robot-ticks held still)",
             conflicts.total: "our per-stage conflicts (all stages)"}
  - name: energy
    title: "Dynamic tasks: total energy with and without negotiation cost"
    metrics: [energy.total, energy.without_communication]
    ylabel: "energy consumed (battery %, sum over robots)"
    legend: {energy.total: "with negotiation", energy.without_communication: "without negotiation"}
