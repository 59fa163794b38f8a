# Self-adaptation under faults (beyond the paper): the static scenario with lossy links
# (0, 10, 30, 50 % of messages lost) and with 0 to 3 robots breaking down mid-route.
# Completion, conflicts and energy show what each fault costs; five trials per cell.
format: 1
name: faults
description: "Static scenario under message loss and robot failures"
scenario: scenarios/static.yaml
seeds: {start: 1, count: 5}
overrides: {comm: {patience: 6}}
sweep:
  - {message_loss: [0.0, 0.1, 0.3, 0.5], label: "loss {message_loss}"}
  - {"set.failures": [[{robot: 7, tick: 120}]], label: "1 failure"}
  - {"set.failures": [[{robot: 7, tick: 120}, {robot: 14, tick: 160}]], label: "2 failures"}
  - {"set.failures": [[{robot: 7, tick: 120}, {robot: 14, tick: 160}, {robot: 3, tick: 200}]],
     label: "3 failures"}
figures:
  - name: completion
    title: "Faults: tasks completed"
    metrics: [tasks_completed]
    ylabel: "tasks completed (of 3)"
  - name: conflicts
    title: "Faults: conflicts"
    metrics: [conflicts.paper, conflicts.total]
    legend: {conflicts.paper: "the paper's measure (robot-ticks held still)",
             conflicts.total: "our per-stage conflicts"}
    ylabel: count
  - name: energy
    title: "Faults: energy"
    metrics: [energy.total, energy.communication]
    ylabel: "energy consumed (battery %, sum over robots)"
