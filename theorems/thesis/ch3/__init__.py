"""Chapter 3: RLS with constant forgetting, EFRA and MRLS with bounded covariance (sections 3.3-3.10).

Topics: :mod:`.rls` (``ch3.rls``: the review of RLS, (3.1)-(3.4)), :mod:`.efra` (``ch3.efra``: Theorem 3.1
(EFRA)), :mod:`.mrls` (``ch3.mrls``: Theorem 3.1 (MRLS) and its proof), :mod:`.approx` (``ch3.approx``:
section 3.6), :mod:`.coef` (``ch3.coef``: section 3.7), :mod:`.ex1`, :mod:`.ex2`, :mod:`.ex3`
(``ch3.ex1``-``ch3.ex3``: Examples 1-3, sections 3.8-3.10)."""
