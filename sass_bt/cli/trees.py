"""``sass tree validate|export|import|render`` and ``sass nodes``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..errors import SassError, TreeError
from ..trees import catalogue, cpp, loader, model, recorder, render, writer, xml

_SUFFIX_FORMATS = {
    ".txt": "ascii",
    ".mmd": "mermaid",
    ".mermaid": "mermaid",
    ".dot": "dot",
    ".gv": "dot",
    ".svg": "svg",
    ".png": "png",
}


def register(subparsers: Any) -> None:
    tree = subparsers.add_parser("tree", help="validate, convert and draw tree files")
    sub = tree.add_subparsers(dest="tree_command", required=True)

    v = sub.add_parser("validate", help="check tree files (YAML or BT.CPP XML); non-zero on error")
    v.add_argument("files", nargs="+", metavar="FILE")
    from .app import add_allow_import

    add_allow_import(v)
    v.set_defaults(func=cmd_validate)

    e = sub.add_parser(
        "export", help="write a tree file as BehaviorTree.CPP XML (Groot2), YAML or a C++ header"
    )
    e.add_argument("file", metavar="FILE")
    fmt = e.add_mutually_exclusive_group(required=True)
    fmt.add_argument("--xml", action="store_true", help="BehaviorTree.CPP XML, format 4")
    fmt.add_argument("--yaml", action="store_true", help="the YAML tree format, normalised")
    fmt.add_argument(
        "--cpp-header",
        action="store_true",
        help="C++ declarations (providedPorts) of the node types the XML names, for BT.CPP",
    )
    e.add_argument(
        "--dialect",
        choices=xml.DIALECTS,
        default="btcpp",
        help="btcpp: BT.CPP's own control nodes (Groot2); py_trees: what "
        "py_trees.parsers.behaviour_tree_xml builds (default: btcpp)",
    )
    e.add_argument("-o", "--output", metavar="OUT", help="output file (default: stdout)")
    e.set_defaults(func=cmd_export)

    i = sub.add_parser("import", help="read BehaviorTree.CPP XML back into the YAML format")
    i.add_argument("file", metavar="FILE.xml")
    i.add_argument("-o", "--output", metavar="OUT.yaml", help="output file (default: stdout)")
    i.set_defaults(func=cmd_import)

    r = sub.add_parser("render", help="draw a tree: ascii, unicode, mermaid, dot, svg, png")
    r.add_argument("file", metavar="FILE")
    r.add_argument(
        "--format",
        choices=render.FORMATS,
        help="default: from the -o suffix, else ascii",
    )
    r.add_argument("-o", "--output", metavar="OUT", help="output file (default: stdout)")
    r.add_argument(
        "--blackboard", action="store_true", help="show each node's keys and the data flow"
    )
    r.add_argument(
        "--run", metavar="DIR", help=f"colour by status: a run's --out dir ({recorder.FILE_NAME})"
    )
    r.add_argument("--robot", type=int, default=1, help="robot id of --run (default: 1)")
    r.add_argument("--tick", type=int, help="tick of --run (default: the last recorded)")
    r.add_argument(
        "--engine",
        choices=("auto", "graphviz", "builtin"),
        default="auto",
        help="SVG layout: Graphviz if installed (auto), or the built-in one",
    )
    r.set_defaults(func=cmd_render)

    n = subparsers.add_parser("nodes", help="list every node type with its ports")
    n.add_argument("--xml", action="store_true", help="as a BehaviorTree.CPP TreeNodesModel")
    n.set_defaults(func=cmd_nodes)


def load_any(path: str) -> model.TreeDocument:
    """A YAML tree file, or BT.CPP XML by its ``.xml`` suffix."""
    if Path(path).suffix.lower() == ".xml":
        return loader.import_xml(path)
    return loader.load_tree_file(path)


def _emit(text: str | bytes, output: str | None) -> None:
    if output:
        from .. import outputs

        out = outputs.output_file(output)
        if isinstance(text, bytes):
            outputs.write_bytes(out, text)
        else:
            outputs.write_text(out, text)
        size = len(text if isinstance(text, bytes) else text.encode("utf-8"))
        print(f"wrote {out} ({size} bytes)")
        return
    if isinstance(text, bytes):
        if sys.stdout.isatty():
            raise SassError("PNG is binary", fix="give -o FILE.png")
        sys.stdout.buffer.write(text)
        sys.stdout.flush()
        return
    sys.stdout.write(text)


def cmd_validate(args: argparse.Namespace) -> int:
    bad = 0
    for path in args.files:
        if Path(path).suffix.lower() == ".xml":
            _, errors = loader.check_xml_file(path)
        else:
            _, errors = loader.check_tree_file(path)
        for err in errors:
            print(str(err), file=sys.stderr)
        if errors:
            bad += 1
        else:
            print(f"{path}: ok")
    return 1 if bad else 0


def cmd_export(args: argparse.Namespace) -> int:
    doc = load_any(args.file)
    if args.cpp_header:
        text = cpp.cpp_header(doc)
    elif args.yaml:
        text = writer.dump_yaml(doc)
    else:
        text = xml.export_xml(doc, dialect=args.dialect)
    _emit(text, args.output)
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    doc = loader.import_xml(args.file)
    _emit(writer.dump_yaml(doc, header=f"Imported from {Path(args.file).name}."), args.output)
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    fmt = args.format
    if fmt is None:
        fmt = (
            _SUFFIX_FORMATS.get(Path(args.output).suffix.lower(), "ascii")
            if args.output
            else "ascii"
        )
    doc = load_any(args.file)
    statuses = None
    title = None
    if args.run:
        tick = args.tick
        if tick is None:
            data = recorder.read_recording(args.run)
            entry = data["robots"].get(str(args.robot), {})
            changes = entry.get("changes") or [[0]]
            tick = int(changes[-1][0])
        statuses = recorder.load_statuses(args.run, args.robot, tick)
        title = f"robot {args.robot}, tick {tick} ({Path(args.run).name})"
        paths = {i.path for root in render.roots(doc) for i in root.iterate()}
        if not paths & set(statuses):
            raise TreeError(
                f"the recording in {args.run} is of another tree",
                file=args.file,
                fix="render the tree file the run used",
            )
    elif args.tick is not None:
        raise SassError("--tick needs --run DIR")
    out = render.render(
        doc, fmt, blackboard=args.blackboard, statuses=statuses, engine=args.engine, title=title
    )
    _emit(out, args.output)
    return 0


def cmd_nodes(args: argparse.Namespace) -> int:
    if args.xml:
        sys.stdout.write(xml.tree_nodes_model_xml())
    else:
        sys.stdout.write(catalogue.format_catalogue(catalogue.catalogue()))
    return 0
