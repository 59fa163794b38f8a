# SPEC §7 "scale": R5+T1, R10+T2, R15+T3, R20+T4 with the default law (T+Low_E) and the
# distance matrix; batteries N(90, 10); ten trials.
format: 1
name: scale
description: "Scalability and complexity: R5+T1 .. R20+T4"
seeds: {start: 1, count: 10}
sweep:
  - {scenario: scenarios/r5-t1.yaml, label: R5+T1}
  - {scenario: scenarios/r10-t2.yaml, label: R10+T2}
  - {scenario: scenarios/r15-t3.yaml, label: R15+T3}
  - {scenario: scenarios/r20-t4.yaml, label: R20+T4}
  # The improved planner on the same layouts and seeds.
  - {scenario: scenarios/r5-t1.yaml, routing: priority-stop-go, set.negotiation.routing_round: local, label: R5+T1 improved}
  - {scenario: scenarios/r10-t2.yaml, routing: priority-stop-go, set.negotiation.routing_round: local, label: R10+T2 improved}
  - {scenario: scenarios/r15-t3.yaml, routing: priority-stop-go, set.negotiation.routing_round: local, label: R15+T3 improved}
  - {scenario: scenarios/r20-t4.yaml, routing: priority-stop-go, set.negotiation.routing_round: local, label: R20+T4 improved}
figures:
  - name: conflicts
    title: "Scale: conflict frequency"
    metrics: [conflicts.paper, conflicts.total]
    ylabel: count
    legend: {conflicts.paper: "conflicts, the paper's measure (robot-ticks held still)",
             conflicts.total: "our per-stage conflicts (all stages)"}
  - name: comm-vs-moving
    title: "Scale: communication vs moving energy"
    metrics: [energy.communication, energy.moving]
    ylabel: "energy (battery %, sum over robots)"
    legend: {energy.communication: communication, energy.moving: moving}
  - name: comm-share
    title: "Scale: share of communication in the energy consumed"
    metrics: [energy.communication_share]
    ylabel: "communication / total"
  - name: comm-per-task
    title: "Scale: communication energy per task"
    metrics: [energy.communication_per_task]
    ylabel: "battery % per task"
