"""What a data file may ask of this machine: the bounds every loader checks before it allocates.

A scenario, tree or experiment file is data that people download and share. These bounds
keep a small file from exhausting the machine (an alias bomb, a file nested a thousand deep,
a billion robots): each is checked while or right after the file is read, before anything
the size of the request is built, and a breach is one line naming the file and the limit.
``docs/security.md`` explains the choice of each figure.
"""

from __future__ import annotations

MAX_FILE_BYTES = 16 * 1024 * 1024
"""A data file larger than this is refused before it is parsed."""

MAX_YAML_NODES = 1_000_000
"""Values a YAML file may expand to, aliases counted at every use (billion-laughs bound)."""

MAX_DEPTH = 64
"""Nesting depth of mappings and lists in YAML, and of elements in XML."""

MAX_ROBOTS = 100_000
"""Robots in one scenario (every robot has a tree; see benchmarks/ for the cost of one)."""

MAX_TASKS = 10_000
"""Tasks in one scenario."""

MAX_TICKS = 10_000_000
"""``tick_limit``: the longest run a scenario may ask for."""

MAX_SEEDS = 10_000
"""Seeds (trials per cell) in one experiment."""

MAX_TRIALS = 100_000
"""Trials (cells x seeds) in one experiment file or suite."""

MAX_CELLS = 100_000
"""Cells of one experiment's sweep (the product of its axes)."""

MAX_CANVAS = 1e7
"""Width or height of the world in px (a robot of radius 10 is 1e-6 of it)."""

MAX_TREE_NODES = 10_000
"""Nodes of one tree document, subtrees expanded."""

MAX_LABEL_WIDTH = 64
"""Width a label template may pad a field to (``{law:>10}``)."""
