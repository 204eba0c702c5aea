"""Chapter 7's excitation conditions: sequences, deciders with certificates, a checker, constructions.

Modules (one per topic):

* :mod:`~oracles.excitation.grammar` -- the bounded expression grammar of spec files;
* :mod:`~oracles.excitation.series` -- closed-form nonnegative sequences (monomial sums), p-series
  comparison, Arb sums;
* :mod:`~oracles.excitation.linalg` -- exact rational matrices, the Loewner order, certified
  ``lambda_min`` bounds;
* :mod:`~oracles.excitation.sequences` -- :class:`Prefix` and :class:`Family` (``S_k`` by closed
  forms), their JSON specs;
* :mod:`~oracles.excitation.definitions` -- the classes (Definitions 7-12, (7.15)), their readings
  and the hierarchy;
* :mod:`~oracles.excitation.analysis` -- structural facts about a family (bounds, period sums,
  quadratic forms along a direction);
* :mod:`~oracles.excitation.kernel` -- :class:`Certificate` and the :class:`Kernel` that verifies it;
* :mod:`~oracles.excitation.deciders` -- :func:`decide`: the search for certificates;
* :mod:`~oracles.excitation.prefix_evidence` -- evidence on prefixes (never a proof);
* :mod:`~oracles.excitation.constructions` -- Theorems 11-12, Corollary 4, Proposition 7 as
  transformations of certificates;
* :mod:`~oracles.excitation.certificates` -- ``ltf-excitation/1`` files and :func:`check_file`;
* :mod:`~oracles.excitation.rls_consequence` -- what a classification means for RLS ((7.9)-(7.10));
* :mod:`~oracles.excitation.generator` -- :func:`generate`: certified counterexamples;
* :mod:`~oracles.excitation.plot` -- window diagrams (Figures 7.1-7.4);
* :mod:`~oracles.excitation.cli` -- ``ltf excitation``.

Example::

    from oracles.excitation import Family, decide, check_document, document
    f = Family.scalar("1/(k+1)^2", repeat=2)        # the thesis's GPE-2 sequence 1, 1, 1/4, 1/4, ...
    d = decide(f)                                   # has GPE-2, GPE-1; lacks PE, WPE, MEOP, OP, 7.15
    assert check_document(document(f, d.certificates)).exit_code == 0
"""

from oracles.excitation import constructions, definitions, grammar, series
from oracles.excitation.certificates import SCHEMA, CheckReport, check_document, check_file, document, write_document
from oracles.excitation.deciders import Decision, decide
from oracles.excitation.definitions import CLASSES, LEVEL
from oracles.excitation.generator import Generated, GenerationError, generate, separable_pairs
from oracles.excitation.kernel import Certificate, Kernel, Verdict
from oracles.excitation.prefix_evidence import evidence
from oracles.excitation.rls_consequence import consequence, error_trajectory
from oracles.excitation.sequences import ExcitationFormatError, Family, Pattern, Prefix, Term, from_json

__all__ = [
    "Family",
    "Prefix",
    "Term",
    "Pattern",
    "from_json",
    "ExcitationFormatError",
    "CLASSES",
    "LEVEL",
    "Certificate",
    "Kernel",
    "Verdict",
    "decide",
    "Decision",
    "evidence",
    "consequence",
    "error_trajectory",
    "generate",
    "Generated",
    "GenerationError",
    "separable_pairs",
    "SCHEMA",
    "CheckReport",
    "check_document",
    "check_file",
    "document",
    "write_document",
    "constructions",
    "definitions",
    "grammar",
    "series",
]
