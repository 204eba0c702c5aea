"""``ch4.consistency``, section 4.6 (Theorem 6 and its proof in :mod:`.thm6`): the consistency corollary (i => ii => iii), Corollary 4.2 (i)-(iii) with
(4.26) and the limit displayed in its proof, and the remark that the converse of (i) fails.

Asymptotic statements are decided by exact limits of closed forms on families of forgetting rates
whose sums have closed forms (constant gamma, beta_k = 1 + 1/k, and a convergent product
rho_k = R - (R - 1) 2^{-(k+1)}): the closed forms are checked against the direct sums at small
indices in every evaluation, and their limits (rational functions of X = x^j, or of j) are
computed by sympy.  Consistency of a family is decided on scalar data phi_k = 1 (persistent with
window N, alpha = beta = N + 1) through the exact limit of var(theta_k) (Lemma 4), and sampled by
Monte Carlo on the given cyclic data.
"""

from __future__ import annotations

from hypothesis import strategies as st

from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.ch4.consistency._corollaries import (
    COR1,
    COR2,
    CRF_IN,
    E426_IN,
    FAM_ALL,
    FAM_CONV,
    FAM_CRF,
    FAM_H,
    FAM_HYP,
    FAM_RLS,
    FAM_V,
    FAMILY_DATA,
    IMPL_I,
    IMPL_II,
    R_426,
    R_426C,
    R_CONS,
    R_D1,
    R_D2,
    R_D3,
    R_DEG,
    R_G1,
    R_I0,
    R_I_II,
    R_I_II_V,
    R_II_III,
    R_II_III_V,
    R_NOTC,
    R_NOTC_V,
    R_RH,
    SEC,
    SINGULAR_WITNESS,
    _families,
    check_cor41_corrected,
    check_cor41_i_implies_ii,
    check_cor42_i,
    check_cor42_ii,
    check_cor42_iii_corrected,
    check_cor42_iii_proof_corrected,
    check_remark_converse,
)
from theorems.thesis.common.rls_hypotheses import NOISE_V_PD, WINDOW_DEF3, on

claim(
    "ch4.consistency.cor41", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary", form="statement",
    statement="Under the notation and assumptions of Theorem 6, consider i) limsup q_{u,xi}/s_{l,xi}^2 = 0; ii) "
    "(theta_k) is consistent; iii) liminf q_{l,xi}/s_{u,xi}^2 = 0. Then i) => ii) => iii).",
    reading="Theorem 6 allows any stationary variance V in N^p (a degenerate Gaussian for singular V); V = 0 is "
    "excluded (ch4.consistency hypotheses).  The implications are decided on families with closed forms on the data "
    "phi_k = 1 (p = 1) or [1 0]^T (p = 2), consistency by the exact limit of var(theta_k) (Lemma 4).",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"), hypotheses=FAM_HYP,
    checks=[
        Given(
            R_II_III,
            SINGULAR_WITNESS,
            "constant gamma = 2, phi_k = [1 0]^T, N = 1, P_0 = 1, V = diag(0, 1) (singular, nonzero)",
            instance=False,
        ),
        Fuzzed(R_I_II, FAM_ALL, examples=8),
        Fuzzed(R_II_III, FAM_ALL, examples=8),
    ],
    title="The consistency corollary i) => ii) => iii).",
    notes="""Exact limits on the families (constant gamma > 1 and = 1, 1 + 1/k, a convergent product) with V positive definite (ill-conditioned, tiny, huge) and singular but nonzero, on the data phi_k = 1 or [1 0]^T.

    ii) => iii) needs lambda_min(V) > 0: with a singular V != 0 whose noise never enters the estimate (V = diag(0, 1) with phi_k = [1 0]^T: phi_k^T V phi_k = 0), var(theta_k) = H_{0,k} -> 0 for every beta_k >= 1 (Theorem 4), so CRF with gamma > 1 is consistent while liminf q_l/s_u^2 = gamma^{-(4N+2)}(gamma^{N+1} - 1)/(gamma^{N+1} + 1) > 0.  The proof divides (4.22) by alpha lambda_min(V)/beta^2.  (V = 0, excluded here, fails the same way.)""",
)


claim(
    "ch4.consistency.cor41.i-implies-ii", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary",
    form="statement",
    statement="Under the notation and assumptions of Theorem 6: i) limsup q_{u,xi}/s_{l,xi}^2 = 0 implies ii) "
    "(theta_k) is consistent [the first implication of the corollary; its proof: lim lambda_max(var theta_k) = 0 by "
    "(4.23), then Lemma 4].",
    reading="As for ch4.consistency.cor41: the implication on its own, which Corollary 4.2 i) and ii) use.",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"), hypotheses=on(FAM_HYP, R_I_II),
    relations=[IMPL_I.relation()],
    checks=[Fuzzed(R_I_II, FAM_ALL, examples=8), Computed(check_cor41_i_implies_ii, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; z3")],
    title="The first implication of the consistency corollary, i) => ii).",
)


claim(
    "ch4.consistency.cor41.corrected", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary", form="statement",
    statement="Corrected: with V positive definite (lambda_min(V) > 0), i) => ii) => iii).",
    corrects="ch4.consistency.cor41", uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"),
    relations=[IMPL_I.relation(), IMPL_II.relation()],
    hypotheses=[*on([FAMILY_DATA, NOISE_V_PD], R_I_II_V, R_II_III_V)],
    checks=[Fuzzed(R_I_II_V, FAM_V, examples=8), Fuzzed(R_II_III_V, FAM_V, examples=8), Computed(check_cor41_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; z3")],
    title="The corollary with a nondegenerate noise.",
)


claim(
    "ch4.consistency.cor42-i", **COR2, equations=("(4.26)",), kind="corollary", form="asymptotic",
    statement="Under the notation and assumptions of Theorem 6: i) assume that prod_{k>=0} beta_k is finite. Then "
    "(theta_k) is consistent.",
    reading="Decided on the convergent family rho_k = R - (R - 1) 2^{-(k+1)}: statement i) of the corollary above "
    "(exact limit), consistency (exact limit of var(theta_k), scalar data) and Monte Carlo on the given data.",
    uses=("ch4.consistency.cor41.i-implies-ii", "ch4.consistency.cor42-i.proof"), hypotheses=FAM_HYP,
    checks=[Fuzzed(R_I0, FAM_CONV, examples=4), Fuzzed(R_CONS, FAM_CONV, examples=4), Computed(check_cor42_i, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="Corollary 4.2 i): a convergent product of forgetting rates is consistent.",
)


claim(
    "ch4.consistency.cor42-i.proof", **{**COR2, "label": "Corollary 4.2 (proof of i)"}, equations=("(4.26)",),
    kind="proof step", form="inequality",
    statement="Let K > 0 with rho - eps < rho_i < rho + eps for i >= K, k_eps the smallest integer with xi(k_eps, N)(N + 1) "
    ">= K, B_eps = sum_{i=0}^{xi(k_eps,N)} rho_{i(N+1)+N}^2, C_eps = sum_{i=0}^{xi(k_eps,N)} rho_{i(N+1)}. Then for all "
    "k > k_eps, q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 (xi(k,N) - xi(k_eps,N) - 1)) / (C_eps + (rho - eps)"
    "(xi(k,N) - xi(k_eps,N) - 1))^2 (4.26).",
    hypotheses=[WINDOW_DEF3], checks=[Fuzzed(R_426, E426_IN, examples=12)],
    title="(4.26) in the proof of Corollary 4.2 i).",
    notes="""Exactly for k from k_eps + 1 over several windows, on convergent families rho_k = R - (R - 1) h_k with polynomial and geometric h_k (so the product R and the index K for each eps are exact).

    q_{u,xi} - B_eps has xi - xi_eps terms, each below (rho + eps)^2; (4.26) counts xi - xi_eps - 1.  It fails at the first k with xi(k, N) = xi_eps + 1 (and for k > k_eps with xi = xi_eps the denominator counts -1 terms).  The limsup argument is unaffected: with xi - xi_eps terms the bound still tends to 0.""",
)


claim(
    "ch4.consistency.cor42-i.proof.corrected", **{**COR2, "label": "Corollary 4.2 (proof of i)"},
    equations=("(4.26)",), kind="proof step", form="inequality",
    statement="Corrected: for all k with xi(k, N) >= xi(k_eps, N) + 1, q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 "
    "(xi - xi_eps)) / (C_eps + (rho - eps)(xi - xi_eps - 1))^2, whose limit is 0.",
    corrects="ch4.consistency.cor42-i.proof", hypotheses=[WINDOW_DEF3],
    checks=[Fuzzed(R_426C, E426_IN, examples=12)], title="(4.26) with the right count.",
)


claim(
    "ch4.consistency.cor42-ii", **COR2, equations=("(4.4)",), kind="corollary", form="asymptotic",
    statement="ii) let beta_0 = 1 and for all k > 0, beta_k = 1 + 1/k. Then (theta_k) is consistent [proof: rho_i = "
    "i + 1, and thus q_{u,xi} and s_{l,xi}^2 are polynomials of degree three and four, respectively].",
    uses=("ch4.consistency.cor41.i-implies-ii",),
    hypotheses=[*on([WINDOW_DEF3], R_DEG), *on(FAM_HYP, R_I0, R_CONS)],
    checks=[
        Fuzzed(R_RH, st.fixed_dictionaries({"I": st.integers(0, 60)}), examples=10),
        Fuzzed(R_DEG, st.fixed_dictionaries({"N": st.integers(1, 5)}), examples=4),
        Fuzzed(R_I0, FAM_H, examples=4),
        Fuzzed(R_CONS, FAM_H, examples=4), Computed(check_cor42_ii, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="Corollary 4.2 ii): beta_k = 1 + 1/k is consistent.",
    notes="The proof restates 'for all k >= 0, let beta_k = 1 + 1/k', which is undefined at k = 0; the statement's beta_0 = 1 is what makes rho_i = i + 1.",
)


claim(
    "ch4.consistency.cor42-iii", **COR2, equations=("(4.22)",), kind="corollary", form="statement",
    statement="iii) let gamma in [1, oo), and, for all k >= 0, let beta_k = gamma. Then (theta_k) is consistent if and "
    "only if gamma = 1 [and thus RLS with a constant, nontrivial forgetting factor is not consistent].",
    reading="Under the assumptions of Theorem 6 as printed, which allow a singular noise variance V != 0; decided by "
    "exact limits of var(theta_k) on the data phi_k = 1 (p = 1) or [1 0]^T (p = 2).",
    uses=("ch4.consistency.cor41", "ch4.consistency.cor42-iii.proof"), hypotheses=FAM_HYP,
    checks=[
        Given(
            R_NOTC,
            SINGULAR_WITNESS,
            "gamma = 2, phi_k = [1 0]^T, V = diag(0, 1) (singular, nonzero)",
            instance=False,
        ),
        Fuzzed(R_CONS, FAM_RLS, examples=4),
        Fuzzed(R_NOTC, FAM_CRF, examples=8),
    ],
    title="Corollary 4.2 iii): CRF is consistent iff lambda = 1.",
    notes="""Exact limits of var(theta_k) (closed forms) for gamma = 1 and gamma > 1, V positive definite (ill-conditioned, tiny, huge) and singular but nonzero.

    With a singular V != 0 whose noise never enters the estimate (V = diag(0, 1), phi_k = [1 0]^T) CRF with gamma > 1 is consistent: var(theta_k) = H_{0,k} -> 0 (so also without noise, V = 0, which is excluded here).  With V_11 > 0 the limit is V_11 (gamma - 1)/(gamma + 1) > 0 and the corollary holds.""",
)


claim(
    "ch4.consistency.cor42-iii.corrected", **COR2, equations=("(4.22)",), kind="corollary", form="statement",
    statement="Corrected: with V positive definite, CRF (beta_k = gamma) is consistent iff gamma = 1.",
    corrects="ch4.consistency.cor42-iii", uses=("ch4.consistency.cor41.corrected",),
    hypotheses=[FAMILY_DATA, NOISE_V_PD],
    checks=[
        Fuzzed(R_CONS, FAM_RLS, examples=4),
        Fuzzed(R_NOTC_V, _families(fams=("crf",), singular=False), examples=8), Computed(check_cor42_iii_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="iii) with a nondegenerate noise.",
)


claim(
    "ch4.consistency.cor42-iii.proof", **{**COR2, "label": "Corollary 4.2 (proof of iii)"}, equations=("(4.22)",),
    kind="proof step", form="limit",
    statement="gamma = 1: limsup q_u/s_l^2 = limsup xi^{-1} = 0. gamma > 1: rho_i = gamma^{i+1}, and liminf q_l/s_u^2 = "
    "(1/gamma^{2N}) ((1 - gamma^{N+1})^2/(1 - gamma^{2(N+1)})) liminf (1 - gamma^{2(N+1)(xi+1)})/(1 - gamma^{(N+1)"
    "(xi+1)})^2 = (1/gamma^{2N}) (gamma^{N+1} - 1)/(gamma^{N+1} + 1), which is positive because gamma > 1.",
    hypotheses=[WINDOW_DEF3],
    checks=[
        Fuzzed(R_G1, st.fixed_dictionaries({"N": st.integers(1, 3)}), examples=3),
        Fuzzed(R_D1, CRF_IN, examples=6),
        Fuzzed(R_D2, CRF_IN, examples=6),
    ],
    title="The limits in the proof of Corollary 4.2 iii).",
    notes="""The exact liminf (closed forms, sympy limit in X = gamma^{(N+1) xi}) against each printed expression, windows N = 1..3 (Definition 3).

    The first line is negative: (1 - x)^2/(1 - x^2) = (1 - x)/(1 + x) < 0 for x = gamma^{N+1} > 1 (the remaining liminf is 1).  The second line flips the sign and has gamma^{-2N} where the limit is gamma^{-(4N+2)} (gamma^{N+1} - 1)/(gamma^{N+1} + 1): e.g. gamma = 2, N = 0: 1/12, not 1/3.  Positive either way, so the conclusion stands.""",
)


claim(
    "ch4.consistency.cor42-iii.proof.corrected", **{**COR2, "label": "Corollary 4.2 (proof of iii)"},
    equations=("(4.22)",), kind="proof step", form="limit",
    statement="Corrected: for gamma > 1, liminf q_{l,xi}/s_{u,xi}^2 = gamma^{-(4N+2)} (gamma^{N+1} - 1)/(gamma^{N+1} + 1) > 0.",
    corrects="ch4.consistency.cor42-iii.proof", hypotheses=[WINDOW_DEF3],
    checks=[Fuzzed(R_D3, CRF_IN, examples=6), Computed(check_cor42_iii_proof_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices")],
    title="The limit of the proof of iii), computed.",
)


claim(
    "ch4.consistency.remark-converse", **SEC, label="remark after Corollary 4.2 (and section 4.1)", kind="remark",
    form="statement",
    statement="Corollary 4.2 shows that if prod beta_k converges, then VRF is consistent, but also that the converse is "
    "false, since prod_{k>0} (1 + 1/k) = oo [section 4.1: the forgetting law beta_k = 1 + 1/k, whose infinite product "
    "diverges, is also consistent].",
    uses=("ch4.consistency.cor42-i", "ch4.consistency.cor42-ii"),
    checks=[Fuzzed(R_RH, st.fixed_dictionaries({"I": st.integers(0, 200)}), examples=6), Computed(check_remark_converse, trust="exact rationals; sympy")],
    title="beta_k = 1 + 1/k: consistent with a divergent product.",
)
