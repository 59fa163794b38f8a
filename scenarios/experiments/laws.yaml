# SPEC §7 "laws": heterogeneous batteries N(90, 30), 20 robots, 3 tasks; the four
# priority laws and CATA_U (with Low_E); ten trials.
format: 1
name: laws
description: "Priority laws with heterogeneous batteries N(90, 30)"
scenario: scenarios/laws.yaml
seeds: {start: 1, count: 10}
sweep:
  - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "{law}"}
  - {law: Low_E, formation: cata-u, label: CATA_U}
figures:
  - name: conflicts
    title: "Laws, batteries N(90, 30): conflict frequency"
    metrics: [conflicts.total, routing_waits]
    ylabel: count
    legend: {conflicts.total: "conflicts (all stages)",
             routing_waits: "robot-ticks held by routing (authors' count)"}
  - name: comm-energy
    title: "Laws: communication energy"
    metrics: [energy.communication]
    ylabel: "energy (battery %, sum over robots)"
  - name: system-energy
    title: "Laws: system energy"
    metrics: [energy.total]
    ylabel: "energy consumed (battery %, sum over robots)"
