"""Chapter 4, section 4.3 (``ch4.crf``): the CRF cost (4.1) as printed and Proposition 1
((4.2)-(4.3)).

"theta_{k+1} is the minimiser of J_k" is decided as: the symmetric differences of J_k (evaluated as
printed) vanish at theta_{k+1}, which for a strictly convex quadratic is exactly stationarity, i.e.
minimality.  All in exact rational arithmetic on fuzzed data, with beta_k over (0, oo) (Theorem 3
allows any positive rates) and lambda in (0, 1] (exactly 1 and tiny included).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics.exact import qvec
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Computed, Fuzzed
from theorems.thesis.common.costs import J41, LAM, residual_sq
from theorems.thesis.common.problems import (
    Q,
    crf_step,
    fq,
    guarded,
    problem,
    problems,
    quad,
    stationarity,
)
from theorems.thesis.common.rls_hypotheses import LAMBDA, P0_PD

SEC3 = {"chapter": 4, "section": "4.3"}


def _crf_run(pr: Any, lam: flint.fmpq) -> list[flint.fmpq_mat]:
    th, P = pr.theta0, pr.P0
    out = [th]
    for k in range(pr.K):
        th, P = crf_step(th, P, pr.phis[k], pr.ys[k], lam)
        out.append(th)
    return out


CRF_DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), extra={"lam": LAM})


def _prop1(printed: bool, reg_power_shift: int = 1):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs)
        lam = fq(inputs["lam"])
        if not (0 < lam <= 1):
            return Measure(outside="lambda in (0, 1]", test="==0")
        ths = _crf_run(pr, lam)
        tot = Q(0)
        for k in range(pr.K):
            tot += stationarity(J41(pr, k, lam, printed=printed, reg_power=k + reg_power_shift), ths[k + 1])
        return Measure(margin=tot, test="==0", quantities={"K": pr.K, "lambda": lam})

    return fn


R_P1 = Relation(
    "prop1-minimises-4.1",
    "theta_{k+1} of (4.2)-(4.3) from theta_0, P_0 is the minimiser of (4.1) as printed (||e_k|| in the sum over i)",
    _prop1(True),
    trust="exact rational arithmetic",
)

R_P1C = Relation(
    "prop1-minimises-4.1-with-e_i",
    "theta_{k+1} of (4.2)-(4.3) is the minimiser of (4.1) with ||e_i||^2 in the sum (weight lambda^{k+1} on the "
    "regularisation)",
    _prop1(False),
    trust="exact rational arithmetic",
)

_P1K = _prop1(False, 0)


def _p1k_not(b: Any, inputs: Mapping[str, Any]) -> Measure:
    m = _P1K(b, inputs)
    return m if m.outside else Measure(margin=m.margin, test=">0", quantities=m.quantities)


R_P1K = Relation(
    "weight-lambda^k-not-minimised",
    "with (3.1)'s regularisation weight lambda^k in (4.1) (and ||e_i||^2), the theta_{k+1} of (4.2)-(4.3) is NOT "
    "its minimiser (the sum of squared symmetric differences is > 0)",
    _p1k_not,
    trust="exact rational arithmetic",
)


claim(
    "ch4.crf.prop1", **SEC3, label="Proposition 1", equations=("(4.1)", "(4.2)", "(4.3)"), kind="proposition",
    form="identity",
    statement="For all k >= 0, define J_k by (4.1), J_k(theta) = sum_{i=0}^k lambda^{k-i} ||e_k||^2 + lambda^{k+1} "
    "(theta - theta_0)^T P_0^{-1} (theta - theta_0) with e_k = y_k - phi_k theta. Then its minimiser theta_{k+1} is "
    "given by theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (4.2), P_{k+1} = P_k/lambda - P_k "
    "phi_k^T (lambda I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k / lambda (4.3).",
    hypotheses=[P0_PD, LAMBDA], checks=[Fuzzed(R_P1, CRF_DATA)], title="Proposition 1: CRF minimises (4.1).",
    notes="""As printed: the summand is ||e_k||^2 although the sum runs over i.

    Stationarity of (4.1) as printed at the theta_{k+1} of (4.2)-(4.3), exactly, for every k of fuzzed data.

    As printed, the sum is (sum_i lambda^{k-i}) ||y_k - phi_k theta||^2: only the last measurement enters the cost, which (4.2)-(4.3) do not minimise.  The summand must be ||e_i||^2.""",
)


claim(
    "ch4.crf.prop1.corrected", **SEC3, label="Proposition 1", equations=("(4.1)", "(4.2)", "(4.3)"),
    kind="proposition", form="identity",
    statement="Corrected: with J_k(theta) = sum_{i=0}^k lambda^{k-i} ||y_i - phi_i theta||^2 + lambda^{k+1} (theta - "
    "theta_0)^T P_0^{-1} (theta - theta_0), the minimiser theta_{k+1} is given by (4.2)-(4.3).",
    corrects="ch4.crf.prop1", hypotheses=[P0_PD, LAMBDA], checks=[Fuzzed(R_P1C, CRF_DATA)],
    title="Proposition 1 with e_i.", notes="Exact, fuzzed (lambda = 1 and tiny included).",
)


def _reindex(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """(4.1) read with e_i, at k, equals (3.1) at k + 1 with phi(i) = phi_{i-1}, y(i) = y_{i-1}."""
    try:
        pr = problem(inputs)
    except Exception:
        return Measure(outside="P_0 in P^n", test="==0")
    lam = fq(inputs["lam"])
    if not (0 < lam <= 1):
        return Measure(outside="lambda in (0, 1]", test="==0")
    th = qvec(inputs["theta"]) if "theta" in inputs else pr.theta0 + qvec([1] * pr.n)
    tot = Q(0)
    for k in range(pr.K):
        j41 = J41(pr, k, lam, printed=False)(th)
        kk = k + 1  # (3.1) with data i = 1..kk
        j31 = sum((lam ** (kk - i) * residual_sq(pr, i - 1, th) for i in range(1, kk + 1)), Q(0)) + lam**kk * quad(
            th - pr.theta0, pr.P0inv
        )
        tot += (j41 - j31) ** 2
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_RE = Relation(
    "4.1-is-3.1-reindexed",
    "(4.1) with e_i at k equals (3.1) at k + 1 with the data shifted, phi(i) = phi_{i-1}",
    _reindex,
    trust="exact rational arithmetic",
)


def check_cost_weight(ctx: Any) -> Any:
    """(a) (4.1) at k equals (3.1) at k + 1 with the data re-indexed, exactly; (b) with lambda^{k+1}, (4.2)-(4.3) minimise it; (c) one exact instance where the weight lambda^k would not be minimised by (4.2)-(4.3)."""
    from theorems.engine.sources import given, instance

    inst = {"P0": [[1]], "theta0": [0], "phis": [[[1]]], "ys": [[1]], "lam": Fraction(1, 2)}
    yield instance(given(ctx, R_P1K, inst, what="lambda = 1/2, one datum phi_0 = y_0 = 1, P_0 = 1, theta_0 = 0"))


claim(
    "ch4.crf.cost-weight", **SEC3, label="(4.1)", equations=("(3.1)", "(4.1)"), kind="remark", form="identity",
    statement="(4.1) is the cost function for CRF: its regularisation weight lambda^{k+1} (where (3.1) has lambda^k) "
    "is the index shift of (3.1) to data numbered from 0 (theta_{k+1} minimises J_k over y_0..y_k), and is the "
    "weight for which (4.2)-(4.3) started at P_0 give the minimiser.",
    reading="The summand read as ||e_i||^2 (see ch4.crf.prop1).", uses=("ch4.crf.prop1.corrected",),
    relations=[R_P1K], hypotheses=[P0_PD, LAMBDA],
    checks=[Fuzzed(R_RE, CRF_DATA), Fuzzed(R_P1C, CRF_DATA), Computed(check_cost_weight, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)")],
    title="(4.1)'s lambda^{k+1} against (3.1)'s lambda^k.",
    notes="""As stated (our finding, examined as a claim).

    lambda^{k+1} is right: (3.1) has k data i = 1..k and weight lambda^k; (4.1) has k + 1 data i = 0..k, so the same cost carries lambda^{k+1}.  With lambda^k, (4.2)-(4.3) would have to start from lambda P_0.""",
)
