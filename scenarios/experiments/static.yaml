# SPEC §7 "static": the paper's static task assignment. 20 robots, 3 tasks released at
# 5 s, batteries N(90, 10); the four priority laws with the distance matrix, and CATA_U
# (compared with Low_E, as the paper does). Ten trials: seed k draws the k-th set of
# initial batteries, the same set for every law.
format: 1
name: static
description: "Static task assignment, 20 robots + 3 tasks: priority laws and CATA_U"
scenario: scenarios/static.yaml
seeds: {start: 1, count: 10}
# The paper's system (the scenario's defaults: paper-stop-go routing, every robot in every
# routing round) beside the improved planner (priority-stop-go with detours, proposals
# exchanged within collision reach), on the same seeds.
sweep:
  - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "{law}"}
  - {law: Low_E, formation: cata-u, label: CATA_U}
  - {law: [Low_E, High_E, T+Low_E, T+High_E], routing: priority-stop-go, set.negotiation.routing_round: local,
     label: "{law} improved"}
  - {law: Low_E, formation: cata-u, routing: priority-stop-go, set.negotiation.routing_round: local, label: CATA_U improved}
figures:
  - name: conflicts
    title: "Static, 20 robots + 3 tasks: conflict frequency"
    metrics: [conflicts.paper, conflicts.total]
    ylabel: count
    legend: {conflicts.paper: "conflicts, the paper's measure (robot-ticks held still)",
             conflicts.total: "our per-stage conflicts (all stages)"}
  - name: energy
    title: "Static: total energy with and without negotiation cost"
    metrics: [energy.total, energy.without_communication]
    ylabel: "energy consumed (battery %, sum over robots)"
    legend: {energy.total: "with negotiation", energy.without_communication: "without negotiation"}
  - name: distance
    title: "Static: total travel distance"
    metrics: [distance.total]
    ylabel: "distance (px, sum over robots)"
