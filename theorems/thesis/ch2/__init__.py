"""Chapter 2: model classes and RLS background (sections 2.1-2.2).

Topics: :mod:`.models` (``ch2.models``: the ARX model classes (2.9)-(2.10)), :mod:`.rls` (``ch2.rls``:
the RLS cost and recursion (2.11)-(2.18), Theorems 1-2 and their proofs), :mod:`.bayes` (``ch2.bayes``:
the Bayesian reading of RLS, (2.19)-(2.22)).

How it is checked
-----------------
Each printed formula is written from the text in exact rationals (flint ``fmpq_mat``, never through
:mod:`estimators`); "theta_{k+1} minimises J_k" is decided as exact stationarity of the printed J_k;
eigenvalues come from the exact characteristic polynomial (rational ones exact, the others Arb
balls) and the Loewner order is decided exactly.  Limit statements (Theorems 1-2) are decided in
forms a machine decides -- the finite-k inequality the proof establishes, fuzzed over persistent
data and decided on a given persistent sequence; the exact limit of its bound (sympy); consistency
by exact covariance propagation and a seeded Monte Carlo with Wilson intervals -- and the evidence
says which.  A display whose limits hold while the termwise inequality offered for it fails is
``unjustified``.

Hypotheses (:mod:`theorems.thesis.common.rls_hypotheses`, declared on every claim): P_0 in P^n;
persistency (1.3) with a window N > 0 and alpha > 0, decided exactly on every window (a persistent
prefix continues periodically with the same N and alpha, so a finite witness starts a sequence the
thesis allows); the noise variance V in N^p, V != 0 (singular allowed).  Typos read silently: the
vec of (2.10) is the row-stacking one (the column-stacking reading is a labelled variant).
"""
