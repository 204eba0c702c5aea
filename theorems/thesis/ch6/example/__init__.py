"""Chapter 6, section 6.6: the example (6.33)-(6.37) and Figure 6.1 -- its model and parameters
(:mod:`.parameters`) and the behaviours the text describes, measured by simulation (:mod:`.simulation`)."""
