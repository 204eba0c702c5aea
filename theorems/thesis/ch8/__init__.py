"""Chapter 8: sequential-cost gradient descent. No claims yet."""
