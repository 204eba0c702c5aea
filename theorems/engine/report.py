"""Reports of a verification run: JSON (schema ``ltf-report/1``), table, Markdown, JUnit XML.

JSON schema (documented in the README, checked by the tests)::

    {"schema": "ltf-report/1",
     "run": {"budget", "seed", "started", "elapsed", "tool"},
     "claims": [{"id", "ref": {"chapter", "section", "label", "equations": [...]},
                 "kind", "form", "statement", "reading", "uses", "corrects", "about", "origin",
                 "hypotheses": [{"name", "text"}], "variant",
                 "verdict", "own_verdict", "rests_on": [...], "finding",
                 "proof_gap": [...], "errors": [...], "requested", "elapsed",
                 "evidence": [{"method", "verdict", "outcome", "summary", "scope", "trusts",
                               "statement", "role", "elapsed", ["hypothesis", "cases",
                               "best_target", "confidence", "details", "witness"]}],
                 "witness": null | {"file", "relation", "text", "test", "margin", "radius"}}],
     "summary": {"total", "verdicts": {verdict: count}, "variants": {verdict: count},
                 "findings": {verdict: count}, "proof_gaps", "witnesses", "elapsed"}}

``verdict`` is the headline verdict (the claim's own evidence with the claims it uses taken into
account), ``own_verdict`` the verdict of its own evidence; ``summary.verdicts`` counts the thesis's
claims, ``summary.variants`` the labelled variants (never findings), ``summary.findings`` the
claims refuted, unjustified or ill-formed as printed.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from typing import Any

from theorems.engine.evidence import FINDINGS, VERDICTS
from theorems.engine.run import ClaimResult, Report

__all__ = ["to_json", "render", "FORMATS", "verdict_label", "profile", "profile_text"]

FORMATS = ("table", "md", "json", "junit")


def _witness(r: ClaimResult) -> dict[str, Any] | None:
    for e in r.evidence:
        if e.witness is not None:
            w = e.witness
            return {
                "file": w.path,
                "relation": w.relation,
                "text": w.text,
                "test": w.test,
                "margin": w.margin,
                "radius": w.radius,
            }
    return None


def claim_json(r: ClaimResult) -> dict[str, Any]:
    c = r.claim
    return {
        "id": c.id,
        "ref": c.ref.as_dict(),
        "kind": c.kind,
        "form": c.form,
        "statement": c.statement,
        "reading": c.reading,
        "uses": list(c.uses),
        "corrects": c.corrects,
        "about": list(c.about),
        "origin": c.origin,
        "hypotheses": [{"name": h.name, "text": h.text} for h in c.hypotheses],
        "variant": c.variant,
        "title": c.title,
        "notes": c.notes,
        "checks": [{"computes": what, "trusts": trust} for what, trust in c.checks()],
        "verdict": r.verdict,
        "own_verdict": r.own_verdict,
        "rests_on": list(r.rests_on),
        "finding": r.finding,
        "proof_gap": list(r.proof_gap),
        "errors": list(r.errors),
        "requested": r.requested,
        "elapsed": round(r.elapsed, 3),
        "evidence": [e.as_dict() for e in r.evidence],
        "witness": _witness(r),
    }


def to_json(rep: Report) -> dict[str, Any]:
    from theorems import __version__

    counts = {v: 0 for v in VERDICTS}
    counts.update(rep.by_verdict())
    variants = {v: 0 for v in VERDICTS}
    variants.update(rep.by_verdict(variants=True))
    findings = {v: 0 for v in FINDINGS}
    for r in rep.findings():
        findings[r.verdict] += 1
    return {
        "schema": "ltf-report/1",
        "run": {
            "budget": rep.budget,
            "seed": rep.seed,
            "started": rep.started,
            "elapsed": round(rep.elapsed, 3),
            "tool": f"learning-to-forget {__version__}",
        },
        "claims": [claim_json(r) for r in rep.results],
        "summary": {
            "total": len(rep.results),
            "verdicts": counts,
            "variants": variants,
            "findings": findings,
            "proof_gaps": sum(1 for r in rep.results if r.proof_gap),
            "witnesses": sum(1 for r in rep.results if _witness(r)),
            "elapsed": round(rep.elapsed, 3),
            "profile": profile(rep),
        },
    }


def profile(rep: Report, top: int = 10) -> dict[str, Any]:
    """Where the time went: the ``top`` slowest claims and the total per evidence method (seconds of
    the processes that ran the checks; with workers they add up to more than the wall time)."""
    methods: dict[str, float] = {}
    for r in rep.results:
        for e in r.evidence:
            methods[e.method] = methods.get(e.method, 0.0) + e.elapsed
    slow = sorted(rep.results, key=lambda r: -r.elapsed)[:top]
    return {
        "check_seconds": round(sum(r.elapsed for r in rep.results), 3),
        "wall_seconds": round(rep.elapsed, 3),
        "methods": {m: round(t, 3) for m, t in sorted(methods.items(), key=lambda x: -x[1])},
        "slowest": [
            {
                "id": r.claim.id,
                "seconds": round(r.elapsed, 3),
                "methods": {
                    m: round(sum(e.elapsed for e in r.evidence if e.method == m), 3)
                    for m in dict.fromkeys(e.method for e in r.evidence)
                },
            }
            for r in slow
        ],
    }


def profile_text(rep: Report, top: int = 10) -> str:
    """The profile as lines of text (``ltf verify --profile``)."""
    p = profile(rep, top)
    lines = [f"profile: {p['check_seconds']:.1f} s of checks in {p['wall_seconds']:.1f} s wall"]
    lines.append("  by method: " + ", ".join(f"{m} {t:.1f} s" for m, t in p["methods"].items()))
    lines.append(f"  the {len(p['slowest'])} slowest claims:")
    for c in p["slowest"]:
        lines.append(
            f"    {c['seconds']:8.2f} s  {c['id']}  ("
            + ", ".join(f"{m} {t:.2f}" for m, t in c["methods"].items())
            + ")"
        )
    return "\n".join(lines)


def verdict_label(r: ClaimResult) -> str:
    v = r.verdict
    below = [x for x in r.rests_on if x != r.claim.id]
    if below:
        v += " (rests on " + ", ".join(below) + ")"
    elif r.own_verdict and r.own_verdict != r.verdict:
        v += f" (own: {r.own_verdict})"
    if r.proof_gap:
        v += " (proof gap)"
    if r.claim.variant:
        v += " [variant]"
    return v


def _methods(r: ClaimResult) -> str:
    seen: list[str] = []
    for e in r.evidence:
        tag = f"{e.method}:{e.verdict}"
        if tag not in seen:
            seen.append(tag)
    return ", ".join(seen)


def _detail(r: ClaimResult) -> str:
    if r.errors:
        return r.errors[0]
    if r.proof_gap:
        return "refuted or unjustified step(s): " + ", ".join(r.proof_gap)
    for e in r.evidence:
        if e.verdict in ("refuted", "inapplicable"):
            return ("justification: " if e.role == "justification" else "") + e.summary
    for e in r.evidence:
        if e.verdict == r.verdict:
            return e.summary
    return ""


def _md_escape(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def render_md(rep: Report) -> str:
    lines = [
        f"# ltf verify: {len(rep.results)} claims, budget {rep.budget}, seed {rep.seed}, {rep.elapsed:.1f} s",
        "",
        "| verdict | count |",
        "|---|---|",
    ]
    for v, n in sorted(rep.by_verdict().items(), key=lambda x: VERDICTS.index(x[0])):
        lines.append(f"| {v} | {n} |")
    var = rep.by_verdict(variants=True)
    if var:
        lines += [
            "",
            "Labelled variants (not the thesis; never findings): " + ", ".join(f"{v}: {n}" for v, n in var.items()),
        ]
    lines += ["", f"Findings about the thesis (refuted, unjustified, ill-formed as printed): {len(rep.findings())}"]
    lines += ["", "| id | label | equations | verdict | methods | detail |", "|---|---|---|---|---|---|"]
    for r in rep.results:
        c = r.claim
        lines.append(
            "| "
            + " | ".join(
                _md_escape(x)
                for x in (
                    c.id,
                    f"{c.ref.label} ({c.ref.section})",
                    " ".join(c.ref.equations),
                    verdict_label(r),
                    _methods(r),
                    _detail(r)[:300],
                )
            )
            + " |"
        )
    return "\n".join(lines) + "\n"


def render_junit(rep: Report) -> str:
    suite = ET.Element(
        "testsuite",
        name="ltf verify",
        tests=str(len(rep.results)),
        failures=str(sum(r.verdict in FINDINGS and not r.claim.variant for r in rep.results)),
        errors=str(sum(r.verdict == "error" for r in rep.results)),
        skipped=str(sum(r.verdict in ("unchecked", "inapplicable") for r in rep.results)),
        time=f"{rep.elapsed:.3f}",
    )
    for r in rep.results:
        case = ET.SubElement(
            suite, "testcase", classname=f"chapter{r.claim.ref.chapter}", name=r.claim.id, time=f"{r.elapsed:.3f}"
        )
        msg = f"{verdict_label(r)}: {_detail(r)}"
        if r.verdict in FINDINGS and not r.claim.variant:
            f = ET.SubElement(case, "failure", message=msg[:500], type=r.verdict)
            w = _witness(r)
            f.text = json.dumps(w) if w else ""
        elif r.verdict == "error":
            e = ET.SubElement(case, "error", message=msg[:500], type="error")
            e.text = "\n".join(r.errors)
        elif r.verdict in ("unchecked", "inapplicable"):
            ET.SubElement(case, "skipped", message=msg[:500])
        out = ET.SubElement(case, "system-out")
        out.text = "\n".join(f"[{e.method}:{e.verdict}] {e.summary}" for e in r.evidence)
    ET.indent(suite)
    return ET.tostring(suite, encoding="unicode", xml_declaration=True) + "\n"


_STYLE = {
    "proved": "bold green",
    "certified": "green",
    "supported": "cyan",
    "unjustified": "bold yellow",
    "refuted": "bold red",
    "ill-formed": "red",
    "inapplicable": "yellow",
    "unchecked": "magenta",
    "error": "bold magenta",
}


def render_table(rep: Report, console: Any = None) -> str:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"ltf verify -- budget {rep.budget}, seed {rep.seed}, {rep.elapsed:.1f} s", show_lines=False)
    t.add_column("id", overflow="fold")
    t.add_column("label")
    t.add_column("eq.")
    t.add_column("verdict")
    t.add_column("evidence", overflow="fold")
    for r in rep.results:
        c = r.claim
        v = verdict_label(r)
        t.add_row(
            c.id,
            f"{c.ref.label} §{c.ref.section}",
            " ".join(c.ref.equations),
            f"[{_STYLE.get(r.verdict, '')}]{v}[/]",
            _detail(r)[:160],
        )
    import io

    cons = Console(
        record=True, file=io.StringIO(), width=console.width if console is not None else 200, force_terminal=False
    )
    cons.print(t)
    counts = ", ".join(f"{v}: {n}" for v, n in sorted(rep.by_verdict().items(), key=lambda x: VERDICTS.index(x[0])))
    cons.print(f"{len(rep.results)} claims -- {counts}")
    var = rep.by_verdict(variants=True)
    if var:
        cons.print("labelled variants (never findings): " + ", ".join(f"{v}: {n}" for v, n in var.items()))
    return cons.export_text()


def render(rep: Report, fmt: str) -> str:
    if fmt == "json":
        return json.dumps(to_json(rep), indent=2) + "\n"
    if fmt == "md":
        return render_md(rep)
    if fmt == "junit":
        return render_junit(rep)
    if fmt == "table":
        return render_table(rep)
    raise ValueError(f"format {fmt!r} not in {FORMATS}")
