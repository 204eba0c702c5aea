"""Chapter 7: excitation -- PE, GPE, WPE and minimum-eigenvalue Oresme partitions (sections 7.3-7.6).

Topics: :mod:`.stability` (Definitions 5-6, Theorem 8), :mod:`.rls` ((7.6)-(7.14), Proposition 4),
:mod:`.pe` (Definition 7, Theorem 9, Proposition 5, Example 1), :mod:`.gas` (Theorem 10), :mod:`.gpe`
(Definitions 8-9, their examples, Figure 7.3), :mod:`.wpe` (BIPs, Definition 10 and its
observations, Table 7.1 and its remark), :mod:`.theorem11`, :mod:`.oresme` (Oresme's proof,
Definitions 11-12, Proposition 6, Lemma 10), :mod:`.theorem12`, :mod:`.corollaries` (Corollaries 3-5,
the example after Corollary 4, Proposition 7).  Shared code: :mod:`theorems.thesis.ch7._excitation`
and the public toolkit :mod:`oracles.excitation`.

How it is checked
-----------------
* Statements about every sequence are fuzzed on exact prefixes from the regimes the hypotheses
  allow and the theorems find hardest -- rank-one terms with weights 2^-40 .. 2^40, zero terms, one
  fixed direction (rank-deficient sums), directions turning toward each other (barely persistent
  sums), prefixes inside Definition 7 with alpha at the smallest window bound, BIP prefixes with
  zero bounds -- each case decided in exact rationals, and checked on certified families (the
  chapter's sequences and the generator's).
* Trajectory statements (Lyapunov stability: a delta(eps) for every k_0) are fuzzed over n = 1..3
  from every start k_0, with ``hypothesis.target`` steering toward the largest growth of
  ||theta~_k|| / ||theta~_{k_0}|| relative to the bound, on horizons of 10 (quick), 60 (standard) and
  120 (deep) steps.
* The thesis's sequences are families of :mod:`oracles.excitation`, and their classes come from the
  deciders' certificates verified by the independent kernel (scope universal: the kernel's proof
  covers every k), each quick-checked by fuzzing the certificate's own data on the exact prefix; a
  class the thesis prints and the kernel refutes is a refutation whose witness is the family's
  numbers.

Readings that are typos and leave the text meaningful: Definition 5 iii) k for k_0; section 7.4.1's
"intersection of N(S_k) = empty" for {0}; Theorem 11's U_l for U~_l; Theorem 12's U_k for U_j;
Proposition 7's "sufficiency" and "necessity" labels swapped; Oresme's BIP indexed from 1.
Definition 9 puts "sum alpha_k = inf" inside "for all k, there exist alpha_k" (read: there exist
sequences (N_k), (alpha_k)); Definition 10 allows alpha_k = 0 where Table 7.1 asks alpha_k > 0;
1/k^2 is undefined at k = 0 (read 1/(k+1)^2 only where a claim says so).  Definition 7 allows N = 0
where chapter 4's Definition 3 asks N >= 1 (the same class).
"""
