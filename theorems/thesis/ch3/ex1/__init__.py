"""``ch3.ex1``: Example 1 (section 3.8) -- its parameter sets and printed bounds (:mod:`.parameters`)
and the behaviours it describes, measured by simulation (:mod:`.simulation`)."""
