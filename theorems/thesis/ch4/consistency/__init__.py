"""``ch4.consistency``: consistency, section 4.6 -- Theorem 6 and its proof (:mod:`.theorem6`),
Corollary 4.2 and its proofs (:mod:`.corollaries`)."""
