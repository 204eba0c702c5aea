"""``ch2.rls``: the RLS cost, minimiser and recursion (:mod:`.background`, (2.11)-(2.18)) and the
convergence results Theorems 1-2 with their proofs (:mod:`.convergence`)."""
