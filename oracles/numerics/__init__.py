"""Numerics: the exact layer, the number backends, the thesis's recursions as printed, the reference
estimators and the definition oracles, each written once over a backend.

* :mod:`oracles.numerics.exact` -- exact numbers, rational matrices, definiteness, spectra, certified
  comparisons: every conversion and exact decision of the house;
* :mod:`oracles.numerics.backends` -- mpmath, Arb balls and exact rationals behind one interface
  (:mod:`oracles.numerics.interface`; the Arb backend and ``certify`` in :mod:`oracles.numerics.arb`);
* :mod:`oracles.numerics.recursions` -- the printed recursions over a backend;
* :mod:`oracles.numerics.reference` -- the reference estimators;
* :mod:`oracles.numerics.definitions` -- minimisers and minimum values of the thesis's costs.
"""
