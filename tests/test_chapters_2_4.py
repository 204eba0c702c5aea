"""Chapters 2 and 4: the hypotheses the claims declare, and the readings their verdicts rest on.

Every claim's verdict is pinned by ``tests/test_verdicts.py``; these tests check the machinery the
audit of issue 10 put under them: witnesses outside the thesis's hypotheses do not stand, the
persistency of finite data is the persistency of a sequence the thesis allows, the strategies reach
the regimes the claims say, and the printed section-4.7 behaviours are decided over a family of
criteria, not under one we chose.
"""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from theorems.engine import load_all
from theorems.engine.budget import Context, budget_named
from theorems.engine.numeric import decide
from theorems.engine.witness import hypotheses_broken, replay
from theorems.maths import sequences as SQ
from theorems.thesis.common import rls_hypotheses as H

REG = load_all()


def _witness(tmp_path, claim_id: str, relation: str, inputs: dict) -> str:
    """A witness file for ``inputs``, with the margin and test the relation computes (replay compares
    them with the file's)."""
    from theorems.engine.numeric import input_strings

    rel = REG.get(claim_id).relations[relation]
    d = decide(rel, inputs, start_prec=256, max_prec=4096, try_exact=True, refine_equalities=True)
    path = tmp_path / "w.json"
    raw = {
        "schema": "ltf-witness/1",
        "claim": claim_id,
        "relation": relation,
        "inputs": input_strings(inputs),
        "test": d.test or ">=0",
        "margin": str(d.margin) if d.status in ("fails", "holds") else "-1",
    }
    path.write_text(json.dumps(raw))
    return str(path)


# ---- the consistency corollary: a singular, nonzero V refutes ii) => iii) -------------------
SINGULAR = {"family": 0, "gamma": 2, "N": 1, "p0": 1, "V": [[0, 0], [0, 1]], "R": 2}


def test_consistency_corollary_is_refuted_with_a_singular_nonzero_noise_variance(tmp_path):
    c = REG.get("ch4.consistency.cor41")
    assert hypotheses_broken(c, "ii=>iii", SINGULAR) == []
    assert replay(_witness(tmp_path, c.id, "ii=>iii", SINGULAR), REG).stands


def test_a_witness_edited_to_no_noise_does_not_stand(tmp_path):
    c = REG.get("ch4.consistency.cor41")
    res = replay(_witness(tmp_path, c.id, "ii=>iii", {**SINGULAR, "V": [[0, 0], [0, 0]]}), REG)
    assert not res.stands and "V in N^p, V != 0" in res.message


def test_with_a_definite_noise_variance_the_corollary_holds():
    c = REG.get("ch4.consistency.cor41.corrected")
    d = decide(c.relations["ii=>iii(V>0)"], {**SINGULAR, "V": [[1, 0], [0, 1]]})
    assert d.status == "holds"


# ---- Definition 3: N >= 1 -------------------------------------------------------------------------
def test_a_window_of_zero_is_outside_definition_3(tmp_path):
    # the old witness of the Theorem 5 chain had N = 0, which Definition 3 does not allow
    inputs = {"P0": [[1]], "theta0": [0], "theta": [1], "phis": [[[1]], [[1]]], "N": 0, "alpha": 1, "betas": [10, 10]}
    res = replay(_witness(tmp_path, "ch4.rate.thm5.proof.chain", "thm5-chain.link3-le", inputs), REG)
    assert not res.stands and "Definition 3: N >= 1" in res.message
    # with N = 1 (alpha = 2: every window of two phi_k = 1) the printed link still fails
    ok = {**inputs, "N": 1, "alpha": 2, "phis": [[[1]], [[1]], [[1]]], "betas": [10, 10, 10]}
    assert replay(_witness(tmp_path, "ch4.rate.thm5.proof.chain", "thm5-chain.link3-le", ok), REG).stands


@settings(max_examples=25, deadline=None, database=None)
@given(SQ.regressor_sequences((1, 3), (1, 2), length=(2, 8), window=(1, 3), kinds=("cyclic", "integer")), st.data())
def test_a_persistent_prefix_continues_periodically_with_the_same_window_and_bound(reg, data):
    # the hypothesis decides persistency on finite data; the last N + 1 regressors repeated give an infinite
    # persistent sequence with the same N and alpha, so a witness on the prefix is one the thesis allows
    phis, N, alpha = reg["phis"], reg["N"], reg["alpha"]
    if not (alpha > 0 and len(phis) >= N + 1 and SQ.pe_lower_bound_holds(phis, N, alpha)):
        return
    reps = data.draw(st.integers(1, 3))
    block = phis[-(N + 1) :]
    longer = phis + block * reps
    assert SQ.pe_lower_bound_holds(longer, N, alpha)


# ---- reach --------------------------------------------------------------------------------------------------
def test_trajectory_strategies_reach_fifty_steps_and_long_windows_at_the_standard_budget():
    from theorems.thesis.common.problems import scaled_problems

    factory = scaled_problems(n=(1, 2), p=(1, 2), ys=False, theta=True, betas="any")
    strat = factory(Context(budget_named("standard")))
    longest, widest = 0, 0

    @settings(max_examples=60, deadline=None, database=None)
    @given(strat)
    def draw(d):
        nonlocal longest, widest
        longest, widest = max(longest, len(d["phis"])), max(widest, int(d["N"]))
        assert int(d["N"]) >= 1

    draw()
    assert longest >= 50 and widest >= 6


@settings(max_examples=40, deadline=None, database=None)
@given(st.integers(1, 3).flatmap(lambda p: H.noise_variances(p)))
def test_noise_variances_are_variances_and_never_zero(V):
    from oracles.numerics.exact import is_psd, qmat

    M = qmat(V)
    assert M == M.transpose() and is_psd(M) and any(x != 0 for row in V for x in row)


def test_noise_variances_include_singular_nonzero_ones():
    seen = set()

    @settings(max_examples=60, deadline=None, database=None)
    @given(H.noise_variances(2))
    def draw(V):
        from oracles.numerics.exact import qmat

        seen.add("singular" if qmat(V).det() == 0 else "definite")

    draw()
    assert seen == {"singular", "definite"}


# ---- section 4.7: the printed behaviours over a family of criteria ---------------------------------------
@pytest.fixture(scope="module")
def sec47():
    from theorems.engine.run import run_claims

    ids = [
        "ch4.example.vrf-4-28",
        "ch4.example.vrf-4-28.criterion-5pc",
        "ch4.example.crf-noisy",
        "ch4.example.crf-noisy.criterion-5pc",
    ]
    return run_claims([REG.get(i) for i in ids], budget="quick", seed=0, witness_dir=None)


def test_a_behaviour_failing_under_our_criterion_is_a_variant_not_a_finding(sec47):
    for printed in ("ch4.example.vrf-4-28", "ch4.example.crf-noisy"):
        r, v = sec47.get(printed), sec47.get(printed + ".criterion-5pc")
        assert r.verdict == "supported" and not r.finding
        assert v.verdict == "refuted" and v.claim.variant and not v.finding


def test_the_family_names_the_readings_under_which_the_behaviour_holds(sec47):
    ev = sec47.get("ch4.example.vrf-4-28").evidence[0]
    q = ev.details["quantities"]
    assert "20%" in q["readings under which it holds"] and "5%/10" not in q["readings under which it holds"]


# ---- (4.27): the input the thesis does not name -----------------------------------------------------------
def test_the_model_holds_per_unit_mass_and_the_force_reading_is_a_variant():
    from theorems.thesis.ch4.example import G1, zoh

    per_mass, force = zoh(G1, True), zoh(G1, False)
    assert abs(float(per_mass["b0"].mid()) - 0.4606) < 5e-5
    ratio = float((per_mass["b0"] / force["b0"]).mid())
    assert abs(ratio - 5) < 1e-9  # m = 5
    assert REG.get("ch4.example.model-4-27.force-input").variant


def test_well_formedness_rests_where_the_print_uses_the_formula():
    # (2.18) is printed with I_n in the algorithm; Theorem 4 prints phi_k in R^{n x m}
    assert "ch2.rls.2-15" in REG.get("ch2.rls.algorithm").uses
    assert "ch2.rls.2-15" not in REG.get("ch2.rls.algorithm.corrected").uses
    assert "ch4.convergence.regressor-shape" in REG.get("ch4.convergence.thm4").uses
    assert "ch4.convergence.regressor-shape" in REG.get("ch4.rate.thm5").uses
    assert REG.get("ch2.rls.2-15").uses == ()
    # Theorem 1 rests on the well-formed normal equations and (2.16), not on the printed (2.18)
    assert "ch2.rls.algorithm" not in REG.get("ch2.rls.thm1").uses


def test_witness_inputs_of_the_window_hypotheses_are_exact_integers():
    assert H.WINDOW_DEF3.fn(None, {"N": Fraction(1)}) and not H.WINDOW_DEF3.fn(None, {"N": Fraction(1, 2)})
    assert not H.WINDOW_DEF3.fn(None, {"N": 0})
