"""The dependency graph of a chapter's claims as SVG, laid out by igraph's Sugiyama layout.

Nodes are the chapter's claims, plus the claims of other chapters they use (drawn grey, linked to
their pages); an edge runs from a used claim to the claim that uses it (``uses``, grey) and from a
printed claim to its corrected form (``corrects``, red, dashed).  Claims without any such edge are
set out in rows below the graph.

As in the Lean blueprints, a node carries two statuses: its **border** is the claim's own verdict
(its own evidence), its **fill** the headline verdict (the verdict once the claims it uses are taken
into account).  The shape says what the claim is: a pill for a theorem, lemma, proposition or
corollary, a rectangle for a proof step or definition, a cut-corner box for an example or remark.
A labelled variant has a dashed border, a finding a thick one, a proof gap a red dot.

Layout: `igraph <https://python.igraph.org>`_ (``Graph.layout_sugiyama``: layering, crossing
reduction by the barycenter heuristic, dummy vertices routing long edges).  It is a well-kept
library whose wheels bundle its C core, so ``pip install`` is all it needs -- no Graphviz binary
-- and it lays out a few hundred nodes in milliseconds.  Layers run left to right, so a wide layer
becomes a tall column that scrolls, and labels are never squeezed.

Size: a long edge is drawn through one bend per layer it crosses, so a graph whose claims each use
all earlier ones would need cubically many.  When more than :data:`MAX_EDGES` edges or
:data:`MAX_BENDS` bends would be drawn, the graph is drawn with its transitive reduction (an edge
implied by a longer path is left out, and the page says how many); when that is still too large,
its claims are set out in rows without edges.  Every edge is always in the site's ``links.json``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from html import escape
from typing import Any

__all__ = ["Graph", "chapter_graph", "COLORS", "NODE_W", "NODE_H"]

#: verdict -> (border / strong colour, fill / light colour)
COLORS: dict[str, tuple[str, str]] = {
    "proved": ("#1a7f37", "#a7e3b5"),
    "certified": ("#2da44e", "#dafbe1"),
    "supported": ("#0969da", "#cfe6ff"),
    "unjustified": ("#bf8700", "#fff1c2"),
    "refuted": ("#cf222e", "#ffd0d0"),
    "ill-formed": ("#8250df", "#eadcff"),
    "inapplicable": ("#6e7781", "#e6e8eb"),
    "unchecked": ("#8c959f", "#ffffff"),
    "error": ("#bf3989", "#ffd6ec"),
}
_EXTERNAL = ("#8c959f", "#f6f8fa")

NODE_W, NODE_H = 236, 26
_COL = NODE_W + 96  # distance between layers (left to right)
_ROW = NODE_H + 14  # distance between nodes of a layer
_PAD = 24
_LABEL_CHARS = 33

_RESULTS = ("theorem", "lemma", "proposition", "corollary")

#: Most edges of one drawn graph (beyond, its transitive reduction is drawn).
MAX_EDGES = 3000
#: Most bends (layers crossed by long edges) of one drawn graph (beyond, its transitive reduction is drawn).
MAX_BENDS = 12_000


@dataclass(frozen=True)
class Graph:
    """A drawn graph: the SVG text, its size and what it holds."""

    svg: str
    width: int
    height: int
    nodes: tuple[str, ...]
    edges: tuple[tuple[str, str, str], ...]  # (from, to, "uses" | "corrects")
    boxes: Mapping[str, tuple[float, float]]  # node -> top-left corner
    layout: str
    total_edges: int = -1  # edges of the claims, drawn or not (-1: all drawn)
    note: str = ""  # what was left out of the drawing, and why


def _short(cid: str, chapter: int) -> str:
    s = cid.removeprefix(f"ch{chapter}.")
    return s if len(s) <= _LABEL_CHARS else s[: _LABEL_CHARS - 1] + "\u2026"


def _shape(kind: str, x: float, y: float, stroke: str, fill: str, width: float, dash: str) -> str:
    common = f'fill="{fill}" stroke="{stroke}" stroke-width="{width}"' + (f' stroke-dasharray="{dash}"' if dash else "")
    w, h = NODE_W, NODE_H
    if kind in _RESULTS:
        return f'<rect x="{x:.1f}" y="{y:.1f}" width="{w}" height="{h}" rx="{h / 2:.0f}" {common}/>'
    if kind in ("example", "remark"):
        c = 7
        pts = [(x + c, y), (x + w - c, y), (x + w, y + c), (x + w, y + h - c), (x + w - c, y + h), (x + c, y + h)]
        pts += [(x, y + h - c), (x, y + c)]
        return '<polygon points="' + " ".join(f"{a:.1f},{b:.1f}" for a, b in pts) + f'" {common}/>'
    return f'<rect x="{x:.1f}" y="{y:.1f}" width="{w}" height="{h}" rx="2" {common}/>'


def _layout(
    n: int, edges: Sequence[tuple[int, int]]
) -> tuple[list[tuple[float, float]], list[list[tuple[float, float]]]]:
    """Sugiyama layout: per node (position in its layer, layer), per edge its control points.

    igraph decides the layers, the order within each layer and the routing of long edges; where its
    averaged coordinates put two items of a layer (nodes or edge bends) closer than the gap, they are
    pushed apart along the layer, keeping igraph's order (seen with igraph 1.0 on some vertex orders).
    """
    import igraph

    g = igraph.Graph(n=n, edges=list(edges), directed=True)
    try:  # igraph 0.11: the layout of the extended graph, whose dummy vertices route the long edges
        lay, ext = g.layout_sugiyama(hgap=1, vgap=1, maxiter=200, return_extended_graph=True)
        routing = _routes(ext, n, len(edges), lay.coords)
    except TypeError:  # igraph >= 1.0 returns the routing with the layout
        lay = g.layout_sugiyama(hgap=1, vgap=1, maxiter=200)
        routing = [[[float(p[0]), float(p[1])] for p in pts] for pts in lay.edge_routing]
    coords = [[float(c[0]), float(c[1])] for c in lay.coords[:n]]
    layers: dict[float, list[list[float]]] = {}
    for item in [*coords, *(p for pts in routing for p in pts)]:
        layers.setdefault(item[1], []).append(item)
    for items in layers.values():
        items.sort(key=lambda p: p[0])  # stable: igraph's order
        for a, b in zip(items, items[1:]):
            b[0] = max(b[0], a[0] + 1.0)
    low = min(p[0] for items in layers.values() for p in items)
    return [(x - low, y) for x, y in coords], [[(x - low, y) for x, y in pts] for pts in routing]


def _routes(ext: Any, n: int, m: int, coords: Sequence[Sequence[float]]) -> list[list[list[float]]]:
    """Per original edge, the coordinates of the dummy vertices its chain in igraph's extended graph
    passes through (edges carry ``_original_eid``; vertices from ``n`` on are dummies), in order."""
    step: list[dict[int, int]] = [{} for _ in range(m)]
    for e in ext.es:
        step[e["_original_eid"]][e.source] = e.target
    out = []
    for chain in step:
        v = next((chain[s] for s in chain if s < n), None)  # from the edge's real source
        pts = []
        while v is not None and v >= n:
            pts.append([float(coords[v][0]), float(coords[v][1])])
            v = chain.get(v)
        out.append(pts)
    return out


def _order(n: int, edges: Sequence[tuple[int, int]]) -> list[int] | None:
    """A topological order of ``0..n-1`` (Kahn), or None when the edges hold a cycle."""
    succ: list[list[int]] = [[] for _ in range(n)]
    indeg = [0] * n
    for a, b in edges:
        succ[a].append(b)
        indeg[b] += 1
    todo = [v for v in range(n) if indeg[v] == 0]
    out = []
    while todo:
        v = todo.pop()
        out.append(v)
        for w in succ[v]:
            indeg[w] -= 1
            if indeg[w] == 0:
                todo.append(w)
    return out if len(out) == n else None


def _bends(n: int, edges: Sequence[tuple[int, int]], order: list[int]) -> int:
    """Bends a layered drawing needs: the layers each edge crosses (longest-path layers)."""
    layer = [0] * n
    succ: list[list[int]] = [[] for _ in range(n)]
    for a, b in edges:
        succ[a].append(b)
    for v in order:
        for w in succ[v]:
            layer[w] = max(layer[w], layer[v] + 1)
    return sum(max(0, abs(layer[b] - layer[a]) - 1) for a, b in edges)


def _reduction(n: int, edges: Sequence[tuple[int, int]], order: list[int]) -> set[int]:
    """Indices of the edges of the transitive reduction of a DAG (bit sets of reachable nodes)."""
    pos = {v: k for k, v in enumerate(order)}
    out_edges: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for k, (a, b) in enumerate(edges):
        out_edges[a].append((b, k))
    reach = [0] * n
    keep: set[int] = set()
    for v in reversed(order):
        r = 0
        for w, k in sorted(out_edges[v], key=lambda e: pos[e[0]]):
            if not (r >> w) & 1:
                keep.add(k)
                r |= reach[w] | (1 << w)
            else:
                r |= reach[w]
        reach[v] = r
    # parallel edges (a uses and a corrects edge between the same claims) both stay
    pairs = {edges[k] for k in keep}
    return {k for k, e in enumerate(edges) if e in pairs}


def _drawable(ranked: list[str], edges: list[tuple[str, str, str]]) -> tuple[list[tuple[str, str, str]], str]:
    """The edges to draw within :data:`MAX_EDGES` and :data:`MAX_BENDS`, and a note on what is left out."""
    index = {i: k for k, i in enumerate(ranked)}
    pairs = [(index[a], index[b]) for a, b, _ in edges]
    order = _order(len(ranked), pairs)
    if order is not None and len(edges) <= MAX_EDGES and _bends(len(ranked), pairs, order) <= MAX_BENDS:
        return edges, ""
    if order is not None:
        keep = _reduction(len(ranked), pairs, order)
        kept = [e for k, e in enumerate(edges) if k in keep]
        kp = [pairs[k] for k in sorted(keep)]
        if len(kept) <= MAX_EDGES and _bends(len(ranked), kp, order) <= MAX_BENDS:
            why = (
                f"{len(edges) - len(kept)} of the {len(edges)} edges are implied by longer paths and not drawn "
                "(transitive reduction; every edge is in links.json)"
            )
            return kept, why
    why = (
        f"the {len(edges)} edges are too many to draw (more than {MAX_EDGES} edges or {MAX_BENDS} bends"
        + (", or a cycle" if order is None else "")
        + "); the claims are set out in rows and every edge is in links.json"
    )
    return [], why


def chapter_graph(
    chapter: int,
    claims: Mapping[str, Mapping[str, Any]],
    *,
    href: Callable[[str], str],
    labels: Mapping[str, str] | None = None,
    own: Sequence[Mapping[str, Any]] | None = None,
) -> Graph:
    """Draw the graph of ``chapter``'s claims (``claims``: every claim of the report by id; ``own``:
    the chapter's claims, when the caller has them at hand).

    ``href(id)`` gives each node's link; ``labels`` optional text per id (default: the id without
    ``ch<N>.``).  The drawing stays within :data:`MAX_EDGES` and :data:`MAX_BENDS` (module docstring).
    """
    if own is None:
        own = [c for c in claims.values() if c["ref"]["chapter"] == chapter]
    ids = [c["id"] for c in own]
    members = set(ids)
    edges: list[tuple[str, str, str]] = []
    external: list[str] = []
    for c in own:
        for u in c.get("uses", []):
            edges.append((u, c["id"], "uses"))
            if u not in members and u not in external:
                external.append(u)
        t = c.get("corrects")
        if t:
            edges.append((t, c["id"], "corrects"))
            if t not in members and t not in external:
                external.append(t)
    nodes = ids + external
    linked = {a for a, _, _ in edges} | {b for _, b, _ in edges}
    ranked = [i for i in nodes if i in linked]
    total = len(edges)
    edges, note = _drawable(ranked, edges)
    if not edges:
        ranked = []
    alone = [i for i in nodes if i not in ranked]
    index = {i: k for k, i in enumerate(ranked)}
    boxes: dict[str, tuple[float, float]] = {}
    paths: list[tuple[str, str, str, list[tuple[float, float]]]] = []
    height = _PAD
    width = 2 * _PAD + NODE_W
    if ranked:
        coords, routing = _layout(len(ranked), [(index[a], index[b]) for a, b, _ in edges])

        def place(pos: float, layer: float) -> tuple[float, float]:
            return _PAD + layer * _COL, _PAD + pos * _ROW

        for i, (pos, layer) in zip(ranked, coords):
            boxes[i] = place(pos, layer)
        for (a, b, kind), ctrl in zip(edges, routing):
            (xa, ya), (xb, yb) = boxes[a], boxes[b]
            pts = [(xa + NODE_W, ya + NODE_H / 2)]
            for pos, layer in ctrl:
                cx, cy = place(pos, layer)
                pts += [(cx, cy + NODE_H / 2), (cx + NODE_W, cy + NODE_H / 2)]
            pts.append((xb, yb + NODE_H / 2))
            paths.append((a, b, kind, pts))
        width = int(max(x for x, _ in boxes.values()) + NODE_W + _PAD)
        height = int(max(y for _, y in boxes.values()) + NODE_H + 2 * _PAD)
    if alone:
        per_row = max(1, (width - 2 * _PAD + 24) // (NODE_W + 24))
        per_row = max(per_row, 4)
        top = height + (28 if ranked else 16)
        for k, i in enumerate(alone):
            boxes[i] = (_PAD + (k % per_row) * (NODE_W + 24), top + (k // per_row) * _ROW)
        width = max(width, int(_PAD + per_row * (NODE_W + 24)))
        height = int(max(y for _, y in boxes.values()) + NODE_H + _PAD)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="graph" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" role="img" aria-label="dependency graph of chapter {chapter}" '
        f'data-nodes="{len(nodes)}" data-edges="{len(edges)}">',
        "<defs>"
        '<marker id="arrow-uses" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
        'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#8c959f"/></marker>'
        '<marker id="arrow-corrects" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
        'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#cf222e"/></marker>'
        "</defs>",
        f'<rect x="0" y="0" width="{width}" height="{height}" fill="#ffffff"/>',
    ]
    if ranked and alone:
        y = min(boxes[i][1] for i in alone) - 12
        out.append(
            f'<text x="{_PAD}" y="{y:.1f}" font-family="sans-serif" font-size="11" fill="#57606a">'
            "claims with no uses or corrects edge in this chapter</text>"
        )
    out.append('<g class="edges">')
    for a, b, kind, pts in paths:
        d = f"M{pts[0][0]:.1f},{pts[0][1]:.1f}"
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):  # horizontal tangents: a smooth curve through the bends
            if y0 == y1:
                d += f" L{x1:.1f},{y1:.1f}"
            else:
                m = (x0 + x1) / 2
                d += f" C{m:.1f},{y0:.1f} {m:.1f},{y1:.1f} {x1:.1f},{y1:.1f}"
        style = 'stroke="#cf222e" stroke-dasharray="5 3"' if kind == "corrects" else 'stroke="#8c959f"'
        out.append(
            f'<path class="edge {kind}" data-from="{escape(a)}" data-to="{escape(b)}" d="{d}" fill="none" '
            f'{style} stroke-width="1.2" marker-end="url(#arrow-{kind})"/>'
        )
    out.append("</g>")
    out.append('<g class="nodes">')
    for i in nodes:
        x, y = boxes[i]
        c = claims.get(i)
        if c is None or i not in members:
            stroke, fill = _EXTERNAL
            verdict = c["verdict"] if c is not None else "not in this report"
            kind = c["kind"] if c is not None else ""
            shape = _shape(kind, x, y, stroke, fill, 1.2, "2 2")
            title = f"{i} (chapter {c['ref']['chapter']}): {verdict}" if c is not None else f"{i}: not in this report"
            cls = "node external"
            text = i if len(i) <= _LABEL_CHARS else i[: _LABEL_CHARS - 1] + "\u2026"
        else:
            own_v, head = c["own_verdict"], c["verdict"]
            stroke, fill = COLORS[own_v][0], COLORS[head][1]
            finding = bool(c.get("finding"))
            shape = _shape(c["kind"], x, y, stroke, fill, 3.2 if finding else 2.0, "5 3" if c.get("variant") else "")
            title = f"{i}\n{c['ref']['label']} ({c['ref']['section']}) {' '.join(c['ref']['equations'])}\n"
            title += f"headline (fill): {head}; own (border): {own_v}"
            if c.get("variant"):
                title += "; labelled variant"
            if c.get("proof_gap"):
                title += "; proof gap"
            cls = f"node v-{head}" + (" variant" if c.get("variant") else "") + (" finding" if finding else "")
            text = (labels or {}).get(i) or _short(i, chapter)
        gap = ""
        if c is not None and i in members and c.get("proof_gap"):
            gap = f'<circle cx="{x + NODE_W - 6:.1f}" cy="{y + 6:.1f}" r="4" fill="#cf222e"/>'
        out.append(
            f'<a href="{escape(href(i))}" id="n-{escape(i)}" class="{cls}" data-id="{escape(i)}">'
            f"<title>{escape(title)}</title>{shape}{gap}"
            f'<text x="{x + 9:.1f}" y="{y + NODE_H / 2 + 4:.1f}" font-family="sans-serif" font-size="11.5" '
            f'fill="#1f2328">{escape(text)}</text></a>'
        )
    out.append("</g></svg>")
    return Graph(
        "\n".join(out),
        width,
        height,
        tuple(nodes),
        tuple(edges),
        boxes,
        "igraph Sugiyama" if ranked else "rows (no edges)",
        total,
        note,
    )
