"""Every registered claim, run at the quick budget: its verdict is pinned by a golden file.

One run of ``load_all()`` at the quick budget (seed 0) for the whole module; then

* each claim's verdict (and its own verdict before its uses are taken into account) must equal the
  one recorded in ``tests/golden/verdicts.json`` -- a changed verdict fails with the list of changes;
* no claim is ``error`` or ``unchecked``, and every piece of evidence states its trust;
* every ``corrects`` target is a finding -- refuted, unjustified or ill-formed (a corrected form
  corrects something the print gets wrong);
* every witness the run wrote satisfies its claim's hypotheses and replays (``ltf replay``
  recomputes it and the refutation stands).

Regenerate the golden file after a deliberate change, and say why in the commit::

    .venv/bin/python -m pytest tests/test_verdicts.py --update-golden
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from theorems.engine import load_all, run_claims
from theorems.engine.evidence import FINDINGS
from theorems.engine.witness import replay

GOLDEN = Path(__file__).parent / "golden" / "verdicts.json"
REG = load_all()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    # two worker processes: the report does not depend on it (tests/test_parallel.py), the wall time halves
    return run_claims(list(REG), budget="quick", seed=0, witness_dir=tmp_path_factory.mktemp("witnesses"), jobs=2)


def verdicts_of(report) -> dict[str, str]:
    return {r.claim.id: r.verdict for r in report.results}


def test_every_verdict_equals_the_golden_file(report, request):
    now = verdicts_of(report)
    if request.config.getoption("--update-golden"):
        GOLDEN.write_text(json.dumps(dict(sorted(now.items())), indent=1) + "\n")
        pytest.skip(f"wrote {GOLDEN} ({len(now)} claims)")
    golden = json.loads(GOLDEN.read_text())
    changes = [
        f"{cid}: {golden.get(cid, '(new)')} -> {now.get(cid, '(gone)')}"
        for cid in sorted(set(golden) | set(now))
        if golden.get(cid) != now.get(cid)
    ]
    assert not changes, "verdicts changed (regenerate with --update-golden if deliberate):\n" + "\n".join(changes)


def test_no_claim_is_an_error_or_unchecked(report):
    bad = [(r.claim.id, r.verdict, r.errors) for r in report.results if r.verdict in ("error", "unchecked")]
    assert not bad
    for r in report.results:
        assert r.evidence, r.claim.id
        for e in r.evidence:
            assert e.trusts, (r.claim.id, e.summary)


def test_every_corrected_form_corrects_a_finding(report):
    # a corrected form corrects what the print gets wrong: a refuted, unjustified or ill-formed claim
    v = verdicts_of(report)
    wrong = [(c.id, c.corrects, v[c.corrects]) for c in REG if c.corrects and v[c.corrects] not in FINDINGS]
    assert not wrong


def test_every_witness_satisfies_its_claims_hypotheses(report):
    from theorems.engine.witness import hypotheses_broken, read_witness

    outside = []
    for r in report.results:
        for w in r.witnesses:
            raw, inputs = read_witness(w)
            broken = hypotheses_broken(r.claim, raw["relation"], inputs)
            if broken:
                outside.append(f"{w}: outside {broken}")
    assert not outside


def test_every_witness_replays(report):
    paths = [w for r in report.results for w in r.witnesses]
    assert paths, "the quick run refutes something"
    failures = []
    for w in paths:
        res = replay(w, REG)
        if not res.stands:
            failures.append(f"{w}: {res.message}")
    assert not failures


@pytest.mark.deep
def test_every_witness_of_the_standard_budget_is_inside_its_hypotheses_and_replays(tmp_path):
    """The same at the standard budget (a few minutes with two workers: run with --deep)."""
    from theorems.engine.witness import hypotheses_broken, read_witness

    rep = run_claims(list(REG), budget="standard", seed=0, witness_dir=tmp_path, jobs=2)
    bad = []
    for r in rep.results:
        for w in r.witnesses:
            raw, inputs = read_witness(w)
            broken = hypotheses_broken(r.claim, raw["relation"], inputs)
            res = replay(w, REG)
            if broken or not res.stands:
                bad.append(f"{w}: outside {broken}; {res.message}")
    assert not bad


def test_the_committed_docs_are_a_regeneration_of_this_run(report, request):
    """``docs/thesis/`` is generated (``ltf docs``) from the quick run at seed 0: a page edited by hand, or a
    verdict or evidence that changed without regenerating the pages, fails here (``--update-golden`` rewrites)."""
    from theorems.app.docs import render_docs
    from theorems.engine.report import to_json

    docs = Path(__file__).resolve().parents[1] / "docs" / "thesis"
    pages = render_docs(to_json(report))
    if request.config.getoption("--update-golden"):
        docs.mkdir(parents=True, exist_ok=True)
        for name, text in pages.items():
            (docs / name).write_text(text)
        pytest.skip(f"wrote {len(pages)} pages to {docs}")
    differ = sorted(n for n, text in pages.items() if not (docs / n).is_file() or (docs / n).read_text() != text)
    extra = sorted(p.name for p in docs.glob("*.md") if p.name not in pages)
    assert not differ and not extra, f"regenerate with `ltf docs --out docs/thesis`: differ {differ}, extra {extra}"
