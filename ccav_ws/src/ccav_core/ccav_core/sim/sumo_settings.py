"""How the SUMO co-simulation runs (``SumoSettings``): apart from ``sumo_cosim`` so that reading
its defaults (the parameter table, every node's start) imports neither sumolib nor the engine."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class SumoSettings:
    """How SUMO runs; times in SUMO seconds."""

    step_length_s: float = 1.0
    background_period_s: float = 2.0  # one background trip per this many s; 0: none
    background_end_s: float = 7200.0
    warmup_s: float = 120.0
    time_to_teleport_s: float = 300.0  # SUMO's jam resolution; AV teleports are counted
    gui: bool = False  # sumo-gui over TraCI instead of libsumo (needs a display)
    work_dir: Path | None = None  # generated net and demand (None: a temporary directory)
