"""Every chapter-2 and chapter-4 claim, run at the quick budget: its verdict must be computed.

The same parametrised test over the registry as for chapter 3 (no hand-kept list): for each claim
the check really runs, its evidence states its trust base, the verdict is one the engine derived
(never ``unchecked`` or ``error``), every refutation's witness replays, and every corrected form is
linked to a printed claim that is refuted.  A few headline findings are pinned as regressions.
"""

from __future__ import annotations

import pytest

from theorems.engine.claims import load_all
from theorems.engine.run import run_claims
from theorems.engine.witness import replay

REG = load_all()
CH24 = [c.id for c in REG if c.ref.chapter in (2, 4)]

#: findings that the checks must keep finding (each is recomputed by the test, never assumed)
EXPECTED = {
    "ch2.rls.thm1.proof.error-recursion": "refuted",
    "ch2.bayes.2-22": "refuted",
    "ch4.crf.prop1": "refuted",
    "ch4.crf.prop1.corrected": "supported",
    "ch4.vrf.thm3": "refuted",
    "ch4.vrf.thm3.corrected": "supported",
    "ch4.convergence.thm4": "supported",
    "ch4.convergence.thm4.proof.chain": "refuted",
    "ch4.convergence.thm4.hypothesis-a": "certified",
    "ch4.rate.thm5": "supported",
    "ch4.rate.thm5.proof.chain": "refuted",
    "ch4.lemmas.lemma6": "refuted",
    "ch4.lemmas.lemma6.corrected": "supported",
    "ch4.consistency.thm6": "supported",
    "ch4.consistency.thm6.proof.upper-chain": "refuted",
    "ch4.consistency.cor42-iii.proof": "refuted",
    "ch4.example.model-4-27": "refuted",
    "ch4.example.model-4-27.corrected": "certified",
}


def test_chapters_2_and_4_are_registered_consistently():
    assert len(CH24) >= 80
    assert REG.dangling() == []
    for cid in CH24:
        c = REG.get(cid)
        assert c.doc, f"{cid}: the check has a docstring"
        if c.corrects:
            assert cid.endswith(".corrected") and c.corrects in REG


@pytest.mark.parametrize("claim_id", CH24)
def test_chapter_2_4_claim_verdict_is_computed(claim_id, tmp_path):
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
    if claim_id in EXPECTED:
        assert r.verdict == EXPECTED[claim_id], (claim_id, r.verdict)


def test_lemma5_is_not_refuted_by_values_that_round_to_the_same_float():
    # a false alarm the deep budget once raised: limsup lambda_max(A_k) was taken with a float key,
    # so 0 and 2^-1500 tied and the maximum came out as 0 (an exact "margin" of -2^-1500)
    from fractions import Fraction

    from theorems.engine.numeric import decide
    from theorems.thesis.ch4.lemmas import R_L5

    eps = Fraction(1, 2**1500)
    inputs = {"As": [[[0]], [[0]], [[eps]]], "Bs": [[[0]], [[0]], [[1]]]}
    d = decide(R_L5, inputs)
    assert d.status == "holds" and d.margin == "0"  # exact: the bound is attained
