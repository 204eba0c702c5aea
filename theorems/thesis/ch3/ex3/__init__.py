"""``ch3.ex3``: Example 3 (section 3.10), sudden loss of persistency with sensor noise -- parameters
(:mod:`.parameters`) and behaviours (:mod:`.simulation`)."""
