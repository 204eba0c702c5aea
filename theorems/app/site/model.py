"""Reports the site is built from: ``ltf verify --format json`` files (schema ``ltf-report/1``), read
with bounds and checked field by field, and the claims' links (uses, used by, corrects, corrected by).

A report is untrusted input: it is read by :func:`oracles.files.read_json` (a regular file only --
a FIFO is refused, never waited on --, at most :data:`MAX_BYTES`, nested at most :data:`MAX_DEPTH`
levels, ASCII numbers), holds at most :data:`MAX_CLAIMS` claims, and every field the site or
``ltf reproduce --report`` uses is checked for its type (a claim without ``kind`` or ``statement``,
a section such as ``3.\u00b2`` or of 5000 digits, ``evidence[].witness`` as a list: one
:class:`ReportError` naming the file and the field).  Claim ids become file names, so they must be
claim ids (:func:`theorems.engine.witness.is_claim_id`: ASCII, nothing after the last segment).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from theorems.engine.evidence import FINDINGS, VERDICTS

__all__ = [
    "ReportError",
    "load_report",
    "check_report",
    "Site",
    "MAX_BYTES",
    "MAX_CLAIMS",
    "MAX_DEPTH",
    "MAX_CHAPTER",
    "counts",
    "is_finding",
]

#: Largest report read (a full deep run is a few MB).
MAX_BYTES = 64 * 1024 * 1024
#: Most claims of one report (the thesis has a few hundred).
MAX_CLAIMS = 20_000
#: Deepest nesting of a report's JSON.
MAX_DEPTH = 32
#: Largest chapter number (it names files: ``chapter-N.html``).
MAX_CHAPTER = 999

#: A section as the claims print it: ``3.5``, ``4.5.1``, ``5 (introduction)`` (ASCII, short).
_SECTION = re.compile(r"[0-9]{1,3}(\.[0-9]{1,3}){0,5}( \([A-Za-z0-9 ,.-]{1,40}\))?", re.ASCII)
#: Printable text of one line (labels, kinds, verdict names).
_LINE = re.compile(r"[^\x00-\x1f\x7f]*")


class ReportError(ValueError):
    """A report file that cannot be used: the message names the file and the field."""


def _expect(cond: bool, where: str, what: str, found: Any) -> None:
    if not cond:
        text = repr(found)
        if len(text) > 60:
            text = text[:57] + "..."
        raise ReportError(f"{where}: expected {what}, found {text}")


def _is_str(v: Any) -> bool:
    return type(v) is str


def _is_int(v: Any) -> bool:
    return type(v) is int  # a JSON integer (never a boolean)


def _is_scalar(v: Any) -> bool:
    return v is None or type(v) in (str, int, float, bool)


def _ids(v: Any) -> bool:
    from theorems.engine.witness import is_claim_id

    return isinstance(v, list) and all(is_claim_id(x) for x in v)


def _check_claim(c: Any, name: str, i: int, seen: set[str]) -> None:
    from theorems.engine.witness import is_claim_id

    w = f"{name}: claims[{i}]"
    _expect(isinstance(c, dict), w, "an object", c)
    cid = c.get("id")
    _expect(is_claim_id(cid), f"{w}.id", "a claim id ch<N>.<topic>.<name> (ASCII)", cid)
    _expect(cid not in seen, f"{w}.id", "a unique id", cid)
    seen.add(cid)
    w = f"{name}: claim {cid}"
    ref = c.get("ref")
    _expect(isinstance(ref, dict), f"{w}: ref", "an object", ref)
    ch = ref.get("chapter")
    _expect(_is_int(ch) and 0 <= ch <= MAX_CHAPTER, f"{w}: ref.chapter", f"an integer in 0..{MAX_CHAPTER}", ch)
    sec = ref.get("section")
    _expect(_is_str(sec) and bool(_SECTION.fullmatch(sec)), f"{w}: ref.section", "a section such as 3.5", sec)
    _expect(
        _is_str(ref.get("label")) and bool(_LINE.fullmatch(ref["label"])),
        f"{w}: ref.label",
        "one line",
        ref.get("label"),
    )
    eqs = ref.get("equations")
    _expect(isinstance(eqs, list) and all(_is_str(e) for e in eqs), f"{w}: ref.equations", "strings", eqs)
    for k in ("kind", "statement"):
        _expect(_is_str(c.get(k)), f"{w}: {k}", "a string", c.get(k))
    for k in ("form", "reading", "variant", "origin"):
        _expect(_is_str(c.get(k, "")), f"{w}: {k}", "a string", c.get(k))
    _expect(bool(_LINE.fullmatch(c["kind"])), f"{w}: kind", "one line", c["kind"])
    for k in ("verdict", "own_verdict"):
        _expect(_is_str(c.get(k)) and c.get(k) in VERDICTS, f"{w}: {k}", f"one of {', '.join(VERDICTS)}", c.get(k))
    for k in ("uses", "about", "rests_on", "proof_gap"):
        _expect(_ids(c.get(k, [])), f"{w}: {k}", "a list of claim ids", c.get(k))
    errs = c.get("errors", [])
    _expect(isinstance(errs, list) and all(_is_str(x) for x in errs), f"{w}: errors", "a list of strings", errs)
    corr = c.get("corrects")
    _expect(corr is None or is_claim_id(corr), f"{w}: corrects", "null or a claim id", corr)
    _expect(type(c.get("finding", False)) is bool, f"{w}: finding", "true or false", c.get("finding"))
    for k in ("requested",):
        _expect(type(c.get(k, True)) is bool, f"{w}: {k}", "true or false", c.get(k))
    hyps = c.get("hypotheses", [])
    _expect(isinstance(hyps, list), f"{w}: hypotheses", "a list", hyps)
    for j, h in enumerate(hyps):
        ok = isinstance(h, dict) and _is_str(h.get("name")) and _is_str(h.get("text"))
        _expect(ok, f"{w}: hypotheses[{j}]", "an object with name and text", h)
    evs = c.get("evidence", [])
    _expect(isinstance(evs, list), f"{w}: evidence", "a list", evs)
    for j, e in enumerate(evs):
        _expect(isinstance(e, dict), f"{w}: evidence[{j}]", "an object", e)
        for k in ("method", "verdict", "summary"):
            _expect(_is_str(e.get(k)), f"{w}: evidence[{j}].{k}", "a string", e.get(k))
        for k in (
            "outcome",
            "role",
            "scope",
            "statement",
            "hypothesis",
            "cases",
            "best_target",
            "confidence",
            "elapsed",
        ):
            _expect(_is_scalar(e.get(k)), f"{w}: evidence[{j}].{k}", "a string or a number", e.get(k))
        t = e.get("trusts", [])
        _expect(isinstance(t, list) and all(_is_str(x) for x in t), f"{w}: evidence[{j}].trusts", "strings", t)
        _expect(e.get("details") is None or isinstance(e["details"], dict), f"{w}: evidence[{j}].details",
                "an object", e.get("details"))  # fmt: skip
        _expect(e.get("witness") is None or _is_str(e["witness"]), f"{w}: evidence[{j}].witness",
                "null or a file name", e.get("witness"))  # fmt: skip
    wit = c.get("witness")
    _expect(wit is None or isinstance(wit, dict), f"{w}: witness", "null or an object", wit)
    if wit is not None:
        _expect(wit.get("file") is None or _is_str(wit["file"]), f"{w}: witness.file", "a file name", wit.get("file"))
        for k in ("relation", "text", "test", "margin", "radius"):
            _expect(_is_scalar(wit.get(k)), f"{w}: witness.{k}", "a string", wit.get(k))


def check_report(data: Any, name: str) -> dict[str, Any]:
    """Check every field the site uses, for its type and bounds; return ``data`` (raises
    :class:`ReportError` naming the file and the field)."""
    _expect(isinstance(data, dict), name, "a JSON object (an ltf verify --format json report)", type(data).__name__)
    _expect(data.get("schema") == "ltf-report/1", f"{name}: schema", "'ltf-report/1'", data.get("schema"))
    run = data.get("run")
    _expect(isinstance(run, dict), f"{name}: run", "an object", run)
    for k in ("budget", "started"):
        _expect(_is_str(run.get(k)), f"{name}: run.{k}", "a string", run.get(k))
    _expect(_is_int(run.get("seed")), f"{name}: run.seed", "an integer", run.get("seed"))
    for k in ("elapsed", "tool"):
        _expect(_is_scalar(run.get(k)), f"{name}: run.{k}", "a string or a number", run.get(k))
    claims = data.get("claims")
    _expect(isinstance(claims, list), f"{name}: claims", "a list", claims)
    _expect(len(claims) <= MAX_CLAIMS, f"{name}: claims", f"at most {MAX_CLAIMS} claims", f"{len(claims)} claims")
    seen: set[str] = set()
    for i, c in enumerate(claims):
        _check_claim(c, name, i, seen)
    return data


def load_report(path: str | Path) -> dict[str, Any]:
    """Read and check one report file (raises :class:`ReportError` with one clear line)."""
    from oracles.files import CaseFormatError, read_json

    try:
        data = read_json(path, MAX_BYTES, max_depth=MAX_DEPTH, exact_numbers=False)
    except CaseFormatError as exc:
        raise ReportError(str(exc)) from None
    return check_report(data, str(path))


def is_finding(c: Mapping[str, Any]) -> bool:
    """Refuted, unjustified or ill-formed as printed, and not a labelled variant (the report's rule)."""
    if "finding" in c and isinstance(c["finding"], bool):
        return c["finding"]
    return c["verdict"] == c["own_verdict"] and c["verdict"] in FINDINGS and not c.get("variant")


@dataclass
class Site:
    """The claims of the primary report with their links, and every report's verdicts.

    ``reports[0]`` is the primary report: its claims get pages and its evidence is shown; the
    others add their verdicts to each claim's table of runs.
    """

    reports: Sequence[Mapping[str, Any]]
    names: Sequence[str]
    claims: dict[str, Mapping[str, Any]] = field(init=False)
    used_by: dict[str, list[str]] = field(init=False)
    corrected_by: dict[str, list[str]] = field(init=False)
    referred_by: dict[str, list[str]] = field(init=False)
    _index: list[dict[str, Mapping[str, Any]]] = field(init=False, repr=False)
    _by_chapter: dict[int, list[Mapping[str, Any]]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not self.reports:
            raise ReportError("no report given")
        self._index = [{c["id"]: c for c in rep["claims"]} for rep in self.reports]
        self.claims = {c["id"]: c for c in self.reports[0]["claims"]}
        self.used_by = {i: [] for i in self.claims}
        self.corrected_by = {i: [] for i in self.claims}
        self.referred_by = {i: [] for i in self.claims}
        self._by_chapter = {}
        for c in self.claims.values():
            self._by_chapter.setdefault(c["ref"]["chapter"], []).append(c)
            for u in c.get("uses", []):
                self.used_by.setdefault(u, []).append(c["id"])
            for u in c.get("about", []):
                self.referred_by.setdefault(u, []).append(c["id"])
            if c.get("corrects"):
                self.corrected_by.setdefault(c["corrects"], []).append(c["id"])

    @property
    def primary(self) -> Mapping[str, Any]:
        return self.reports[0]

    def chapters(self) -> list[int]:
        return sorted(self._by_chapter)

    def of_chapter(self, chapter: int) -> list[Mapping[str, Any]]:
        return self._by_chapter.get(chapter, [])

    def runs_of(self, cid: str) -> list[tuple[Mapping[str, Any], Mapping[str, Any] | None]]:
        """``(run info, claim in that report or None)`` for every report."""
        return [(rep["run"], idx.get(cid)) for rep, idx in zip(self.reports, self._index)]

    def extra_ids(self) -> list[str]:
        """Claims of the other reports that the primary report does not have (listed, no page)."""
        out: dict[str, None] = {}
        for rep in self.reports[1:]:
            out.update((c["id"], None) for c in rep["claims"] if c["id"] not in self.claims)
        return list(out)


def counts(claims: Iterable[Mapping[str, Any]]) -> dict[str, int]:
    out = {v: 0 for v in VERDICTS}
    for c in claims:
        out[c["verdict"]] += 1
    return out
