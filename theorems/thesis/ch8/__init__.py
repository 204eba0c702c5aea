"""Chapter 8: sequential-cost gradient descent (SGD) and its global asymptotic stability.

Topics: :mod:`.iteration` (``ch8.iteration``: the costs (8.1), the gradient maps (8.3)-(8.4), A1-A4 and
the gradient iteration (8.5)-(8.6), sections 8.1-8.2.4), :mod:`.regret` (``ch8.regret``: (8.7)),
:mod:`.ex1` (``ch8.ex1``: Example 1, (8.8)), :mod:`.fixedpoint` (``ch8.fixedpoint``: section 8.3,
Definition 13, Propositions 8-10, (8.9)-(8.11)), :mod:`.lemmas` (``ch8.lemmas``: Lemmas 11-13, (8.12)),
:mod:`.gas` (``ch8.gas``: Definition 14, Theorem 13, Definition 15, Theorem 14, (8.13)-(8.14)),
:mod:`.ex2`, :mod:`.ex3`, :mod:`.ex4` (``ch8.ex2``..``ch8.ex4``: Examples 2-4, section 8.6).

Shared computations (error maps, partitions, periodic data, strategies) are in
:mod:`theorems.thesis.ch8._sgd`; the printed recursions in :mod:`oracles.numerics.recursions`
(``ls_window``, ``gradient_step``, ``error_map``).

How it is checked
-----------------
With a common minimiser x* the error obeys x_{k+1} - x* = (I - mu_k A_k)(x_k - x*), so GAS is a
statement about products of error maps, decided in finite forms: periodic data (the partition
U_j = {jL, ..., jL + L - 1} repeating with the data) decide it exactly -- Lyapunov stability by
nonexpansive maps, attractivity by a period product of norm below 1 (equivalent to spectral radius
below 1 when every factor is a symmetric contraction with spectrum in [0, 1]), otherwise by the
spectral radius; long non-periodic horizons follow the error map by map against the bound of
Propositions 8/10.  Reach: weights from xi I (the boundary) to 1000 xi, xi down to 1e-6, windows l_k
of several lengths, with ``hypothesis.target`` steering toward the slowest contraction.

Notes: (8.1)'s "not full rank" is sufficient, not necessary, for infinitely many minimisers, and
"subspace" is an affine set; Lemma 13's statement does not introduce (U_k) (read: the partition of
the weak ultimate positivity); Proposition 10 needs the intervals in increasing order; the proof of
Theorem 13 calls q~_k a coefficient of f_k (of F_k) and cites "(13)" for Lemma 13; Definition 14's
(phi_k) in R^{n x m} gives phi^T phi in N^m (Theorem 14 uses R^{p x n}).
"""
