"""Chapter 4, section 4.6: Theorem 6 ((4.22)-(4.23)) and every display of its proof.

The covariance var(theta_k) is propagated exactly (:mod:`theorems.maths.covariance`) from the error
recursion, independently of the closed forms the proof prints; the bounds are decided in their
finite-k forms (the ones that give (4.22)-(4.23) in the limit through Lemmas 5-7), and the limsup
and liminf links of the proof are decided termwise on fuzzed data and, where a link fails in the
limit too, by exact limits (sympy) on a periodic example: phi alternating [s 0], [0 1] with CRF
beta_k = gamma, P_0 = I, V = 1, whose covariance has closed-form limits.
"""

from __future__ import annotations

from fractions import Fraction

from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.ch4.consistency._thm6 import (
    CH,
    DATA,
    DATA_SHORT,
    GAMMA_GE_1,
    NU_DATA,
    PER_IN,
    R_424,
    R_425,
    R_DEC,
    R_DECC,
    R_DIV,
    R_H0,
    R_H0C,
    R_H0V,
    R_L4_LIM,
    R_LIM6,
    R_REC,
    R_T6L,
    R_T6U,
    R_U3_LIM,
    R_VZ,
    REACH,
    S_NONZERO,
    SEC,
    THM,
    check_thm6,
    check_thm6_proof_h0_limit,
    periodic_data,
)
from theorems.thesis.common.problems import (
    given_data,
)
from theorems.thesis.common.rls_hypotheses import THEOREM4, THEOREM6, on

claim(
    "ch4.consistency.thm6", **SEC, label="Theorem 6", equations=("(4.11)", "(4.12)", "(4.13)", "(4.22)", "(4.23)"),
    kind="theorem", form="asymptotic",
    statement="Let (phi_k) be persistently exciting with window N, lower bound alpha and upper bound beta < oo; "
    "theta_0 ~ N(theta, P_0); (nu_k) stationary Gaussian white noise with variance V uncorrelated with theta_0, "
    "y_k = phi_k theta + nu_k; beta_k >= 1. Then theta_k is Gaussian with mean theta-bar, and (alpha lambda_min(V) / "
    "beta^2) liminf q_{l,xi}/s_{u,xi}^2 <= liminf lambda_min(var theta_k) (4.22) <= limsup lambda_max(var theta_k) <= "
    "(beta lambda_max(V)/alpha^2) limsup q_{u,xi}/s_{l,xi}^2 (4.23).",
    reading="'mean theta-bar' is read as mean theta (the proof's conclusion; theta-bar is not defined).  (4.22)-(4.23) "
    "are decided in the finite-k forms whose liminf/limsup are their two sides (Lemma 7 with s_l, s_u -> oo), with "
    "var(theta_k) propagated exactly.",
    hypotheses=on(THEOREM6, "4.23-finite-k", "4.22-finite-k"),
    uses=(
        "ch4.consistency.thm6.proof.recursions",
        "ch4.consistency.thm6.proof.var-closed-form",
        "ch4.consistency.thm6.proof.var-decomposition",
        "ch4.consistency.thm6.proof.4-24-4-25",
        "ch4.consistency.thm6.proof.divergence",
        "ch4.consistency.thm6.proof.h0-limit",
        "ch4.consistency.thm6.proof.upper-chain",
        "ch4.consistency.thm6.proof.lower-chain",
        "ch4.lemmas.lemma3",
        "ch4.lemmas.lemma5",
        "ch4.lemmas.lemma6",
        "ch4.lemmas.lemma7",
    ),
    checks=[
        Given(
            R_T6U,
            {**given_data(30, "crf"), "V": [[Fraction(1, 20)]], "beta_up": 3},
            "the given cyclic data, beta_k = 2, V = 1/20, 30 steps",
        ),
        Given(R_T6L, {**given_data(30, "crf"), "V": [[Fraction(1, 20)]], "beta_up": 3}, "the same"),
        Given(R_T6U, {**given_data(30, "harmonic"), "V": [[Fraction(1, 20)]], "beta_up": 3}, "beta_k = 1 + 1/(k+1)"),
        Fuzzed(R_T6U, DATA, note=REACH),
        Fuzzed(R_T6L, DATA, note=REACH), Computed(check_thm6, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); exact covariance propagation; Monte Carlo")],
    title="Theorem 6: the asymptotic covariance bounds (4.22)-(4.23).",
    notes="The conclusion holds although two links of the proof fail in the limit (ch4.consistency.thm6.proof.upper-chain and lower-chain): the correct chains divide by lambda_min(P_0^{-1} + M_k)^2 (upper) and lambda_max(P_0^{-1} + M_k)^2 (lower), which (4.24) bounds by alpha s_l and beta s_u.",
)


claim(
    "ch4.consistency.thm6.proof.recursions", **THM, equations=("(4.11)",), kind="proof step", form="identity",
    statement="From (4.11), theta~_{k+1} = beta_k^{-1} P_{k+1} P_k^{-1} theta~_k + P_{k+1} phi_k^T nu_k. Next, define "
    "z_k = P_k^{-1} theta~_k ... Furthermore, z_{k+1} = beta_k^{-1} z_k + phi_k^T nu_k.",
    uses=("ch4.vrf.lemma1",), hypotheses=THEOREM4, checks=[Fuzzed(r, NU_DATA) for r in R_REC],
    title="The error and z recursions of the proof of Theorem 6.",
    notes="""Exactly for drawn noise realisations nu_k (the identities are pathwise), on Theorem 6's data (persistent, beta_k >= 1), horizons up to 6/50/80 steps.

    '[z_k nu_k]^T ~ N(0_{2x1}, diag(var(z_k), V))' has the sizes of n = p = 1; in general the mean is 0 in R^{n+p}.""",
)


claim(
    "ch4.consistency.thm6.proof.var-closed-form", **THM, equations=("(4.14)",), kind="proof step", form="identity",
    statement="var(z_{k+1}) = beta_k^{-2} var(z_k) + phi_k^T V phi_k. Since theta_{k+1} = P_{k+1} z_{k+1} + theta, "
    "theta_{k+1} ~ N(theta, P_{k+1} var(z_{k+1}) P_{k+1}). Since var(z_0) = P_0^{-1} P_0 P_0^{-1} = P_0^{-1}, "
    "var(z_{k+1}) = rho_k^{-2}(P_0^{-1} + sum_{i=0}^k rho_i^2 phi_i^T V phi_i).",
    uses=("ch4.consistency.thm6.proof.recursions", "ch4.lemmas.lemma3"), hypotheses=THEOREM6,
    checks=[Fuzzed(r, DATA) for r in R_VZ], title="The covariance of z_k, recursively and in closed form.",
    notes="Against the covariance of theta~_k propagated exactly from the error recursion (independent of the printed forms).",
)


claim(
    "ch4.consistency.thm6.proof.var-decomposition", **THM, equations=("(4.15)",), kind="proof step",
    form="identity",
    statement="Noting that var(theta_k) = H_{0,k} + H_{nu,k}, with M_k = sum_{i=0}^k rho_i phi_i^T phi_i, M_{nu,k} = "
    "sum_{i=0}^k rho_i^2 phi_i^T V phi_i, H_{0,k} = (P_0^{-1} + M_k)^{-1} P_0^{-1} (P_0^{-1} + M_k)^{-1}, H_{nu,k} = "
    "(P_0^{-1} + M_k)^{-1} M_{nu,k} (P_0^{-1} + M_k)^{-1}.",
    uses=("ch4.consistency.thm6.proof.var-closed-form",), hypotheses=THEOREM6, checks=[Fuzzed(R_DEC, DATA)],
    title="The decomposition of var(theta_k).",
    notes="""Against the exactly propagated covariance.

    M_k and M_{nu,k} sum up to i = k, which is the data of theta_{k+1}: P_{k+1} = rho_k (P_0^{-1} + M_k)^{-1} (4.15), so var(theta_{k+1}) = H_{0,k} + H_{nu,k}.  Off by one; harmless for the limits.""",
)


claim(
    "ch4.consistency.thm6.proof.var-decomposition.corrected", **THM, equations=("(4.15)",), kind="proof step",
    form="identity", statement="Corrected: var(theta_{k+1}) = H_{0,k} + H_{nu,k}.",
    corrects="ch4.consistency.thm6.proof.var-decomposition", uses=("ch4.consistency.thm6.proof.var-closed-form",),
    hypotheses=THEOREM6, checks=[Fuzzed(R_DECC, DATA)], title="The decomposition with the right index.",
)


claim(
    "ch4.consistency.thm6.proof.4-24-4-25", **THM, equations=("(4.18)", "(4.24)", "(4.25)"), kind="proof step",
    form="inequality",
    statement="For all k >= 0, it follows from Lemma 2 that alpha s_{l,xi(k,N)} I <= M_k <= beta s_{u,xi(k,N)} I "
    "(4.24) and alpha lambda_min(V) q_{l,xi(k,N)} I <= M_{nu,k} <= beta lambda_max(V) q_{u,xi(k,N)} I (4.25).",
    uses=("ch4.rate.lemma2",), hypotheses=THEOREM6, checks=[Fuzzed(R_424, DATA), Fuzzed(R_425, DATA)],
    title="(4.24) and (4.25).",
    notes="""As printed; k up to K - 1 - N so that every window involved lies in the data.

    (4.24) in the exact Loewner order; (4.25) with Arb eigenvalues of exact matrices.""",
)


claim(
    "ch4.consistency.thm6.proof.divergence", **THM, equations=("(4.24)",), kind="proof step", form="limit",
    statement="Since beta_k >= 1, it follows that q_{l,xi(k,N)} -> oo as k -> oo, and thus lambda_max(M_k) -> oo.",
    reading="Finite-k forms: q_{l,xi} >= xi and lambda_max(M_k) >= alpha xi (the second from (4.24); it does not "
    "follow from the first, as 'thus' says, but from s_{l,xi} >= xi).",
    uses=("ch4.consistency.thm6.proof.4-24-4-25",), hypotheses=THEOREM6, checks=[Fuzzed(R_DIV, DATA)],
    title="The divergence of the sums.",
)


claim(
    "ch4.consistency.thm6.proof.h0-limit", **THM, equations=("(4.30)",), kind="proof step", form="limit",
    statement="From this result and Lemma 6 it follows that limsup lambda_max(H_{0,k}) <= limsup lambda_max(P_0^{-1}) / "
    "lambda_max(M_k)^2 = 0.",
    reading="As printed: both limsups are 0 under Theorem 6's hypotheses (lambda_min(M_k) >= alpha s_{l,xi} -> oo by "
    "(4.24)), so the display holds.  Its justification, Lemma 6's (4.30) at i = 1 used termwise, lambda_max(H_{0,k}) "
    "<= lambda_max(P_0^{-1}) / lambda_max(M_k)^2, is decided separately (role justification).",
    uses=("ch4.lemmas.lemma6", "ch4.consistency.thm6.proof.divergence"), relations=[R_LIM6],
    hypotheses=on(THEOREM6, R_H0V, R_H0),
    checks=[
        Fuzzed(R_H0V, DATA, note=REACH),
        Given(R_H0, periodic_data(12), "the periodic example, s = 2, gamma = 2, 12 steps", role="justification"),
        Fuzzed(R_H0, DATA_SHORT, role="justification"), Computed(check_thm6_proof_h0_limit, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="The vanishing of H_{0,k}.",
    notes="""The limsups as printed (statement); the termwise inequality from Lemma 6 (justification).

    Unjustified, not refuted: the termwise bound inherits the index error of (4.30) (it needs lambda_min(P_0^{-1} + M_k)^2 in the denominator) and fails, but both limsups are 0.""",
)


claim(
    "ch4.consistency.thm6.proof.h0-limit.corrected", **THM, equations=("(4.30)", "(4.33)"), kind="proof step",
    form="limit",
    statement="Corrected: lambda_max(H_{0,k}) <= lambda_max(P_0^{-1}) / (lambda_min(P_0^{-1}) + lambda_min(M_k))^2 -> 0.",
    corrects="ch4.consistency.thm6.proof.h0-limit",
    uses=("ch4.lemmas.lemma6.corrected", "ch4.consistency.thm6.proof.4-24-4-25"), hypotheses=THEOREM6,
    checks=[Fuzzed(R_H0C, DATA, note=REACH)], title="The H_0 bound with lambda_min.",
)


claim(
    "ch4.consistency.thm6.proof.upper-chain", **THM, equations=("(4.24)", "(4.25)"), kind="proof step",
    form="inequality",
    statement="limsup lambda_max(var theta_k) <= limsup lambda_max(H_{0,k}) + limsup lambda_max(H_{nu,k}) = limsup "
    "lambda_max(H_{nu,k}) <= limsup lambda_max(M_{nu,k}) / lambda_max(P_0^{-1} + M_k)^2 <= limsup lambda_max(M_{nu,k}) "
    "/ lambda_max(M_k)^2 <= (beta lambda_max(V)/alpha^2) limsup q_{u,xi}/s_{l,xi}^2.",
    reading="As printed the chain compares limsups: the third link is decided as a limsup inequality by exact limits on "
    "the periodic example (phi alternating [s 0], [0 1], CRF beta_k = gamma, P_0 = I, V = 1: inside Theorem 6's "
    "hypotheses), where it fails (statement).  The termwise inequalities each link is derived from, with "
    "var(theta_{k+1}) = H_{0,k} + H_{nu,k}, are decided separately (role justification).",
    uses=(
        "ch4.lemmas.lemma5",
        "ch4.lemmas.lemma6",
        "ch4.consistency.thm6.proof.4-24-4-25",
        "ch4.consistency.thm6.proof.h0-limit",
    ),
    hypotheses=[
        *on(THEOREM6, *(CH[k] for k in ("U1", "U3", "U4", "U5"))),
        *on([GAMMA_GE_1, S_NONZERO], R_U3_LIM),
    ],
    checks=[
        Fuzzed(R_U3_LIM, PER_IN, examples=6),
        Given(CH["U3"], periodic_data(20), "the periodic example, s = 2, gamma = 2, 20 steps", role="justification"),
        *[Fuzzed(CH[k], DATA_SHORT, role="justification") for k in ("U1", "U3", "U4", "U5")],
    ],
    title="The upper chain of the proof of Theorem 6, link by link.",
    notes="""Statement: the third link as a limsup inequality by exact limits on the periodic example (persistent with N = 1, alpha = min(1, s^2), beta = max(1, s^2); gamma > 1, V = 1).  Justification: each link termwise on fuzzed persistent data (windows N = 1 up to 2/6/12, horizons up to 8/20/40 steps, V positive definite over twelve decades and singular but nonzero).

    Lemma 6's (4.30) as printed divides by lambda_max(P_0^{-1} + M_k)^2; the correct bound divides by lambda_min(...)^2.  In the periodic example with s > 1, limsup lambda_max(H_nu) = (gamma^2 - 1)/(gamma^2 + 1) while the printed right side tends to (gamma^2 - 1)/((gamma^2 + 1) s^2).  The other links hold.""",
)


claim(
    "ch4.consistency.thm6.proof.lower-chain", **THM, equations=("(4.24)", "(4.25)", "(4.34)"), kind="proof step",
    form="inequality",
    statement="(alpha lambda_min(V)/beta^2) liminf q_{l,xi}/s_{u,xi}^2 <= liminf lambda_min(M_{nu,k})/lambda_min(M_k)^2 = "
    "liminf lambda_min(M_{nu,k})/[lambda_max(P_0^{-1}) + lambda_min(M_k)]^2 <= liminf lambda_max(M_{nu,k})/"
    "lambda_min(P_0^{-1} + M_k)^2 <= liminf [lambda_min(H_{0,k}) + lambda_min(H_{nu,k})] = liminf lambda_min(var theta_k).",
    reading="As printed the chain compares liminfs: the link into liminf [lambda_min(H_{0,k}) + lambda_min(H_{nu,k})] "
    "is decided as a liminf inequality by exact limits on the periodic example (inside Theorem 6's hypotheses), where "
    "it fails (statement); the '=' by Lemma 7 (a limit statement, checked there).  The termwise inequalities are "
    "decided separately (role justification).",
    uses=("ch4.lemmas.lemma5", "ch4.lemmas.lemma6", "ch4.lemmas.lemma7", "ch4.consistency.thm6.proof.4-24-4-25"),
    hypotheses=[
        *on(THEOREM6, *(CH[k] for k in ("L1", "L3", "L4", "L5"))),
        *on([GAMMA_GE_1, S_NONZERO], R_L4_LIM),
    ],
    checks=[
        Fuzzed(R_L4_LIM, PER_IN, examples=6),
        Given(CH["L4"], periodic_data(20), "the periodic example, s = 2, gamma = 2, 20 steps", role="justification"),
        *[Fuzzed(CH[k], DATA_SHORT, role="justification") for k in ("L1", "L3", "L4", "L5")],
    ],
    title="The lower chain of the proof of Theorem 6, link by link.",
    notes="""Statement: the link into liminf [lambda_min(H_0) + lambda_min(H_nu)] by exact limits on the periodic example.  Justification: each link termwise on fuzzed persistent data (windows N = 1 up to 2/6/12, horizons up to 8/20/40 steps, V positive definite over twelve decades and singular but nonzero).

    The step with lambda_max(P_0^{-1}) + lambda_min(M_k) is valid (lambda_min(P_0^{-1} + M_k) <= lambda_max(P_0^{-1}) + lambda_min(M_k)) but moves to lambda_max(M_nu)/lambda_min(P_0^{-1} + M_k)^2, an upper bound of lambda_max(H_nu), which the next link then bounds by lambda_min(H_nu): false (termwise and in the limit: s^2 (gamma^2 - 1)/((gamma^2 + 1) gamma^2) against (gamma^2 - 1)/((gamma^2 + 1) s^2) in the example).  The last '=' holds only as liminfs (H_{0,k} -> 0).  Correct chain: lambda_min(H_nu) >= lambda_min(M_nu)/lambda_max(P_0^{-1} + M_k)^2 >= alpha lambda_min(V) q_l/(lambda_max(P_0^{-1}) + beta s_u)^2.""",
)


claim(
    "ch4.consistency.thm6.proof.upper-chain.corrected", **THM, equations=("(4.24)", "(4.25)", "(4.33)"),
    kind="proof step", form="inequality",
    statement="Corrected: lambda_max(H_{nu,k}) <= lambda_max(M_{nu,k})/lambda_min(P_0^{-1} + M_k)^2 <= beta lambda_max(V) "
    "q_{u,xi}/(lambda_min(P_0^{-1}) + alpha s_{l,xi})^2; with H_{0,k} -> 0, Lemma 5 and Lemma 7 this gives (4.23).",
    corrects="ch4.consistency.thm6.proof.upper-chain",
    uses=("ch4.lemmas.lemma6.corrected", "ch4.consistency.thm6.proof.4-24-4-25", "ch4.lemmas.lemma7"),
    hypotheses=THEOREM6,
    checks=[Fuzzed(CH["C-upper"], DATA, note=REACH), Fuzzed(R_T6U, DATA, note=REACH)],
    title="The upper chain with lambda_min(P_0^{-1} + M_k).",
)


claim(
    "ch4.consistency.thm6.proof.lower-chain.corrected", **THM, equations=("(4.24)", "(4.25)", "(4.33)"),
    kind="proof step", form="inequality",
    statement="Corrected: lambda_min(var theta_{k+1}) >= lambda_min(H_{nu,k}) >= lambda_min(M_{nu,k})/lambda_max(P_0^{-1} "
    "+ M_k)^2 >= alpha lambda_min(V) q_{l,xi}/(lambda_max(P_0^{-1}) + beta s_{u,xi})^2; with Lemma 7 this gives (4.22).",
    corrects="ch4.consistency.thm6.proof.lower-chain",
    uses=("ch4.lemmas.lemma6.corrected", "ch4.consistency.thm6.proof.4-24-4-25", "ch4.lemmas.lemma7"),
    hypotheses=THEOREM6,
    checks=[Fuzzed(CH["C-lower"], DATA, note=REACH), Fuzzed(R_T6L, DATA, note=REACH)],
    title="The lower chain with lambda_max(P_0^{-1} + M_k).",
)
