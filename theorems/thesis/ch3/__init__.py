"""Chapter 3: RLS with constant forgetting, EFRA and MRLS with bounded covariance (sections 3.3-3.10).

Topics: :mod:`.rls` (``ch3.rls``: the review of RLS, (3.1)-(3.4)), :mod:`.efra` (``ch3.efra``: Theorem 3.1
(EFRA)), :mod:`.mrls` (``ch3.mrls``: Theorem 3.1 (MRLS) and its proof), :mod:`.approx` (``ch3.approx``:
section 3.6), :mod:`.coef` (``ch3.coef``: section 3.7), :mod:`.ex1`, :mod:`.ex2`, :mod:`.ex3`
(``ch3.ex1``-``ch3.ex3``: Examples 1-3, sections 3.8-3.10).

How it is checked
-----------------
Scalar statements about the parameters ((3.5)-(3.8), (3.12)-(3.16), every displayed step of the
MRLS proof, section 3.7's procedure) are sympy statements proved by sympy (identities) or z3
(QF_NRA) and quick-checked by fuzzing the same statement; a displayed chain ``a = b < c = d`` is
checked link by link, so a false link shows even when the chain's conclusion holds.  Matrix
statements ((3.9)-(3.10), (3.17)-(3.19), the inductions) run the printed recursion over a number
backend on exact inputs decided with Arb balls, eigenvalue enclosures included.  The examples'
parameter sets are decided against their theorems' hypotheses on the printed numbers, and the
behaviours the examples describe are measured by seeded simulation
(:mod:`theorems.thesis.common.reconvergence` states how the vague words are read).

Hypotheses declared (the fuzzer draws inside them; ``ltf replay`` refuses a witness outside them):
Theorem 3.1 (RLS): lambda in (0, 1], P_0 positive definite.  EFRA: alpha in (0, 1), gamma in (0,
alpha), beta, delta > 0, (3.5), and (3.8) sigma I <= P_0 <= nu I.  MRLS: beta, delta > 0, gamma in
[1, 3/2), (3.12), alpha in (0, alpha_bar) for every step after (3.13), (3.16) on P_0, eps_k > 0; the
induction steps on states the recursion reaches.  Reach: parameters at the edges of (3.5) and
(3.12), delta over 1e-9..1e9, alpha near alpha_bar, P_0 at both ends of its interval, regressors
zero, sparse, tiny, huge or along the smallest eigendirection of P_0, rank-deficient rows, eps_k over
1e-9..1e9, with ``hypothesis.target`` toward the smallest slack.

With the printed P_0 = 100 I, EFRA (3.49) = (3.53) and MRLS (3.46), (3.54)-(3.55) make P_1 indefinite
at the first update: a sentence about such a run is declared as printed (``inapplicable``) and as a
labelled variant started at the largest P_0 its theorem allows (never a finding).
"""
