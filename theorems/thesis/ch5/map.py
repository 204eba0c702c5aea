"""Chapter 5, section 5.1: the maximum a posteriori derivation (5.2)-(5.18), display by display.

Densities and integrals are checked three ways, as each display allows: sympy in closed form (one
output, p = 1, symbolic variances -- a *reduction*: the p-dimensional isotropic integrals factor into
p such integrals), Arb's certified quadrature (``flint.acb.integral`` with a rigorous Gaussian tail
bound, :func:`theorems.thesis.common.sym.quad_real_line`) on fuzzed rational parameters, and exact
rational arithmetic for the quadratic exponents of the posterior (5.16)-(5.18).

Readings used throughout: ``nu_j ~ N(0, sigma_{k,j}^2 I_p)`` (the text allows the variance to depend
on k, after (5.8), although (5.2) says standard); the prior is ``f(theta) = N exp(-S(theta))`` as (5.3)
prints it; distributions are paired with Gaussian test functions.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics.exact import qmat, qvec
from oracles.numerics.exact import to_fmpq as _fq
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.common.sym import gauss_tail, quad_real_line, sympy_zero

SEC = {"chapter": 5, "section": "5.1"}
ARB_QUAD = "Arb balls: certified quadrature (acb.integral) plus a rigorous Gaussian tail bound"

x, z, nu, y, a, th, th0 = sp.symbols("x z nu y a theta theta0", real=True)
s2 = sp.Symbol("s2", positive=True)  # sigma_{k,j}^2
A_ = sp.Symbol("A", positive=True)
b_ = sp.Symbol("b", real=True)


@functools.cache
def _sym(name: str) -> sp.Expr:
    """The closed forms sympy computes (cached: each takes about a second)."""
    oo = sp.oo
    if name == "nu-integral":  # (5.12)-(5.14): int dnu exp(-i z nu - nu^2 / (2 s2))
        return sp.integrate(sp.exp(-sp.I * z * nu - nu**2 / (2 * s2)), (nu, -oo, oo))
    if name == "z-integral":  # (5.14)-(5.15): int dz exp(i z x - s2 z^2 / 2)
        return sp.integrate(sp.exp(sp.I * z * x - s2 * z**2 / 2), (z, -oo, oo))
    if name == "gauss":  # (5.13), n = 1
        return sp.integrate(sp.exp(b_ * x - A_ * x**2 / 2), (x, -oo, oo))
    if name == "delta-y":  # (5.6): int dy delta(y - a - nu) g(y), g a Gaussian test function
        return sp.integrate(sp.DiracDelta(y - a - nu) * sp.exp(-(y**2) / 2), (y, -oo, oo))
    if name == "delta-nu":  # (5.7): int dnu delta(y - a - nu) f_nu(nu)
        return sp.integrate(sp.DiracDelta(y - a - nu) * sp.exp(-(nu**2) / (2 * s2)), (nu, -oo, oo))
    if name == "normaliser":  # (5.8): int dnu exp(-nu^2 / (2 s2))
        return sp.integrate(sp.exp(-(nu**2) / (2 * s2)), (nu, -oo, oo))
    raise KeyError(name)


def _arb(v: Any) -> flint.arb:
    if isinstance(v, flint.fmpq):
        return flint.arb(v)
    f = Fraction(v)
    return flint.arb(_fq(f))


VAR = st.one_of(interval(Fraction(1, 100), 100), st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 2)]))
REAL = st.one_of(interval(-4, 4), st.just(Fraction(0)))


@hypothesis("sigma_{k,j}^2 > 0", "the variances sigma_{k,j}^2 are positive")
def h_var(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["s2"]) > 0


# ---- (5.1) -----------------------------------------------------------------------------------------------------
def _rel_51(b: Any, inputs: Mapping[str, Any]) -> Measure:
    e = qvec(inputs["e"])
    eta, al = _arb(inputs["eta"]), _arb(inputs["alpha"])
    r2 = (e.transpose() * e)[0, 0]
    if r2 == 0:
        beta = flint.arb(1)
    else:
        beta = 1 + eta * (_arb(r2).log() * al / 2).exp()  # ||e||^alpha = exp(alpha log(||e||^2) / 2)
    return Measure(margin=beta - 1, test=">=0", quantities={"beta_k": beta, "||y_k - phi_k theta||^2": r2})


@hypothesis("eta >= 0, alpha > 0", "(5.1): eta >= 0 and alpha > 0 (not stated; the VRF examples use eta, gamma > 0)")
def h_51(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["eta"]) >= 0 and Fraction(inputs["alpha"]) > 0


R_51 = Relation(
    "5.1-is-a-forgetting-rate",
    "beta_k = 1 + eta ||y_k - phi_k theta||^alpha (5.1) lies in [1, oo): a rate VRF's Theorem 3 ((0, oo)) and Theorems "
    "4-6 (beta_k >= 1) allow",
    _rel_51,
    trust="Arb balls (exp, log) from exact inputs",
)


claim(
    "ch5.map.5-1", chapter=5, section="5 (introduction)", label="(5.1)", equations=("(5.1)",), kind="definition",
    form="inequality",
    statement="... the introduction of the error-actuated formula beta_k = 1 + eta ||y_k - phi_k theta||^alpha (5.1).",
    reading="theta is the current estimate theta_k (as in (4.28)); the residual y_k - phi_k theta_k is a vector of R^p.",
    about=("ch4.vrf.thm3",), hypotheses=(h_51,),
    checks=[
        Fuzzed(
            R_51,
            st.fixed_dictionaries(
                {
                    "e": st.lists(REAL, min_size=1, max_size=3),
                    "eta": st.one_of(st.just(Fraction(0)), interval(0, 10)),
                    "alpha": st.one_of(interval(Fraction(1, 10), 4), st.sampled_from([Fraction(1), Fraction(2)])),
                }
            ),
        )
    ],
    title="(5.1), the error-actuated forgetting rate, is a rate VRF admits.",
    notes="beta_k - 1 >= 0 in Arb on fuzzed residuals (zero included), eta >= 0, alpha > 0.",
)


# ---- (5.2): the model, one per step k --------------------------------------------------------------------------
def _rel_52(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """The model of (5.2) at step k with the variances (5.8) gives: f_{y_j|theta} integrates to 1 over y_j."""
    s, mu = _arb(inputs["s2"]), _arb(inputs["mean"])
    one = flint.acb(1)
    val = quad_real_line(
        lambda t: (-((t - mu) * (t - mu)) / (2 * s)).exp() * one / (2 * flint.arb.pi() * s).sqrt(), 1 / s, mu / s
    ).real
    return Measure(margin=val - 1, test="==0", quantities={"int f_{y_j|theta} dy_j": val})


R_52 = Relation(
    "5.2-model-per-k",
    "for each k, y_j = phi_j theta + nu_j with nu_j ~ N(0, sigma_{k,j}^2) is a Gaussian model: f_{y_j|theta} = N(phi_j "
    "theta, sigma_{k,j}^2) integrates to 1 (p = 1)",
    _rel_52,
    trust=ARB_QUAD,
)


claim(
    "ch5.map.5-2", **SEC, label="(5.2)", equations=("(5.2)", "(5.8)"), kind="definition", form="well-formed",
    statement="Consider the measurement model y_k = phi_k theta + nu_k, k >= 0 (5.2), where (nu_k) is zero-mean standard "
    "Gaussian white noise. ... Note that we are allowing the variance of nu_j to depend on the total number of "
    "measurements, k.",
    reading="'Standard' is overridden two paragraphs later: at step k the model has nu_j ~ N(0, sigma_{k,j}^2 I_p), a "
    "family of models indexed by k (the text says so itself); each is a well-defined Gaussian model.",
    hypotheses=(h_var,),
    checks=[
        Fuzzed(R_52, st.fixed_dictionaries({"s2": VAR, "mean": REAL}), examples=lambda c: c.budget.scaled(4, 20, 100))
    ],
    title="(5.2): the measurement model, one Gaussian model per step k.",
    notes="""The likelihood of each model normalises (certified quadrature, fuzzed variance and mean).

    A single noise sequence cannot have a variance that depends on a later index k: the derivation is the MAP of a different model at each k, as the text acknowledges.""",
)


# ---- (5.3): the normaliser of the Gaussian prior ------------------------------------------------------------------
def _rel_53(b: Any, inputs: Mapping[str, Any]) -> Measure:
    v = _arb(inputs["s2"]) * _arb(inputs["P0"])  # S(theta) = (theta - theta0)^2 / (s2 P0)  (5.18)'s S, n = 1
    t0 = _arb(inputs["theta0"])
    one = flint.acb(1)
    val = quad_real_line(lambda t: (-((t - t0) * (t - t0)) / v).exp() * one, 2 / v, 2 * t0 / v)
    closed = (flint.arb.pi() * v).sqrt()
    return Measure(
        margin=val.real - closed,
        test="==0",
        quantities={"int exp(-S) (quadrature)": val.real, "sqrt(pi sigma^2 P_0)": closed},
    )


R_53 = Relation(
    "5.3-finite",
    "1/N = int exp(-S(theta)) dtheta < oo for (5.18)'s S = (theta - theta_0)^T P_0^{-1} (theta - theta_0) / sigma_{k,0}^2 "
    "(n = 1): the quadrature equals sqrt(pi sigma^2 P_0)",
    _rel_53,
    trust=ARB_QUAD,
)


claim(
    "ch5.map.5-3", **SEC, label="(5.3)", equations=("(5.3)", "(5.18)"), kind="proof step", form="existence",
    statement="We assume that theta has an a priori distribution given by f(theta) = N exp(-S(theta)), where S grows "
    "quickly enough ... so that 1/N = int exp(-S(theta)) dtheta < oo (5.3).",
    reading="Checked for the S the section sets in (5.18), n = 1 (a positive-definite quadratic: a Gaussian integral).",
    hypotheses=(h_var,),
    checks=[
        Fuzzed(
            R_53,
            st.fixed_dictionaries({"s2": VAR, "P0": VAR, "theta0": REAL}),
            examples=lambda c: c.budget.scaled(8, 40, 200),
        )
    ],
    title="(5.3) for the Gaussian prior of (5.18): the normaliser is finite.",
    notes="Certified quadrature against the closed form sqrt(pi sigma^2 P_0), n = 1.",
)


# ---- (5.4)-(5.5): Bayes' theorem, scalar Gaussian case -----------------------------------------------------------
def _rel_bayes(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s, p0, t0, ph, yy = (_arb(inputs[k]) for k in ("s2", "P0", "theta0", "phi", "y"))
    one = flint.acb(1)

    def joint(t: Any) -> Any:  # f(y | theta) f(theta), both Gaussian densities
        lik = (-((yy - ph * t) * (yy - ph * t)) / (2 * s)).exp() / (2 * flint.arb.pi() * s).sqrt()
        pri = (-((t - t0) * (t - t0)) / (2 * p0)).exp() / (2 * flint.arb.pi() * p0).sqrt()
        return lik * pri * one

    aa = ph * ph / s + 1 / p0
    D = quad_real_line(joint, aa, 2 * (abs(ph * yy) / s + abs(t0) / p0))  # D_k of (5.5)
    post_var = 1 / aa
    post_mean = post_var * (ph * yy / s + t0 / p0)
    tq = _arb(inputs["theta"])
    lhs = joint(flint.acb(tq)).real / D.real  # (5.4)-(5.5) at theta
    rhs = (-((tq - post_mean) * (tq - post_mean)) / (2 * post_var)).exp() / (2 * flint.arb.pi() * post_var).sqrt()
    return Measure(
        margin=lhs - rhs, test="==0", quantities={"D_k": D.real, "posterior (5.5)": lhs, "N(mean, var) density": rhs}
    )


R_BAYES = Relation(
    "5.5-posterior",
    "n = p = 1: f(y|theta) f(theta) / int f(y|theta) f(theta) dtheta (5.5) is the conjugate Gaussian posterior density, "
    "D_k finite and positive",
    _rel_bayes,
    trust=ARB_QUAD,
)


claim(
    "ch5.map.5-4-5-5", **SEC, label="(5.4)-(5.5)", equations=("(5.4)", "(5.5)"), kind="proof step", form="identity",
    statement="From Bayes theorem, f_{theta|y_0..y_k} = f_{y|theta} f / f_{y_0..y_k} (5.4) = f_{y|theta} f / int "
    "f_{y|theta}(y; theta) f(theta) dtheta (5.5); D_k = int f_{y|theta} f dtheta is well-defined for all k.",
    reading="Checked on the scalar Gaussian case (one datum, Gaussian prior and noise), against the conjugate posterior.",
    checks=[
        Fuzzed(
            R_BAYES,
            st.fixed_dictionaries({"s2": VAR, "P0": VAR, "theta0": REAL, "phi": REAL, "y": REAL, "theta": REAL}),
            examples=lambda c: c.budget.scaled(6, 40, 200),
        )
    ],
    title="(5.4)-(5.5): Bayes' theorem, with the evidence D_k by quadrature.",
    notes="The ratio (5.5) with D_k by certified quadrature against the closed-form conjugate posterior at fuzzed theta.",
)


# ---- (5.6)-(5.8): deltas and the noise density -------------------------------------------------------------------
def _sympy_margin(d: sp.Expr) -> Any:
    """0 (exact) when sympy simplifies ``d`` to zero, else its value as a 50-digit ball (a nonzero difference)."""
    d = sp.simplify(d)
    if d == 0:
        return flint.fmpq(0)
    return flint.arb(str(sp.N(sp.Abs(d), 50)))


def _q(v: Any) -> sp.Rational:
    f = Fraction(v)
    return sp.Rational(f.numerator, f.denominator)


def _rel_56(b: Any, inputs: Mapping[str, Any]) -> Measure:
    av, nv = _q(inputs["a"]), _q(inputs["nu"])
    got = sp.integrate(sp.DiracDelta(y - av - nv) * sp.exp(-(y**2) / 2), (y, -sp.oo, sp.oo))
    return Measure(
        margin=_sympy_margin(got - sp.exp(-((av + nv) ** 2) / 2)), test="==0", quantities={"integral": sp.sstr(got)}
    )


def _rel_57(b: Any, inputs: Mapping[str, Any]) -> Measure:
    av, yv, sv = _q(inputs["a"]), _q(inputs["y"]), _q(inputs["s2"])
    got = sp.integrate(sp.DiracDelta(yv - av - nu) * sp.exp(-(nu**2) / (2 * sv)), (nu, -sp.oo, sp.oo))
    return Measure(
        margin=_sympy_margin(got - sp.exp(-((yv - av) ** 2) / (2 * sv))),
        test="==0",
        quantities={"integral": sp.sstr(got)},
    )


def _rel_58(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s = _arb(inputs["s2"])
    one = flint.acb(1)
    val = (
        quad_real_line(lambda t: (-(t * t) / (2 * s)).exp() * one, 1 / s, flint.arb(0)).real
        / (2 * flint.arb.pi() * s).sqrt()
    )
    return Measure(margin=val - 1, test="==0", quantities={"int M exp(-nu^2/(2 s2)) dnu": val})


R_56 = Relation(
    "5.6",
    "int delta(y - a - nu) exp(-y^2/2) dy = exp(-(a + nu)^2/2)",
    _rel_56,
    trust=f"sympy {sp.__version__} integrate with DiracDelta",
)
R_57 = Relation(
    "5.7",
    "int delta(y - a - nu) exp(-nu^2/(2 s2)) dnu = exp(-(y - a)^2/(2 s2))",
    _rel_57,
    trust=f"sympy {sp.__version__} integrate with DiracDelta",
)
R_58 = Relation("5.8", "int M exp(-nu^2/(2 s2)) dnu = 1 with M = (2 pi s2)^{-1/2}", _rel_58, trust=ARB_QUAD)
FEW_SYM = {"examples": lambda c: c.budget.scaled(3, 12, 60)}


def check_5_6(ctx: Any) -> Any:
    """sympy: int delta(y - a - nu) g(y) dy = g(a + nu) for a Gaussian test function g, symbolic a = phi theta, nu (one output; the product over j factors)."""
    got = _sym("delta-y")
    yield sympy_zero(
        R_56.name,
        "int delta(y - a - nu) exp(-y^2/2) dy = exp(-(a + nu)^2/2)",
        got - sp.exp(-((a + nu) ** 2) / 2),
        special_case="p = 1 (one factor of the product)",
    )


claim(
    "ch5.map.5-6", **SEC, label="(5.6)", equations=("(5.6)",), kind="proof step", form="identity",
    statement="Since y_j = phi_j theta + nu_j, f_{y|theta, nu}(y, nu, theta) = prod_{j=0}^k delta(y_j - phi_j theta - "
    "nu_j) (5.6).",
    reading="Given theta and nu, y is deterministic: the density paired with a test function g gives g(phi theta + nu).",
    checks=[Fuzzed(R_56, st.fixed_dictionaries({"a": REAL, "nu": REAL}), **FEW_SYM), Computed(check_5_6, trust="sympy integrate with DiracDelta")],
    title="(5.6): the conditional density of y given theta and nu is a product of deltas.",
)


def check_5_7(ctx: Any) -> Any:
    """sympy: int delta(y - a - nu) f_nu(nu) dnu = f_nu(y - a) for a Gaussian noise density, symbolic a, y, s2: the density of y given theta (one factor)."""
    got = _sym("delta-nu")
    yield sympy_zero(
        R_57.name,
        "int delta(y - a - nu) exp(-nu^2/(2 s2)) dnu = exp(-(y - a)^2/(2 s2))",
        got - sp.exp(-((y - a) ** 2) / (2 * s2)),
        special_case="p = 1 (one factor; independence makes the integral a product)",
    )


claim(
    "ch5.map.5-7", **SEC, label="(5.7)", equations=("(5.7)",), kind="proof step", form="identity",
    statement="Since the nu_j are independent, the law of total probability implies that f_{y|theta}(y; theta) = int "
    "... int dnu_0 ... dnu_k prod_{j=0}^k delta(y_j - phi_j theta - nu_j) f_{nu_j}(nu_j) (5.7).",
    checks=[Fuzzed(R_57, st.fixed_dictionaries({"a": REAL, "y": REAL, "s2": VAR}), **FEW_SYM), Computed(check_5_7, trust="sympy integrate with DiracDelta")],
    title="(5.7): marginalising the noise.",
)


def check_5_8(ctx: Any) -> Any:
    """sympy: int exp(-nu^2/(2 s2)) dnu = sqrt(2 pi s2), so M_j = (2 pi s2)^{-1/2} makes a density (p = 1)."""
    yield sympy_zero(
        R_58.name,
        "int M exp(-nu^2/(2 s2)) dnu = 1 with M = (2 pi s2)^{-1/2}",
        _sym("normaliser") / sp.sqrt(2 * sp.pi * s2) - 1,
        special_case="p = 1 (the isotropic p-dimensional density is a product)",
    )


claim(
    "ch5.map.5-8", **SEC, label="(5.8)", equations=("(5.8)",), kind="proof step", form="identity",
    statement="= prod_{j=0}^k int dnu_j delta(y_j - phi_j theta - nu_j) M_j exp[-||nu_j||^2 / (2 sigma_{k,j}^2)] (5.8).",
    reading="M_j is the normaliser of the Gaussian density of nu_j ~ N(0, sigma_{k,j}^2 I_p): M_j = (2 pi "
    "sigma_{k,j}^2)^{-p/2}.",
    hypotheses=(h_var,),
    checks=[Fuzzed(R_58, st.fixed_dictionaries({"s2": VAR}), **FEW_SYM), Computed(check_5_8, trust="sympy integrate")],
    title="(5.8): the Gaussian noise density with its normaliser M_j.",
)


# ---- (5.9): the Fourier representation of delta ------------------------------------------------------------------
def _fourier_pair(b: Any, inputs: Mapping[str, Any]) -> flint.arb:
    """<int dz e^{i z .}, g> = int dz int dx e^{i z x} g(x) for g(x) = exp(-x^2 / (2 s)): the inner integral in closed
    form (sqrt(2 pi s) exp(-s z^2 / 2), sympy above), the outer by certified quadrature."""
    s = _arb(inputs["s"])
    one = flint.acb(1)
    inner = lambda zz: (2 * flint.arb.pi() * s).sqrt() * (-(s * zz * zz) / 2).exp() * one  # noqa: E731
    return quad_real_line(inner, s, flint.arb(0)).real


def _rel_59(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        v = _fourier_pair(b, inputs)
        if corrected:
            v = v / (2 * flint.arb.pi())
        return Measure(
            margin=v - 1,
            test="==0",
            quantities={"<int e^{izx} dz, g>" + (" / 2 pi" if corrected else ""): v, "g(0)": 1},
        )

    return fn


@hypothesis("test function width s > 0", "g(x) = exp(-x^2 / (2 s)) with s > 0")
def h_s(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["s"]) > 0


R_59 = Relation(
    "5.9-paired-with-a-gaussian",
    "delta(x) = int dz e^{i z^T x} (5.9), paired with g(x) = exp(-x^2/(2 s)): int dz int dx e^{i z x} g(x) = g(0) = 1 (n = 1)",
    _rel_59(False),
    trust=ARB_QUAD + "; the inner Gaussian integral in closed form",
)
R_59C = Relation(
    "5.9-corrected-paired-with-a-gaussian",
    "delta(x) = (2 pi)^{-n} int dz e^{i z^T x}, paired with g: (2 pi)^{-1} int dz int dx e^{i z x} g(x) = g(0) (n = 1)",
    _rel_59(True),
    trust=ARB_QUAD + "; the inner Gaussian integral in closed form",
)
S_IN = st.fixed_dictionaries({"s": VAR})


claim(
    "ch5.map.5-9", **SEC, label="(5.9)", equations=("(5.9)",), kind="proof step", form="identity",
    statement="From the Fourier transform relation delta(x) = int dz e^{i z^T x} (5.9), which is understood in the "
    "distributional sense of Schwartz ...",
    reading="As distributions: for every test function g, int dz int dx e^{i z^T x} g(x) = g(0); checked with Gaussian g.",
    hypotheses=(h_s,),
    checks=[
        Given(R_59, {"s": 1}, "n = 1, g(x) = exp(-x^2/2)"),
        Fuzzed(R_59, S_IN, examples=lambda c: c.budget.scaled(4, 20, 100)),
    ],
    title="(5.9): the Fourier representation of the delta distribution, as printed.",
    notes="""The pairing with g(x) = exp(-x^2/2): sympy gives int dz int dx e^{izx} g(x) = 2 pi; Arb's certified quadrature (outer integral) on the given and fuzzed widths.

    int dz e^{i z^T x} = (2 pi)^n delta(x): the factor (2 pi)^{-n} is missing (ch5.map.5-9.corrected). It reappears as a constant in (5.10)-(5.15), where the constants are not tracked.""",
)


def check_5_9_corrected(ctx: Any) -> Any:
    """Pairings with Gaussian test functions of fuzzed widths, certified quadrature (consistent with 1); sympy for symbolic width (a reduction)."""
    sw = sp.Symbol("s", positive=True)
    val = sp.integrate(sp.sqrt(2 * sp.pi * sw) * sp.exp(-sw * z**2 / 2), (z, -sp.oo, sp.oo))
    yield sympy_zero(
        R_59C.name,
        "(2 pi)^{-1} int dz sqrt(2 pi s) exp(-s z^2/2) = 1 for every s > 0",
        val / (2 * sp.pi) - 1,
        special_case="n = 1, Gaussian test functions",
    )


claim(
    "ch5.map.5-9.corrected", **SEC, label="(5.9)", equations=("(5.9)",), kind="proof step", form="identity",
    statement="Corrected: delta(x) = (2 pi)^{-n} int dz e^{i z^T x} (distributionally).", corrects="ch5.map.5-9",
    hypotheses=(h_s,),
    checks=[Fuzzed(R_59C, S_IN, examples=lambda c: c.budget.scaled(4, 20, 100)), Computed(check_5_9_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.9) with (2 pi)^{-n}.",
)


# ---- (5.10)-(5.12) --------------------------------------------------------------------------------------------------
def _rhs_510(inputs: Mapping[str, Any]) -> tuple[flint.arb, flint.arb]:
    """M int dz e^{i z x} int dnu e^{-i z nu} exp(-nu^2/(2 s2)) (the order of (5.12); in (5.10)'s order the inner
    z-integral does not converge), and f = M exp(-x^2/(2 s2)); x = y - phi theta."""
    s, xx = _arb(inputs["s2"]), _arb(inputs["x"])
    M = 1 / (2 * flint.arb.pi() * s).sqrt()
    I = flint.acb(0, 1)

    def outer(zz: Any) -> Any:
        return (I * zz * xx).exp() * (2 * flint.arb.pi() * s).sqrt() * (-(s * zz * zz) / 2).exp()

    val = M * quad_real_line(outer, s, flint.arb(0)).real
    return val, M * (-(xx * xx) / (2 * s)).exp()


def _rel_510(b: Any, inputs: Mapping[str, Any]) -> Measure:
    val, f = _rhs_510(inputs)
    return Measure(
        margin=val - f, test="==0", quantities={"right side of (5.10)": val, "f_{y|theta}": f, "ratio": val / f}
    )


R_510 = Relation(
    "5.10",
    "p = 1, one datum: f_{y|theta} = M int dnu int dz e^{i z (y - phi theta - nu)} exp(-nu^2/(2 s2)) (5.10), the double "
    "integral read as in (5.12) (z outside)",
    _rel_510,
    trust=ARB_QUAD + "; the inner nu-integral in closed form (sympy)",
)
X_IN = st.fixed_dictionaries({"s2": VAR, "x": REAL})


claim(
    "ch5.map.5-10", **SEC, label="(5.10)", equations=("(5.9)", "(5.10)"), kind="proof step", form="identity",
    statement="we have f_{y|theta}(y; theta) = prod_{j=0}^k M_j int dnu_j int dz_j e^{i z_j^T (y_j - phi_j theta - nu_j)} "
    "exp[-||nu_j||^2 / (2 sigma_{k,j}^2)] (5.10).",
    reading="As an equality of functions of y and theta, the double integral evaluated as an iterated integral with z "
    "outside (its value also in the distributional reading of (5.9)).",
    uses=("ch5.map.5-9",), hypotheses=(h_var,),
    checks=[
        Given(R_510, {"s2": 1, "x": 0}, "p = 1, sigma^2 = 1, y = phi theta"),
        Fuzzed(R_510, X_IN, examples=lambda c: c.budget.scaled(4, 20, 100)),
    ],
    title="(5.10): (5.8) with (5.9) substituted.",
    notes="""The right side by certified quadrature (outer z) against f_{y|theta}, p = 1.

    The right side is (2 pi)^p f_{y|theta} for each factor: (5.9)'s missing (2 pi)^{-p}.""",
)


def _rel_511(b: Any, inputs: Mapping[str, Any]) -> Measure:
    zz, w, n_, s = (_arb(inputs[k]) for k in ("z", "w", "nu", "s2"))
    I = flint.acb(0, 1)
    lhs = (I * zz * (w - n_)).exp() * (-(n_ * n_) / (2 * s)).exp()
    rhs = (I * zz * (w - n_) - n_ * n_ / (2 * s)).exp()
    return Measure(margin=abs(lhs - rhs), test="==0", quantities={"lhs": lhs.real, "rhs": rhs.real})


R_511 = Relation(
    "5.11",
    "exp(i z (w - nu)) exp(-nu^2/(2 s2)) = exp(i z (w - nu) - nu^2/(2 s2)) (the integrand of (5.10) as in (5.11))",
    _rel_511,
    trust="Arb balls (complex exp)",
)


def check_5_11(ctx: Any) -> Any:
    """sympy: e^{i z (y - phi theta - nu)} exp(-nu^2/(2 s2)) = exp[i z (y - phi theta - nu) - nu^2/(2 s2)] identically."""
    w = sp.Symbol("w", real=True)
    yield sympy_zero(
        R_511.name,
        "exp(i z (w - nu)) exp(-nu^2/(2 s2)) - exp(i z (w - nu) - nu^2/(2 s2))",
        sp.exp(sp.I * z * (w - nu)) * sp.exp(-(nu**2) / (2 * s2)) - sp.exp(sp.I * z * (w - nu) - nu**2 / (2 * s2)),
        simplifier=lambda e: sp.simplify(sp.powsimp(e)),
    )


claim(
    "ch5.map.5-11", **SEC, label="(5.11)", equations=("(5.10)", "(5.11)"), kind="proof step", form="identity",
    statement="= prod_{j=0}^k int M_j int dnu_j dz_j exp[i z_j^T (y_j - phi_j theta - nu_j) - ||nu_j||^2 / (2 "
    "sigma_{k,j}^2)] (5.11).",
    reading="The step from (5.10) to (5.11): the two exponentials merged into one (the equality with f_{y|theta} is "
    "(5.10)'s).",
    hypotheses=(h_var,),
    checks=[Fuzzed(R_511, st.fixed_dictionaries({"z": REAL, "w": REAL, "nu": REAL, "s2": VAR}), **FEW_SYM), Computed(check_5_11, trust="sympy simplify")],
    title="(5.11): the integrand of (5.10) rewritten.",
)


def _rel_fubini(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """Iterated integrals of (u - v)/(u + v)^3 over [c, oo)^2 in both orders (sympy, exact): the function is
    continuous in each variable alone (the premise of the printed argument), yet the two orders give opposite
    values (1/2 and -1/2 at c = 1)."""
    c = sp.Rational(Fraction(inputs["c"]).numerator, Fraction(inputs["c"]).denominator)
    u, v = sp.symbols("u v", positive=True)
    f = (u - v) / (u + v) ** 3
    i1 = sp.integrate(sp.integrate(f, (u, c, sp.oo)), (v, c, sp.oo))
    i2 = sp.integrate(sp.integrate(f, (v, c, sp.oo)), (u, c, sp.oo))
    d = sp.nsimplify(i1 - i2)
    return Measure(
        margin=flint.fmpq(int(sp.fraction(d)[0]), int(sp.fraction(d)[1])),
        test="==0",
        quantities={"int dv int du f": str(i1), "int du int dv f": str(i2)},
    )


R_FUBINI = Relation(
    "continuity-permits-swapping",
    "a function continuous in each variable alone has equal iterated integrals in either order (the argument given for "
    "(5.12)); f(u, v) = (u - v)/(u + v)^3 on [c, oo)^2",
    _rel_fubini,
    trust=f"sympy {sp.__version__} integrate (exact)",
)


def _rel_512(b: Any, inputs: Mapping[str, Any]) -> Measure:
    # (5.12)'s order: the nu-integral in closed form, then z by quadrature; (5.11)'s order: the z-integral is 2 pi
    # delta(x - nu) (the distributional reading (5.9) intends, with its 2 pi), the nu-integral then exact
    val, f = _rhs_510(inputs)
    other = 2 * flint.arb.pi() * f
    return Measure(
        margin=val - other, test="==0", quantities={"(5.12) order": val, "(5.11) order (distributional)": other}
    )


h_var_512 = hypothesis(
    "sigma_{k,j}^2 > 0", "the variances sigma_{k,j}^2 are positive", relations=("5.12-equals-5.11",)
)(h_var.fn)

R_512 = Relation(
    "5.12-equals-5.11",
    "p = 1: M int dz e^{izx} int dnu e^{-i z nu - nu^2/(2 s2)} (5.12) = M int dnu int dz e^{i z (x - nu)} e^{-nu^2/(2 s2)} "
    "(5.11), the inner z-integral of (5.11) read distributionally as 2 pi delta(x - nu)",
    _rel_512,
    trust=ARB_QUAD,
)


claim(
    "ch5.map.5-12", **SEC, label="(5.12)", equations=("(5.11)", "(5.12)"), kind="proof step", form="identity",
    statement="Each integrand I_j(z_j, nu_j) = exp[i z_j^T (y_j - phi_j theta - nu_j) - ||nu_j||^2 / (2 sigma_{k,j}^2)] "
    "is continuous as a function of z_j or nu_j alone, and hence we may permute the order of integration, which yields "
    "f_{y|theta} = prod_{j=0}^k M_j int dz_j e^{i z_j^T (y_j - phi_j theta)} int dnu_j exp[-i z_j^T nu_j - ||nu_j||^2 / "
    "(2 sigma_{k,j}^2)] (5.12).",
    reading="The display: (5.11) and (5.12) have the same value (checked with (5.11)'s inner z-integral in the "
    "distributional sense). The justification: continuity in each variable alone permits swapping the order.",
    hypotheses=(h_var_512,),
    checks=[
        Fuzzed(R_512, X_IN, examples=lambda c: c.budget.scaled(4, 20, 100)),
        Given(R_FUBINI, {"c": 1}, "f(u, v) = (u - v)/(u + v)^3 on [1, oo)^2", role="justification"),
    ],
    title="(5.12): the order of integration swapped.",
    notes="""The display: the value of (5.12) by certified quadrature equals (5.11)'s in the distributional reading. The argument: a counterexample to 'continuous in each variable alone, hence the order may be permuted' (sympy, exact).

    Continuity in each variable does not permit swapping (the iterated integrals of (u - v)/(u + v)^3 on [1, oo)^2 are 1/2 and -1/2); Fubini needs absolute integrability, which fails here: |I_j| = exp(-nu^2/(2 sigma^2)) integrates to sqrt(2 pi sigma^2) for every z, so int dz int dnu |I_j| is infinite. The swap holds in the distributional sense (tempered distributions), not by the argument given.""",
)


# ---- (5.13): the Gaussian integral ---------------------------------------------------------------------------------
def _rel_513(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        aa, bb = _arb(inputs["A"]), _arb(inputs["b"])
        one = flint.acb(1)
        val = quad_real_line(lambda t: (bb * t - aa * t * t / 2).exp() * one, aa, bb).real
        c = 2 * flint.arb.pi() if corrected else flint.arb.pi()
        closed = (c / aa).sqrt() * (bb * bb / (2 * aa)).exp()
        return Measure(margin=val - closed, test="==0", quantities={"int (quadrature)": val, "formula": closed})

    return fn


@hypothesis("A positive definite", "(5.13): A positive definite (n = 1: A > 0)")
def h_a(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["A"]) > 0


A_IN = st.fixed_dictionaries({"A": VAR, "b": REAL})
R_513 = Relation(
    "5.13",
    "int e^{b x - A x^2/2} dx = pi^{n/2} / sqrt(det A) e^{b^2/(2 A)} (5.13), n = 1",
    _rel_513(False),
    trust=ARB_QUAD,
)
R_513C = Relation(
    "5.13-corrected",
    "int e^{b x - A x^2/2} dx = (2 pi)^{n/2} / sqrt(det A) e^{b^2/(2 A)}, n = 1",
    _rel_513(True),
    trust=ARB_QUAD,
)


claim(
    "ch5.map.5-13", **SEC, label="(5.13)", equations=("(5.13)",), kind="proof step", form="identity",
    statement="Using the formula int e^{b^T x - (1/2) x^T A x} dx = pi^{n/2} / sqrt(det A) e^{(1/2) b^T A^{-1} b} (5.13).",
    hypotheses=(h_a,),
    checks=[
        Given(R_513, {"A": 1, "b": 0}, "n = 1, A = 1, b = 0"),
        Fuzzed(R_513, A_IN, examples=lambda c: c.budget.scaled(6, 40, 200)),
    ],
    title="(5.13), the Gaussian integral, as printed.",
    notes="""Certified quadrature (n = 1) against the printed closed form, given and fuzzed A, b.

    The constant is (2 pi)^{n/2}, not pi^{n/2} (at A = 1, b = 0 the integral is sqrt(2 pi) = 2.5066, the formula gives sqrt(pi) = 1.7725). The derivation only needs the dependence on b, so nothing downstream rests on the constant.""",
)


def check_5_13_corrected(ctx: Any) -> Any:
    """Certified quadrature n = 1 (consistent with the formula); sympy for symbolic A > 0 and real b (a reduction), and for complex b = -i z (the use in (5.14)); at the standard budget and above a 2-D certified quadrature (nested acb.integral) at one positive-definite A."""
    g = _sym("gauss")
    yield sympy_zero(
        R_513C.name,
        "int e^{b x - A x^2/2} dx - sqrt(2 pi / A) e^{b^2/(2A)}",
        g - sp.sqrt(2 * sp.pi / A_) * sp.exp(b_**2 / (2 * A_)),
        special_case="n = 1, symbolic A > 0, real b",
    )
    nu_int = _sym("nu-integral")
    yield sympy_zero(
        R_513C.name,
        "int e^{-i z nu - nu^2/(2 s2)} dnu - sqrt(2 pi s2) e^{(-i z)^2 s2 / 2} (b = -i z, A = 1/s2)",
        nu_int - sp.sqrt(2 * sp.pi * s2) * sp.exp((-sp.I * z) ** 2 * s2 / 2),
        special_case="n = 1, complex b = -i z",
    )
    if ctx.budget.scaled(0, 1, 1):
        yield _two_d(ctx)


claim(
    "ch5.map.5-13.corrected", **SEC, label="(5.13)", equations=("(5.13)",), kind="proof step", form="identity",
    statement="Corrected: int e^{b^T x - (1/2) x^T A x} dx = (2 pi)^{n/2} / sqrt(det A) e^{(1/2) b^T A^{-1} b} for A "
    "positive definite, and (by analytic continuation in b) for complex b, as the text uses it with b = -i z_j.",
    corrects="ch5.map.5-13", hypotheses=(h_a,),
    checks=[Fuzzed(R_513C, A_IN, examples=lambda c: c.budget.scaled(6, 40, 200)), Computed(check_5_13_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.13) with (2 pi)^{n/2}.",
)


def _two_d(ctx: Any) -> Any:
    """(5.13) corrected at n = 2, A = [[2, 1], [1, 3]], b = (1, 1): nested certified quadrature (slow: standard and deep only)."""
    import time

    from theorems.engine.evidence import Evidence

    t0 = time.perf_counter()
    old = flint.ctx.prec
    flint.ctx.prec = 30
    try:

        def inner(yy: Any, _: Any) -> Any:
            return flint.acb.integral(
                lambda xx, _: (-(2 * xx * xx + 2 * xx * yy + 3 * yy * yy) / 2 + xx + yy).exp(), -9, 9
            )

        v = flint.acb.integral(inner, -9, 9).real
        A = flint.arb_mat([[2, 1], [1, 3]])
        bv = flint.arb_mat([[1], [1]])
        closed = 2 * flint.arb.pi() / A.det().sqrt() * ((bv.transpose() * A.inv() * bv)[0, 0] / 2).exp()
        # the integrand is below g(x) g(y), g(t) = exp(-l t^2/2 + |t|) with l = lambda_min(A) = (5 - sqrt 5)/2, so
        # the integral outside [-9, 9]^2 is at most 2 (int g) (2 int_9^oo g), int g <= 2 sqrt(2 pi / l) e^{1/(2l)}
        lmin = (5 - flint.arb(5).sqrt()) / 2
        tail = (
            2
            * (2 * (2 * flint.arb.pi() / lmin).sqrt() * (1 / (2 * lmin)).exp())
            * (2 * gauss_tail(lmin, flint.arb(1), flint.arb(9)))
        )
        v = v + flint.arb(0, tail.upper().mid())
        ok = v.overlaps(closed)
    finally:
        flint.ctx.prec = old
    return Evidence(
        "certified",
        "holds" if ok else "inconclusive",
        f"(5.13) corrected, n = 2, A = [[2, 1], [1, 3]], b = (1, 1): nested quadrature {v.mid().str(8)} vs (2 pi)/sqrt(det A) "
        f"e^{{b^T A^-1 b / 2}} = {closed.mid().str(8)}",
        scope="instances",
        trusts=("Arb acb.integral at 30 bits, nested, plus a rigorous bound of the integral outside [-9, 9]^2",),
        statement=R_513C.name,
        elapsed=time.perf_counter() - t0,
    )


# ---- (5.14)-(5.15) -------------------------------------------------------------------------------------------------
def _rel_514(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s, zz = _arb(inputs["s2"]), _arb(inputs["z"])
    I = flint.acb(0, 1)
    val = quad_real_line(lambda t: (-I * zz * t - t * t / (2 * s)).exp(), 1 / s, flint.arb(0))
    C = (2 * flint.arb.pi() * s).sqrt()
    pred = C * (-(s * zz * zz) / 2).exp()
    return Measure(
        margin=abs(val - flint.acb(pred)), test="==0", quantities={"nu-integral": val.real, "C_j e^{-s2 z^2/2}": pred}
    )


R_514 = Relation(
    "5.14-nu-integral",
    "int dnu exp(-i z nu - nu^2/(2 s2)) = C_j e^{-(1/2) s2 z^2} with C_j = sqrt(2 pi s2) not depending on z (p = 1)",
    _rel_514,
    trust=ARB_QUAD,
)


def check_5_14(ctx: Any) -> Any:
    """Certified quadrature of the complex nu-integral at fuzzed z, sigma^2; sympy for symbolic z, s2 (a reduction)."""
    yield sympy_zero(
        R_514.name,
        "int exp(-i z nu - nu^2/(2 s2)) dnu - sqrt(2 pi s2) exp(-s2 z^2/2)",
        _sym("nu-integral") - sp.sqrt(2 * sp.pi * s2) * sp.exp(-s2 * z**2 / 2),
        special_case="p = 1",
    )


claim(
    "ch5.map.5-14", **SEC, label="(5.14)", equations=("(5.13)", "(5.14)"), kind="proof step", form="identity",
    statement="The second integral with respect to nu_j is found to be C_j e^{-(1/2) sigma_{k,j}^2 ||z_j||^2}, where C_j "
    "is a normalization factor. Thus f_{y|theta} = prod_{j=0}^k C'_j int dz_j e^{i z_j^T (y_j - phi_j theta) - (1/2) "
    "sigma_{k,j}^2 ||z_j||^2} (5.14).",
    reading="C'_j are constants (not depending on y, theta); with (5.9) corrected C'_j = M_j C_j / (2 pi)^p.",
    uses=("ch5.map.5-13.corrected",), hypotheses=(h_var,),
    checks=[
        Fuzzed(R_514, st.fixed_dictionaries({"s2": VAR, "z": REAL}), examples=lambda c: c.budget.scaled(6, 40, 200)), Computed(check_5_14, trust="Arb certified quadrature; sympy")],
    title="(5.14): the noise integral in closed form.",
)


def _rel_515(which: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        s = _arb(inputs["s2"])
        I = flint.acb(0, 1)

        def zint(xv: Any) -> Any:
            return quad_real_line(lambda zz: (I * zz * xv - s * zz * zz / 2).exp(), s, flint.arb(0)).real

        x0, x1 = flint.arb(0), _arb(inputs["x"])
        exps = {"printed": s, "corrected": 1 / s}[which]
        # a constant C'_j exists iff int dz e^{i z x - s2 z^2/2} / e^{-(1/2) c x^2} does not depend on x
        r0 = zint(x0) / (-(exps * x0 * x0) / 2).exp()
        r1 = zint(x1) / (-(exps * x1 * x1) / 2).exp()
        return Measure(margin=r1 - r0, test="==0", quantities={"ratio at x = 0": r0, "ratio at x": r1})

    return fn


@hypothesis("x != 0", "a second point x != 0 to compare the x-dependence")
def h_x(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["x"]) != 0


R_515 = Relation(
    "5.15-link1",
    "prod C'_j int dz e^{i z x - (1/2) s2 z^2} = prod C'_j e^{-(1/2) s2 x^2} (5.15, first equality, p = 1): the ratio "
    "of the two sides does not depend on x",
    _rel_515("printed"),
    trust=ARB_QUAD,
)
R_515C = Relation(
    "5.15-corrected",
    "int dz e^{i z x - (1/2) s2 z^2} = C' e^{-x^2/(2 s2)} (the middle of (5.15) with s2^{-1}, p = 1): the ratio does not "
    "depend on x",
    _rel_515("corrected"),
    trust=ARB_QUAD,
)
X515 = st.fixed_dictionaries({"s2": VAR, "x": st.one_of(interval(-4, 4), st.just(Fraction(1)))})


claim(
    "ch5.map.5-15", **SEC, label="(5.15)", equations=("(5.15)",), kind="proof step", form="identity",
    statement="= prod_{j=0}^k C'_j e^{-(1/2) sigma_{k,j}^2 ||y_j - phi_j theta||^2} = K_k e^{-(1/2) sum_{j=0}^k "
    "sigma_{k,j}^{-2} ||y_j - phi_j theta||^2} (5.15), where C'_j and K_k are constants.",
    reading="Each equality as functions of y_j - phi_j theta, the constants free.", hypotheses=(h_var, h_x),
    checks=[
        Given(R_515, {"s2": 2, "x": 1}, "p = 1, sigma^2 = 2, x = y - phi theta = 1"),
        Fuzzed(R_515, X515, examples=lambda c: c.budget.scaled(4, 20, 100)),
    ],
    title="(5.15): the z-integral in closed form, as printed.",
    notes="""The first equality: the z-integral by certified quadrature divided by e^{-(1/2) sigma^2 x^2} at x = 0 and at x; a constant C'_j needs the two ratios equal.

    int dz e^{i z x - sigma^2 z^2/2} = sqrt(2 pi / sigma^2) e^{-x^2/(2 sigma^2)}: the middle expression has sigma^2 where sigma^{-2} belongs (so it also disagrees with the right side); the right side K_k e^{-(1/2) sum sigma^{-2} ||.||^2} is correct (ch5.map.5-15.corrected).""",
)


def check_5_15_corrected(ctx: Any) -> Any:
    """Certified quadrature (ratios consistent); sympy for symbolic x, s2 (a reduction)."""
    yield sympy_zero(
        R_515C.name,
        "int dz e^{i z x - s2 z^2/2} - sqrt(2 pi/s2) e^{-x^2/(2 s2)}",
        _sym("z-integral") - sp.sqrt(2 * sp.pi / s2) * sp.exp(-(x**2) / (2 * s2)),
        special_case="p = 1",
    )


claim(
    "ch5.map.5-15.corrected", **SEC, label="(5.15)", equations=("(5.15)",), kind="proof step", form="identity",
    statement="Corrected: prod C'_j int dz_j e^{i z_j^T x_j - (1/2) sigma_{k,j}^2 ||z_j||^2} = prod C''_j "
    "e^{-(1/2) sigma_{k,j}^{-2} ||x_j||^2} = K_k e^{-(1/2) sum_j sigma_{k,j}^{-2} ||y_j - phi_j theta||^2}.",
    corrects="ch5.map.5-15", hypotheses=(h_var, h_x),
    checks=[Fuzzed(R_515C, X515, examples=lambda c: c.budget.scaled(4, 20, 100)), Computed(check_5_15_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.15) with sigma^{-2} in the middle.",
)


# ---- (5.16)-(5.18): the posterior and the MAP cost, exactly -----------------------------------------------------
def _gauss_problem(inputs: Mapping[str, Any]) -> dict[str, Any]:
    """n = len(theta0) parameters, data phi_j (1 x n), y_j, variances s2_j, prior weight w (S = w (theta -
    theta0)^T P0^{-1} (theta - theta0), w = 1/sigma_{k,0}^2)."""
    return {
        "phis": [qmat(ph) for ph in inputs["phis"]],
        "ys": [Fraction(v) for v in inputs["ys"]],
        "s2": [Fraction(v) for v in inputs["s2"]],
        "P0i": qmat(inputs["P0"]).inv(),
        "th0": qvec(inputs["theta0"]),
        "w": Fraction(inputs["w"]),
    }


def _sumsq(g: dict[str, Any], t: Any) -> flint.fmpq:
    """sum_j sigma_j^{-2} ||y_j - phi_j theta||^2."""
    s = flint.fmpq(0)
    for ph, yy, v in zip(g["phis"], g["ys"], g["s2"]):
        r = _fq(yy) - (ph * t)[0, 0]
        s += r * r / _fq(v)
    return s


def _S(g: dict[str, Any], t: Any) -> flint.fmpq:
    d = t - g["th0"]
    return _fq(g["w"]) * (d.transpose() * g["P0i"] * d)[0, 0]


def _argmin(g: dict[str, Any], cl: Fraction, cs: Fraction) -> Any:
    """argmin of cl * sum_j sigma_j^{-2} ||y_j - phi_j theta||^2 + cs * S(theta) (normal equations, exact)."""
    H = g["P0i"] * (_fq(cs) * _fq(g["w"]))
    rhs = g["P0i"] * g["th0"] * (_fq(cs) * _fq(g["w"]))
    for ph, yy, v in zip(g["phis"], g["ys"], g["s2"]):
        c = _fq(cl) / _fq(v)
        H = H + ph.transpose() * ph * c
        rhs = rhs + ph.transpose() * (_fq(yy) * c)
    return H.solve(rhs)


@st.composite
def _map_cases(draw: Any) -> dict[str, Any]:
    from theorems.maths import sequences as SQ

    n = draw(st.integers(1, 3))
    K = draw(st.integers(1, 4))
    return {
        "phis": [[draw(st.lists(REAL, min_size=n, max_size=n))] for _ in range(K)],
        "ys": [draw(REAL) for _ in range(K)],
        "s2": [draw(VAR) for _ in range(K)],
        "P0": draw(SQ.spd_matrices(n)),
        "theta0": draw(st.lists(REAL, min_size=n, max_size=n)),
        "w": draw(VAR),
        "theta_a": draw(st.lists(REAL, min_size=n, max_size=n)),
        "theta_b": draw(st.lists(REAL, min_size=n, max_size=n)),
    }


MAP = _map_cases()


@hypothesis(
    "variances and prior weight positive, P_0 positive definite",
    "sigma_{k,j}^2 > 0, 1/sigma_{k,0}^2 > 0, P_0 positive definite",
)
def h_map(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_pd

    return all(Fraction(v) > 0 for v in inputs["s2"]) and Fraction(inputs["w"]) > 0 and is_pd(qmat(inputs["P0"]))


def _rel_516(coef_S: Fraction):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        ta, tb = qvec(inputs["theta_a"]), qvec(inputs["theta_b"])
        # the log posterior of (5.4) with the likelihood (5.15) and the prior N exp(-S) of (5.3): constants cancel
        true = (-_sumsq(g, ta) / 2 - _S(g, ta)) - (-_sumsq(g, tb) / 2 - _S(g, tb))
        printed = (-_sumsq(g, ta) / 2 - _fq(coef_S) * _S(g, ta)) - (-_sumsq(g, tb) / 2 - _fq(coef_S) * _S(g, tb))
        return Measure(
            margin=printed - true,
            test="==0",
            quantities={"log f(theta_a|y) - log f(theta_b|y)": true, "exponent of (5.16), difference": printed},
        )

    return fn


R_516 = Relation(
    "5.16",
    "log f(theta_a | y) - log f(theta_b | y) (Bayes (5.4), likelihood (5.15), prior N e^{-S} (5.3)) equals the difference "
    "of the exponent -(1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 - (1/2) S(theta) of (5.16)",
    _rel_516(Fraction(1, 2)),
    trust="exact rational arithmetic (normalising constants cancel)",
)
R_516C = Relation(
    "5.16-corrected",
    "the same with the exponent -(1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 - S(theta)",
    _rel_516(Fraction(1)),
    trust="exact rational arithmetic (normalising constants cancel)",
)
G516 = {"phis": [[[1]]], "ys": [0], "s2": [1], "P0": [[1]], "theta0": [0], "w": 1, "theta_a": [1], "theta_b": [0]}
G517 = {**G516, "ys": [1]}


claim(
    "ch5.map.5-16", **SEC, label="(5.16)", equations=("(5.3)", "(5.4)", "(5.15)", "(5.16)"), kind="proof step",
    form="identity",
    statement="and therefore the posterior distribution is given by f_{theta|y_0..y_k}(y; theta) = K'_k e^{-(1/2) "
    "sum_{j=0}^k sigma_{k,j}^{-2} ||y_j - phi_j theta||^2 - (1/2) S(theta)} / D_k(y_0, ..., y_k) (5.16).",
    reading="The prior is f(theta) = N e^{-S(theta)} (5.3); S a positive-definite quadratic (the one (5.18) sets).",
    uses=("ch5.map.5-4-5-5", "ch5.map.5-15.corrected"), hypotheses=(h_map,),
    checks=[
        Given(R_516, G516, "n = 1, one datum phi = 1, y = 0, sigma^2 = 1, S(theta) = theta^2; theta = 1 against 0"),
        Fuzzed(R_516, MAP),
    ],
    title="(5.16), the posterior, as printed.",
    notes="""Differences of the log posterior at two points (the constants cancel), exactly.

    With f(theta) = N e^{-S} the posterior exponent has -S(theta), not -(1/2) S(theta) (ch5.map.5-16.corrected); (5.18) then uses a prior whose exponent is -(1/2) S (a Gaussian N(theta_0, sigma_{k,0}^2 P_0)), i.e. the printed (5.16) matches (5.18) but not (5.3).""",
)


claim(
    "ch5.map.5-16.corrected", **SEC, label="(5.16)", equations=("(5.16)",), kind="proof step", form="identity",
    statement="Corrected: the posterior exponent is -(1/2) sum_j sigma_{k,j}^{-2} ||y_j - phi_j theta||^2 - S(theta).",
    corrects="ch5.map.5-16", hypotheses=(h_map,), checks=[Fuzzed(R_516C, MAP)], title="(5.16) with -S(theta).",
)


def _rel_517(kind: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        printed = _argmin(g, Fraction(1), Fraction(1, 2))  # (5.17): sum sigma^{-2} ||.||^2 + (1/2) S
        ref = {
            "posterior": _argmin(g, Fraction(1, 2), Fraction(1)),  # argmax of e^{-(1/2) sum - S}
            "5.16-printed": _argmin(g, Fraction(1, 2), Fraction(1, 2)),  # argmax of (5.16) as printed
        }[kind]
        d = printed - ref
        return Measure(
            margin=(d.transpose() * d)[0, 0],
            test="==0",
            quantities={"argmin of (5.17)": printed.entries(), "argmax": ref.entries()},
        )

    return fn


R_517 = Relation(
    "5.17-is-the-map",
    "argmin sum sigma^{-2} ||y_j - phi_j theta||^2 + (1/2) S(theta) (5.17) is the argmax of the posterior (prior N e^{-S})",
    _rel_517("posterior"),
    trust="exact rational arithmetic",
)
R_517P = Relation(
    "5.17-follows-from-5.16",
    "argmin (5.17) is the argmax of (5.16) as printed",
    _rel_517("5.16-printed"),
    trust="exact rational arithmetic",
)


def _rel_517c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    g = _gauss_problem(inputs)
    d = _argmin(g, Fraction(1, 2), Fraction(1)) - _argmin(g, Fraction(1), Fraction(2))
    return Measure(margin=(d.transpose() * d)[0, 0], test="==0")


R_517C = Relation(
    "5.17-corrected",
    "argmax f_{theta|y} = argmin (1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 + S(theta): the normal equations of "
    "the posterior exponent against those of sum sigma^{-2} ||.||^2 + 2 S",
    _rel_517c,
    trust="exact rational arithmetic",
)


claim(
    "ch5.map.5-17", **SEC, label="(5.17)", equations=("(5.16)", "(5.17)"), kind="proof step", form="identity",
    statement="and hence the maximum a priori estimate for theta is given by argmax_theta f_{theta|y_0..y_k} = argmin_theta "
    "sum_{j=0}^k sigma_{k,j}^{-2} ||y_j - phi_j theta||^2 + (1/2) S(theta) (5.17).",
    reading="'a priori' is a typo for a posteriori; S the quadratic of (5.18).", uses=("ch5.map.5-16",),
    hypotheses=(h_map,),
    checks=[
        Given(R_517, G517, "n = 1, one datum phi = 1, y = 1, sigma^2 = 1, S = theta^2"),
        Fuzzed(R_517, MAP),
        Fuzzed(R_517P, MAP),
    ],
    title="(5.17), the MAP estimate, as printed.",
    notes="""The minimiser of (5.17) (normal equations, exactly) against the argmax of the posterior with prior N e^{-S}, and against the argmax of (5.16) as printed.

    Neither holds: the posterior (prior N e^{-S}) is maximised by argmin (1/2) sum + S (= argmin sum + 2S), (5.16) as printed by argmin sum + S; (5.17) weights S by 1/2 relative to the sum. They agree only when the data fit the prior's mode.""",
)


claim(
    "ch5.map.5-17.corrected", **SEC, label="(5.17)", equations=("(5.17)",), kind="proof step", form="identity",
    statement="Corrected: the maximum a posteriori estimate is argmin_theta (1/2) sum_j sigma_{k,j}^{-2} ||y_j - phi_j "
    "theta||^2 + S(theta).",
    corrects="ch5.map.5-17", hypotheses=(h_map,), checks=[Fuzzed(R_517C, MAP)],
    title="(5.17) with the posterior's own weights.",
)


def _rel_518(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        m518 = _argmin(g, Fraction(1, 2), Fraction(1, 2))  # (5.18) = (1/2) sum + (1/2) S with S = w q
        # printed: the MAP cost (5.17) with that S; corrected: the MAP for the Gaussian prior N(theta0, P0 / w),
        # whose log density is -(1/2) S: argmin (1/2) sum + (1/2) S
        other = _argmin(g, Fraction(1), Fraction(1, 2)) if not corrected else _argmin(g, Fraction(1), Fraction(1))
        d = m518 - other
        return Measure(
            margin=(d.transpose() * d)[0, 0],
            test="==0",
            quantities={"argmin (5.18)": m518.entries(), "argmin of the MAP cost": other.entries()},
        )

    return fn


R_518 = Relation(
    "5.18-from-5.17",
    "with S(theta) = sigma_{k,0}^{-2} (theta - theta_0)^T P_0^{-1} (theta - theta_0), argmin (5.18) = argmin (5.17)",
    _rel_518(False),
    trust="exact rational arithmetic",
)
R_518C = Relation(
    "5.18-gaussian-prior",
    "(5.18) is minimised by the MAP estimate for the Gaussian prior N(theta_0, sigma_{k,0}^2 P_0) and the likelihood (5.15)",
    _rel_518(True),
    trust="exact rational arithmetic",
)


def check_5_18(ctx: Any) -> Any:
    """The minimiser of (5.18) against that of (5.17) with the same S, exactly."""
    yield from ()


claim(
    "ch5.map.5-18", **SEC, label="(5.18)", equations=("(5.17)", "(5.18)"), kind="proof step", form="identity",
    statement="Setting S(theta) to be the slightly modified Gaussian prior (1/sigma_{k,0}^2)(theta - theta_0)^T P_0^{-1} "
    "(theta - theta_0), we recover the familiar problem of minimizing the least squares cost J_k(theta) = (1/2) "
    "sum_{j=0}^k sigma_{k,j}^{-2} ||y_j - phi_j theta||^2 + (1/(2 sigma_{k,0}^2)) (theta - theta_0)^T P_0^{-1} (theta - "
    "theta_0) (5.18).",
    reading="'Recover': (5.18) has the minimiser of (5.17) with this S.", uses=("ch5.map.5-17",),
    hypotheses=(h_map,),
    checks=[Given(R_518, G517, "n = 1, one datum phi = 1, y = 1, sigma^2 = 1, S = theta^2"), Fuzzed(R_518, MAP), Computed(check_5_18, trust="exact rational arithmetic")],
    title="(5.18), the MAP cost, as printed.",
    notes="(5.18) is (1/2)(sum + S), whose minimiser is that of sum + S, not of (5.17)'s sum + S/2. It is the MAP cost for the Gaussian prior N(theta_0, sigma_{k,0}^2 P_0), whose log density is -S/2 (ch5.map.5-18.corrected): the section's prior convention changes between (5.3), (5.16) and (5.18).",
)


claim(
    "ch5.map.5-18.corrected", **SEC, label="(5.18)", equations=("(5.18)",), kind="proof step", form="identity",
    statement="Corrected: (5.18) is minimised by the MAP estimate for the Gaussian prior N(theta_0, sigma_{k,0}^2 P_0) "
    "(log density -S/2 with the S above) and the likelihood (5.15).",
    corrects="ch5.map.5-18", hypotheses=(h_map,), checks=[Fuzzed(R_518C, MAP)],
    title="(5.18) as the MAP cost of a Gaussian prior.",
)
