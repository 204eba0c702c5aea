"""Chapter 6: matrix forgetting, VDF and VRDF (sections 6.1-6.6).

Topics: :mod:`.prop2`, :mod:`.prop3` (Propositions 2-3), :mod:`.cor1` (Corollary 1), :mod:`.thm7`
(Theorem 7 and every display of its proof), :mod:`.cor2` (Corollary 2), :mod:`.spec` (the
specialisations of section 6.5 and their stated equivalences), :mod:`.appendix` (Lemmas 8-9),
:mod:`.example` (section 6.6 and Figure 6.1).

How it is checked
-----------------
The printed recursions are written once in :mod:`oracles.numerics.recursions` and used by the claims
and by :mod:`oracles.numerics.reference.matrix`; the cost (6.1) with (6.14)-(6.16) is built from its
sums by :func:`oracles.numerics.definitions.matrix_forgetting`, never from the recursion.  Everything
algebraic is exact (flint ``fmpq_mat``) on strategies that reach the edges
(:mod:`theorems.thesis.common.matrix_forgetting`): R_k of every symmetric kind with A_k positive
definite (indefinite, singular, negative semidefinite, zero), singular R_{-1} with alpha_{-1} -
theta_0 in its kernel, singular or zero Q_i, rational nonsingular B_k of every kind (scalar
lambda^{-1/2} I with lambda near 0 and 1, scaled rational orthogonal, signed permutations, triangular
and general with condition numbers to about 1e6), and a third of Theorem 7's cases with an exactly
singular R_k (so the Pi_k term of (6.18) is exercised); the rules (6.28)-(6.32) with rational
orthonormal eigenbases (Cayley transforms, rotations inside a repeated eigenvalue).  Section 6.6 by
simulation of the scenario ``sec6.6`` (theta_0 = 0, P_0 = I, tau = 10, eps = 0.1: none given by the
thesis).

Readings and notes: the proof of Theorem 7 cites "Lemma 1" for what is Proposition 3;
Pi_{k-1}...Pi_i in (6.16) is the empty product I at i = k; section 6.5 calls the eigendecomposition
of P_k an SVD; the preface's "the same iteration can arise as the minimizer to multiple, very
different least-squares costs" holds for VRF, but the two costs have the same Hessian and minimiser
and differ only by an additive constant.
"""
