"""Chapter 8, sections 8.4-8.5: global asymptotic stability (``ch8.gas``).

Modules: :mod:`.definitions` (Definitions 14 and 15, (8.13), and the shapes of Theorem 14's
weights), :mod:`.theorem13` (Theorem 13, its proof steps and the note after it), :mod:`.theorem14`
(Theorem 14 (8.14) as printed and corrected, and its proof steps)."""
