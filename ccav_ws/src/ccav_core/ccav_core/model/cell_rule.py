"""Which connected components of a BS's covered road are its gamma-rate cells (paper, section
II-B; the builder: ``ccav_core.cells.builder``). A scenario names one (``cell_rule``); the rate
map, the offline commands and the experiment build their cells with it."""

from __future__ import annotations

from enum import StrEnum

from ccav_core.errors import CcavError


class CellRule(StrEnum):
    """``coverage``: every component is a cell, so every covered metre lies in some cell and a
    BS may hold several cells or none; ``paper``: the component holding the BS (the paper's
    condition 2), one cell per BS."""

    COVERAGE = "coverage"
    PAPER = "paper"


DEFAULT_CELL_RULE = CellRule.COVERAGE
# Handover tolerance (``coverage`` rule): two cells' runs on one segment connect where the
# uncovered gap between them is at most this long; 0 (the default): only where they touch.
MAX_HANDOVER_TOLERANCE_M = 100.0


def cell_rule(value: str | CellRule, error: type[CcavError] = CcavError) -> CellRule:
    """``value`` as a CellRule, else ``error`` naming the valid ones."""
    try:
        return CellRule(value)
    except ValueError:
        names = ", ".join(r.value for r in CellRule)
        raise error(f"cell_rule: must be one of {names}, got {value!r}") from None


def handover_tolerance(value: float, rule: CellRule, error: type[CcavError] = CcavError) -> float:
    """``value`` as a handover tolerance in metres: finite, in [0, MAX_HANDOVER_TOLERANCE_M],
    and 0 under the ``paper`` rule (its cells connect only where they share a bin or an RI)."""
    tolerance_m = float(value)
    if not 0.0 <= tolerance_m <= MAX_HANDOVER_TOLERANCE_M:
        raise error(
            f"handover_tolerance_m: must lie in [0, {MAX_HANDOVER_TOLERANCE_M:g}] m, got {value!r}"
        )
    if rule is CellRule.PAPER and tolerance_m > 0.0:
        raise error("handover_tolerance_m: must be 0 under cell_rule paper")
    return tolerance_m
