"""Chapter 2: model classes and RLS background (sections 2.1-2.2).

Topics: :mod:`.models` (``ch2.models``: the ARX model classes (2.9)-(2.10)), :mod:`.rls` (``ch2.rls``:
the RLS cost and recursion (2.11)-(2.18), Theorems 1-2 and their proofs), :mod:`.bayes` (``ch2.bayes``:
the Bayesian reading of RLS, (2.19)-(2.22))."""
