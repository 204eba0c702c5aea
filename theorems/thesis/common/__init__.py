"""What the claim modules share: the one documented place for declaration helpers.

* :mod:`~theorems.engine.sources` -- the evidence sources of ``claim(checks=...)``
  (:class:`~theorems.engine.sources.Given`, :class:`~theorems.engine.sources.Fuzzed`,
  :class:`~theorems.engine.sources.Proved`), prove-and-quick-check, printed numbers, chains,
  hypotheses decided on given numbers, ``instance`` and ``reduction``;
* :mod:`~theorems.engine.simulation` -- behaviours measured by seeded simulation of the
  scenarios (seed relations, Wilson intervals over seeds, printed configurations);
* :mod:`~theorems.thesis.common.problems` -- exact RLS/VRF problems of chapters 2 and 4 (data,
  strategies, the sums of Lemma 2 and Theorem 6, margins);
* :mod:`~theorems.thesis.common.costs` -- the costs (2.11), (4.1), (4.5) as printed;
* :mod:`~theorems.thesis.common.consistency` -- error moments and Monte Carlo tails (Theorem 6,
  Corollary 4.2, the chapter-2 consistency remark);
* :mod:`~theorems.thesis.common.gaussian` -- Gaussian estimators (Lemma 4) and semidefinite test
  matrices;
* :mod:`~theorems.thesis.ch3._bounded` -- the symbols, hypotheses and parameter strategies of EFRA
  and MRLS (chapter 3);
* :mod:`~theorems.thesis.common.reconvergence` -- the printed parameter sets and the simulation inputs of
  chapter 3's examples, and the :class:`~theorems.thesis.common.reconvergence.ScenarioRuns` source.

Nothing here declares a claim.
"""
