"""The paper's findings: the criteria, their numbers on a run, and the report's paragraph.

- :mod:`~mrcal.report.findings.criteria`: each run-up finding as one measure against one
  bound (:data:`FINDINGS`), with its margin and verdict;
- :mod:`~mrcal.report.findings.numbers`: the measures, computed from the run-ups' columns by
  the stage ``simulate`` into summary.json (:func:`finding_numbers`);
- :mod:`~mrcal.report.findings.paragraph`: the report's sentences, from the files the stages
  wrote (:func:`findings`).
"""

from mrcal.report.findings.criteria import (FINDINGS, MARGINAL, NEAR_CRITICAL, SETTLE_TIME, Bound,
                                            Finding, margins, verdict, verdicts)
from mrcal.report.findings.numbers import finding_numbers
from mrcal.report.findings.paragraph import findings, verdict_rows, why_sentences

__all__ = ["FINDINGS", "MARGINAL", "NEAR_CRITICAL", "SETTLE_TIME", "Bound", "Finding",
           "finding_numbers", "findings", "margins", "verdict", "verdict_rows", "verdicts",
           "why_sentences"]
