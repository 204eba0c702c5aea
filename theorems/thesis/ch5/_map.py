"""Chapter 5, the MAP derivation of artificial uncertainty (5.1)-(5.18): the distributions, densities and
relations of every display, from the printed text (the records are in :mod:`theorems.thesis.ch5.map`).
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
from oracles.numerics.exact import qvec
from oracles.numerics.exact import to_fmpq as _fq
from theorems.engine.claims import Measure, Relation, hypothesis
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


def check_5_7(ctx: Any) -> Any:
    """sympy: int delta(y - a - nu) f_nu(nu) dnu = f_nu(y - a) for a Gaussian noise density, symbolic a, y, s2: the density of y given theta (one factor)."""
    got = _sym("delta-nu")
    yield sympy_zero(
        R_57.name,
        "int delta(y - a - nu) exp(-nu^2/(2 s2)) dnu = exp(-(y - a)^2/(2 s2))",
        got - sp.exp(-((y - a) ** 2) / (2 * s2)),
        special_case="p = 1 (one factor; independence makes the integral a product)",
    )


def check_5_8(ctx: Any) -> Any:
    """sympy: int exp(-nu^2/(2 s2)) dnu = sqrt(2 pi s2), so M_j = (2 pi s2)^{-1/2} makes a density (p = 1)."""
    yield sympy_zero(
        R_58.name,
        "int M exp(-nu^2/(2 s2)) dnu = 1 with M = (2 pi s2)^{-1/2}",
        _sym("normaliser") / sp.sqrt(2 * sp.pi * s2) - 1,
        special_case="p = 1 (the isotropic p-dimensional density is a product)",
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


def check_5_15_corrected(ctx: Any) -> Any:
    """Certified quadrature (ratios consistent); sympy for symbolic x, s2 (a reduction)."""
    yield sympy_zero(
        R_515C.name,
        "int dz e^{i z x - s2 z^2/2} - sqrt(2 pi/s2) e^{-x^2/(2 s2)}",
        _sym("z-integral") - sp.sqrt(2 * sp.pi / s2) * sp.exp(-(x**2) / (2 * s2)),
        special_case="p = 1",
    )
