"""Reports the site is built from: ``ltf verify --format json`` files (schema ``ltf-report/1``), read
with bounds and checked field by field, and the claims' links (uses, used by, corrects, corrected by).

A report is untrusted input: it is read only up to :data:`MAX_BYTES`, parsed with :mod:`json` (never
eval or pickle), and every field the site uses is checked; a bad file gives one
:class:`ReportError` naming the file and the field.  Claim ids become file names, so they must
match the engine's id pattern.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from theorems.engine.evidence import FINDINGS, VERDICTS

__all__ = ["ReportError", "load_report", "check_report", "Site", "MAX_BYTES", "counts", "is_finding"]

#: Largest report read (a full deep run is a few MB).
MAX_BYTES = 256 * 1024 * 1024

_ID = re.compile(r"^ch\d+(\.[a-z0-9][a-z0-9-]*)+$")


class ReportError(ValueError):
    """A report file that cannot be used: the message names the file and the field."""


def _expect(cond: bool, where: str, what: str, found: Any) -> None:
    if not cond:
        text = repr(found)
        if len(text) > 60:
            text = text[:57] + "..."
        raise ReportError(f"{where}: expected {what}, found {text}")


def check_report(data: Any, name: str) -> dict[str, Any]:
    """Check the fields the site uses; return ``data`` (raises :class:`ReportError`)."""
    _expect(isinstance(data, dict), name, "a JSON object (an ltf verify --format json report)", type(data).__name__)
    _expect(data.get("schema") == "ltf-report/1", f"{name}: schema", "'ltf-report/1'", data.get("schema"))
    run = data.get("run")
    _expect(isinstance(run, dict), f"{name}: run", "an object", run)
    for k in ("budget", "started"):
        _expect(isinstance(run.get(k), str), f"{name}: run.{k}", "a string", run.get(k))
    _expect(isinstance(run.get("seed"), int), f"{name}: run.seed", "an integer", run.get("seed"))
    claims = data.get("claims")
    _expect(isinstance(claims, list), f"{name}: claims", "a list", claims)
    seen: set[str] = set()
    for i, c in enumerate(claims):
        w = f"{name}: claims[{i}]"
        _expect(isinstance(c, dict), w, "an object", c)
        cid = c.get("id")
        _expect(isinstance(cid, str) and bool(_ID.match(cid)), f"{w}.id", "a claim id ch<N>.<topic>.<name>", cid)
        _expect(cid not in seen, f"{w}.id", "a unique id", cid)
        seen.add(cid)
        w = f"{name}: claim {cid}"
        ref = c.get("ref")
        _expect(isinstance(ref, dict), f"{w}: ref", "an object", ref)
        _expect(isinstance(ref.get("chapter"), int), f"{w}: ref.chapter", "an integer", ref.get("chapter"))
        for k in ("section", "label"):
            _expect(isinstance(ref.get(k), str), f"{w}: ref.{k}", "a string", ref.get(k))
        eqs = ref.get("equations")
        _expect(isinstance(eqs, list) and all(isinstance(e, str) for e in eqs), f"{w}: ref.equations", "strings", eqs)
        for k in ("kind", "form", "statement", "reading", "variant", "origin"):
            _expect(isinstance(c.get(k, ""), str), f"{w}: {k}", "a string", c.get(k))
        for k in ("verdict", "own_verdict"):
            _expect(c.get(k) in VERDICTS, f"{w}: {k}", f"one of {', '.join(VERDICTS)}", c.get(k))
        for k in ("uses", "about", "rests_on", "proof_gap", "errors"):
            v = c.get(k, [])
            _expect(isinstance(v, list) and all(isinstance(x, str) for x in v), f"{w}: {k}", "a list of strings", v)
        _expect(c.get("corrects") is None or isinstance(c.get("corrects"), str), f"{w}: corrects", "null or an id", c)
        hyps = c.get("hypotheses", [])
        _expect(isinstance(hyps, list), f"{w}: hypotheses", "a list", hyps)
        for j, h in enumerate(hyps):
            ok = isinstance(h, dict) and isinstance(h.get("name"), str) and isinstance(h.get("text"), str)
            _expect(ok, f"{w}: hypotheses[{j}]", "an object with name and text", h)
        evs = c.get("evidence", [])
        _expect(isinstance(evs, list), f"{w}: evidence", "a list", evs)
        for j, e in enumerate(evs):
            _expect(isinstance(e, dict), f"{w}: evidence[{j}]", "an object", e)
            for k in ("method", "verdict", "summary"):
                _expect(isinstance(e.get(k), str), f"{w}: evidence[{j}].{k}", "a string", e.get(k))
            t = e.get("trusts", [])
            _expect(isinstance(t, list), f"{w}: evidence[{j}].trusts", "a list", t)
        wit = c.get("witness")
        _expect(wit is None or isinstance(wit, dict), f"{w}: witness", "null or an object", wit)
        if wit is not None:
            _expect(isinstance(wit.get("file", ""), str | None), f"{w}: witness.file", "a path", wit.get("file"))
    return data


def load_report(path: str | Path) -> dict[str, Any]:
    """Read and check one report file (raises :class:`ReportError` with one clear line)."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise ReportError(f"{p}: cannot read: {exc.strerror}") from None
    if size > MAX_BYTES:
        raise ReportError(f"{p}: {size} bytes, larger than the {MAX_BYTES} bytes a report may have")
    try:
        with p.open("rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ReportError(f"{p}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise ReportError(f"{p}: not JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except OSError as exc:
        raise ReportError(f"{p}: cannot read: {exc.strerror}") from None
    return check_report(data, str(p))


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

    def __post_init__(self) -> None:
        if not self.reports:
            raise ReportError("no report given")
        self._index = [{c["id"]: c for c in rep["claims"]} for rep in self.reports]
        self.claims = {c["id"]: c for c in self.reports[0]["claims"]}
        self.used_by = {i: [] for i in self.claims}
        self.corrected_by = {i: [] for i in self.claims}
        self.referred_by = {i: [] for i in self.claims}
        for c in self.claims.values():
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
        return sorted({c["ref"]["chapter"] for c in self.claims.values()})

    def of_chapter(self, chapter: int) -> list[Mapping[str, Any]]:
        return [c for c in self.claims.values() if c["ref"]["chapter"] == chapter]

    def runs_of(self, cid: str) -> list[tuple[Mapping[str, Any], Mapping[str, Any] | None]]:
        """``(run info, claim in that report or None)`` for every report."""
        return [(rep["run"], idx.get(cid)) for rep, idx in zip(self.reports, self._index)]

    def extra_ids(self) -> list[str]:
        """Claims of the other reports that the primary report does not have (listed, no page)."""
        out: list[str] = []
        for rep in self.reports[1:]:
            out += [c["id"] for c in rep["claims"] if c["id"] not in self.claims and c["id"] not in out]
        return out


def counts(claims: Iterable[Mapping[str, Any]]) -> dict[str, int]:
    out = {v: 0 for v in VERDICTS}
    for c in claims:
        out[c["verdict"]] += 1
    return out
