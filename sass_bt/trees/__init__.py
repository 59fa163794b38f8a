"""Tree files: the YAML format, its validation and the construction of py_trees trees."""

from .loader import NodeSpec, TreeDocument, build_tree, load_tree_file, node_types

__all__ = ["NodeSpec", "TreeDocument", "build_tree", "load_tree_file", "node_types"]
