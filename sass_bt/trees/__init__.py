"""Tree files: the YAML format, its validation, building py_trees trees, XML and diagrams.

``model`` is the data model, ``loader`` reads and validates YAML, ``build`` expands and
builds py_trees trees, ``xml`` speaks BehaviorTree.CPP, ``render`` draws, ``catalogue``
lists the node types, ``recorder`` records node statuses of a run, ``cli`` is ``sass tree``.
"""

from .build import build_tree, build_trees, expand, tree_path
from .loader import check_tree_file, load_tree_file
from .model import NodeSpec, TreeDocument, node_types

__all__ = [
    "NodeSpec",
    "TreeDocument",
    "build_tree",
    "build_trees",
    "check_tree_file",
    "expand",
    "load_tree_file",
    "node_types",
    "tree_path",
]
