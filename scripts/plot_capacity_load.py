"""The cell load over time of recorded runs in one figure (docs/capacity.md): for each bag, the
highest AVs under a BS / its N over time, as ``ccav eval`` measures it (capacity line).

    . scripts/env.sh && .venv/bin/python scripts/plot_capacity_load.py OUT.png LABEL=BAG...
"""

from __future__ import annotations

import pathlib
import sys

from rclpy.serialization import deserialize_message

from ccav_bringup.bag import iter_raw_messages
from ccav_bringup.traffic_eval import TrafficMessages
from ccav_core.capacity.measured import load_over_time, measured_stays
from ccav_core.cctc.association import serving_association
from ccav_core.experiments.flow_figure import plot_capacity_load
from ccav_core.model.scenario import load_scenario_text
from ccav_ros.conversions import cell_map_from_msg, gamma_topic
from ccav_ros.interfaces import interface_class


def run_load(bag: str):
    traffic, scenario_text, cells = TrafficMessages(), None, {}
    for topic, type_name, data, _log, _publish in iter_raw_messages(bag):
        if traffic.take(topic, type_name, data):
            continue
        if topic == "/ccav/scenario":
            scenario_text = deserialize_message(data, interface_class(type_name)).data
        elif topic.startswith("/ccav/cell_maps/"):
            cells[topic] = (type_name, data)  # the last one counts
    scenario = load_scenario_text(scenario_text, bag)
    type_name, data = cells[f"/ccav/{gamma_topic(scenario.gamma_mbps)}"]
    cell_map = cell_map_from_msg(
        deserialize_message(data, interface_class(type_name)), scenario.network.segment_length_m
    )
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
