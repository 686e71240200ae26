"""The cell load over time of recorded runs in one figure (docs/capacity.md): for each bag, the
highest AVs under a BS / its N over time, as ``ccav eval`` measures it (capacity line).

    . scripts/env.sh && .venv/bin/python scripts/plot_capacity_load.py OUT.png LABEL=BAG...
"""

from __future__ import annotations

import pathlib
import sys

from ccav_bringup.evaluate import read_recording
from ccav_core.capacity.measured import load_over_time, measured_stays
from ccav_core.cctc.association import serving_association
from ccav_core.experiments.flow_figure import plot_capacity_load
from ccav_core.model.scenario import load_scenario_text
from ccav_ros.conversions import cell_map_from_msg


def run_load(bag: str):
    recording = read_recording([bag])
    scenario = load_scenario_text(recording.scenario_text, bag)
    cell_map = cell_map_from_msg(
        recording.last_cell_map(scenario.gamma_mbps), scenario.network.segment_length_m
    )
    traffic = recording.traffic
    t_s, avs, segments, offsets_m, _speeds = traffic.trip_samples(scenario.network)
    stays = measured_stays(
        serving_association(scenario.network, cell_map), t_s, avs, segments, offsets_m
    )
    return load_over_time(stays, traffic.capacity_avs())


def main() -> None:
    out, *runs = sys.argv[1:]
    series = {label: run_load(bag) for label, bag in (run.split("=", 1) for run in runs)}
    print(plot_capacity_load(series, pathlib.Path(out)))


if __name__ == "__main__":
    main()
