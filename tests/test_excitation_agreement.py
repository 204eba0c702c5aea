"""Agreement on chapter-7 data: the fast RLS and CRF (``lam = 1``) of :mod:`estimators` against the
certified reference, under the tolerance model of :mod:`oracles.conformance.agreement`, on sequences from the
generator that excite slowly (``P_k^{-1}`` growing like ``log k`` or ``k^(1-p)``) or lose
excitation along a direction (a summable weight: one eigenvalue of ``P_k`` never falls)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import estimators as E
from oracles.conformance.trace import evaluate
from oracles.excitation.cases import excitation_cases, rls_case
from oracles.excitation.sequences import Family

FACTORIES = {"rls": lambda th, P: E.RLS(th, P), "crf": lambda th, P, lam: E.CRF(th, P, lam)}
OK = ("pass", "beyond-precision")


@pytest.mark.parametrize(
    "family, label",
    [
        (Family.scalar("1/(k+1)"), "harmonic: P^-1 grows like log k"),
        (Family.pulses("m*(m+3)/2"), "pulses with growing gaps"),
        (Family.scalar("(k+1)^(-3)"), "summable: excitation lost"),
        (Family.scalar("(1/2)^k"), "geometric: excitation lost fast"),
    ],
)
@pytest.mark.parametrize("algorithm", ["rls", "crf"])
def test_fast_rls_agrees_with_the_reference_on_chapter_7_sequences(family, label, algorithm):
    case = rls_case(family, 60, algorithm=algorithm, theta=[2.5])
    out = evaluate(FACTORIES[algorithm], case)
    assert out.status in OK, f"{label}: {out.message}"
    assert out.checked >= 40


def test_excitation_lost_along_a_direction_leaves_an_error_the_reference_confirms():
    """GPE-2 but not WPE in N^2: the estimate never converges along u; fast and reference agree."""
    from oracles.excitation import generate

    g = generate(["GPE-2"], ["WPE"], n=2, seed=3)
    case = rls_case(g.family, 80, theta=[1.0, -2.0])
    out = evaluate(FACTORIES["rls"], case)
    assert out.status in OK, out.message
    tr = E.run(E.RLS(case.theta0, case.P0), case.phis, case.ys)
    err = np.linalg.norm(tr.theta[-1] - np.array([1.0, -2.0]))
    assert err > 1e-2  # not GAS: the consequence the generator certifies


@settings(max_examples=12, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(excitation_cases())
def test_fuzzed_slowly_exciting_and_losing_sequences_agree(case):
    out = evaluate(FACTORIES[case.algorithm], case)
    assert out.status in OK + ("undecidable",), f"{case.describe()}: {out.status} {out.message}"


@pytest.mark.deep
@settings(max_examples=300, deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(excitation_cases(length=(50, 400)))
def test_fuzzed_agreement_deep(case):
    out = evaluate(FACTORIES[case.algorithm], case)
    assert out.status in OK + ("undecidable",), f"{case.describe()}: {out.status} {out.message}"


def test_the_tolerance_still_catches_a_bug_on_slowly_exciting_data():
    from mutants import MUTANTS

    case = rls_case(Family.scalar("1/(k+1)"), 60, algorithm="crf", theta=[2.5])
    caught = {m.name: evaluate(m.factory, case).status for m in MUTANTS if m.algorithm == "crf"}
    assert caught["gain-sign"] == "fail" and caught["lam-missing"] != "fail"  # lam = 1: forgetting never acts
