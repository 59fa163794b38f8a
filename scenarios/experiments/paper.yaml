# Every experiment of the paper (SPEC §7), ten trials each:
#   sass experiment run scenarios/experiments/paper.yaml --out results/paper
#   sass experiment plot results/paper && sass experiment report results/paper
format: 1
name: paper
description: "Yang & Parasuraman, every experiment of the evaluation"
include: [static.yaml, scale.yaml, laws.yaml, task-order.yaml, dynamic.yaml]
seeds: {start: 1, count: 10}
