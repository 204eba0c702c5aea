"""Every chapter-3 claim, run at the quick budget: its verdict must be computed from evidence.

One parametrised test over the registry (no hand-kept list): for each claim the check really
runs, yields evidence that states its trust base, the verdict is one the engine derived (never
``unchecked`` or ``error``), and every refutation's witness replays.
"""

from __future__ import annotations

import pytest

from theorems.engine.claims import load_all
from theorems.engine.run import run_claims
from theorems.engine.witness import replay

REG = load_all()
CH3 = [c.id for c in REG if c.ref.chapter == 3]


def test_registry_is_consistent():
    assert CH3, "chapter 3 has claims"
    assert REG.dangling() == [], "every uses/corrects names a registered claim"
    for c in REG:
        if c.corrects:
            assert c.id.endswith(".corrected") or c.corrects in REG


@pytest.mark.parametrize("claim_id", CH3)
def test_chapter3_claim_verdict_is_computed(claim_id, tmp_path):
    rep = run_claims([REG.get(claim_id)], budget="quick", seed=0, witness_dir=tmp_path)
    r = rep.results[0]
    assert r.verdict not in ("error", "unchecked"), (r.verdict, r.errors)
    assert r.evidence, "evidence present"
    for e in r.evidence:
        assert e.trusts, "trust base stated"
    if r.verdict == "refuted":
        assert r.witnesses
        for w in r.witnesses:
            res = replay(w, REG)
            assert res.stands, res.message
