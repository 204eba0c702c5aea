"""``ch4.rate``: the rate of convergence, section 4.5.2 -- Lemma 2 (:mod:`.lemma2`), Definition 4
and Theorem 5 with its proof (:mod:`.theorem5`), Corollary 4.1 and the remarks on faster rates
(:mod:`.corollary41`)."""
