"""Write the site: every page into a fresh folder beside the target, then swapped into place.

The target folder is replaced only when it is absent, empty, or a site written here before (it
holds the marker file :data:`MARKER`); anything else is refused, so a mistyped ``--html`` never
deletes a user's files.  A ``--html`` that is a symlink to a folder is followed: the site is written
in the folder it points to and the link is left as it is.  The new folder is registered with
:mod:`oracles.outputs`, so a build that fails or is interrupted (SIGTERM included) leaves the previous
site as it was and no hidden folder behind; the swap is one atomic rename (``RENAME_EXCHANGE``).

Witness files are copied only from the witness folder named by the command (``--witness-dir``, or
the folder the run of ``ltf report`` itself wrote), **by name**: a path in a report is never opened;
its file name is looked up in that folder, and the file is copied only when it is a regular file
holding a valid witness of that very claim.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import stat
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

_WITNESS_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,250}\.json", re.ASCII)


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


def check_target(out: Path) -> Path:
    """Check ``--html`` before any work; return the folder the site goes to (a symlink's target).

    Raises
    ------
    SiteError
        A file, a device, a dangling symlink, or a folder that is neither empty nor a site.
    """
    from oracles.outputs import OutputError, check_folder, stat_output

    out = Path(out)
    if os.path.islink(out):
        real = Path(os.path.realpath(out))
        if not real.is_dir():
            raise SiteError(f"{out}: a symlink to {real}, which is not a folder")
        out = real
    try:
        st = stat_output(out, what="--html")
        if st is not None and not stat.S_ISDIR(st.st_mode):
            raise SiteError(f"{out}: exists and is not a folder")
        if st is not None and not _is_site(out) and any(out.iterdir()):
            raise SiteError(f"{out}: a folder that is neither empty nor a site written by ltf report; choose another")
        check_folder(out.parent if str(out.parent) else Path("."), what="--html: the folder of")
    except OutputError as exc:
        raise SiteError(str(exc)) from None
    return out


def _is_site(folder: Path) -> bool:
    try:
        return stat.S_ISREG(os.lstat(folder / MARKER).st_mode)
    except OSError:
        return False


def _write(path: Path, text: str | bytes) -> None:
    """Create a file of the new site (the folder is ours and fresh: never an existing file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "xb") as fh:
        fh.write(text.encode("utf-8") if isinstance(text, str) else text)


def _witness_names(c: Mapping[str, Any]) -> list[tuple[str, str]]:
    """``(path in the report, file name)`` of the witnesses a claim names."""
    paths = [e.get("witness") for e in c.get("evidence", [])] + [(c.get("witness") or {}).get("file")]
    out = []
    for p in paths:
        if isinstance(p, str) and p:
            out.append((p, p.replace("\\", "/").rsplit("/", 1)[-1]))
    return out


def _copy_witnesses(site: Site, root: Path, witness_dir: Path) -> dict[str, str]:
    """Copy, from ``witness_dir`` and by name, the witness files of the primary report's claims that
    are regular files holding a valid witness of that claim; report path -> site path."""
    from oracles.files import CaseFormatError, read_bytes
    from theorems.engine.witness import MAX_BYTES, WitnessError, read_witness, witness_file_prefix

    copies: dict[str, str] = {}
    owner: dict[str, str] = {}  # file name copied -> the claim its witness is of
    for cid, c in site.claims.items():
        for p, name in _witness_names(c):
            if p in copies or not _WITNESS_NAME.fullmatch(name) or not name.startswith(witness_file_prefix(cid)):
                continue
            src, dest = witness_dir / name, root / "witnesses" / name
            if name in owner:
                if owner[name] != cid:
                    continue
            else:
                try:
                    if os.path.islink(src):
                        continue  # a link in the witness folder is not a file of the run
                    data = read_bytes(src, MAX_BYTES)  # a regular file only, read once
                except CaseFormatError:
                    continue
                _write(dest, data)
                try:  # the copy itself is checked: a valid witness of this very claim
                    ok = read_witness(dest)[0]["claim"] == cid
                except WitnessError:
                    ok = False
                if not ok:
                    dest.unlink()
                    continue
                owner[name] = cid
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
    witness_dir: str | Path | None = None,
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
    witness_dir : path, optional
        Copy the witness files the report names, looked up by name in this folder (see the module
        docstring), into ``witnesses/``; without it none is copied.

    Raises
    ------
    SiteError, ReportError
    """
    from oracles.outputs import new_folder, remove_folder, replace_folder

    given = Path(out)
    out = check_target(given)
    names = list(names) if names is not None else [f"report {i + 1}" for i in range(len(reports))]
    if len(names) != len(reports):
        raise ReportError("one name per report expected")
    site = Site(reports, names)
    tmp = new_folder(out.parent, prefix=f".{out.name}.")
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
        graphs = {
            ch: chapter_graph(ch, site.claims, href=claim_file, own=site.of_chapter(ch)) for ch in site.chapters()
        }
        copies = _copy_witnesses(site, tmp, Path(witness_dir)) if witness_dir is not None else {}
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
            standalone = chapter_graph(ch, site.claims, href=lambda i: "../" + claim_file(i), own=site.of_chapter(ch))
            _write(tmp / "graphs" / f"chapter-{ch}.svg", '<?xml version="1.0" encoding="UTF-8"?>\n' + standalone.svg)
            n += 2
        for cid in site.claims:
            _write(tmp / claim_file(cid), pages.claim(cid))
            n += 1
        _write(tmp / "links.json", pages.links_json())
        _write(tmp / MARKER, json.dumps({"schema": "ltf-site/1", "claims": len(site.claims)}) + "\n")
        replace_folder(tmp, out)
    except BaseException:
        remove_folder(tmp)
        raise
    return BuildResult(
        out,
        n,
        len(site.claims),
        {ch: (len(g.nodes), g.total_edges) for ch, g in graphs.items()},
        sum(1 for p in passages.values() if p is not None and p.found),
        len(set(copies.values())),
    )
