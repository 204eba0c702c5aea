"""Conformance: checking an implementation of the estimator protocol against the certified reference.

* :mod:`oracles.conformance.cases` -- test cases and their exact JSON form;
* :mod:`oracles.conformance.agreement` -- the forward-error model of a candidate's trajectory;
* :mod:`oracles.conformance.formulations` -- textbook formulations and their weaknesses;
* :mod:`oracles.conformance.trace` -- one candidate run and its decision;
* :mod:`oracles.conformance.causes` -- named causes of failures;
* :mod:`oracles.conformance.campaign` -- ``oracles.check``, a fuzz campaign over a Python implementation;
* :mod:`oracles.conformance.conform` -- vectors and traces for other languages (``ltf conform``);
* :mod:`oracles.conformance.profiles` -- what an implementation supports;
* :mod:`oracles.conformance.pytest_plugin` -- the pytest plugin.
"""
