"""Chapter 4: RLS with variable-rate forgetting (sections 4.3-4.8).

Topics: :mod:`.crf` (``ch4.crf``: the CRF cost (4.1) and Proposition 1), :mod:`.vrf` (``ch4.vrf``: the VRF
cost (4.5), Lemma 1 and Theorem 3), :mod:`.convergence` (``ch4.convergence``: Definition 3, Theorem 4),
:mod:`.rate` (``ch4.rate``: Definition 4, Lemma 2, Theorem 5, Corollary 4.1), :mod:`.consistency`
(``ch4.consistency``: Theorem 6 and Corollary 4.2), :mod:`.example` (``ch4.example``: section 4.7),
:mod:`.lemmas` (``ch4.lemmas``: the appendix, Lemmas 3-7)."""
