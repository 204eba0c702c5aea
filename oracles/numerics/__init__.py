"""Numerics: the number backends, the thesis's recursions as printed, the reference estimators and
the definition oracles, each written once over a backend.

* :mod:`oracles.numerics.backends` -- mpmath, Arb balls and exact rationals behind one interface;
* :mod:`oracles.numerics.recursions` -- the printed recursions over a backend;
* :mod:`oracles.numerics.reference` -- the reference estimators;
* :mod:`oracles.numerics.definitions` -- minimisers and minimum values of the thesis's costs.
"""
