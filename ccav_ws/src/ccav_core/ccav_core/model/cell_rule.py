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


def cell_rule(value: str | CellRule, error: type[CcavError] = CcavError) -> CellRule:
    """``value`` as a CellRule, else ``error`` naming the valid ones."""
    try:
        return CellRule(value)
    except ValueError:
        names = ", ".join(r.value for r in CellRule)
        raise error(f"cell_rule: must be one of {names}, got {value!r}") from None
