"""The general tools the chapter-2 and chapter-4 checks rest on: exact spectra and Loewner order,
Monte Carlo intervals, exact covariance propagation, fitted rates, exact limits, exact sequence
strategies, and the fuzzer's shrink budget."""

from __future__ import annotations

from fractions import Fraction

import flint
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from oracles.numerics.exact import eigenvalues, is_psd, lam, lam_max, lam_min, loewner_le
from theorems.engine import BUDGETS, Context
from theorems.engine.claims import Measure, Relation
from theorems.engine.fuzz import fuzz
from theorems.engine.numeric import decide
from theorems.engine.stochastic import bonferroni, compare, mean_interval, wilson, z_value
from theorems.maths import sequences as SQ
from theorems.maths.covariance import propagate
from theorems.maths.limits import limit_relation, prove_limit
from theorems.maths.rates import fit_geometric, fit_power, t_quantile


# ---- spectra --------------------------------------------------------------------------------------
def test_rational_eigenvalues_are_exact_and_ordered_largest_first():
    ev = eigenvalues([[2, 1, 0], [1, 2, 0], [0, 0, 3]])
    assert ev == [3, 3, 1] and all(isinstance(x, flint.fmpq) for x in ev)
    assert lam([[2, 1, 0], [1, 2, 0], [0, 0, 3]], 1) == 3 and lam_min([[5, 0], [0, Fraction(1, 7)]]) == flint.fmpq(1, 7)


def test_irrational_eigenvalues_are_enclosed():
    A = [[2, 1], [1, 3]]
    ev = eigenvalues(A)
    want = np.linalg.eigvalsh(np.array(A, dtype=float))[::-1]
    for b, w in zip(ev, want):
        assert isinstance(b, flint.arb) and b.contains(flint.arb(float(w)).mid()) or abs(float(b.mid()) - w) < 1e-12
    assert lam_max(A) > lam_min(A)


def test_eigenvalues_agreeing_to_thousands_of_bits_are_isolated_exactly():
    # I + 2^-3000 S: an irreducible cubic whose three roots agree to 3000 bits (flint's complex_roots
    # did not return on such a cubic; Rump's method needs ~ 2^-3000 accuracy, the Sturm fallback does not)
    S = [[2, 1, 0], [1, 3, 1], [0, 1, 5]]
    eps = flint.fmpq(1, 2**3000)
    M = [[(1 if i == j else 0) + eps * S[i][j] for j in range(3)] for i in range(3)]
    old = flint.ctx.prec
    flint.ctx.prec = 4096
    try:
        ev = eigenvalues(M)
        mu = [(e - 1) / eps for e in ev]  # eigenvalues of S, from those of M
    finally:
        flint.ctx.prec = old
    want = np.linalg.eigvalsh(np.array(S, dtype=float))[::-1]
    assert [abs(float(m.mid()) - w) < 1e-9 for m, w in zip(mu, want)] == [True] * 3
    assert ev[0] > ev[1] > ev[2]  # disjoint balls, largest first


def test_the_sturm_fallback_encloses_the_same_roots_as_rump():
    from oracles.numerics.exact import _factor_roots, _sturm_roots

    f = flint.fmpq_mat([[2, 1, 0], [1, 3, 1], [0, 1, 5]]).charpoly()
    for a, b in zip(
        sorted(_sturm_roots(f, 200), key=lambda x: x.mid()), sorted(_factor_roots(f), key=lambda x: x.mid())
    ):
        assert a.overlaps(b) and float(a.rad()) < 1e-55


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-3, 3), min_size=9, max_size=9))
def test_is_psd_agrees_with_the_definition(entries):
    M = np.array(entries, dtype=float).reshape(3, 3)
    S = M @ M.T  # PSD, often singular
    assert is_psd(S.astype(int).tolist())
    T = S - np.eye(3) * (np.linalg.eigvalsh(S)[0] + 1)  # lambda_min = -1: not PSD
    assert not is_psd([[Fraction(float(x)) for x in r] for r in T])


def test_loewner_order_is_exact_at_the_boundary():
    assert loewner_le([[1, 0], [0, 1]], [[1, 0], [0, 1]])
    assert not loewner_le([[1, 0], [0, 1]], [[1, 0], [0, Fraction(999999, 1000000)]])
    with pytest.raises(ValueError):
        eigenvalues([[1, 2], [3, 4]])


def test_huge_entries_do_not_overflow():
    assert eigenvalues([[10**400, 0], [0, 1]])[0] == 10**400


# ---- stochastic -----------------------------------------------------------------------------------
def test_normal_quantile_and_bonferroni():
    assert abs(z_value(0.95) - 1.959963984540054) < 1e-12
    assert bonferroni(0.95, 5) == pytest.approx(0.99)


def test_wilson_interval_contains_the_estimate_and_handles_the_ends():
    iv = wilson(0, 20, 0.95)
    assert iv.lo == 0 and 0 < iv.hi < 0.2
    iv = wilson(20, 20, 0.95)
    assert iv.hi == 1 and 0.8 < iv.lo < 1
    iv = wilson(7, 20)
    assert iv.lo < 0.35 < iv.hi


def test_wilson_coverage_is_near_its_level():
    rng = np.random.default_rng(1)
    p, n, hits = 0.3, 50, 0
    for _ in range(2000):
        s = int(rng.binomial(n, p))
        iv = wilson(s, n, 0.95)
        hits += iv.lo <= p <= iv.hi
    assert 0.92 < hits / 2000 < 0.98


def test_compare_is_three_way():
    iv = mean_interval(np.random.default_rng(0).standard_normal(1000) + 5, 0.99)
    assert compare(iv, ">", 4) == "holds" and compare(iv, "<", 4) == "fails" and compare(iv, ">", 5) == "inconclusive"


# ---- covariance -----------------------------------------------------------------------------------
def test_exact_propagation_of_an_ar1_recursion():
    a, s0, v = flint.fmpq(1, 2), flint.fmpq(3), flint.fmpq(1, 5)
    K = 6
    F = [flint.fmpq_mat([[a]])] * K
    G = [flint.fmpq_mat([[1]])] * K
    mom = propagate(F, G, flint.fmpq_mat([[s0]]), flint.fmpq_mat([[v]]), mean0=flint.fmpq_mat([[2]]))
    for k in range(K + 1):
        closed = a ** (2 * k) * s0 + v * sum((a ** (2 * i) for i in range(k)), flint.fmpq(0))
        assert mom.covariances[k][0, 0] == closed
        assert mom.means[k][0, 0] == 2 * a**k


# ---- rates ----------------------------------------------------------------------------------------
def test_student_t_quantile():
    assert t_quantile(0.95, 10) == pytest.approx(2.228138851986, rel=1e-9)
    assert t_quantile(0.99, 5000) == pytest.approx(z_value(0.99))


def test_fitted_rates_of_exact_power_and_geometric_laws():
    k = np.arange(10, 1000)
    f = fit_power(k, 3.0 / k**1.5)
    assert f.slope == pytest.approx(-1.5) and f.lo <= -1.5 <= f.hi
    g = fit_geometric(k, 2.0 * 0.9**k)
    assert g.slope == pytest.approx(np.log(0.9))


# ---- limits ---------------------------------------------------------------------------------------
x = sp.Symbol("x", positive=True)
c = sp.Symbol("c", positive=True)


def test_limit_proofs_and_relations():
    assert prove_limit("inv", "c/x -> 0", c / x, x, sp.Integer(0)).outcome == "holds"
    assert prove_limit("inv", "c/x -> 1?", c / x, x, sp.Integer(1)).outcome == "inconclusive"
    r = limit_relation("r", "(c x + 1)/x -> c", lambda q: ((q["c"] * x + 1) / x, x, q["c"]))
    assert decide(r, {"c": Fraction(3, 2)}).status == "holds"
    wrong = limit_relation("w", "(c x + 1)/x -> 0", lambda q: ((q["c"] * x + 1) / x, x, sp.Integer(0)))
    assert decide(wrong, {"c": Fraction(3, 2)}).status == "fails"


# ---- exact sequences ------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(SQ.regressor_sequences((1, 3), (1, 2), length=(1, 12), kinds=("cyclic",)))
def test_cyclic_regressors_are_persistent_with_their_candidate_bound(reg):
    K, N = len(reg["phis"]), reg["N"]
    if K >= N + 1 and reg["alpha"] > 0:
        assert SQ.pe_lower_bound_holds(reg["phis"], N, reg["alpha"])


@settings(max_examples=40, deadline=None)
@given(SQ.regressor_sequences(3, 1, length=(3, 12), kinds=("subspace",)))
def test_subspace_regressors_are_never_persistent(reg):
    assert not SQ.pe_lower_bound_holds(reg["phis"], reg["N"], Fraction(1, 10**12))


@settings(max_examples=60, deadline=None)
@given(SQ.forgetting_rates(12))
def test_forgetting_rates_are_exact_and_at_least_one(betas):
    assert len(betas) == 12 and all(isinstance(b, Fraction) and b >= 1 for b in betas)


def test_convergent_rates_have_the_closed_form_product():
    betas = SQ._closed_convergent(Fraction(2), "geometric", 30, 1)
    rho = Fraction(1)
    for b in betas:
        rho *= b
    assert rho == 2 - Fraction(1, 2**30)


# ---- fuzz: the shrink budget ----------------------------------------------------------------------
def _false(b, inputs):
    v = Fraction(inputs["x"])
    return Measure(margin=flint.fmpq(1) - flint.fmpq(v.numerator, v.denominator), test=">0")


def test_a_spent_shrink_budget_still_gives_a_certified_witness():
    rel = Relation("x<1", "x < 1", _false)
    ctx = Context(budget=BUDGETS["quick"], seed=3, claim_id="ch0.toy.shrink")
    ev = fuzz(ctx, rel, st.fixed_dictionaries({"x": st.fractions(0, 10**6)}), shrink_steps=0)
    assert ev.outcome == "fails" and ev.witness is not None
    assert Fraction(ev.witness.inputs["x"]) >= 1


def test_the_shrunk_witness_depends_on_the_seed_alone():
    rel = Relation("x<1", "x < 1", _false)
    strat = st.fixed_dictionaries({"x": st.fractions(0, 10**6)})
    runs = [
        fuzz(Context(budget=BUDGETS["quick"], seed=3, claim_id="ch0.toy.shrink"), rel, strat, shrink_steps=20)
        for _ in range(3)
    ]
    assert len({r.witness.inputs["x"] for r in runs}) == 1


def test_rational_limit_with_vanishing_terms():
    from theorems.maths.limits import rational_limit

    j, Z = sp.symbols("j Z", positive=True)
    assert rational_limit((3 * j + Z) / (j + 1), j) == 3
    assert rational_limit((j + Z) / (j**2 - Z), j, (Z,)) == 0
    assert rational_limit(j**2 / (2 * j + 1), j) == sp.oo
    with pytest.raises(ValueError):
        rational_limit(Z * j / (j + 1), j, (Z,))  # the leading coefficient vanishes with Z: not decided


def test_a_claims_cases_do_not_depend_on_the_modules_loaded(tmp_path, monkeypatch):
    # hypothesis mixes literals of loaded local modules into its draws; the fuzzer empties that pool,
    # so `ltf verify --claim ID` meets the cases the full run met
    seen: list[list[Fraction]] = [[], []]
    run = [0]

    def record(b, inputs):
        seen[run[0]].append(Fraction(inputs["x"]))
        return Measure(margin=flint.fmpq(1), test=">0")

    rel = Relation("rec", "records its inputs", record)
    ctx = Context(budget=BUDGETS["quick"], seed=5, claim_id="ch0.toy.reproducible")
    strategy = st.fixed_dictionaries({"x": st.integers(-(10**9), 10**9).map(Fraction)})
    fuzz(ctx, rel, strategy)
    (tmp_path / "ltf_constants_probe.py").write_text("K = [731952, -731952, 412337, 99173311, 5551212]\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib

    importlib.import_module("ltf_constants_probe")
    run[0] = 1
    fuzz(ctx, rel, strategy)
    assert seen[0] and seen[0] == seen[1]
