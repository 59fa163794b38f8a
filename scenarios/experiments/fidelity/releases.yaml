# docs/model.md §8: tasks released by time (the authors) or when the task before them is
# done (our former rule), dynamic 1+1+1 under the authors' system otherwise.
format: 1
name: fidelity-releases
description: "Dynamic 1+1+1: releases by time vs after the previous task"
scenario: scenarios/dynamic-1-1-1.yaml
seeds: {start: 1, count: 5}
sweep:
  - law: [Low_E, High_E, T+Low_E, T+High_E]
    set.tasks: [[{id: 1, center: [325, 475], radius: 200, duration: 100, release: {tick: 12}},
                 {id: 2, center: [1200, 700], radius: 100, duration: 25, release: {tick: 75, after: 1}},
                 {id: 3, center: [1075, 175], radius: 70, duration: 25, release: {tick: 150, after: 2}}]]
    label: "after {law}"
  - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "timed {law}"}
