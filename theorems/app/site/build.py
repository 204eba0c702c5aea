"""Write the site: every page into a fresh folder beside the target, then moved into place.

The target folder is replaced only when it is absent, empty, or a site written here before (it
holds the marker file :data:`MARKER`); anything else is refused, so a mistyped ``--html`` never
deletes a user's files.  A build that fails leaves the previous site as it was.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from theorems.app.site.assets import JS, css
from theorems.app.site.graph import chapter_graph
from theorems.app.site.model import ReportError, Site
from theorems.app.site.pages import FigureEntry, Pages, claim_file
from theorems.app.site.thesis import ThesisText

__all__ = ["build_site", "check_target", "BuildResult", "MARKER", "SiteError"]

#: The file that marks a folder as a site written by ``ltf report --html``.
MARKER = ".ltf-site"


class SiteError(ValueError):
    """The site cannot be written where asked (the message says why)."""


@dataclass(frozen=True)
class BuildResult:
    path: Path
    pages: int
    claims: int
    graphs: dict[int, tuple[int, int]]  # chapter -> (nodes, edges)
    located: int  # claims whose thesis passage was found
    witnesses: int  # witness files copied


def check_target(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise SiteError(f"{out}: exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).is_file():
        raise SiteError(f"{out}: a folder that is neither empty nor a site written by ltf report; choose another")


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def _copy_witnesses(site: Site, root: Path) -> dict[str, str]:
    """Copy every witness file named by the primary report that exists; report path -> site path."""
    copies: dict[str, str] = {}
    used: set[str] = set()
    for c in site.claims.values():
        paths = [e.get("witness") for e in c.get("evidence", [])] + [(c.get("witness") or {}).get("file")]
        for p in paths:
            if not isinstance(p, str) or not p or p in copies:
                continue
            src = Path(p)
            if not src.is_file() or src.stat().st_size > 16 * 1024 * 1024:
                continue
            name = src.name
            stem, n = name, 1
            while name in used:  # two folders holding files of one name
                n += 1
                name = f"{Path(stem).stem}.{n}{src.suffix}"
            used.add(name)
            (root / "witnesses").mkdir(exist_ok=True)
            shutil.copyfile(src, root / "witnesses" / name)
            copies[p] = f"witnesses/{name}"
    return copies


def build_site(
    reports: Sequence[Mapping[str, Any]],
    out: str | Path,
    *,
    names: Sequence[str] | None = None,
    thesis: ThesisText | None = None,
    thesis_note: str = "",
    figures: Sequence[FigureEntry] = (),
    copy_witnesses: bool = True,
) -> BuildResult:
    """Write the site of ``reports`` (checked report dicts; the first is the primary) into ``out``.

    Parameters
    ----------
    reports : sequence of mapping
        Reports as read by :func:`theorems.app.site.model.load_report`.
    out : path
        The site's folder (see the module docstring for when it may be replaced).
    names : sequence of str, optional
        A name per report (its file name), shown on the pages.
    thesis : ThesisText, optional
        The thesis text; without it every page says ``thesis_note`` instead of the passage.
    figures : sequence of FigureEntry
        The figures page; an entry's ``image`` is a file to copy into ``figures/``.
    copy_witnesses : bool
        Copy the witness files the report names (when they exist) into ``witnesses/``.

    Raises
    ------
    SiteError, ReportError
    """
    out = Path(out)
    check_target(out)
    names = list(names) if names is not None else [f"report {i + 1}" for i in range(len(reports))]
    if len(names) != len(reports):
        raise ReportError("one name per report expected")
    site = Site(reports, names)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        passages = {}
        for cid, c in site.claims.items():
            r = c["ref"]
            passages[cid] = (
                None
                if thesis is None
                else thesis.locate(r["section"], r["equations"], r["label"], c.get("statement", ""))
            )
        note = thesis_note or "The thesis text was not available when the site was built; no passage is shown."
        graphs = {ch: chapter_graph(ch, site.claims, href=claim_file) for ch in site.chapters()}
        copies = _copy_witnesses(site, tmp) if copy_witnesses else {}
        report_files = []
        for i, rep in enumerate(reports):
            rel = f"reports/report-{i + 1}.json"
            _write(tmp / rel, json.dumps(rep, indent=1) + "\n")
            report_files.append(rel)
        entries = []
        for f in figures:
            if f.image:
                rel = f"figures/figure-{f.name}{Path(f.image).suffix}"
                (tmp / "figures").mkdir(exist_ok=True)
                shutil.copyfile(f.image, tmp / rel)
                f = replace(f, image=rel)
            entries.append(f)
        pages = Pages(site, passages, note, entries, copies, report_files, graphs)
        _write(tmp / "assets" / "site.css", css())
        _write(tmp / "assets" / "site.js", JS)
        _write(tmp / "assets" / "search-index.js", pages.search_index())
        n = 0
        for name, text in (
            ("index.html", pages.index()),
            ("figures.html", pages.figures_page()),
            ("search.html", pages.search_page()),
        ):
            _write(tmp / name, text)
            n += 1
        for ch in graphs:
            _write(tmp / f"chapter-{ch}.html", pages.chapter(ch))
            _write(tmp / f"graph-{ch}.html", pages.graph(ch))
            standalone = chapter_graph(ch, site.claims, href=lambda i: "../" + claim_file(i))
            _write(tmp / "graphs" / f"chapter-{ch}.svg", '<?xml version="1.0" encoding="UTF-8"?>\n' + standalone.svg)
            n += 2
        for cid in site.claims:
            _write(tmp / claim_file(cid), pages.claim(cid))
            n += 1
        _write(tmp / MARKER, json.dumps({"schema": "ltf-site/1", "claims": len(site.claims)}) + "\n")
        os.chmod(tmp, 0o755)
        _replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return BuildResult(
        out,
        n,
        len(site.claims),
        {ch: (len(g.nodes), len(g.edges)) for ch, g in graphs.items()},
        sum(1 for p in passages.values() if p is not None and p.found),
        len(copies),
    )


def _replace(new: Path, out: Path) -> None:
    """Move ``new`` to ``out``, replacing a previous site there (the old one is removed last)."""
    old = None
    if out.exists():
        old = out.with_name(f".{out.name}.old-{os.getpid()}")
        os.replace(out, old)
    try:
        os.replace(new, out)
    except BaseException:
        if old is not None:
            os.replace(old, out)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
