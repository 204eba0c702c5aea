"""``ch3.approx``: section 3.6, the approximation of RLS by MRLS -- the printed remarks
(:mod:`.remarks`) and the behaviour measured on the examples (:mod:`.simulation`)."""
