# SPEC §7 "laws": heterogeneous batteries N(90, 30), 20 robots, 3 tasks; the four
# priority laws and CATA_U (with Low_E); ten trials.
format: 1
name: laws
description: "Priority laws with heterogeneous batteries N(90, 30)"
scenario: scenarios/laws.yaml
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
    title: "Laws, batteries N(90, 30): conflict frequency"
    metrics: [conflicts.paper, conflicts.total]
    ylabel: count
    legend: {conflicts.paper: "conflicts, the paper's measure (robot-ticks held still)",
             conflicts.total: "our per-stage conflicts (all stages)"}
  - name: comm-energy
    title: "Laws: communication energy"
    metrics: [energy.communication]
    ylabel: "energy (battery %, sum over robots)"
  - name: system-energy
    title: "Laws: system energy"
    metrics: [energy.total]
    ylabel: "energy consumed (battery %, sum over robots)"
