"""Tree diagrams: ascii, unicode, Mermaid, Graphviz dot, SVG and PNG.

Every renderer is a pure function of a :class:`TreeDocument`: it draws the main tree with its
subtrees expanded in place (a SubTree node, then the subtree's root below it), then any tree
the main tree does not use. Literal ports are part of a node's label; ``blackboard=True``
adds every port's blackboard key and, in the graph formats, the data flow between nodes
through those keys. ``statuses`` (instance path -> ``SUCCESS``/``FAILURE``/``RUNNING``/
``INVALID``, see :mod:`.recorder`) colours each node by its status at one tick of a run;
the graph formats then carry a legend of the status colours. ``title`` (e.g. ``robot 3,
tick 80``) heads the diagram. In dot and the built-in SVG the blackboard view lists the keys
in one table (key, written by, read by) instead of an edge per port.

SVG comes from Graphviz ``dot`` when it is installed, else from a built-in layered layout;
PNG needs Graphviz.
"""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
import time
from collections.abc import Iterator
from typing import Any
from xml.sax.saxutils import escape

from ..errors import SassError
from . import build, catalogue, model
from .build import Const, Instance
from .model import NodeSpec, TreeDocument

FORMATS = ("ascii", "unicode", "mermaid", "dot", "svg", "png")
STATUSES = ("SUCCESS", "FAILURE", "RUNNING", "INVALID")
GRAPHVIZ_HINT = (
    "install Graphviz: 'apt-get install -y graphviz' (Debian/Ubuntu), 'brew install graphviz' "
    "(macOS) or 'conda install -c conda-forge graphviz'"
)

_KIND_FILL = {
    "control": "#dbe9f6",
    "decorator": "#e8def8",
    "action": "#ffffff",
    "condition": "#fff4d6",
    "subtree": "#e2f0d9",
    "unknown": "#eeeeee",
}
_STATUS_FILL = {
    "SUCCESS": "#9be29b",
    "FAILURE": "#f4a6a6",
    "RUNNING": "#ffd966",
    "INVALID": "#e0e0e0",
}
_KEY_FILL = "#f7f7f7"


# ----------------------------------------------------------------------------- the view


@dataclasses.dataclass(frozen=True)
class _Row:
    """One node as every renderer sees it."""

    inst: Instance
    depth: int
    kind: str
    level: str | None
    """The need a NeedsPriority child serves."""
    last: tuple[bool, ...]
    """For each ancestor level (and this one): is it the last child?"""

    @property
    def spec(self) -> NodeSpec:
        return self.inst.spec


def _kinds() -> dict[str, str]:
    cat = catalogue.catalogue()
    return {name: entry.kind for name, entry in cat.items()}


def roots(doc: TreeDocument) -> list[Instance]:
    """The main tree expanded, then each tree the main tree does not use."""
    main = build.expand(doc, namespace="/")
    used = {i.spec.tree for i in main.iterate() if i.spec.type == "SubTree"}
    used.add(doc.main)
    extra = [build.expand(doc, namespace="/", tree=t) for t in doc.trees if t not in used]
    return [main, *extra]


def _rows(doc: TreeDocument) -> Iterator[tuple[str, list[_Row]]]:
    from ..behaviours.needs import LEVELS

    kinds = _kinds()

    def walk(
        inst: Instance, depth: int, level: str | None, last: tuple[bool, ...]
    ) -> Iterator[_Row]:
        spec = inst.spec
        kind = "subtree" if spec.type == "SubTree" else kinds.get(spec.type, "unknown")
        yield _Row(inst, depth, kind, level, last)
        n = len(inst.children)
        for i, child in enumerate(inst.children):
            lvl = LEVELS[i] if spec.type == "NeedsPriority" and i < len(LEVELS) else None
            yield from walk(child, depth + 1, lvl, (*last, i == n - 1))

    for root in roots(doc):
        tree = root.path.split("/", 1)[0]
        yield tree, list(walk(root, 0, None, (True,)))


def type_label(spec: NodeSpec) -> str:
    """``Sequence memory=false``, ``HoldPosition stage=basic``, ``SubTree Selection``."""
    if spec.type == "SubTree":
        return f"SubTree {spec.tree}"
    extra = [f"{k}={catalogue.format_literal(v)}" for k, v in spec.params.items()]
    extra += [
        f"{k}={catalogue.format_literal(v)}"
        for k, v in spec.ports.items()
        if not model.is_reference(v)
    ]
    return " ".join([spec.type, *extra])


def _bound(b: build.Binding) -> str:
    return f"= {catalogue.format_literal(b.value)}" if isinstance(b, Const) else b


def _port_lines(row: _Row, directions: dict[tuple[str, str], str]) -> list[tuple[str, str, str]]:
    """(direction, port, key or literal) for each port the node binds to a key."""
    out: list[tuple[str, str, str]] = []
    spec = row.spec
    for port, b in row.inst.bindings.items():
        if spec.type != "SubTree" and not isinstance(b, str):
            continue  # literals are in the label already
        d = "remap" if spec.type == "SubTree" else directions.get((spec.type, port), "in")
        out.append((d, port, _bound(b)))
    return out


def _directions() -> dict[tuple[str, str], str]:
    out: dict[tuple[str, str], str] = {}
    for name, entry in catalogue.catalogue().items():
        for p in entry.ports:
            out[(name, p.name)] = "in" if p.direction == "input" else "out"
    return out


def _status_of(row: _Row, statuses: dict[str, str] | None) -> str | None:
    if statuses is None:
        return None
    path = row.inst.path
    if row.spec.type == "SubTree" and row.inst.children:
        path = row.inst.children[0].path
    return statuses.get(path, "INVALID")


def _short_path(path: str) -> str:
    """The last two parts of an instance path: ``selection/plan``."""
    return "/".join(path.split("/")[-2:])


def key_table(doc: TreeDocument) -> list[tuple[str, list[str], list[str]]]:
    """(key, nodes writing it, nodes reading it) for every blackboard key the trees use."""
    directions = _directions()
    keys: dict[str, tuple[list[str], list[str]]] = {}
    for _tree, rows in _rows(doc):
        for row in rows:
            for d, _port, key in _port_lines(row, directions):
                if d == "remap" or key.startswith("="):
                    continue
                writers, readers = keys.setdefault(key, ([], []))
                name = _short_path(row.inst.path)
                target = writers if d == "out" else readers
                if name not in target:
                    target.append(name)
    return [(k, w, r) for k, (w, r) in keys.items()]


# ----------------------------------------------------------------------------- text


def render_ascii(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> str:
    """The tree as plain ASCII text (``|--``, ``` `-- ```)."""
    return _text(doc, blackboard, statuses, ("|-- ", "`-- ", "|   ", "    "), title)


def render_unicode(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> str:
    """The tree as text with box-drawing characters."""
    return _text(doc, blackboard, statuses, ("├── ", "└── ", "│   ", "    "), title)


def _text(
    doc: TreeDocument,
    blackboard: bool,
    statuses: dict[str, str] | None,
    glyphs: tuple[str, str, str, str],
    title: str | None = None,
) -> str:
    tee, elbow, bar, blank = glyphs
    directions = _directions() if blackboard else {}
    out: list[str] = [title, ""] if title else []
    for tree, rows in _rows(doc):
        if out and out[-1] != "":
            out.append("")
        out.append(f"{tree}" + ("  (main)" if tree == doc.main else ""))
        for row in rows:
            if row.depth == 0:
                lead, under = "", ""
            else:
                lead = "".join(blank if last else bar for last in row.last[1:-1])
                lead += elbow if row.last[-1] else tee
                under = "".join(blank if last else bar for last in row.last[1:])
            text = f"{row.spec.name}  ({type_label(row.spec)})"
            if row.level:
                text += f"  [need: {row.level}]"
            status = _status_of(row, statuses)
            if status:
                text += f"  <{status}>"
            out.append(f"{lead}{text}")
            if blackboard:
                below = under + (bar if row.inst.children else blank)
                for d, port, key in _port_lines(row, directions):
                    arrow = "<-" if d in ("in", "remap") else "->"
                    out.append(f"{below}{d:<5} {port} {arrow} {key}".rstrip())
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------- mermaid


_MERMAID_SHAPES = {
    "control": ('["', '"]'),
    "decorator": ('[/"', '"\\]'),
    "action": ('("', '")'),
    "condition": ('(["', '"])'),
    "subtree": ('[["', '"]]'),
    "unknown": ('["', '"]'),
}


def _mermaid_text(text: str) -> str:
    return (
        text.replace("&", "#amp;").replace('"', "#quot;").replace("<", "#lt;").replace(">", "#gt;")
    )


def render_mermaid(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> str:
    """A Mermaid flowchart: paste it into Markdown inside a ```` ```mermaid ```` fence."""
    directions = _directions() if blackboard else {}
    lines = ["---", f"title: {_mermaid_text(title)}", "---"] if title else []
    lines.append("flowchart TD")
    edges: list[str] = []
    flow: list[str] = []
    keys: dict[str, str] = {}
    classes: dict[str, list[str]] = {}
    ids: dict[str, str] = {}
    n = 0
    for tree, rows in _rows(doc):
        parents: list[str] = []
        for row in rows:
            nid = f"n{n}"
            n += 1
            ids[row.inst.path] = nid
            del parents[row.depth :]
            label = f"{row.spec.name}<br/>{_mermaid_text(type_label(row.spec))}"
            if row.depth == 0 and tree != doc.main:
                label = f"{_mermaid_text(tree)}: {label}"
            a, b = _MERMAID_SHAPES.get(row.kind, _MERMAID_SHAPES["unknown"])
            lines.append(f"    {nid}{a}{label}{b}")
            if parents:
                tag = f"|{row.level}|" if row.level else ""
                edges.append(f"    {parents[-1]} -->{tag} {nid}")
            parents.append(nid)
            status = _status_of(row, statuses)
            classes.setdefault(status.lower() if status else row.kind, []).append(nid)
            if blackboard:
                for d, _port, key in _port_lines(row, directions):
                    if d == "remap" or key.startswith("="):
                        continue
                    if key not in keys:
                        keys[key] = f"k{len(keys)}"
                        lines.append(f'    {keys[key]}[("{_mermaid_text(key)}")]')
                    if d == "in":
                        flow.append(f"    {keys[key]} -.-> {nid}")
                    else:
                        flow.append(f"    {nid} -.-> {keys[key]}")
    lines += edges + flow
    if statuses is not None:
        lines.append('    subgraph legend["status"]')
        lines += [f'        legend_{st.lower()}["{st}"]' for st in STATUSES]
        lines.append("    end")
    for kind, fill in _KIND_FILL.items():
        lines.append(f"    classDef {kind} fill:{fill},stroke:#555")
    if statuses is not None:
        for status, fill in _STATUS_FILL.items():
            lines.append(f"    classDef {status.lower()} fill:{fill},stroke:#555")
    if keys:
        lines.append(f"    classDef key fill:{_KEY_FILL},stroke:#999,stroke-dasharray:3")
        classes["key"] = list(keys.values())
    for cls, members in classes.items():
        lines.append(f"    class {','.join(members)} {cls}")
    if statuses is not None:
        lines += [f"    class legend_{st.lower()} {st.lower()}" for st in STATUSES]
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- dot

_DOT_SHAPES = {
    "control": "box",
    "decorator": "hexagon",
    "action": "box",
    "condition": "ellipse",
    "subtree": "component",
    "unknown": "box",
}


def _dot_text(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def _html(text: str) -> str:
    return escape(text, {'"': "&quot;"})


def _dot_key_table(doc: TreeDocument) -> str:
    """The blackboard as one HTML-label node: key, written by, read by."""
    rows = [
        '<TR><TD BGCOLOR="#e6e6e6"><B>key</B></TD><TD BGCOLOR="#fbe3cf"><B>written by</B></TD>'
        '<TD BGCOLOR="#d7e6f8"><B>read by</B></TD></TR>'
    ]
    for key, writers, readers in key_table(doc):
        rows.append(
            f'<TR><TD ALIGN="LEFT">{_html(key)}</TD>'
            f'<TD ALIGN="LEFT">{_html(", ".join(writers) or "-")}</TD>'
            f'<TD ALIGN="LEFT">{_html(", ".join(readers) or "-")}</TD></TR>'
        )
    table = "".join(rows)
    return (
        '  blackboard [shape=plaintext, style="", fontsize=9, label=<<TABLE BORDER="0" '
        f'CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">{table}</TABLE>>];'
    )


def _dot_legend() -> list[str]:
    out = [
        "  subgraph cluster_legend {",
        '    label="status"; fontsize=9; color="#999999";',
    ]
    names = []
    for status in STATUSES:
        out.append(
            f'    legend_{status.lower()} [label="{status}", shape=box, style="filled,rounded", '
            f'fillcolor="{_STATUS_FILL[status]}", fontsize=8];'
        )
        names.append(f"legend_{status.lower()}")
    out.append(f"    {{rank=same; {'; '.join(names)};}}")
    out.append("  }")
    return out


def render_dot(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> str:
    """Graphviz dot text (``dot -Tsvg`` draws it)."""
    out = [
        f'digraph "{_dot_text(doc.main)}" {{',
        "  rankdir=TB;",
        "  ordering=out;",
        '  node [fontname="Helvetica", fontsize=10, style="filled", penwidth=0.8];',
        '  edge [fontname="Helvetica", fontsize=8, arrowsize=0.6, color="#555555"];',
    ]
    if title:
        out.append(f'  label="{_dot_text(title)}"; labelloc=t; fontname="Helvetica"; fontsize=12;')
    n = 0
    deepest = ("", -1)
    for tree, rows in _rows(doc):
        parents: list[str] = []
        for row in rows:
            nid = f"n{n}"
            n += 1
            if row.depth > deepest[1]:
                deepest = (nid, row.depth)
            del parents[row.depth :]
            label = f"{row.spec.name}\\n{_dot_text(type_label(row.spec))}"
            if row.depth == 0 and tree != doc.main:
                label = f"{_dot_text(tree)}: {label}"
            status = _status_of(row, statuses)
            fill = _STATUS_FILL[status] if status else _KIND_FILL.get(row.kind, "#eeeeee")
            style = "filled,rounded" if row.kind in ("control", "action") else "filled"
            if row.kind == "control":
                style += ",bold"
            out.append(
                f'  {nid} [label="{label}", shape={_DOT_SHAPES.get(row.kind, "box")}, '
                f'style="{style}", fillcolor="{fill}"];'
            )
            if parents:
                tag = f' [label="{row.level}"]' if row.level else ""
                out.append(f"  {parents[-1]} -> {nid}{tag};")
            parents.append(nid)
    if blackboard and key_table(doc):
        out.append(_dot_key_table(doc))
        out.append(f"  {deepest[0]} -> blackboard [style=invis];")  # the table below the tree
    if statuses is not None:
        out += _dot_legend()
    out.append("}")
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------- svg / png


def has_graphviz() -> bool:
    return shutil.which("dot") is not None


def _graphviz(dot: str, fmt: str) -> bytes:
    exe = shutil.which("dot")
    if exe is None:
        raise SassError(f"{fmt} needs Graphviz's 'dot', which is not installed", fix=GRAPHVIZ_HINT)
    done = subprocess.run([exe, f"-T{fmt}"], input=dot.encode(), capture_output=True, check=False)
    if done.returncode != 0:
        raise SassError(f"Graphviz failed: {done.stderr.decode(errors='replace').strip()}")
    return done.stdout


def render_svg(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    engine: str = "auto",
    title: str | None = None,
) -> str:
    """SVG by Graphviz (``engine="graphviz"``) or the built-in layout (``"builtin"``);
    ``"auto"`` takes Graphviz when it is installed."""
    if engine not in ("auto", "graphviz", "builtin"):
        raise SassError(f"unknown SVG engine '{engine}'", fix="use auto, graphviz or builtin")
    if engine == "graphviz" or (engine == "auto" and has_graphviz()):
        dot = render_dot(doc, blackboard=blackboard, statuses=statuses, title=title)
        return _graphviz(dot, "svg").decode()
    return render_svg_builtin(doc, blackboard=blackboard, statuses=statuses, title=title)


def render_png(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> bytes:
    """PNG by Graphviz."""
    dot = render_dot(doc, blackboard=blackboard, statuses=statuses, title=title)
    return _graphviz(dot, "png")


_CHAR_W = 6.6
_LINE_H = 14.0
_PAD_X = 8.0
_PAD_Y = 6.0
_GAP_X = 14.0
_GAP_Y = 36.0


def render_svg_builtin(
    doc: TreeDocument,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    title: str | None = None,
) -> str:
    """SVG from a layered tree layout in pure Python (no Graphviz): linear in the nodes."""
    directions = _directions() if blackboard else {}
    boxes: list[dict[str, Any]] = []
    offset_x = 0.0
    for tree, rows in _rows(doc):
        nodes: list[dict[str, Any]] = []
        stack: list[dict[str, Any]] = []
        for row in rows:
            texts = [row.spec.name, type_label(row.spec)]
            if row.depth == 0 and tree != doc.main:
                texts[0] = f"{tree}: {texts[0]}"
            if row.level:
                texts.append(f"need: {row.level}")
            if blackboard:
                for d, port, key in _port_lines(row, directions):
                    arrow = "<-" if d in ("in", "remap") else "->"
                    texts.append(f"{d} {port} {arrow} {key}")
            w = max(len(t) for t in texts) * _CHAR_W + 2 * _PAD_X
            h = len(texts) * _LINE_H + 2 * _PAD_Y
            box = {"row": row, "texts": texts, "w": w, "h": h, "kids": [], "status": None}
            box["status"] = _status_of(row, statuses)
            del stack[row.depth :]
            if stack:
                stack[-1]["kids"].append(box)
            stack.append(box)
            nodes.append(box)
        root = nodes[0]
        _measure(root)
        _place(root, offset_x, 0.0, _level_heights(root))
        offset_x += root["band"] + 3 * _GAP_X
        boxes += nodes
    top = 0.0
    head: list[str] = []
    if title:
        head.append(
            f'<text x="0" y="{_LINE_H:.1f}" font-size="14" font-weight="bold">'
            f"{escape(title)}</text>"
        )
        top += 2 * _LINE_H
    if statuses is not None:
        head += _svg_legend(top)
        top += 2 * _LINE_H
    for b in boxes:
        b["y"] += top
    width = max((b["x"] + b["w"] / 2 for b in boxes), default=0.0) + _GAP_X
    height = max((b["y"] + b["h"] for b in boxes), default=0.0) + _GAP_X
    tail: list[str] = []
    if blackboard:
        tail, table_w, table_h = _svg_key_table(doc, height + _GAP_Y)
        width = max(width, table_w)
        height += _GAP_Y + table_h
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="-{_GAP_X} -{_GAP_X} {width + _GAP_X:.0f} {height + _GAP_X:.0f}" '
        'font-family="Helvetica, Arial, sans-serif" font-size="11">',
        f"<title>{escape(title or doc.main)}</title>",
        *head,
    ]
    for b in boxes:
        for k in b["kids"]:
            x1, y1 = b["x"], b["y"] + b["h"]
            x2, y2 = k["x"], k["y"]
            ym = (y1 + y2) / 2
            out.append(
                f'<path d="M{x1:.1f},{y1:.1f} V{ym:.1f} H{x2:.1f} V{y2:.1f}" fill="none" '
                'stroke="#555" stroke-width="0.8"/>'
            )
    for b in boxes:
        row = b["row"]
        fill = _STATUS_FILL[b["status"]] if b["status"] else _KIND_FILL.get(row.kind, "#eee")
        x0, y0 = b["x"] - b["w"] / 2, b["y"]
        rx = 8 if row.kind in ("action", "condition") else 2
        width_attr = "1.6" if row.kind == "control" else "0.8"
        out.append(
            f'<g><title>{escape(row.inst.path)}</title><rect x="{x0:.1f}" y="{y0:.1f}" '
            f'width="{b["w"]:.1f}" height="{b["h"]:.1f}" rx="{rx}" fill="{fill}" '
            f'stroke="#555" stroke-width="{width_attr}"/>'
        )
        for i, text in enumerate(b["texts"]):
            ty = y0 + _PAD_Y + (i + 0.8) * _LINE_H
            weight = ' font-weight="bold"' if i == 0 else ""
            size = ' font-size="9" fill="#444"' if i >= 2 else ""
            out.append(
                f'<text x="{b["x"]:.1f}" y="{ty:.1f}" text-anchor="middle"{weight}{size}>'
                f"{escape(text)}</text>"
            )
        out.append("</g>")
    out += tail
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _svg_legend(y: float) -> list[str]:
    """Status swatches (circles, so that every rect is a node)."""
    out = [f'<g class="legend"><text x="0" y="{y + _LINE_H:.1f}" font-weight="bold">status</text>']
    x = 50.0
    for status in STATUSES:
        out.append(
            f'<circle cx="{x:.1f}" cy="{y + _LINE_H * 0.65:.1f}" r="6" '
            f'fill="{_STATUS_FILL[status]}" stroke="#555" stroke-width="0.8"/>'
            f'<text x="{x + 10:.1f}" y="{y + _LINE_H:.1f}">{status}</text>'
        )
        x += 10 + len(status) * _CHAR_W + 24
    out.append("</g>")
    return out


def _svg_key_table(doc: TreeDocument, y: float) -> tuple[list[str], float, float]:
    """The blackboard's keys as a text table: key, written by, read by."""
    rows = [("key", "written by", "read by")]
    rows += [(k, ", ".join(w) or "-", ", ".join(r) or "-") for k, w, r in key_table(doc)]
    widths = [max(len(r[i]) for r in rows) * _CHAR_W * 0.9 + 16 for i in range(3)]
    xs = [0.0, widths[0], widths[0] + widths[1]]
    out = ['<g class="blackboard" font-size="10">']
    for j, row in enumerate(rows):
        ty = y + (j + 0.8) * _LINE_H
        weight = ' font-weight="bold"' if j == 0 else ""
        for i, text in enumerate(row):
            out.append(f'<text x="{xs[i]:.1f}" y="{ty:.1f}"{weight}>{escape(text)}</text>')
        if j == 0:
            out.append(
                f'<line x1="0" y1="{ty + 4:.1f}" x2="{sum(widths):.1f}" y2="{ty + 4:.1f}" '
                'stroke="#555" stroke-width="0.8"/>'
            )
    out.append("</g>")
    return out, sum(widths), len(rows) * _LINE_H


def _measure(box: dict[str, Any]) -> None:
    """Each subtree's band width: its own box or its children side by side (post-order)."""
    order: list[dict[str, Any]] = []
    todo = [box]
    while todo:
        b = todo.pop()
        order.append(b)
        todo.extend(b["kids"])
    for b in reversed(order):
        kids = sum(k["band"] for k in b["kids"]) + _GAP_X * max(len(b["kids"]) - 1, 0)
        b["band"] = max(b["w"], kids)


def _level_heights(box: dict[str, Any]) -> list[float]:
    heights: list[float] = []
    todo = [(box, 0)]
    while todo:
        b, d = todo.pop()
        if d == len(heights):
            heights.append(0.0)
        heights[d] = max(heights[d], b["h"])
        todo.extend((k, d + 1) for k in b["kids"])
    tops = [0.0]
    for h in heights[:-1]:
        tops.append(tops[-1] + h + _GAP_Y)
    return tops


def _place(box: dict[str, Any], left: float, _top: float, tops: list[float]) -> None:
    todo = [(box, left, 0)]
    while todo:
        b, x, d = todo.pop()
        b["x"] = x + b["band"] / 2
        b["y"] = tops[d]
        kids_w = sum(k["band"] for k in b["kids"]) + _GAP_X * max(len(b["kids"]) - 1, 0)
        cx = x + (b["band"] - kids_w) / 2
        for k in b["kids"]:
            todo.append((k, cx, d + 1))
            cx += k["band"] + _GAP_X


# ----------------------------------------------------------------------------- dispatch


def render(
    doc: TreeDocument,
    fmt: str,
    *,
    blackboard: bool = False,
    statuses: dict[str, str] | None = None,
    engine: str = "auto",
    title: str | None = None,
) -> str | bytes:
    """Any of :data:`FORMATS`; ``png`` is bytes, the others text."""
    kw: dict[str, Any] = {"blackboard": blackboard, "statuses": statuses, "title": title}
    if fmt == "ascii":
        return render_ascii(doc, **kw)
    if fmt == "unicode":
        return render_unicode(doc, **kw)
    if fmt == "mermaid":
        return render_mermaid(doc, **kw)
    if fmt == "dot":
        return render_dot(doc, **kw)
    if fmt == "svg":
        return render_svg(doc, engine=engine, **kw)
    if fmt == "png":
        return render_png(doc, **kw)
    raise SassError(f"unknown format '{fmt}'", fix=f"use one of {', '.join(FORMATS)}")


# ----------------------------------------------------------------------------- benchmarks


def synthetic_tree_document(n_nodes: int, *, branching: int = 4) -> TreeDocument:
    """A valid document of exactly ``n_nodes`` nodes (composites over leaves), to time the
    renderers on large trees. Node ``i`` has children ``b*i+1 .. b*i+b`` (heap order)."""
    if n_nodes < 1:
        raise ValueError("n_nodes must be at least 1")
    leaves: tuple[tuple[str, dict[str, Any]], ...] = (
        ("Idle", {}),
        ("MoveApart", {}),
        ("HoldPosition", {"stage": "hold", "task": "{task}"}),
        ("ResetNegotiation", {"level": "{level}"}),
    )

    def node(i: int, parent: str) -> NodeSpec:
        kids = [j for j in range(branching * i + 1, branching * i + branching + 1) if j < n_nodes]
        if not kids:
            ntype, ports = leaves[i % len(leaves)]
            name = f"n{i}"
            return NodeSpec(ntype, name, f"{parent}/{name}", None, ports=dict(ports))
        ntype = "Sequence" if (i // branching) % 2 == 0 else "Selector"
        name = f"n{i}"
        path = f"{parent}/{name}"
        children = tuple(node(j, path) for j in kids)
        return NodeSpec(ntype, name, path, None, params={"memory": True}, children=children)

    root = node(0, "Synthetic")
    return TreeDocument(path="<synthetic>", main="Synthetic", trees={"Synthetic": root}, ports={})


def render_benchmark(n_nodes: int = 1000, *, engine: str = "auto") -> dict[str, float]:
    """Seconds to render a synthetic tree of ``n_nodes`` nodes in each text format and SVG."""
    doc = synthetic_tree_document(n_nodes)
    out: dict[str, float] = {}
    for fmt in ("ascii", "mermaid", "dot"):
        t = time.perf_counter()
        render(doc, fmt)
        out[fmt] = time.perf_counter() - t
    t = time.perf_counter()
    render_svg(doc, engine="builtin")
    out["svg-builtin"] = time.perf_counter() - t
    if engine != "builtin" and has_graphviz():
        t = time.perf_counter()
        render_svg(doc, engine="graphviz")
        out["svg-graphviz"] = time.perf_counter() - t
    return out
