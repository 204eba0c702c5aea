"""Chapter 5: artificial uncertainty (section 5.1).

Topics: :mod:`.map` (``ch5.map``: the MAP derivation (5.1)-(5.18)), :mod:`.uncertainty`
(``ch5.uncertainty``: its consequences (5.19)-(5.20) and the uncertainty of a measurement).

How it is checked
-----------------
Densities and integrals three ways: sympy in closed form (one output, symbolic variances -- recorded
as a reduction, since the isotropic p-dimensional integrals factor into p of them), Arb's certified
quadrature (``flint.acb.integral`` plus a rigorous Gaussian tail bound,
:func:`theorems.thesis.common.sym.quad_real_line`) on fuzzed rational parameters, and exact rationals
for the quadratic exponents of the posterior; (5.18)-(5.19) are compared exactly with chapter 4's
cost (4.5) and its recursion (4.11)-(4.13) for forgetting rates of every kind.  A 2-D certified
quadrature of (5.13) runs at the standard budget and above.

The section's prior convention changes three times: (5.3) writes f = N e^{-S}, (5.16) and (5.18)
use a Gaussian whose log density is -S/2, (5.17) weights S by 1/2 relative to the data; (5.2)'s
"standard" noise gets variances sigma_{k,j}^2 that depend on the later index k (a family of models,
as the text acknowledges).  Typos read silently: "maximum a priori" (a posteriori), i for j in
(5.19)-(5.20).
"""
