"""Traffic control on overlapping cells (docs/traffic_control.md): how many BSs end with L = 0 or N
= 0.

Per network (the Manhattan grid, the packaged city, SUMO's DRT and bs3d with a 9-BS lattice and
a random ESM), on the model cells at the scenario's gamma (ccav_core.offline.model_cell_maps):
each BS's L and C (ccav_core.cctc.traffic_geometry), its v* (Lemma 1 on one channel) at the
controllers' default parameters, Lemma 2's allocation over the roads as the allocator solves it
(B_0 = 10, max total throughput, continuous; bottlenecks only when no allocation equalises every
road), and N = N_Gamma^{v*}(B). Prints one Markdown table.

    . scripts/env.sh && .venv/bin/python scripts/bench_association.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from ccav_cell_controller.cell_controller_node import MODEL_PARAMETERS
from ccav_core.cctc.cell_kpi import (
    CctcParameters,
    cell_sum_flow_av_per_min,
    max_avs_per_channel,
    max_controllable_avs,
    maximise_cell_flow,
)
from ccav_core.cctc.channel_allocation import (
    DEFAULT_TOTAL_CHANNELS,
    Cell,
    ChannelAllocationError,
    allocate_channels,
)
from ccav_core.cctc.traffic_geometry import cell_geometry, cell_lanes, roads_through_cells
from ccav_core.model.scenario import Scenario, load_scenario
from ccav_core.offline import model_cell_maps
from ccav_ros.parameter_table import spec

SCENARIOS = Path(__file__).resolve().parents[1] / "ccav_ws/src/ccav_core/ccav_core/scenarios"
SUMO_NETS = {"DRT": "tools/game/DRT/osm.net.xml", "bs3d": "tools/game/bs3d/bs.net.xml"}


def scenarios(work: Path) -> dict[str, Scenario]:
    import sumo

    loaded = {
        name: load_scenario(str(SCENARIOS / f"{name}.yaml")) for name in ("manhattan", "city")
    }
    for name, relative in SUMO_NETS.items():
        path = work / f"{name}.yaml"
        path.write_text(
            f"network: {{kind: sumo, path: '{Path(sumo.SUMO_HOME) / relative}'}}\n"
            "base_stations: {count: 9}\nesm: {kind: random}\n"
        )
        loaded[name] = load_scenario(str(path))
    return loaded


def measure(scenario: Scenario) -> dict[str, int]:
    (cells,) = model_cell_maps(scenario, [scenario.gamma_mbps])
    network = scenario.network
    defaults = {name: spec("cell_controller", name).default for name in MODEL_PARAMETERS}
    params = CctcParameters(carrier_frequency_hz=scenario.radio.carrier_frequency_hz, **defaults)
    roads = roads_through_cells(network, cells)
    with_cells = sorted({c.bs_id for c in cells.cells if not c.is_empty})
    geometry = {
        bs: cell_geometry(network, cells, bs, params.lane_width_m, roads) for bs in with_cells
    }
    serving = [bs for bs, g in geometry.items() if g is not None]
    speed = {bs: maximise_cell_flow(params, geometry[bs], 1.0).speed_mps for bs in serving}
    lanes = cell_lanes(roads)
    phi = {
        bs: float(
            cell_sum_flow_av_per_min(
                max_avs_per_channel(speed[bs], params), speed[bs], geometry[bs], params
            )
        )
        for bs in serving
    }
    alive = [Cell(str(bs), phi[bs], lanes[str(bs)]) for bs in serving if phi[bs] > 0]
    known = {c.name for c in alive}
    kept = [r for r in roads if all(p.cell in known for p in r.segments)]
    try:
        result = allocate_channels(alive, kept, DEFAULT_TOTAL_CHANNELS)
    except ChannelAllocationError:  # as the allocator: bottleneck flows alone
        result = allocate_channels(alive, kept, DEFAULT_TOTAL_CHANNELS, match_flows=False)
    channels = {int(name): b for name, b in result.channels.items()}
    n = {  # a BS without a geometry publishes no operating point: N = 0
        bs: int(max_controllable_avs(speed[bs], params, channels.get(bs, 0.0)))
        if bs in speed
        else 0
        for bs in with_cells
    }
    return {
        "cells": sum(not c.is_empty for c in cells.cells),
        "BSs with cells": len(with_cells),
        "BSs with L >= 1": len(serving),
        "BSs with cells, L = 0": len(with_cells) - len(serving),
        "BSs with cells, N = 0": sum(n[bs] == 0 for bs in with_cells),
        "BSs with L >= 1, N = 0": sum(n[bs] == 0 for bs in serving),
        "of which B = 0": sum(n[bs] == 0 and channels.get(bs, 0.0) == 0 for bs in serving),
    }


def main() -> None:
    with tempfile.TemporaryDirectory() as work:
        rows = {name: measure(s) for name, s in scenarios(Path(work)).items()}
    columns = list(next(iter(rows.values())))
    print("| network | " + " | ".join(columns) + " |")
    print("| --- |" + " ---: |" * len(columns))
    for name, row in rows.items():
        print(f"| {name} | " + " | ".join(str(row[c]) for c in columns) + " |")


if __name__ == "__main__":
    main()
