"""``ch3.mrls``: Theorem 3.1 (MRLS), section 3.5 -- alpha_bar, (3.15) and the scalar steps of the
proof (:mod:`.theorem`), the covariance bounds (3.19) and the matrix steps (:mod:`.covariance`)."""
