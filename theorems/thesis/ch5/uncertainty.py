"""Chapter 5, section 5.1: the consequence the section draws -- VRF's cost as a MAP cost with artificial
uncertainty sigma_{k,j}^2 (5.19), the covariance (5.20), the CRF table, and the behaviour of the
artificial uncertainty in k.

(5.18) with (5.19) is compared with chapter 4's VRF cost (4.5) (with ||e_i||^2, the cost Theorem 3 is
about) and with its recursion (4.11)-(4.13) (:func:`oracles.numerics.recursions.vrf_theorem3`), exactly, on
forgetting rates beta_k > 0 of every kind (below 1 included, as Theorem 3 allows).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Computed, Fuzzed, Given, Proved, rel
from theorems.engine.symbolic import Statement
from theorems.maths.limits import limit_relation, prove_limit
from theorems.thesis.common.costs import residual_sq
from theorems.thesis.common.problems import Q, fq, guarded, problem, problems, quad, rho_seq, stationarity, vrf_step

SEC = {"chapter": 5, "section": "5.1"}
DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), betas="any", allow_below_one=True)


@hypothesis("beta_k > 0", "VRF (Theorem 3): beta_k in (0, oo)")
def h_beta(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(Fraction(v) > 0 for v in inputs["betas"])


@hypothesis("P_0 positive definite", "(5.18) and Theorem 3: P_0 positive definite")
def h_p0(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_pd

    return is_pd(qmat(inputs["P0"]))


def _cost518(pr: Any, k: int, rho: list[Any], prior_index: int) -> Any:
    """(5.18) with sigma_{k,j}^2 = rho_k / rho_j (5.19, i read as j) and the prior variance sigma_{k,m}^2 = rho_k /
    rho_m for m = ``prior_index`` (0 as printed: sigma_{k,0}; -1: rho_{-1} = 1)."""
    rm = Q(1) if prior_index == -1 else rho[prior_index]

    def J(th: Any) -> Any:
        s = Q(0)
        for j in range(k + 1):
            s += residual_sq(pr, j, th) * rho[j] / rho[k]
        return s / 2 + quad(th - pr.theta0, pr.P0inv) * rm / rho[k] / 2

    return J


def _rel_519(prior_index: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        rho = rho_seq(pr.betas)
        th, P = pr.theta0, pr.P0
        tot = Q(0)
        for k in range(pr.K):
            th, P = vrf_step(th, P, pr.phis[k], pr.ys[k], pr.betas[k])  # theta_{k+1}: minimiser of (4.5)
            tot += stationarity(_cost518(pr, k, rho, prior_index), th)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K, "beta_0": pr.betas[0]})

    return fn


R_519 = Relation(
    "5.18-5.19-is-vrf",
    "(5.18) with sigma_{k,j}^2 = rho_k/rho_j (5.19) is minimised by VRF's theta_{k+1} ((4.11)-(4.13), the minimiser of "
    "(4.5)), for every k",
    _rel_519(0),
    trust="exact rational arithmetic",
)
R_519C = Relation(
    "5.18-with-sigma_{k,-1}-is-vrf",
    "(5.18) with sigma_{k,j}^2 = rho_k/rho_j and the prior variance sigma_{k,-1}^2 = rho_k/rho_{-1} = rho_k is minimised "
    "by VRF's theta_{k+1}, for every k",
    _rel_519(-1),
    trust="exact rational arithmetic",
)
WIT = {"P0": [[1]], "theta0": [0], "phis": [[[1]]], "ys": [[1]], "betas": [2], "N": 0, "alpha": 1}


claim(
    "ch5.uncertainty.5-19", **SEC, label="(5.19)",
    equations=("(5.18)", "(5.19)", "(4.5)", "(4.11)", "(4.12)", "(4.13)"), kind="proof step", form="identity",
    statement="By reference to the VRF cost, we infer that sigma_{k,j} = sqrt(rho_k / rho_i) = sqrt(beta_k ... "
    "beta_{i+1}) (5.19).",
    reading="i is j (the subscript of the left side); 'the VRF cost' is (4.5) with ||e_i||^2, whose minimiser is VRF's "
    "theta_{k+1} (Theorem 3); (5.18) with these sigma_{k,j} (the prior's sigma_{k,0} included) should have that "
    "minimiser.",
    about=("ch4.vrf.thm3.corrected",), hypotheses=(h_beta, h_p0),
    checks=[
        Given(R_519, WIT, "n = p = 1, P_0 = 1, theta_0 = 0, phi_0 = y_0 = 1, beta_0 = 2"),
        Fuzzed(R_519, DATA, shrink_steps=10),
    ],
    title="(5.19): the artificial uncertainty that makes (5.18) the VRF cost.",
    notes="""Stationarity of (5.18) with (5.19) at the VRF iterate (4.11)-(4.13), exactly, every k.

    With sigma_{k,0}^2 = rho_k / rho_0 the prior weight of (5.18) is rho_0 / rho_k = beta_0 / rho_k, while (4.5) has 1/rho_k: the minimisers differ unless beta_0 = 1 (at k = 0, beta_0 = 2: 1/2 against VRF's 2/3). The prior's variance must be rho_k / rho_{-1} = rho_k (ch5.uncertainty.5-19.corrected); for the measurements (5.19) is right.""",
)


claim(
    "ch5.uncertainty.5-19.corrected", **SEC, label="(5.19)", equations=("(5.18)", "(5.19)", "(4.5)"),
    kind="proof step", form="identity",
    statement="Corrected: sigma_{k,j}^2 = rho_k / rho_j for the measurements and rho_k / rho_{-1} = rho_k for the prior "
    "make (5.18) one half of (4.5) (with ||e_i||^2), minimised by VRF's theta_{k+1}.",
    corrects="ch5.uncertainty.5-19", about=("ch4.vrf.thm3.corrected",), hypotheses=(h_beta, h_p0),
    checks=[Fuzzed(R_519C, DATA)], title="(5.19) with the prior's variance rho_k.",
    notes="Stationarity at chapter 4's recursion, exactly, beta_k > 0 of every kind.",
)


@guarded
def _rel_product(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, beta_positive=True)
    rho = rho_seq(pr.betas)
    tot = Q(0)
    for k in range(pr.K):
        for i in range(k + 1):
            prod = Q(1)
            for m in range(i + 1, k + 1):
                prod *= pr.betas[m]
            tot += (rho[k] / rho[i] - prod) ** 2
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_PROD = Relation(
    "rho_k/rho_i = beta_k...beta_{i+1}",
    "rho_k / rho_i = beta_k ... beta_{i+1} for 0 <= i <= k (the empty product 1 at i = k)",
    _rel_product,
    trust="exact rational arithmetic",
)


claim(
    "ch5.uncertainty.5-19-product", **SEC, label="(5.19)", equations=("(4.4)", "(5.19)"), kind="proof step",
    form="identity", statement="sqrt(rho_k / rho_i) = sqrt(beta_k ... beta_{i+1}) (5.19, second equality).",
    hypotheses=(h_beta, h_p0), checks=[Fuzzed(R_PROD, DATA)],
    title="(5.19), second equality: rho_k / rho_i is the product of the rates after i.",
    notes="Exact, every 0 <= i <= k, beta_k of every kind.",
)


# ---- (5.20) ----------------------------------------------------------------------------------------------------
def _rel_520(prior: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        rho = rho_seq(pr.betas)
        k = pr.K - 1
        worst, q = Q(0), {}
        for j in range(k + 1):
            phi = pr.phis[j]
            p = phi.nrows()
            v_nu = rho[k] / rho[j]  # sigma_{k,j}^2
            v_th = {"5.18": rho[k] / rho[0], "corrected": rho[k]}[prior]  # the prior covariance is v_th P_0
            # Cov(y_j) = phi_j Cov(theta) phi_j^T + Cov(nu_j) for independent theta, nu_j (Lemma 3, chapter 4)
            cov = phi * pr.P0 * phi.transpose() * v_th + qmat(
                [[v_nu if r == c else 0 for c in range(p)] for r in range(p)]
            )
            printed = phi * pr.P0 * phi.transpose() + qmat(
                [[v_nu if r == c else 0 for c in range(p)] for r in range(p)]
            )
            d = cov - printed
            worst += sum((d[r, c] ** 2 for r in range(p) for c in range(p)), Q(0))
            q.setdefault("Cov(y_0) under the model", cov.entries())
            q.setdefault("(5.20) at j = 0", printed.entries())
        return Measure(margin=worst, test="==0", quantities=q)

    return fn


R_520 = Relation(
    "5.20",
    "Cov(y_j) = phi_j P_0 phi_j^T + beta_k...beta_{j+1} I_p (5.20) for y_j = phi_j theta + nu_j with theta ~ N(theta_0, "
    "sigma_{k,0}^2 P_0) ((5.18)'s prior) and nu_j ~ N(0, sigma_{k,j}^2 I_p), independent, (5.19)",
    _rel_520("5.18"),
    trust="exact rational arithmetic; the covariance of a sum of independent Gaussian vectors (Lemma 3)",
)


claim(
    "ch5.uncertainty.5-20", **SEC, label="(5.20)", equations=("(5.19)", "(5.20)"), kind="proof step",
    form="identity",
    statement="That is, VRF treats the measurement y_j with noise nu_j as having the covariance Cov(y_j) = phi_j P_0 "
    "phi_j^T + beta_k ... beta_{i+1} (5.20) (approximately beta_k ... beta_{i+1}).",
    reading="i is j; the scalar is times I_p; theta has (5.18)'s Gaussian prior N(theta_0, sigma_{k,0}^2 P_0) and nu_j "
    "~ N(0, sigma_{k,j}^2 I_p), independent. The approximation 'approximately beta_k ... beta_{i+1}' states no size and is "
    "not checked.",
    about=("ch4.lemmas.lemma3",), hypotheses=(h_beta, h_p0),
    checks=[
        Given(
            R_520,
            {"P0": [[1]], "theta0": [0], "phis": [[[1]], [[1]]], "ys": [[0], [0]], "betas": [2, 2], "N": 0, "alpha": 1},
            "n = p = 1, P_0 = 1, phi = 1, beta_0 = beta_1 = 2, k = 1",
        ),
        Fuzzed(R_520, DATA, shrink_steps=10),
    ],
    title="(5.20): the covariance VRF assigns to a measurement, as printed.",
    notes="""The covariance of phi_j theta + nu_j under the section's model against (5.20), exactly, for every j <= k.

    The prior covariance of (5.18) is sigma_{k,0}^2 P_0 = (rho_k / rho_0) P_0 (rho_k P_0 with the corrected (5.19)), so the first term is scaled; (5.20) holds only with an unscaled prior N(theta_0, P_0), i.e. when rho_k = rho_0.""",
)


# ---- CRF: the table and the limit -------------------------------------------------------------------------------
lam, m = sp.Symbol("lambda", positive=True), sp.Symbol("m", integer=True, nonnegative=True)
TABLE = {
    0: sp.Integer(1),
    1: 1 / sp.sqrt(lam),
    2: 1 / lam,
    3: 1 / lam ** sp.Rational(3, 2),
    4: 1 / lam**2,
    5: 1 / lam ** sp.Rational(5, 2),
}


def _rel_table(b: Any, inputs: Mapping[str, Any]) -> Measure:
    L = sp.Rational(Fraction(inputs["lam"]).numerator, Fraction(inputs["lam"]).denominator)
    worst = Q(0)
    for mm, printed in TABLE.items():
        sigma2 = (1 / L) ** mm  # sigma_{k,k-m}^2 = rho_k / rho_{k-m} with beta = 1/lambda
        d = sp.nsimplify(sigma2 - printed.subs(lam, L) ** 2)
        worst += flint.fmpq(int(sp.fraction(d)[0]), int(sp.fraction(d)[1])) ** 2
    return Measure(margin=worst, test="==0", quantities={"lambda": Fraction(inputs["lam"])})


R_TABLE = Relation(
    "crf-table",
    "beta_k = 1/lambda: sigma_{k,k-m} = 1/sqrt(lambda^m), the printed table (k: 1, k-1: 1/sqrt(lambda), k-2: 1/lambda, "
    "k-3: lambda^{-3/2}, k-4: lambda^{-2}, k-5: lambda^{-5/2}), compared as squares (exact)",
    _rel_table,
    trust="exact rational arithmetic (squares of the printed entries)",
)


@hypothesis("lambda in (0, 1]", "CRF: lambda in (0, 1]")
def h_lam(b: Any, inputs: Mapping[str, Any]) -> bool:
    return 0 < Fraction(inputs["lam"]) <= 1


LAM_IN = st.fixed_dictionaries({"lam": st.one_of(interval(0, 1, hi_closed=True), st.just(Fraction(99, 100)))})


def check_crf_table(ctx: Any) -> Any:
    """sympy: (1/lambda)^{m/2} = lambda^{-m/2} for symbolic lambda > 0 (a proof), and the six printed entries squared against sigma^2 exactly on fuzzed lambda."""
    from theorems.thesis.common.sym import sympy_zero

    for mm, printed in TABLE.items():
        yield sympy_zero(
            R_TABLE.name,
            f"sigma_{{k,k-{mm}}} = sqrt((1/lambda)^{mm}) = printed entry",
            sp.sqrt((1 / lam) ** mm) - printed,
            special_case=f"the entry k - {mm}",
        )


claim(
    "ch5.uncertainty.crf-table", **SEC, label="(5.19), CRF", equations=("(5.19)",), kind="example", form="identity",
    statement="Setting beta_k = 1/lambda for all k to obtain CRF, we get sigma_{k,j} = 1/sqrt(lambda^{k-j}). Thus at step "
    "k, CRF presumes the following level of uncertainty for the trailing measurements: k: 1, k-1: 1/sqrt(lambda), k-2: "
    "1/lambda, k-3: 1/lambda^{3/2}, k-4: 1/lambda^2, k-5: 1/lambda^{5/2}.",
    hypotheses=(h_lam,),
    checks=[Fuzzed(R_TABLE, LAM_IN, examples=lambda c: c.budget.scaled(10, 40, 200)), Computed(check_crf_table, trust="sympy; exact rationals")],
    title="The CRF table of artificial uncertainties.",
)


W_LIMIT = limit_relation(
    "crf-weight-vanishes",
    "beta_k = 1/lambda, lambda in (0, 1): the weight 1/sigma_{k,j}^2 = lambda^{k-j} of a fixed measurement j tends to 0 "
    "as k -> oo (its covariance to oo)",
    lambda p: (p["lam"] ** (sp.Symbol("k", positive=True) - p["j"]), sp.Symbol("k", positive=True), sp.Integer(0)),
    outside=lambda p: None if 0 < p["lam"] < 1 else "lambda in (0, 1)",
)


@hypothesis("lambda in (0, 1)", "CRF with forgetting: lambda in (0, 1)")
def h_lam_open(b: Any, inputs: Mapping[str, Any]) -> bool:
    return 0 < Fraction(inputs["lam"]) < 1


def check_crf_limit(ctx: Any) -> Any:
    """sympy limits on fuzzed rational lambda, j; and symbolically, lim lambda^{k-j} = 0 for 0 < lambda < 1 (lambda = 1/(1+t), t > 0)."""
    t = sp.Symbol("t", positive=True)
    k = sp.Symbol("k", positive=True)
    j = sp.Symbol("j", nonnegative=True)
    yield prove_limit(
        W_LIMIT.name, W_LIMIT.text, (1 / (1 + t)) ** (k - j), k, sp.Integer(0), assumptions="lambda = 1/(1 + t), t > 0"
    )


claim(
    "ch5.uncertainty.crf-limit", **SEC, label="(5.19), CRF", equations=("(5.19)",), kind="remark", form="limit",
    statement="Thus, CRF sees each fixed data point as having successively more uncertainty as the estimation process "
    "progresses. As k -> oo, the covariance associated with each fixed measurement will become infinite, and the weight "
    "of the measurement in the estimate will become negligible.",
    reading="lambda in (0, 1) (lambda = 1 does not forget); the weight is 1/sigma_{k,j}^2 = lambda^{k-j}.",
    hypotheses=(h_lam_open,),
    checks=[
        Fuzzed(
            W_LIMIT,
            st.fixed_dictionaries({"lam": interval(0, 1), "j": st.integers(0, 5).map(Fraction)}),
            examples=lambda c: c.budget.scaled(6, 30, 100),
        ), Computed(check_crf_limit, trust="sympy limit")],
    title="CRF: the artificial uncertainty of a fixed measurement grows without bound.",
)


# ---- the uncertainty of a fixed measurement is revised, non-decreasing under forgetting ----------------------------
r, bn = sp.symbols("r b", real=True)
S_MONO = Statement(
    "sigma-non-decreasing",
    "sigma_{k+1,j}^2 = beta_{k+1} sigma_{k,j}^2 >= sigma_{k,j}^2 when beta_{k+1} >= 1 (r = sigma_{k,j}^2 > 0, b = beta_{k+1})",
    (r, bn),
    (("sigma_{k,j}^2 > 0", rel(r, ">", 0)), ("beta_{k+1} >= 1 (forgetting)", rel(bn, ">=", 1))),
    rel(bn * r, ">=", r),
)


claim(
    "ch5.uncertainty.revised", chapter=5, section="5 (introduction)", label="artificial uncertainty",
    equations=("(5.19)",), kind="remark", form="inequality",
    statement="We will see that the inclusion of any forgetting whatsoever can be regarded as an artificial increase in "
    "the uncertainty associated with past measurements at the current step. Incredibly, this artificial uncertainty will "
    "actually change at each step, and thus the estimator will see a fixed data point as having variable, non-decreasing "
    "measure of uncertainty associated with it as time and the number of measurements increase.",
    reading="'Forgetting' is beta_k >= 1 (chapter 4: the cumulative weight non-decreasing); sigma_{k,j}^2 = rho_k/rho_j "
    "(5.19), so sigma_{k+1,j}^2 = beta_{k+1} sigma_{k,j}^2.",
    checks=[Proved(S_MONO, st.fixed_dictionaries({"r": interval(0, 100), "b": interval(1, 10, lo_closed=True)}))],
    title="The artificial uncertainty of a fixed measurement is non-decreasing in k under forgetting.",
    notes="""z3 proof of b r >= r for b >= 1, r > 0, quick-checked by fuzzing.

    With beta_k < 1 (allowed by Theorem 3) the uncertainty decreases; the statement needs forgetting.""",
)


def _rel_6_15_12(b: Any, inputs: Mapping[str, Any]) -> Measure:
    betas = [fq(v) for v in inputs["betas"]]  # beta_0..beta_15
    rho = rho_seq(betas)
    s15, s12 = rho[15] / rho[6], rho[12] / rho[6]
    return Measure(margin=s15 - s12, test=">0", quantities={"sigma_{15,6}^2": s15, "sigma_{12,6}^2": s12})


R_6_15 = Relation(
    "step-6-at-15-vs-12",
    "there are rates with sigma_{15,6}^2 > sigma_{12,6}^2: the data of step 6 more uncertain at step 15 than at step 12",
    _rel_6_15_12,
    trust="exact rational arithmetic",
)


claim(
    "ch5.uncertainty.step-6", **SEC, label="artificial uncertainty", equations=("(5.19)",), kind="remark",
    form="existence",
    statement="Thus, the data taken at step 6 may be associated with more uncertainty at step 15 than it is at step 12.",
    checks=[Given(R_6_15, {"betas": [1] * 13 + [2, 1, 1]}, "beta_13 = 2, every other beta_k = 1", instance=False)],
    title="The artificial uncertainty of step 6 at steps 12 and 15.",
    notes="One instance, exactly: sigma_{15,6}^2 = 2 > sigma_{12,6}^2 = 1.",
)


_ = (qvec, m)
