"""A case's [tolerances] judged on its metrics (harness.compare.metrics),
and, given a baseline of earlier metrics, the regression check.

A check passes when the metric (max, final or RMS of the pair's
difference) is within the tolerance's limit, and, with a baseline, when it
has not grown beyond the baseline by more than the tolerance's `regression`
fraction (plus a floor of 1e-6 of the limit, so that round-off far below
the limit is not called a regression).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from harness.case import CaseError
from harness.compare.quantities import DIFFERENCE_QUANTITIES


@dataclass
class Check:
    case: str
    name: str
    pair: str
    quantity: str
    metric: str
    value: float
    limit: float
    reason: str
    baseline: float | None = None
    passed: bool = True
    why: str = ""
    skipped: str = ""  # why it was not judged (an engine of its pair left out of this run); passed stays True


def check_quantities(case) -> None:
    """CaseError for a tolerance on a quantity no pair's differences have
    (asked by check and before flying, not found by the gate afterwards)."""
    for t in case.tolerances:
        if t.quantity not in DIFFERENCE_QUANTITIES:
            raise CaseError(case.path, f"tolerances.{t.name}.quantity",
                            f"{t.quantity!r} is no difference quantity (harness/compare/differences.py: {', '.join(DIFFERENCE_QUANTITIES)})")
    if case.sweep is not None and case.sweep.worst_quantity not in DIFFERENCE_QUANTITIES:
        raise CaseError(case.path, "sweep.worst_quantity",
                        f"{case.sweep.worst_quantity!r} is no difference quantity (harness/compare/differences.py: {', '.join(DIFFERENCE_QUANTITIES)})")


def metric_value(metrics: dict, pair: str, quantity: str, metric: str) -> float:
    """metrics[pair][quantity][metric]; `final` as its magnitude."""
    m = metrics[pair][quantity]
    return abs(m["final"]) if metric == "final" else m[metric]


def judge(case, metrics: dict, baseline: dict | None = None, flown=None) -> list[Check]:
    """The checks of one flown case (KeyError: a tolerance names a pair or
    quantity the metrics have not got).  `flown`: the engines this run was
    asked to fly, when fewer than the case's (`--engines`); a tolerance on
    a pair with an engine of the case left out is skipped, saying so."""
    checks = []
    for t in case.tolerances:
        pair = "-".join(t.pair)
        left_out = [e for e in t.pair if flown is not None and e in case.engines and e not in flown]
        if left_out:
            checks.append(Check(case.name, t.name, pair, t.quantity, t.metric, math.nan, t.limit, t.reason,
                                skipped=f"{' and '.join(left_out)} not flown in this run"))
            continue
        value = metric_value(metrics, pair, t.quantity, t.metric)
        check = Check(case.name, t.name, pair, t.quantity, t.metric, value, t.limit, t.reason)
        if not math.isfinite(value):  # NaN > limit is false: it passed every limit
            check.passed, check.why = False, f"the metric is {value}: no limit can judge it"
        elif value > t.limit:
            check.passed, check.why = False, f"{value:.3g} exceeds the limit {t.limit:.3g}"
        if baseline is not None:
            try:
                old = metric_value(baseline, pair, t.quantity, t.metric)
            except KeyError:
                old = None
            check.baseline = old
            if old is not None and not math.isfinite(old):  # value > NaN is false: the regression check could never fail
                check.passed = False
                check.why = (check.why + "; " if check.why else "") + f"the baseline's value is {old}: make the baseline again"
            elif old is not None and value > old * (1.0 + t.regression) + 1e-6 * t.limit:
                check.passed = False
                check.why = (check.why + "; " if check.why else "") + f"grew from the baseline {old:.3g} by more than {100 * t.regression:g} %"
        checks.append(check)
    return checks
