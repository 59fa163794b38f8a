"""sass-bt: the Self-Adaptive Swarm System on py_trees."""
