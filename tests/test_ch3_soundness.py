"""Chapter 3 under the soundness rules of issue 10: hypotheses declared and enforced, no refutation
under a reading the author cannot have meant, printed behaviours decided over every reading."""

from __future__ import annotations

from fractions import Fraction

from theorems.engine import load_all
from theorems.engine.witness import hypotheses_broken

REG = load_all()
F = Fraction


def test_the_printed_efra_bounds_rest_on_the_ill_formed_update_and_the_scalar_reading_is_a_variant():
    for cid in ("ch3.efra.bounds-i", "ch3.efra.bounds-ii", "ch3.efra.bounds-iii"):
        c = REG.get(cid)
        assert "ch3.efra.update-well-formed" in c.uses and not c.variant
        assert any("n = 1" in h.name for h in c.hypotheses)  # checked only where (3.10) typechecks
    v = REG.get("ch3.efra.bounds-scalar-reading")
    assert v.variant and "ch3.efra.bounds-i" in v.about and not v.uses


def test_an_indefinite_state_is_outside_the_upper_induction():
    # the old witness of ch3.mrls.proof.upper-induction: P_{k-1} = [[-q]] is no state of the recursion
    c = REG.get("ch3.mrls.proof.upper-induction")
    prm = {"gamma": F(1), "beta": F(1, 10), "delta": F(1), "alpha": F(1, 100)}
    bad = {**prm, "P": [[F(-1, 2)]], "phi": [[F(1)]], "eps": F(1, 4)}
    good = {**prm, "P": [[F(0)]], "phi": [[F(1)]], "eps": F(1, 4)}
    assert any("positive semidefinite" in h for h in hypotheses_broken(c, "upper-induction", bad))
    assert hypotheses_broken(c, "upper-induction", good) == []


def test_step_v_is_checked_on_an_alpha_that_step_ii_allows():
    c = REG.get("ch3.coef.step-v")
    # lambda = 1: no alpha passes (3.40), so the old witness is outside the procedure
    assert hypotheses_broken(c, "step-v-hypotheses", {"lam": F(1), "x": F(11, 10), "y": F(1), "alpha": F(1, 2)})
    assert not hypotheses_broken(c, "step-v-hypotheses", {"lam": F(5, 8), "x": F(3, 2), "y": F(1), "alpha": F(3, 10)})


def test_examples_refer_to_their_theorems_and_runs_from_a_chosen_p0_are_variants():
    for cid in ("ch3.ex1.params-3-45", "ch3.ex1.params-3-46", "ch3.ex2.params-3-49", "ch3.ex2.params-3-50"):
        c = REG.get(cid)
        assert not c.uses and c.about
    for c in REG:
        if c.id.startswith("ch3.") and (c.id.endswith(("-at-sigma0", "-at-nu", "-variants", "-at-5pct"))):
            assert c.variant, c.id
    assert not REG.get("ch3.ex2.sim.reconvergence-20000").variant


def test_the_printed_reconvergence_is_decided_over_every_criterion():
    from theorems.engine.budget import BUDGETS, Context
    from theorems.thesis.ch3.ex2 import BAND, BAND_5
    from theorems.thesis.common.reconvergence import CRITERIA, ex2_inputs

    ctx = Context(BUDGETS["quick"], seed=0, claim_id="ch3.ex2.sim.reconvergence-20000")
    inputs = ex2_inputs(band_lo=F(15_000), band_hi=F(25_000), **CRITERIA)(ctx)
    m, ok, q = BAND.margins(inputs)
    m5, ok5, _ = BAND_5.margins(inputs)
    assert ok.all() and not ok5.any()  # holds under 1 % and 2 %, fails under the 5 % reading alone
    assert float(m[0]) >= max(float(v[0]) for k, v in q.items() if k.startswith("margin per seed"))
