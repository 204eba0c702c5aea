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

from fractions import Fraction

from hypothesis import strategies as st

from oracles.exact_strategies import interval
from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.ch5._map import (
    A_IN,
    FEW_SYM,
    R_51,
    R_52,
    R_53,
    R_56,
    R_57,
    R_58,
    R_59,
    R_59C,
    R_510,
    R_511,
    R_512,
    R_513,
    R_513C,
    R_514,
    R_515,
    R_515C,
    R_BAYES,
    R_FUBINI,
    REAL,
    S_IN,
    SEC,
    VAR,
    X515,
    X_IN,
    check_5_6,
    check_5_7,
    check_5_8,
    check_5_9_corrected,
    check_5_11,
    check_5_13_corrected,
    check_5_14,
    check_5_15_corrected,
    h_51,
    h_a,
    h_s,
    h_var,
    h_var_512,
    h_x,
)
from theorems.thesis.ch5._map_posterior import (
    G516,
    G517,
    MAP,
    R_516,
    R_516C,
    R_517,
    R_517C,
    R_517P,
    R_518,
    R_518C,
    check_5_18,
    h_map,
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


claim(
    "ch5.map.5-6", **SEC, label="(5.6)", equations=("(5.6)",), kind="proof step", form="identity",
    statement="Since y_j = phi_j theta + nu_j, f_{y|theta, nu}(y, nu, theta) = prod_{j=0}^k delta(y_j - phi_j theta - "
    "nu_j) (5.6).",
    reading="Given theta and nu, y is deterministic: the density paired with a test function g gives g(phi theta + nu).",
    checks=[Fuzzed(R_56, st.fixed_dictionaries({"a": REAL, "nu": REAL}), **FEW_SYM), Computed(check_5_6, trust="sympy integrate with DiracDelta")],
    title="(5.6): the conditional density of y given theta and nu is a product of deltas.",
)


claim(
    "ch5.map.5-7", **SEC, label="(5.7)", equations=("(5.7)",), kind="proof step", form="identity",
    statement="Since the nu_j are independent, the law of total probability implies that f_{y|theta}(y; theta) = int "
    "... int dnu_0 ... dnu_k prod_{j=0}^k delta(y_j - phi_j theta - nu_j) f_{nu_j}(nu_j) (5.7).",
    checks=[Fuzzed(R_57, st.fixed_dictionaries({"a": REAL, "y": REAL, "s2": VAR}), **FEW_SYM), Computed(check_5_7, trust="sympy integrate with DiracDelta")],
    title="(5.7): marginalising the noise.",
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


claim(
    "ch5.map.5-9.corrected", **SEC, label="(5.9)", equations=("(5.9)",), kind="proof step", form="identity",
    statement="Corrected: delta(x) = (2 pi)^{-n} int dz e^{i z^T x} (distributionally).", corrects="ch5.map.5-9",
    hypotheses=(h_s,),
    checks=[Fuzzed(R_59C, S_IN, examples=lambda c: c.budget.scaled(4, 20, 100)), Computed(check_5_9_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.9) with (2 pi)^{-n}.",
)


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


claim(
    "ch5.map.5-13.corrected", **SEC, label="(5.13)", equations=("(5.13)",), kind="proof step", form="identity",
    statement="Corrected: int e^{b^T x - (1/2) x^T A x} dx = (2 pi)^{n/2} / sqrt(det A) e^{(1/2) b^T A^{-1} b} for A "
    "positive definite, and (by analytic continuation in b) for complex b, as the text uses it with b = -i z_j.",
    corrects="ch5.map.5-13", hypotheses=(h_a,),
    checks=[Fuzzed(R_513C, A_IN, examples=lambda c: c.budget.scaled(6, 40, 200)), Computed(check_5_13_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.13) with (2 pi)^{n/2}.",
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


claim(
    "ch5.map.5-15.corrected", **SEC, label="(5.15)", equations=("(5.15)",), kind="proof step", form="identity",
    statement="Corrected: prod C'_j int dz_j e^{i z_j^T x_j - (1/2) sigma_{k,j}^2 ||z_j||^2} = prod C''_j "
    "e^{-(1/2) sigma_{k,j}^{-2} ||x_j||^2} = K_k e^{-(1/2) sum_j sigma_{k,j}^{-2} ||y_j - phi_j theta||^2}.",
    corrects="ch5.map.5-15", hypotheses=(h_var, h_x),
    checks=[Fuzzed(R_515C, X515, examples=lambda c: c.budget.scaled(4, 20, 100)), Computed(check_5_15_corrected, trust="Arb certified quadrature; sympy")],
    title="(5.15) with sigma^{-2} in the middle.",
)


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
