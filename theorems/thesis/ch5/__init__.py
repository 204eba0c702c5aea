"""Chapter 5: artificial uncertainty (section 5.1). No claims yet."""
