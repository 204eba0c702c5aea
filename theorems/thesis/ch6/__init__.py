"""Chapter 6: matrix forgetting, VDF and VRDF (sections 6.1-6.6). No claims yet."""
