# docs/model.md §8: CATA_U's reward length scale, 200 px (our former default) vs the
# authors' 100 x step = 1000 px, static scenario under Low_E as in the paper.
format: 1
name: fidelity-cata-u
description: "Static, CATA_U: length scale L = 200 vs 1000 px"
scenario: scenarios/static.yaml
seeds: {start: 1, count: 5}
sweep:
  - {law: Low_E, formation: cata-u, set.planner_params: [{formation: {L: 200}}], label: "L 200"}
  - {law: Low_E, formation: cata-u, label: "L 1000"}
