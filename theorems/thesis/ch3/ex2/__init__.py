"""``ch3.ex2``: Example 2 (section 3.9), sudden change of parameters -- parameters
(:mod:`.parameters`) and behaviours (:mod:`.simulation`)."""
