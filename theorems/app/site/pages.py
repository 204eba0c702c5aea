"""The site's pages as HTML text: the overview, a page per chapter, per graph, per claim, the figures
and the search page.  Every value from a report is escaped; every link is relative.

Sizes are linear in the report's: a claim page lists at most :data:`MAX_LINKS` of its uses, users,
references, failing steps and corrected forms (then a count; every link is in the site's
``links.json``), a verdict names at most :data:`MAX_RESTS` of the claims it rests on, a statement
quoted on another claim's page is cut at :data:`MAX_QUOTE` characters, and the navigation names at
most :data:`MAX_NAV` chapters (the overview lists them all).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from html import escape
from typing import Any

from theorems.app.site.graph import COLORS, Graph
from theorems.app.site.model import Site, counts, is_finding
from theorems.app.site.thesis import Passage
from theorems.engine.evidence import VERDICTS

__all__ = ["FigureEntry", "Pages", "claim_file", "MAX_LINKS", "MAX_RESTS", "MAX_NAV", "MAX_QUOTE"]

_MAX_VALUE = 1500  # characters of one evidence detail shown
#: Links of one list on a claim page (uses, used by, ...); the rest are counted and in links.json.
MAX_LINKS = 60
#: Claims named in one verdict's "rests on".
MAX_RESTS = 4
#: Chapters named in the navigation bar of every page.
MAX_NAV = 16
#: Characters of a statement quoted on another claim's page.
MAX_QUOTE = 2000


@dataclass(frozen=True)
class FigureEntry:
    """What the site shows of one figure (built from :mod:`theorems.app.figures` by the command)."""

    name: str
    title: str
    anchor: str
    chapter: int
    section: str
    caption: str
    pending: str = ""
    #: (scenario, printed configuration keys, ((variant key, why), ...))
    scenarios: tuple[tuple[str, tuple[str, ...], tuple[tuple[str, str], ...]], ...] = ()
    claims: tuple[str, ...] = ()
    image: str | None = None  # path relative to the site root
    image_note: str = ""


def claim_file(cid: str) -> str:
    """The page of a claim, relative to the site root (ids are checked to be file-name safe)."""
    return f"claims/{cid}.html"


def _e(x: Any) -> str:
    return escape(str(x), quote=True)


def _badge(verdict: str, text: str | None = None) -> str:
    cls = f"badge v-{verdict}" if verdict in COLORS else "badge"
    return f'<span class="{cls}">{_e(text or verdict)}</span>'


def _tags(c: Mapping[str, Any]) -> str:
    out = ""
    if is_finding(c):
        out += '<span class="tag finding">finding</span>'
    if c.get("proof_gap"):
        out += '<span class="tag gap">proof gap</span>'
    if c.get("variant"):
        out += '<span class="tag variant">labelled variant</span>'
    return out


def _verdict_cell(c: Mapping[str, Any]) -> str:
    text = c["verdict"]
    below = [x for x in c.get("rests_on", []) if x != c["id"]]
    if below:
        more = f" and {len(below) - MAX_RESTS} more" if len(below) > MAX_RESTS else ""
        text += " (rests on " + ", ".join(below[:MAX_RESTS]) + more + ")"
    elif c["own_verdict"] != c["verdict"]:
        text += f" (own: {c['own_verdict']})"
    return _badge(c["verdict"], text) + _tags(c)


def _detail(c: Mapping[str, Any]) -> str:
    """The evidence sentence that decided a finding (or the first error)."""
    if c.get("errors"):
        return c["errors"][0]
    for role in ("statement", "justification"):
        for e in c.get("evidence", []):
            if e.get("verdict") in ("refuted", "inapplicable") and e.get("role", "statement") == role:
                return ("justification: " if role == "justification" else "") + e["summary"]
    for e in c.get("evidence", []):
        if e.get("verdict") == c["verdict"]:
            return e["summary"]
    return ""


def _short(text: str, n: int = 260) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "\u2026"


@dataclass
class Pages:
    """Renders every page of a :class:`Site`."""

    site: Site
    passages: Mapping[str, Passage | None]
    thesis_note: str
    figures: Sequence[FigureEntry] = ()
    witness_copies: Mapping[str, str] = field(default_factory=dict)  # witness path in the report -> site path
    report_files: Sequence[str] = ()  # copies of the reports, relative to the root
    graphs: Mapping[int, Graph] = field(default_factory=dict)
    figures_of: dict[str, list[FigureEntry]] = field(init=False)

    def __post_init__(self) -> None:
        self.figures_of = {}
        for f in self.figures:
            for cid in f.claims:
                self.figures_of.setdefault(cid, []).append(f)

    # ---- frame -----------------------------------------------------------------------------------
    def _page(self, title: str, body: str, *, depth: int = 0, wide: bool = False) -> str:
        up = "../" * depth
        nav = [f'<a class="brand" href="{up}index.html">ltf verdicts</a>', f'<a href="{up}index.html">Overview</a>']
        chapters = self.site.chapters()
        for ch in chapters[:MAX_NAV]:
            nav.append(f'<a href="{up}chapter-{ch}.html">Chapter {ch}</a>')
        if len(chapters) > MAX_NAV:
            nav.append(f'<a href="{up}index.html#chapters">{len(chapters) - MAX_NAV} more chapters</a>')
        nav += [f'<a href="{up}figures.html">Figures</a>', f'<a href="{up}search.html">Search</a>']
        run = self.site.primary["run"]
        foot = (
            f"Built from {len(self.site.reports)} report(s) of ltf verify (schema ltf-report/1); primary: budget "
            f"{_e(run['budget'])}, seed {_e(run['seed'])}, started {_e(run['started'])}, {_e(run.get('tool', ''))}. "
            "Static and self-contained: no request leaves this folder."
        )
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{_e(title)}</title>"
            f'<link rel="stylesheet" href="{up}assets/site.css">'
            f'<script src="{up}assets/site.js"></script>'
            + (f'<script src="{up}assets/search-index.js"></script>' if title == "Search" else "")
            + f"</head><body><header>{''.join(nav)}</header>"
            f"<main{' class=wide' if wide else ''}>{body}</main><footer>{foot}</footer></body></html>\n"
        )

    def _link(self, cid: str, depth: int, *, verdict: bool = True) -> str:
        c = self.site.claims.get(cid)
        if c is None:
            return f'<span class="mono">{_e(cid)}</span> <span class="muted">(not in this report)</span>'
        a = f'<a class="mono" href="{"../" * depth}{claim_file(cid)}">{_e(cid)}</a>'
        return a + (" " + _verdict_cell(c) if verdict else "")

    # ---- overview ----------------------------------------------------------------------------------
    def _counts_table(self, chapters: Iterable[int]) -> str:
        head = "".join(f'<th class="num">{_e(v)}</th>' for v in VERDICTS)
        rows = []
        total = {v: 0 for v in VERDICTS}
        tf = tg = tv = 0
        for ch in chapters:
            thesis = [c for c in self.site.of_chapter(ch) if not c.get("variant")]
            var = [c for c in self.site.of_chapter(ch) if c.get("variant")]
            k = counts(thesis)
            f = sum(is_finding(c) for c in thesis)
            g = sum(bool(c.get("proof_gap")) for c in thesis)
            for v in VERDICTS:
                total[v] += k[v]
            tf, tg, tv = tf + f, tg + g, tv + len(var)
            cells = "".join(
                f'<td class="num">{_badge(v, str(k[v])) if k[v] else "0"}</td>' for v in VERDICTS
            )  # fmt: skip
            vtext = ", ".join(f"{v}: {n}" for v, n in counts(var).items() if n) or "none"
            rows.append(
                f'<tr><td><a href="chapter-{ch}.html">Chapter {ch}</a> (<a href="graph-{ch}.html">graph</a>)</td>'
                f'<td class="num">{len(thesis)}</td>{cells}<td class="num">{f}</td><td class="num">{g}</td>'
                f"<td>{len(var)} ({_e(vtext)})</td></tr>"
            )
        cells = "".join(f'<td class="num">{total[v]}</td>' for v in VERDICTS)
        rows.append(
            f'<tr><th>all</th><td class="num">{sum(total.values())}</td>{cells}<td class="num">{tf}</td>'
            f'<td class="num">{tg}</td><td>{tv}</td></tr>'
        )
        return (
            '<table><tr><th>chapter</th><th class="num">claims</th>'
            + head
            + '<th class="num">findings</th><th class="num">proof gaps</th><th>labelled variants (apart)</th></tr>'
            + "".join(rows)
            + "</table>"
        )

    def _lists(self, chapter: int, depth: int = 0, level: str = "h3") -> str:
        """Findings (refutations of what is printed) first, then unjustified steps, then proof gaps;
        then the labelled variants, apart."""
        cs = self.site.of_chapter(chapter)
        refut = [c for c in cs if is_finding(c) and c["verdict"] != "unjustified"]
        unjust = [c for c in cs if is_finding(c) and c["verdict"] == "unjustified"]
        gaps = [c for c in cs if c.get("proof_gap") and not c.get("variant")]
        variants = [c for c in cs if c.get("variant")]
        out = []

        def block(title: str, items: list[Mapping[str, Any]], empty: str, extra: Any) -> None:
            out.append(f"<{level}>{_e(title)} ({len(items)})</{level}>")
            if not items:
                out.append(f'<p class="muted">{_e(empty)}</p>')
                return
            lis = []
            for c in items:
                r = c["ref"]
                lis.append(
                    f"<li>{self._link(c['id'], depth)} -- {_e(r['label'])} (section {_e(r['section'])}) "
                    f"{_e(' '.join(r['equations']))}<br><span class=muted>{_e(_short(extra(c)))}</span></li>"
                )
            out.append('<ul class="links">' + "".join(lis) + "</ul>")

        def fixed(c: Mapping[str, Any]) -> str:
            fixes = self.site.corrected_by.get(c["id"], [])
            tail = (" Corrected form: " + ", ".join(fixes) + ".") if fixes else ""
            return _detail(c) + tail

        block("Findings: refuted or ill-formed as printed", refut, "none", fixed)
        block("Unjustified steps: true as printed, the justification fails", unjust, "none", fixed)
        block(
            "Proof gaps: claims that hold while a claim they use is refuted or unjustified",
            gaps,
            "none",
            lambda c: "rests on a failing step: " + ", ".join(c.get("proof_gap", [])),
        )
        undecided = [c for c in cs if c["verdict"] in ("error", "unchecked")]
        if undecided:  # a bug or a claim without evidence: never a verdict about the thesis, but never hidden
            block(
                "Not decided: errors and unchecked claims",
                undecided,
                "none",
                lambda c: (c.get("errors") or ["no evidence"])[0],
            )
        block(
            "Labelled variants (not the thesis; never findings)",
            variants,
            "none",
            lambda c: f"{c['verdict']}: {c.get('variant', '')}",
        )
        return "\n".join(out)

    def index(self) -> str:
        reps = []
        for i, (rep, name) in enumerate(zip(self.site.reports, self.site.names)):
            run = rep["run"]
            link = self.report_files[i] if i < len(self.report_files) else ""
            file = f'<a href="{_e(link)}">{_e(name)}</a>' if link else _e(name)
            reps.append(
                f"<tr><td>{'primary' if i == 0 else i + 1}</td><td>{file}</td><td>{_e(run['budget'])}</td>"
                f"<td>{_e(run['seed'])}</td><td>{_e(run['started'])}</td>"
                f"<td class=num>{_e(run.get('elapsed', ''))}</td>"
                f"<td class=num>{len(rep['claims'])}</td><td>{_e(run.get('tool', ''))}</td></tr>"
            )
        body = [
            "<h1>The thesis's claims, checked by machine</h1>",
            "<p>A. L. Bruce, <i>Learning to Forget: Advanced Online Recursive Identification for Estimation and "
            "Adaptive Control</i> (PhD thesis, University of Michigan, 2022). Every verdict below was computed by "
            "<code>ltf verify</code>; a refutation carries a witness that <code>ltf replay</code> recomputes.</p>",
            '<form class="controls" action="search.html" method="get"><input type="search" name="q" '
            'placeholder="search claims by id, label, equation, verdict"><button type="submit">Search</button></form>',
            "<h2>Reports</h2><table><tr><th></th><th>file</th><th>budget</th><th>seed</th><th>started</th>"
            "<th>elapsed (s)</th><th>claims</th><th>tool</th></tr>" + "".join(reps) + "</table>",
        ]
        extra = self.site.extra_ids()
        if extra:
            body.append(
                f'<p class="note">{len(extra)} claim(s) of the other reports are not in the primary report and '
                f"have no page: {_e(', '.join(extra))}</p>"
            )
        body += [
            '<h2 id="chapters">Verdicts per chapter</h2>',
            "<p class=muted>Headline verdicts of the thesis's claims (the claims they use taken into account); "
            "labelled variants are counted apart and are never findings.</p>",
            self._counts_table(self.site.chapters()),
            self._legend_verdicts(),
        ]
        for ch in self.site.chapters():
            body.append(f'<h2><a href="chapter-{ch}.html">Chapter {ch}</a></h2>')
            body.append(self._lists(ch))
        return self._page("ltf verdicts", "\n".join(body))

    def _legend_verdicts(self) -> str:
        meaning = {
            "proved": "symbolic or decision proof of every statement",
            "certified": "given numbers decided rigorously",
            "supported": "no counterexample in N fuzzed cases, or a simulation",
            "unjustified": "true as printed, its justification fails",
            "refuted": "the printed relation fails on a witness inside every hypothesis",
            "ill-formed": "the printed formula does not typecheck",
            "inapplicable": "given numbers break a hypothesis of the result invoked",
            "unchecked": "no evidence",
            "error": "a bug, never a finding",
        }
        return (
            '<div class="legend">' + "".join(f"<span>{_badge(v)} {_e(meaning[v])}</span>" for v in VERDICTS) + "</div>"
        )

    # ---- chapter ---------------------------------------------------------------------------------
    def chapter(self, ch: int) -> str:
        cs = self.site.of_chapter(ch)
        sections: dict[str, list[Mapping[str, Any]]] = {}
        for c in cs:
            if not c.get("variant"):
                sections.setdefault(c["ref"]["section"], []).append(c)

        def key(s: str) -> tuple[int, ...]:  # sections are checked: at most 3 ASCII digits per part
            return tuple(int(x) if x.isascii() and x.isdigit() and len(x) <= 9 else 0 for x in s.split("."))

        rows = []
        for sec in sorted(sections, key=key):
            rows.append(f'<tr><th colspan="5">Section {_e(sec)}</th></tr>')
            for c in sections[sec]:
                rows.append(self._row(c))
        var_rows = [self._row(c) for c in cs if c.get("variant")]
        body = [
            f"<h1>Chapter {ch}</h1>",
            f'<p><a href="graph-{ch}.html">Dependency graph of chapter {ch}</a> &middot; '
            f'<a href="search.html?chapter={ch}">search this chapter</a></p>',
            self._counts_table([ch]),
            self._lists(ch, level="h2"),
            "<h2>All claims of the thesis in this chapter, by section</h2>",
            "<table><tr><th>claim</th><th>label</th><th>equations</th><th>kind</th><th>verdict</th></tr>"
            + "".join(rows)
            + "</table>",
        ]
        if var_rows:
            body += [
                "<h2>Labelled variants (apart: not the thesis, never findings)</h2>",
                "<table><tr><th>claim</th><th>label</th><th>equations</th><th>kind</th><th>verdict</th></tr>"
                + "".join(var_rows)
                + "</table>",
            ]
        return self._page(f"Chapter {ch}", "\n".join(body))

    def _row(self, c: Mapping[str, Any], depth: int = 0) -> str:
        r = c["ref"]
        return (
            f'<tr><td><a class="mono" href="{"../" * depth}{claim_file(c["id"])}">{_e(c["id"])}</a></td>'
            f"<td>{_e(r['label'])}</td><td>{_e(' '.join(r['equations']))}</td><td>{_e(c['kind'])}</td>"
            f"<td>{_verdict_cell(c)}</td></tr>"
        )

    # ---- graph -----------------------------------------------------------------------------------
    def graph(self, ch: int) -> str:
        g = self.graphs[ch]
        shapes = (
            "Shape: pill = theorem, lemma, proposition or corollary; rectangle = proof step or definition; "
            "cut corners = example or remark; dashed grey = a claim of another chapter. Dashed border = labelled "
            "variant; thick border = finding; red dot = proof gap. Edges: grey = uses (from the claim used to the "
            "claim resting on it), red dashed = corrects (from the printed claim to its corrected form)."
        )
        keys = "".join(
            f'<span><span class="key v-{v}"></span>{_e(v)}</span>' for v in VERDICTS if v in COLORS
        )  # fmt: skip
        body = [
            f"<h1>Dependency graph of chapter {ch}</h1>",
            f"<p>{len(g.nodes)} claims, {g.total_edges if g.total_edges >= 0 else len(g.edges)} edges; "
            f"layout: {_e(g.layout)} "
            "(python-igraph). As in the Lean blueprints, a node shows two statuses: its <b>fill</b> is the "
            "headline verdict (with the claims it uses taken into account), its <b>border</b> the claim's own "
            "verdict. Hover a node to highlight its edges; click it for its page.</p>",
            f'<div class="legend">{keys}</div>',
            f'<p class="muted">{_e(shapes)}</p>',
            f'<p class="note">Not drawn: {_e(g.note)}.</p>' if g.note else "",
            '<div class="controls"><button id="zoom-in" type="button">zoom in</button>'
            '<button id="zoom-out" type="button">zoom out</button><button id="zoom-reset" type="button">100%</button>'
            '<input id="graph-find" type="search" placeholder="find a claim in the graph"> <span id="graph-found" '
            'class="muted"></span></div>',
            f'<div class="graph-wrap">{g.svg}</div>',
            f'<p><a href="graphs/chapter-{ch}.svg">The graph as an SVG file</a></p>',
        ]
        return self._page(f"Graph of chapter {ch}", "\n".join(body), wide=True)

    # ---- claim -----------------------------------------------------------------------------------
    def claim(self, cid: str) -> str:
        c = self.site.claims[cid]
        r = c["ref"]
        d = 1
        body = [
            f'<h1 class="mono">{_e(cid)}</h1>',
            f"<p>{_verdict_cell(c)}</p>",
            '<dl class="kv">'
            f"<dt>printed as</dt><dd>{_e(r['label'])}, section {_e(r['section'])}, chapter {_e(r['chapter'])}</dd>"
            f"<dt>equations</dt><dd>{_e(' '.join(r['equations']) or 'none')}</dd>"
            f"<dt>kind, form</dt><dd>{_e(c.get('kind', ''))}, {_e(c.get('form', ''))}</dd>"
            f"<dt>headline verdict</dt><dd>{_badge(c['verdict'])} (with the claims it uses)</dd>"
            f"<dt>own verdict</dt><dd>{_badge(c['own_verdict'])} (its own evidence)</dd>"
            f"<dt>declared at</dt><dd class=mono>{_e(c.get('origin', ''))}</dd>"
            f'<dt>graph</dt><dd><a href="../graph-{_e(r["chapter"])}.html#n-{_e(cid)}">this claim in the '
            f"dependency graph of chapter {_e(r['chapter'])}</a></dd>"
            "</dl>",
        ]
        if c.get("variant"):
            body.append(f'<p class="note">Labelled variant, not the thesis (never a finding): {_e(c["variant"])}</p>')
        body += ["<h2>Statement as printed</h2>", f'<div class="statement">{_e(c["statement"])}</div>']
        body.append(self._passage(cid))
        if c.get("reading"):
            body += ["<h2>Reading</h2>", f"<p>{_e(c['reading'])}</p>"]
        hyps = c.get("hypotheses", [])
        body.append(f"<h2>Hypotheses ({len(hyps)})</h2>")
        if hyps:
            body.append(
                '<dl class="kv">'
                + "".join(f"<dt class=mono>{_e(h['name'])}</dt><dd>{_e(h['text'])}</dd>" for h in hyps)
                + "</dl>"
            )
        else:
            body.append('<p class="muted">none declared</p>')
        body.append(self._links(c, d))
        figs = self.figures_of.get(cid, [])
        if figs:
            body.append("<h2>Measured on</h2><ul class=links>")
            body += [
                f'<li><a href="../figures.html#{_e(f.anchor)}">{_e(f.title)}</a> -- {_e(_short(f.caption, 140))}</li>'
                for f in figs
            ]
            body.append("</ul>")
        body.append(self._runs(cid))
        if c.get("errors"):
            body.append("<h2>Errors</h2>" + "".join(f"<pre>{_e(x)}</pre>" for x in c["errors"]))
        evs = c.get("evidence", [])
        body.append(f"<h2>Evidence ({len(evs)})</h2>")
        body += [self._evidence(e) for e in evs] or ['<p class="muted">none</p>']
        body.append(self._witness(c))
        return self._page(cid, "\n".join(body), depth=d)

    def _passage(self, cid: str) -> str:
        out = ["<h2>In the thesis</h2>"]
        p = self.passages.get(cid)
        if p is None:
            out.append(f'<p class="note">{_e(self.thesis_note)}</p>')
            return "\n".join(out)
        if not p.found:
            out.append(f'<p class="note">The passage was not located: {_e(p.note)}.</p>')
            return "\n".join(out)
        rng = p.line_range
        where = f"lines {rng[0]}-{rng[1]}" if rng and rng[0] != rng[1] else (f"line {rng[0]}" if rng else "")
        sec = (
            f"section {p.section.number} {p.section.title} (lines {p.section.start}-{p.section.end})"
            if p.section
            else ""
        )
        out.append(f"<p>Thesis text {_e(where)}{', ' if where and sec else ''}{_e(sec)}; {_e(p.note)}.</p>")
        for x in p.excerpts:
            out.append(self._excerpt(x.start, x.lines, x.why))
        if p.elsewhere:
            items = "".join(
                f"<li>({_e(e)}) is displayed at line {ln}" + (f", section {_e(s)}" if s else "") + "</li>"
                for e, ln, s in p.elsewhere
            )
            out.append(f"<p>Equations of the claim displayed outside its section:</p><ul>{items}</ul>")
        if p.missing:
            tags = ", ".join("(" + m + ")" for m in p.missing)
            out.append(f'<p class="note">Not tagged anywhere in the text: {_e(tags)}</p>')
        return "\n".join(out)

    @staticmethod
    def _excerpt(start: int, lines: Sequence[str], why: str) -> str:
        rows = "".join(
            f'<tr><td class="ln">{start + i}</td><td>{_e(line)}</td></tr>' for i, line in enumerate(lines)
        )  # fmt: skip
        return f'<div class="excerpt"><div class="why">{_e(why)}</div><table>{rows}</table></div>'

    def _links(self, c: Mapping[str, Any], d: int) -> str:
        cid = c["id"]
        out = []

        def section(title: str, ids: Sequence[str], empty: str = "none") -> None:
            out.append(f"<h2>{_e(title)} ({len(ids)})</h2>")
            if ids:
                out.append(
                    "<ul class=links>" + "".join(f"<li>{self._link(i, d)}</li>" for i in ids[:MAX_LINKS]) + "</ul>"
                )
                out.append(self._more(ids, d))
            else:
                out.append(f'<p class="muted">{_e(empty)}</p>')

        section("Uses (rests on)", list(c.get("uses", [])))
        section("Used by", self.site.used_by.get(cid, []))
        if c.get("about"):
            section("About (refers to, does not rest on)", list(c["about"]))
        if self.site.referred_by.get(cid):
            section("Referred to by", self.site.referred_by[cid])
        if c.get("corrects"):
            t = c["corrects"]
            printed = self.site.claims.get(t)
            out.append("<h2>Corrects</h2>")
            out.append(f"<p>This is the corrected form of {self._link(t, d)}.</p>")
            if printed is not None:
                quoted = _short(printed["statement"], MAX_QUOTE)
                out.append(f'<p>As printed:</p><div class="statement">{_e(quoted)}</div>')
                out.append(f"<p class=muted>What fails as printed: {_e(_short(_detail(printed), 400))}</p>")
        fixes = self.site.corrected_by.get(cid, [])
        if fixes:
            out.append(f"<h2>Corrected forms ({len(fixes)})</h2><ul class=links>")
            for i in fixes[:MAX_LINKS]:
                f = self.site.claims[i]
                out.append(f"<li>{self._link(i, d)}<div class=statement>{_e(f['statement'])}</div></li>")
            out.append("</ul>" + self._more(fixes, d))
        if c.get("rests_on"):
            ids = c["rests_on"]
            out.append(
                "<p>Ill-formed because it rests on: " + ", ".join(self._link(i, d) for i in ids[:MAX_LINKS]) + "</p>"
            )
            out.append(self._more(ids, d))
        if c.get("proof_gap"):
            ids = c["proof_gap"]
            out.append(
                "<p>Proof gap: it rests on failing steps "
                + ", ".join(self._link(i, d) for i in ids[:MAX_LINKS])
                + "</p>"
            )
            out.append(self._more(ids, d))
        return "\n".join(out)

    @staticmethod
    def _more(ids: Sequence[str], d: int) -> str:
        if len(ids) <= MAX_LINKS:
            return ""
        return (
            f'<p class="muted">and {len(ids) - MAX_LINKS} more: every link of every claim is in '
            f'<a href="{"../" * d}links.json">links.json</a>.</p>'
        )

    def links_json(self) -> str:
        """Every claim's links in one document (the claim pages list at most :data:`MAX_LINKS` of each)."""
        doc = {
            cid: {
                "uses": list(c.get("uses", [])),
                "used_by": self.site.used_by.get(cid, []),
                "about": list(c.get("about", [])),
                "referred_by": self.site.referred_by.get(cid, []),
                "corrects": c.get("corrects"),
                "corrected_by": self.site.corrected_by.get(cid, []),
                "rests_on": list(c.get("rests_on", [])),
                "proof_gap": list(c.get("proof_gap", [])),
            }
            for cid, c in self.site.claims.items()
        }
        return json.dumps({"schema": "ltf-site-links/1", "claims": doc}, indent=0) + "\n"

    def _runs(self, cid: str) -> str:
        rows = []
        for i, ((run, c), name) in enumerate(zip(self.site.runs_of(cid), self.site.names)):
            v = _verdict_cell(c) if c is not None else '<span class="muted">not in this report</span>'
            rows.append(
                f"<tr><td>{'primary' if i == 0 else i + 1}</td><td>{_e(name)}</td><td>{_e(run['budget'])}</td>"
                f"<td>{_e(run['seed'])}</td><td>{_e(run['started'])}</td><td>{v}</td></tr>"
            )
        return (
            "<h2>Verdicts of the runs</h2><table><tr><th></th><th>report</th><th>budget</th><th>seed</th>"
            "<th>started</th>"
            "<th>verdict</th></tr>" + "".join(rows) + "</table>"
        )

    def _evidence(self, e: Mapping[str, Any]) -> str:
        head = f"{_e(e.get('method', ''))}: {_badge(e.get('verdict', ''))} "
        head += f"<span class=muted>outcome {_e(e.get('outcome', ''))}"
        head += f", role {_e(e.get('role', 'statement'))}, scope {_e(e.get('scope', ''))}"
        if e.get("statement"):
            head += f", statement {_e(e['statement'])}"
        head += "</span>"
        rows = []
        for k in ("hypothesis", "cases", "best_target", "confidence", "elapsed"):
            if e.get(k) not in (None, ""):
                rows.append(f"<dt>{_e(k)}</dt><dd>{_e(e[k])}</dd>")
        trusts = "".join(f"<li>{_e(t)}</li>" for t in e.get("trusts", []))
        details = e.get("details")
        det = ""
        if isinstance(details, dict) and details:
            items = []
            for k, v in details.items():
                text = v if isinstance(v, str) else json.dumps(v, ensure_ascii=False)
                if len(text) > _MAX_VALUE:
                    text = text[: _MAX_VALUE - 1] + "\u2026"
                items.append(f"<dt>{_e(k)}</dt><dd class=mono>{_e(text)}</dd>")
            det = '<details><summary>details</summary><dl class="kv">' + "".join(items) + "</dl></details>"
        wit = ""
        if e.get("witness"):
            wit = f"<p>witness: <code>{_e(e['witness'])}</code>{self._copy_link(e['witness'])}</p>"
        return (
            f'<div class="evidence"><div class="head">{head}</div><p>{_e(e.get("summary", ""))}</p>'
            f"<p class=muted>trusts:</p><ul>{trusts or '<li>(nothing stated)</li>'}</ul>"
            + (f'<dl class="kv">{"".join(rows)}</dl>' if rows else "")
            + det
            + wit
            + "</div>"
        )

    def _copy_link(self, path: str) -> str:
        copy = self.witness_copies.get(path)
        return f' (<a href="../{_e(copy)}">copy in this site</a>)' if copy else ""

    def _witness(self, c: Mapping[str, Any]) -> str:
        w = c.get("witness")
        if not w:
            return ""
        f = w.get("file") or ""
        rows = "".join(
            f"<dt>{_e(k)}</dt><dd class=mono>{_e(w.get(k, ''))}</dd>"
            for k in ("relation", "text", "test", "margin", "radius")
        )  # fmt: skip
        copy = self.witness_copies.get(f)
        cmd = f"ltf replay {f}" if f else "(the witness file was not written: run ltf verify with --witness-dir)"
        extra = (
            f'<p>A copy is in this site: <a href="../{_e(copy)}">{_e(copy)}</a> '
            f"(from the site's folder: <code>ltf replay {_e(copy)}</code>).</p>"
            if copy
            else ('<p class="muted">The file was not found when the site was built.</p>' if f else "")
        )
        return (
            "<h2>Witness</h2>"
            f'<dl class="kv">{rows}<dt>file</dt><dd class=mono>{_e(f or "none")}</dd></dl>'
            f"<p>Recompute it (exit 0 iff the refutation stands):</p><pre>{_e(cmd)}</pre>{extra}"
        )

    # ---- figures -------------------------------------------------------------------------------
    def figures_page(self) -> str:
        body = [
            "<h1>The thesis's figures, reproduced</h1>",
            "<p>Each figure is drawn by <code>ltf reproduce NAME</code> from the printed configuration of its "
            "scenario, with the labelled variants beside a printed configuration that breaks a hypothesis of its "
            "theorem. The claims measured on it are found from the code: those whose checks run its scenario on "
            "configurations it draws.</p>",
        ]
        if not self.figures:
            body.append('<p class="muted">No figures registered.</p>')
        for f in self.figures:
            body.append(
                f'<h2 id="{_e(f.anchor)}">{_e(f.title)} <span class=muted>(section {_e(f.section)})</span></h2>'
            )
            body.append(f'<p>Caption as printed:</p><div class="statement">{_e(f.caption)}</div>')
            if f.pending:
                body.append(f'<p class="note">Not available yet: {_e(f.pending)}</p>')
            for name, printed, variants in f.scenarios:
                body.append(
                    f"<p>Scenario <code>{_e(name)}</code>: printed configurations {_e(', '.join(printed))}.</p>"
                )
                if variants:
                    body.append(
                        "<ul>"
                        + "".join(
                            f"<li>labelled variant <code>{_e(k)}</code> (not the thesis), drawn beside it: "
                            f"{_e(why)}</li>"
                            for k, why in variants
                        )
                        + "</ul>"
                    )
            if f.image:
                body.append(
                    f'<figure class="repro"><img src="{_e(f.image)}" alt="{_e(f.title)} reproduced">'
                    f"<figcaption class=muted>{_e(f.image_note)}</figcaption></figure>"
                )
            elif not f.pending:
                body.append(
                    f"<p class=muted>Not drawn into this site{(': ' + _e(f.image_note)) if f.image_note else ''}. "
                    f"Draw it with:</p><pre>ltf reproduce {_e(f.name)} --out figure-{_e(f.name)}.png</pre>"
                )
            if f.claims:
                body.append("<p>Claims measured on it:</p><ul class=links>")
                body += [f"<li>{self._link(i, 0)}</li>" for i in f.claims]
                body.append("</ul>")
            elif not f.pending:
                body.append('<p class="muted">No claim is measured on it.</p>')
        return self._page("Figures", "\n".join(body))

    # ---- search ----------------------------------------------------------------------------------
    def search_page(self) -> str:
        opts = '<option value="">any verdict</option>' + "".join(f'<option value="{v}">{v}</option>' for v in VERDICTS)
        opts += '<option value="finding">findings</option><option value="gap">proof gaps</option>'
        opts += '<option value="variant">labelled variants</option>'
        chs = '<option value="">any chapter</option>' + "".join(
            f'<option value="{ch}">chapter {ch}</option>' for ch in self.site.chapters()
        )
        rows = "".join(self._row(c) for c in self.site.claims.values())
        body = [
            "<h1>Search and filter</h1>",
            '<div class="controls"><input id="search-box" type="search" placeholder="id, label, section, equation '
            '(e.g. 3.15), verdict, words of the statement" autofocus>'
            f'<select id="search-verdict">{opts}</select><select id="search-chapter">{chs}</select>'
            '<span id="search-count" class="muted"></span></div>',
            "<table><thead><tr><th>claim</th><th>label</th><th>equations</th><th>kind</th><th>verdict</th></tr></thead>"
            f'<tbody id="search-results">{rows}</tbody></table>',
            "<noscript><p>Without JavaScript the table lists every claim.</p></noscript>",
        ]
        return self._page("Search", "\n".join(body))

    def search_index(self) -> str:
        items = []
        for c in self.site.claims.values():
            r = c["ref"]
            items.append(
                {
                    "id": c["id"],
                    "url": claim_file(c["id"]),
                    "chapter": r["chapter"],
                    "section": r["section"],
                    "label": r["label"],
                    "equations": " ".join(r["equations"]),
                    "kind": c.get("kind", ""),
                    "verdict": c["verdict"],
                    "own": c["own_verdict"],
                    "rests": ", ".join(x for x in c.get("rests_on", []) if x != c["id"]),
                    "finding": is_finding(c),
                    "gap": bool(c.get("proof_gap")),
                    "variant": bool(c.get("variant")),
                    "statement": _short(c.get("statement", ""), 400),
                }
            )
        text = json.dumps(items, ensure_ascii=True, indent=0)
        return "window.LTF_INDEX = " + text.replace("</", "<\\/") + ";\n"
