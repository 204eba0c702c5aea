"""Chapter 2, section 2.2.2: the Bayesian reading (2.20)-(2.22) of the cost (2.11)-(2.12).

The posterior's dependence on theta is what (2.22) states; normalising factors cancel in
differences, so "f(theta | y) = exp(E(theta)) / N'(y)" is decided exactly as
``log f(theta_a | y) - log f(theta_b | y) = E(theta_a) - E(theta_b)`` for rational points, where
the log-densities of the Gaussian prior and likelihood are rational functions of the inputs.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import qvec
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given, reduction
from theorems.maths import sequences as SQ
from theorems.maths.limits import exact_value
from theorems.thesis.common.problems import Q, guarded, outer, problem, problems, quad, stationarity

SEC = {"chapter": 2, "section": "2.2.2"}


def _loglik(pr: Any, th: flint.fmpq_mat) -> flint.fmpq:
    """sum_i log f_{y_i|theta} up to the constant: -1/2 sum ||y_i - phi_i theta||^2 (2.21), nu_i ~ N(0, I_p)."""
    s = Q(0)
    for i in range(pr.K):
        r = pr.ys[i] - pr.phis[i] * th
        s += (r.transpose() * r)[0, 0]
    return -s / 2


def _E222(pr: Any, th: flint.fmpq_mat) -> flint.fmpq:
    """The exponent of (2.22): -1/2 sum ||y_i - phi_i theta||^2 - 1/2 (theta - theta_0)^T P_0^{-1} (theta - theta_0)."""
    return _loglik(pr, th) - quad(th - pr.theta0, pr.P0inv) / 2


def _logprior(pr: Any, th: flint.fmpq_mat, cov: flint.fmpq_mat) -> flint.fmpq:
    """log density of N(theta_0, cov) up to its constant: -1/2 (theta - theta_0)^T cov^{-1} (theta - theta_0)."""
    return -quad(th - pr.theta0, cov.inv()) / 2


def _posterior(printed_prior: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs)
        ta, tb = qvec(inputs["theta_a"]), qvec(inputs["theta_b"])
        cov = pr.P0inv if printed_prior else pr.P0  # N(theta_0, P_0^{-1}) as printed / N(theta_0, P_0)

        def L(t: flint.fmpq_mat) -> flint.fmpq:
            return _loglik(pr, t) + _logprior(pr, t, cov)

        lhs = L(ta) - L(tb)
        rhs = _E222(pr, ta) - _E222(pr, tb)
        return Measure(
            margin=lhs - rhs, test="==0", quantities={"log-posterior difference": lhs, "(2.22) difference": rhs}
        )

    return fn


def _with_points(base: Any) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(base)
        n = len(d["theta0"])
        d["theta_a"] = draw(SQ.vectors(n))
        d["theta_b"] = draw(SQ.vectors(n))
        return d

    return build()


DATA = _with_points(problems(n=(1, 3), p=(1, 2), length=(1, 5)))
R222 = Relation(
    "2.22-with-prior-P0-inverse",
    "prior N(theta_0, P_0^{-1}) and nu ~ N(0, I): log f(theta_a | y) - log f(theta_b | y) equals the difference of "
    "the exponent of (2.22)",
    _posterior(True),
    trust="exact rational arithmetic (normalising constants cancel)",
)
R222C = Relation(
    "2.22-with-prior-P0",
    "prior N(theta_0, P_0): log f(theta_a | y) - log f(theta_b | y) equals the difference of the exponent of (2.22)",
    _posterior(False),
    trust="exact rational arithmetic (normalising constants cancel)",
)


claim(
    "ch2.bayes.2-22", **SEC, label="(2.22)", equations=("(2.20)", "(2.21)", "(2.22)"), kind="proof step",
    form="identity",
    statement="We assume that theta has the prior density N(theta_0, P_0^{-1}) ... Thus the a posteriori distribution "
    "is f(theta | y_0..y_k) = (1/N'(y_0..y_k)) exp(-1/2 sum_{i=0}^k ||y_i - phi_i theta||^2 - 1/2 (theta - "
    "theta_0)^T P_0^{-1} (theta - theta_0)) (2.22).",
    reading="N(m, S) is the Gaussian with mean m and covariance S (the section calls theta_0 and P_0 the mean and "
    "covariance of the prior two paragraphs earlier); nu_k ~ N(0, 1) read as N(0, I_p) for p >= 2.",
    uses=("ch2.bayes.2-20", "ch2.bayes.2-21"),
    checks=[
        Given(
            R222,
            {"P0": [[2]], "theta0": [0], "phis": [[[1]]], "ys": [[0]], "theta_a": [1], "theta_b": [0]},
            "n = p = 1, P_0 = 2, theta_0 = 0, phi_0 = 1, y_0 = 0, theta = 1 against 0",
            instance=False,
        ),
        Fuzzed(R222, DATA),
    ],
    title="The posterior (2.22) under the prior as printed.",
    notes="""The theta-dependence of log prior + log likelihood against the exponent of (2.22), exactly, at two fuzzed points.

    With covariance P_0^{-1} the prior's exponent is -1/2 (theta - theta_0)^T P_0 (theta - theta_0); (2.22) has P_0^{-1}, which needs the prior N(theta_0, P_0).  The two agree only when P_0 = P_0^{-1}, i.e. P_0 = I.""",
)


claim(
    "ch2.bayes.2-22.corrected", **SEC, label="(2.22)", equations=("(2.20)", "(2.21)", "(2.22)"), kind="proof step",
    form="identity",
    statement="Corrected: with the prior N(theta_0, P_0) (mean theta_0, covariance P_0), the posterior is (2.22).",
    corrects="ch2.bayes.2-22", uses=("ch2.bayes.2-20", "ch2.bayes.2-21"), checks=[Fuzzed(R222C, DATA)],
    title="(2.22) with the prior covariance P_0.",
)


def _map(printed_prior: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs)
        W = pr.P0 if printed_prior else pr.P0inv  # inverse covariance of the prior
        A, bb = W, W * pr.theta0
        for i in range(pr.K):
            A = A + outer(pr.phis[i])
            bb = bb + pr.phis[i].transpose() * pr.ys[i]
        th_map = A.inv() * bb  # the maximiser of log prior + log likelihood

        def J(th: flint.fmpq_mat) -> flint.fmpq:  # (2.11)-(2.12) over the data y_0..y_k
            s = Q(0)
            for i in range(pr.K):
                r = pr.ys[i] - pr.phis[i] * th
                s += (r.transpose() * r)[0, 0]
            return s / 2 + quad(th - pr.theta0, pr.P0inv) / 2

        return Measure(margin=stationarity(J, th_map), test="==0", quantities={"theta_MAP": th_map})

    return fn


DATA_MAP = problems(n=(1, 3), p=(1, 2), length=(1, 5))
R_MAP = Relation(
    "map-is-2.11-minimiser",
    "with the prior N(theta_0, P_0^{-1}) and nu ~ N(0, I), the MAP estimate minimises (2.11)-(2.12)",
    _map(True),
    trust="exact rational arithmetic",
)
R_MAPC = Relation(
    "map-is-2.11-minimiser-corrected",
    "with the prior N(theta_0, P_0), the MAP estimate minimises (2.11)-(2.12)",
    _map(False),
    trust="exact rational arithmetic",
)


claim(
    "ch2.bayes.map", **SEC, label="section 2.2.2", equations=("(2.11)", "(2.12)", "(2.22)"), kind="remark",
    form="identity",
    statement="The RLS cost function with the regularisation (2.12) can be interpreted as a Bayesian maximum a priori "
    "(MAP) estimate [with the prior N(theta_0, P_0^{-1}) and nu_k ~ N(0, 1)]: to maximise the posterior, the argument "
    "of the exponential function should be minimised, which is exactly the minimisation of (2.11)-(2.12).",
    uses=("ch2.bayes.2-22", "ch2.rls.normal-equations"),
    checks=[
        Given(
            R_MAP,
            {"P0": [[2]], "theta0": [1], "phis": [[[1]]], "ys": [[0]]},
            "n = p = 1, P_0 = 2, theta_0 = 1, phi_0 = 1, y_0 = 0",
            instance=False,
        ),
        Fuzzed(R_MAP, DATA_MAP),
    ],
    title="The MAP reading of (2.11)-(2.12) under the model of section 2.2.2.",
    notes="""As printed (prior covariance P_0^{-1}).

    The maximiser of log prior + log likelihood (its normal equations), tested for stationarity of (2.11)-(2.12) as printed; exact.

    The MAP under N(theta_0, P_0^{-1}) is (P_0 + sum phi^T phi)^{-1}(P_0 theta_0 + sum phi^T y), the minimiser of (2.11) with regularisation weight P_0 instead of P_0^{-1}.""",
)


claim(
    "ch2.bayes.map.corrected", **SEC, label="section 2.2.2", equations=("(2.11)", "(2.12)", "(2.22)"),
    kind="remark", form="identity",
    statement="Corrected: with the prior N(theta_0, P_0), the MAP estimate is the minimiser (2.13) of (2.11)-(2.12).",
    corrects="ch2.bayes.map", uses=("ch2.bayes.2-22.corrected", "ch2.rls.normal-equations"),
    checks=[Fuzzed(R_MAPC, DATA_MAP)], title="The MAP reading with the prior covariance P_0.",
)


# ---- (2.20) and (2.21): scalar symbolic checks ----------------------------------------------------------------------
th, y, ph, m0 = sp.symbols("theta y phi theta0", real=True)
s0 = sp.Symbol("s", positive=True)


def _gauss(x: sp.Expr, m: sp.Expr, v: sp.Expr) -> sp.Expr:
    return sp.exp(-((x - m) ** 2) / (2 * v)) / sp.sqrt(2 * sp.pi * v)


LIK = _gauss(y, ph * th, 1)  # (2.21) with nu ~ N(0, 1)
PRIOR = _gauss(th, m0, s0)
V_POST = 1 / (1 / s0 + ph**2)
M_POST = V_POST * (m0 / s0 + ph * y)


A_, B_ = sp.Symbol("A", positive=True), sp.Symbol("B", real=True)
_GAUSS_INTEGRAL: list[sp.Expr] = []


def _gauss_integral() -> sp.Expr:
    """sympy's integral of exp(-A t^2/2 + B t) over the real line (A > 0), computed once."""
    if not _GAUSS_INTEGRAL:
        _GAUSS_INTEGRAL.append(sp.integrate(sp.exp(-A_ * th**2 / 2 + B_ * th), (th, -sp.oo, sp.oo)))
    return _GAUSS_INTEGRAL[0]


def _bayes_log_ratio(vals: Mapping[str, sp.Expr] | None = None) -> sp.Expr:
    """log of (2.20)'s right side over the conjugate Gaussian posterior N(m, v), simplified (0 iff equal).

    The evidence integral of f(y|theta) f(theta) is sympy's Gaussian integral with A, B the
    coefficients of the exponent's quadratic polynomial in theta (computed by sympy)."""
    sub = {} if not vals else {m0: vals["theta0"], s0: vals["s"], ph: vals["phi"], y: vals["y"]}
    lik, prior = LIK.subs(sub), PRIOR.subs(sub)
    expo = sp.expand((-((y - ph * th) ** 2) / 2 - (th - m0) ** 2 / (2 * s0)).subs(sub))
    a2, a1, a0 = sp.Poly(expo, th).all_coeffs()
    evidence = sp.exp(a0) / (2 * sp.pi * sp.sqrt(s0.subs(sub))) * _gauss_integral().subs({A_: -2 * a2, B_: a1})
    post = _gauss(th, M_POST.subs(sub), V_POST.subs(sub))
    return sp.simplify(sp.expand_log(sp.log(lik * prior) - sp.log(evidence) - sp.log(post), force=True))


def _bayes_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    vals = {k: exact_value(v) for k, v in inputs.items()}
    if vals["phi"] * vals["y"] + vals["theta0"] / vals["s"] == 0:
        return Measure(outside="B = phi y + theta_0/s != 0 (sympy's closed form of the integral divides by B)")
    lr = _bayes_log_ratio(vals)
    return Measure(margin=flint.fmpq(0 if lr == 0 else 1), test="==0", quantities={"log ratio": sp.sstr(lr)[:200]})


R220 = Relation(
    "2.20-scalar-gaussian",
    "n = p = 1, one datum: (2.20) f(y|theta) f(theta) / integral f(y|theta) f(theta) dtheta equals the Gaussian "
    "N(v (theta0/s + phi y), v), 1/v = 1/s + phi^2 (sympy integral, exact)",
    _bayes_rel,
    trust=f"sympy {sp.__version__} integrate and simplify",
)
B_IN = st.fixed_dictionaries(
    {
        "theta0": st.sampled_from([Fraction(0), Fraction(1), Fraction(-3, 2)]),
        "s": st.sampled_from([Fraction(1), Fraction(1, 4), Fraction(9)]),
        "phi": st.sampled_from([Fraction(0), Fraction(1), Fraction(2), Fraction(-1, 3)]),
        "y": st.sampled_from([Fraction(0), Fraction(1), Fraction(5, 2)]),
    }
)


def check_2_20(ctx: Any) -> Any:
    """The scalar Gaussian case: sympy computes the evidence integral and shows the ratio is the conjugate posterior density (symbolic in theta, y, phi, theta_0, s), quick-checked on rational instances."""
    import time

    from theorems.engine.evidence import Evidence

    yield fuzz(ctx, R220, B_IN, statement=R220.name, examples=ctx.budget.scaled(4, 12, 40))
    t0 = time.perf_counter()
    lr = _bayes_log_ratio()
    ev = Evidence(
        "symbolic",
        "holds" if lr == 0 else "inconclusive",
        f"{R220.text}: log of the ratio simplifies to {sp.sstr(lr)[:100]} (symbolic theta, y, phi, theta_0, s)",
        scope="universal",
        trusts=(f"sympy {sp.__version__} integrate, expand_log, simplify",),
        statement=R220.name,
        elapsed=time.perf_counter() - t0,
    )
    yield reduction(ev, "the scalar Gaussian case of Bayes' theorem")


claim(
    "ch2.bayes.2-20", **SEC, label="(2.20)", equations=("(2.20)",), kind="proof step", form="identity",
    statement="From Bayes theorem and the law of total probability, f_{theta|y_0..y_k} = f_{y|theta} f_theta / "
    "integral f_{y|theta} f_theta dtheta (2.20).",
    relations=[R220], checks=[Computed(check_2_20, trust="sympy integrate/simplify")],
    title="(2.20): Bayes' theorem for densities.",
)


Z = sp.integrate(sp.exp(-((y - ph * th) ** 2) / 2), (y, -sp.oo, sp.oo))


def _norm_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    vals = {k: exact_value(v) for k, v in inputs.items()}
    z = sp.integrate(sp.exp(-((y - vals["phi"] * vals["theta"]) ** 2) / 2), (y, -sp.oo, sp.oo))
    ok = sp.simplify(z - sp.sqrt(2 * sp.pi)) == 0
    return Measure(margin=flint.fmpq(0 if ok else 1), test="==0", quantities={"integral": sp.sstr(z)})


R221 = Relation(
    "2.21-normaliser",
    "integral exp(-||y - phi theta||^2 / 2) dy = sqrt(2 pi) for every theta: N in (2.21) does not depend on theta",
    _norm_rel,
    trust=f"sympy {sp.__version__} integrate",
)


def check_2_21(ctx: Any) -> Any:
    """sympy: the integral of the exponential over y is sqrt(2 pi) whatever phi theta is; quick-checked on rational instances."""
    yield fuzz(
        ctx,
        R221,
        st.fixed_dictionaries({"phi": S.interval(-3, 3), "theta": S.interval(-3, 3)}),
        statement=R221.name,
        examples=ctx.budget.scaled(4, 12, 40),
    )
    from theorems.engine.evidence import Evidence

    ok = sp.simplify(Z - sp.sqrt(2 * sp.pi)) == 0
    ev = Evidence(
        "symbolic",
        "holds" if ok else "inconclusive",
        f"{R221.text}: sympy gives {sp.sstr(Z)} for symbolic phi, theta",
        scope="universal",
        trusts=(f"sympy {sp.__version__} integrate",),
        statement=R221.name,
    )
    yield reduction(ev, "one output; p outputs factor into p such integrals, N = (2 pi)^(p/2)")


claim(
    "ch2.bayes.2-21", **SEC, label="(2.21)", equations=("(2.9)", "(2.21)"), kind="proof step", form="identity",
    statement="Since y_k - phi_k theta = nu_k ~ N(0, 1), f_{y_k|theta}(y_k, theta) = (1/N) exp(-1/2 ||y_k - phi_k "
    "theta||^2) (2.21), where N is a normalisation factor.",
    reading="For p >= 2, nu_k ~ N(0, I_p); N is (2 pi)^(p/2), independent of theta.", relations=[R221],
    checks=[Computed(check_2_21, trust="sympy integrate")],
    title="(2.21): the Gaussian likelihood and its theta-free normaliser.",
)
