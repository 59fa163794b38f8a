# The measured effect of each fidelity decision (docs/model.md §8), five seeds each:
#   sass experiment run scenarios/experiments/fidelity.yaml --out docs/results/fidelity
#   sass experiment report docs/results/fidelity
format: 1
name: fidelity
description: "The authors' system against our former model, one decision at a time"
include: [fidelity/static-chain.yaml, fidelity/releases.yaml, fidelity/cata-u.yaml,
          fidelity/laws-floor.yaml]
