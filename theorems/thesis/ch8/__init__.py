"""Chapter 8: sequential-cost gradient descent (SGD) and its global asymptotic stability.

Topics: :mod:`.iteration` (``ch8.iteration``: the costs (8.1), the gradient maps (8.3)-(8.4), A1-A4 and
the gradient iteration (8.5)-(8.6), sections 8.1-8.2.4), :mod:`.regret` (``ch8.regret``: (8.7)),
:mod:`.ex1` (``ch8.ex1``: Example 1, (8.8)), :mod:`.fixedpoint` (``ch8.fixedpoint``: section 8.3,
Definition 13, Propositions 8-10, (8.9)-(8.11)), :mod:`.lemmas` (``ch8.lemmas``: Lemmas 11-13, (8.12)),
:mod:`.gas` (``ch8.gas``: Definition 14, Theorem 13, Definition 15, Theorem 14, (8.13)-(8.14)),
:mod:`.ex2`, :mod:`.ex3`, :mod:`.ex4` (``ch8.ex2``..``ch8.ex4``: Examples 2-4, section 8.6).

Shared computations (error maps, partitions, periodic data, strategies) are in
:mod:`theorems.thesis.ch8._sgd`; the printed recursions in :mod:`oracles.numerics.recursions`
(``ls_window``, ``gradient_step``, ``error_map``)."""
