"""Chapter 6, section 6.4: Corollary 2 ((6.23)-(6.24)), Pi_k = I_n for nonsingular R_k, and the
specialisation to RLS-CRF (B_k = lambda^{-1/2} I_n), exactly.

Corollary 2 is read per step, as printed ("let k >= 0 and assume that R_k is nonsingular"): at
every k of a Theorem-7 run whose R_k is nonsingular (decided exactly), the update (6.23)-(6.24)
from theta_k, P_k gives the minimiser of (6.1); the steps with a singular R_k are outside the
hypothesis, and a labelled variant applies the update there.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics import recursions as RC
from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed
from theorems.thesis.common.matrix_forgetting import EX, H_THM7, eye, fro2, thm7_cases, thm7_minima
from theorems.thesis.common.problems import crf_step, problems

SEC = {"chapter": 6, "section": "6.4", "label": "Corollary 2"}
CASES = thm7_cases()
EXACT = "exact rational arithmetic"


def _steps(inputs: Mapping[str, Any], singular: bool) -> tuple[flint.fmpq, int]:
    d = thm7_minima(inputs)
    n = len(inputs["theta0"])
    th, P = qvec(inputs["theta0"]), qmat(inputs["P0"])
    tot, used = flint.fmpq(0), 0
    for k, m in enumerate(d.minima):
        if (m.extras["rank_R"] < n) == singular:
            phi, y, B = qmat(inputs["phis"][k]), qvec(inputs["ys"][k]), qmat(inputs["Bs"][k])
            Qk = qmat(inputs["Qs"][k]) if inputs.get("Qs") else eye(phi.nrows())
            th1, P1 = RC.corollary2_step(EX, th, P, phi, y, B, Qk)
            tot += fro2(th1 - m.theta) + fro2(P1 - m.A.inv())
            used += 1
        th, P = m.theta, m.A.inv()
    return tot, used


def _rel(singular: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        tot, used = _steps(inputs, singular)
        if not used:
            return Measure(outside="no step with R_k " + ("singular" if singular else "nonsingular"), test="==0")
        return Measure(margin=tot, test="==0", quantities={"steps checked": used})

    return fn


R_C2 = Relation(
    "6.23-6.24",
    "at every k with R_k nonsingular, (6.23)-(6.24) from theta_k, P_k give theta_{k+1} = argmin J_k and P_{k+1} = A_k^{-1}",
    _rel(False),
    trust=EXACT,
)
R_C2S = Relation(
    "6.23-6.24-at-singular-R",
    "at every k with R_k singular, (6.23)-(6.24) from theta_k, P_k give theta_{k+1} = argmin J_k and P_{k+1} = A_k^{-1}",
    _rel(True),
    trust=EXACT,
)


claim(
    "ch6.cor2.theorem", **SEC, equations=("(6.19)", "(6.23)", "(6.24)"), kind="corollary", form="identity",
    statement="Under the notation and assumptions of Theorem 7, let k >= 0 and assume that R_k is nonsingular. Then "
    "theta_{k+1} is given by P_{k+1} = L_k - L_k phi_k^T (Q_k^{-1} + phi_k L_k phi_k^T)^{-1} phi_k L_k (6.23), "
    "theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k (y_k - phi_k theta_k) (6.24), where L_k is defined by (6.19).",
    uses=("ch6.thm7.theorem", "ch6.cor2.pi-identity"), hypotheses=H_THM7, checks=[Fuzzed(R_C2, CASES)],
    title="Corollary 2: the update without the Pi_k term where R_k is nonsingular.",
    notes="Every step with a nonsingular R_k (rank decided exactly) of the Theorem 7 strategies, exactly.",
)


claim(
    "ch6.cor2.at-singular-r", **SEC, equations=("(6.23)", "(6.24)"), kind="corollary", form="identity",
    statement="Corollary 2's update (6.23)-(6.24) at a step whose R_k is singular.",
    variant="R_k singular: outside Corollary 2's hypothesis (it shows that the hypothesis, and Theorem 7's Pi_k term, "
    "are needed)",
    hypotheses=H_THM7, checks=[Fuzzed(R_C2S, thm7_cases(K=(2, 5)), shrink_steps=10)],
    title="Corollary 2 applied where R_k is singular (a labelled variant).",
    notes="The steps with an exactly singular R_k of the Theorem 7 strategies, exactly.",
)


def _rel_pi(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = thm7_minima(inputs)
    n = len(inputs["theta0"])
    tot, used = flint.fmpq(0), 0
    for m in d.minima:
        R = m.extras["R"]
        if R.det() != 0:
            Rp, _ = EX.pinv(R)
            tot += fro2(R * Rp - eye(n))
            used += 1
    if not used:
        return Measure(outside="no nonsingular R_k", test="==0")
    return Measure(margin=tot, test="==0", quantities={"steps": used})


R_PI = Relation("Pi_k = I", "R_k nonsingular => Pi_k = R_k R_k^+ = I_n", _rel_pi, trust=EXACT)


claim(
    "ch6.cor2.pi-identity", **SEC, equations=("(6.18)",), kind="remark", form="identity",
    statement="If R_k is nonsingular, then Pi_k = I_n.", hypotheses=H_THM7, checks=[Fuzzed(R_PI, CASES)],
    title="Pi_k = I_n for a nonsingular R_k.",
    notes="R_k R_k^+ with the Moore-Penrose inverse of the backend, exactly.",
)


# ---- B_k = lambda^{-1/2} I: RLS-CRF ------------------------------------------------------------------------------
def _rel_crf(b: Any, inputs: Mapping[str, Any]) -> Measure:
    c = flint.fmpq(Fraction(inputs["c"]).numerator, Fraction(inputs["c"]).denominator)
    lam = 1 / (c * c)
    th = th_c = qvec(inputs["theta0"])
    P = P_c = qmat(inputs["P0"])
    n = P.nrows()
    tot = flint.fmpq(0)
    for phi_, y_ in zip(inputs["phis"], inputs["ys"]):
        phi, y = qmat(phi_), qvec(y_)
        th, P = RC.corollary2_step(EX, th, P, phi, y, eye(n) * c, eye(phi.nrows()))
        th_c, P_c = crf_step(th_c, P_c, phi, y, lam)
        tot += fro2(th - th_c) + fro2(P - P_c)
    return Measure(margin=tot, test="==0", quantities={"lambda": lam})


@hypothesis("lambda in (0, 1]", "lambda = 1/c^2 in (0, 1] (B_k = lambda^{-1/2} I_n with c = lambda^{-1/2} >= 1)")
def h_c(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["c"]) >= 1


R_CRF = Relation(
    "cor2-crf",
    "B_k = lambda^{-1/2} I_n, Q_k = I_p: (6.19), (6.23), (6.24) equal the traditional RLS equations with forgetting "
    "factor lambda ((4.2)-(4.3), printed again as (6.12)-(6.13))",
    _rel_crf,
    trust=EXACT,
)
CRF_DATA = problems(
    n=(1, 3),
    p=(1, 2),
    length=(1, 6),
    extra={"c": st.one_of(interval(1, 10, lo_closed=True), st.sampled_from([Fraction(10, 9), Fraction(1000)]))},
)


claim(
    "ch6.cor2.crf", **SEC, equations=("(6.19)", "(6.23)", "(6.24)", "(4.2)", "(4.3)"), kind="remark",
    form="identity",
    statement="Note that, in Corollary 2, B_k can be viewed as a matrix forgetting factor. To see this, let lambda in "
    "(0, 1] and let B_k = (1/sqrt(lambda)) I_n. Then (6.23)-(6.24) specialize to the traditional RLS equations with "
    "forgetting factor lambda (RLS-CRF).",
    reading="Q_k = I_p; lambda = 1/c^2 for rational c >= 1, so that B_k is rational and the check exact.",
    hypotheses=(h_c,), checks=[Fuzzed(R_CRF, CRF_DATA)], title="Corollary 2 with B_k = lambda^{-1/2} I is CRF.",
    notes="Both recursions from theta_0, P_0, exactly, lambda = 1/c^2 from 1 down to 1e-6.",
)
