"""Chapter 7: excitation -- PE, GPE, WPE and minimum-eigenvalue Oresme partitions. No claims yet."""
