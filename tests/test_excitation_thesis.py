"""The sequences of chapter 7, classified as the chapter says -- and where the print says otherwise,
the witness.  Each test reads like the passage it checks."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oracles.excitation import check_document, decide, document, findings
from oracles.excitation import grammar as G
from oracles.excitation.definitions import LEVEL, implies
from oracles.excitation.sequences import Family, Pattern, Term, validate

ALL_BUT_PE = ["WPE", "MEOP", "OP", "7.15", "GPE-2", "GPE-1"]


def test_example_1_harmonic_regressor_is_gas_but_not_pe():
    """Example 1: S_k = 1/(k+1) makes RLS GAS ((7.15): H_k -> inf) but is not PE."""
    d = decide(Family.scalar("1/(k+1)"))
    assert d.has == ALL_BUT_PE and d.lacks == ["PE"]
    pe = d.certificates["PE"]
    assert pe.method == "vanishing-direction" and pe.data["window"] == "ceil((1*(N + 1)/(1*alpha))^(1))"
    # the Oresme grouping of section 7.6: the dyadic MEOP of 1/(k+1) has inf g = 1/2
    assert d.certificates["MEOP"].data["bip"]["kind"] == "dyadic" and d.certificates["MEOP"].data["inf"] == "1/2"
    assert findings.oresme_groups()["holds"]


def test_example_1_strict_inequality_fails_at_k_0():
    f = findings.example1_strict()
    assert not f["holds"] and f["k = 0"]["H_1"] == "1"


def test_one_over_k_squared_is_gpe1_not_715_and_also_gpe2():
    """Section 7.5: (1/k^2) is GPE-1 but not (7.15) -- read 1/(k+1)^2 -- and it is GPE-2 as well, so it
    does not show what GPE-2 adds; 1/(k+1)^3 is GPE-1 without GPE-2."""
    f = findings.gpe1_example_is_gpe2()
    assert not f["holds"] and f["window bound checked exactly for k < K"]
    d = decide(Family.scalar("1/(k+1)^3"))
    assert d.has == ["GPE-1"] and "GPE-2" in d.lacks


def test_the_gpe2_example_is_gpe2_not_wpe_and_its_display_uses_n_k_equal_k():
    """s = (1, 1, 1/2^2, 1/2^2, ...) is GPE-2 but its sum converges; the displayed alpha_k are those of
    N_k = k, not of the stated N_k = k + 1."""
    d = decide(Family.scalar("1/(k+1)^2", repeat=2))
    assert d.has == ["GPE-2", "GPE-1"] and {"WPE", "7.15", "PE"} <= set(d.lacks)
    assert d.certificates["7.15"].data["bound"].startswith("16449")  # 2 zeta(2) = 3.2898...
    f = findings.gpe2_example_alphas()
    assert not f["holds"] and f["with N_k = k"] == f["display"]


def test_pulses_with_growing_gaps_are_wpe_not_pe():
    """1, 0, 1, 0, 0, 1, 0, 0, 0, 1, ...: the n-th 1 followed by n zeros (k + 1 triangular)."""
    f = Family.pulses("m*(m+3)/2")
    assert [int(M[0][0]) for M in f.prefix(15).mats] == [1, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    d = decide(f)
    assert d.has == ALL_BUT_PE and d.lacks == ["PE"]
    bip = d.certificates["WPE"].data["bip"]
    assert (bip["kind"], bip["every"], bip["start"]) == ("pulse-aligned", 1, "m*(m + 3)/2 for m >= 1, 0 for m = 0")
    # PE fails: for every N and alpha the window after the (N+1)-th gap is all zeros
    assert d.certificates["PE"].data["window"].startswith("1/2*(max(0, ceil((N + 1 - 1)/1)))^2")


def test_the_variable_alpha_example_is_not_wpe_as_printed():
    """After Corollary 4: 1, 0, 1/2, 0, 0, 1/4, ... with the values 2^-m sums to 2 (not WPE); its
    printed BIP overlaps and misses 0; the harmonic reading 1/(m+1) is WPE."""
    f = findings.variable_alpha_example()
    assert not f["holds"]
    assert not f["printed BIP is a BIP"][0] and f["overlaps"] == [((3, 5), (5, 8))]
    assert f["values 1/(m+1)"].startswith("has WPE")


def test_the_pe_to_wpe_bip_is_not_a_partition():
    f = findings.pe_wpe_bip(N=2)
    assert not f["holds"] and not f["formula is a BIP"][0] and not f["listed is a BIP"][0]


def test_proposition_4_lyapunov_step_fails_but_stability_holds():
    f = findings.proposition4_lyapunov()
    assert not f["holds"] and not f["P_{k+1}^{-2} >= P_k^{-2}"] and Fraction(f["Delta V"]) > 0
    assert f["lower bound at k = 0 (P_0^{-1} = diag(1, 2), theta = e_1)"] == {"V": "1/2", "claimed": "4/5"}


def test_theorem_12_proof_needs_a_positive_first_window():
    f = findings.theorem12_gap()
    assert not f["holds"] and f["printed construction inf g"] == "0" and f["corrected construction inf g"] == "1"


def test_pe_sequences_are_everything():
    """PE (Definition 7) implies every other class; a rational rotation with constant weight is PE."""
    R = ((Fraction(3, 5), Fraction(-4, 5)), (Fraction(4, 5), Fraction(3, 5)))
    f = validate(
        Family(
            2,
            (
                Term(
                    "smooth",
                    G.const(1),
                    Pattern("rotation", (((Fraction(1), Fraction(0)), (Fraction(0), Fraction(0))),), R=R),
                ),
            ),
        )
    )
    d = decide(f)
    assert d.has == ["PE", "WPE", "MEOP", "7.15", "GPE-2", "GPE-1"] and not d.lacks
    assert d.certificates["PE"].data["N"] == 1  # two consecutive directions 2 theta apart span R^2


# -- the hierarchy, fuzzed ------------------------------------------------------------------------------
WEIGHTS = ["1", "2", "1/(k+1)", "(k+1)^(-1/2)", "1/(k+1)^2", "(k+1)^(-3/2)", "1/(k+1)^3", "(1/2)^k", "3/(2*k+4)"]


@settings(max_examples=15, deadline=None, derandomize=True, database=None)
@given(
    st.lists(
        st.tuples(st.sampled_from(WEIGHTS), st.sampled_from([(1, 0), (0, 1), (1, 1), (1, -2)]), st.integers(1, 2)),
        min_size=1,
        max_size=3,
    )
)
def test_decisions_respect_the_hierarchy_and_pass_the_checker(terms):
    """Random sums of decaying, summable and persistent terms along fixed directions: every decided
    class is certified, no sequence has A but lacks B with A => B, and the file checks."""
    f = validate(
        Family(2, tuple(Term("smooth", G.parse(w), Pattern.vector(v), repeat=r) for w, v, r in terms), name="fuzz")
    )
    d = decide(f)
    for a in d.has:
        for b in d.lacks:
            assert not implies(a, b), (a, b, f.describe())
    assert not d.undecided, (d.undecided, f.describe())  # complete on this fragment
    assert check_document(json.loads(json.dumps(document(f, d.certificates)))).exit_code == 0
    # the scalar picture: (7.15) iff every direction's sum diverges
    assert ("7.15" in d.has) == (max((LEVEL[c] for c in d.has), default=0) >= 4)


@pytest.mark.deep
@settings(max_examples=300, deadline=None, database=None)
@given(
    st.lists(
        st.tuples(st.sampled_from(WEIGHTS), st.sampled_from([(1, 0), (0, 1), (1, 1), (1, -2)]), st.integers(1, 3)),
        min_size=1,
        max_size=4,
    )
)
def test_decisions_respect_the_hierarchy_deep(terms):
    test_decisions_respect_the_hierarchy_and_pass_the_checker.hypothesis.inner_test(terms)
