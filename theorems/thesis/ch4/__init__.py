"""Chapter 4: RLS with variable-rate forgetting (sections 4.3-4.8).

Topics: :mod:`.crf` (``ch4.crf``: the CRF cost (4.1) and Proposition 1), :mod:`.vrf` (``ch4.vrf``: the VRF
cost (4.5), Lemma 1 and Theorem 3), :mod:`.convergence` (``ch4.convergence``: Definition 3, Theorem 4),
:mod:`.rate` (``ch4.rate``: Definition 4, Lemma 2, Theorem 5, Corollary 4.1), :mod:`.consistency`
(``ch4.consistency``: Theorem 6 and Corollary 4.2), :mod:`.example` (``ch4.example``: section 4.7),
:mod:`.lemmas` (``ch4.lemmas``: the appendix, Lemmas 3-7).

How it is checked
-----------------
As for chapter 2: printed formulas in exact rationals, minimisers by exact stationarity of the
printed cost, eigenvalues exact or Arb.  Asymptotic statements are decided, and the evidence says
which form: the finite-k inequality the (corrected) proof establishes, fuzzed over persistent data;
the exact limit of a closed form (sympy; closed forms of the sums of each family of forgetting rates
are checked against the direct sums, and :func:`theorems.maths.limits.rational_limit` decides limits
from degrees and leading coefficients); a rate fitted over a long float64 run with a 95 % t interval
(Corollary 4.1); consistency by exact covariance propagation of theta~_{k+1} = (I - P_{k+1} phi_k^T
phi_k) theta~_k + P_{k+1} phi_k^T nu_k and, separately, by Monte Carlo on the printed recursion.  A
limsup or liminf display of a proof is decided as printed (statement) and the termwise inequality
it is derived from separately (justification).

Hypotheses: P_0 in P^n; lambda in (0, 1]; beta_k > 0 (Theorem 3, Lemma 1) or beta_k >= 1 (Theorems
4-6); persistency with N >= 1 (Definition 3) and alpha > 0; Definition 4's beta < oo; V in N^p, V != 0;
Lemmas 3-7 their own.  Reach: windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps
(quick/standard/deep), rank-one regressors, window eigenvalues over six decades and alpha up to the
tight bound; beta_k exactly 1, 1 + 2^-60, up to 1000, convergent and divergent products; V over twelve
decades, singular but nonzero for p = 2.  Section 4.7 prints no reconvergence criterion: each
sentence is decided over a declared family of readings (relative error 1-20 %, held 1-10 estimates,
"about 10" as 5..15, "roughly 30" as 25..35 or 20..40); the scenarios' own 5 %/10 criterion gives
labelled variants only.
"""
