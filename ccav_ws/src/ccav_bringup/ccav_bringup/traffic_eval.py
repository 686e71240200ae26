"""The `ccav eval` section on Lemma 1 / Lemma 2 in traffic: from a recording's trip samples (the
positions and speeds of the AVs' rate reports), cell controls and channel allocation
(ccav_core.sim.measured_flows), a table and a figure."""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.types import CellMap
from ccav_core.experiments.flow_figure import plot_flow_measurement
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.sim.measured_flows import ControllerPoint, FlowMeasurement, measure_flows, spread

__all__ = [
    "TrafficMessages",
    "format_allocation_objectives",
    "format_flows",
    "plot_flow_measurement",
]
REPORTS_TOPIC = "/ccav/rate_report_batches"
ALLOCATION_TOPIC = "/ccav/channel_allocation"
CONTROL_TOPIC = re.compile(r"^/ccav/bs_(\d+)/cell_control$")


class TrafficMessages:
    """Collects, in file order, what the flow measurement needs: the trips' samples (from the
    signed report batches, which the recorder keeps whole, unlike the per-AV state stream), the
    last cell control of each BS, the last channel allocation and every allocation's objective
    label."""

    def __init__(self) -> None:
        self._samples: dict[tuple[str, int], tuple[float, float, float]] = {}  # (AV, ns) -> x, y, v
        self._controls: dict[int, object] = {}
        self._allocation = None
        self._objectives: list[str] = []

    @staticmethod
    def wants(topic: str) -> bool:
        """Whether messages of this topic are among those."""
        return topic in (REPORTS_TOPIC, ALLOCATION_TOPIC) or CONTROL_TOPIC.match(topic) is not None

    def take(self, topic: str, message) -> None:
        """Keep one (decoded) message of a topic it ``wants``."""
        if topic == REPORTS_TOPIC:
            published_ns = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
            # a trip batch reports samples already driven; a survey batch, its whole drive ahead
            if message.stamps_ns and max(message.stamps_ns) <= published_ns + 1000:
                for row in zip(
                    message.av_ids, message.stamps_ns, message.x_m, message.y_m, message.speeds_mps
                ):
                    self._samples[(row[0], row[1])] = row[2:]  # one per sample, not per BS
        elif topic == ALLOCATION_TOPIC:
            self._allocation = message
            self._objectives.append(message.objective)
        else:
            self._controls[int(CONTROL_TOPIC.match(topic).group(1))] = message

    def allocation_objectives(self) -> tuple[str, ...]:
        """The objective label of every recorded channel allocation, in file order: the one the
        allocator met, e.g. its max-min fallback where Lemma 2's flows cannot match."""
        return tuple(self._objectives)

    def trip_samples(self, network: RoadNetwork) -> tuple[NDArray, ...]:
        """The trips' samples map-matched to segments: (t_s, AV ids, segments, offsets_m,
        speeds_mps)."""
        keys = list(self._samples)
        xyv = np.array([self._samples[k] for k in keys], dtype=np.float64).reshape(-1, 3)
        segments, offsets_m, _distance = network.project(xyv[:, :2])
        t_s = np.array([ns for _av, ns in keys], dtype=np.float64) * 1e-9
        avs = np.array([av for av, _ns in keys])
        return (
            t_s,
            avs,
            np.asarray(segments, dtype=np.int64),
            np.asarray(offsets_m, dtype=np.float64),
            xyv[:, 2],
        )

    def capacity_avs(self) -> dict[int, int]:
        """Each BS's N, from its last cell control."""
        return {bs: int(c.max_controllable_avs) for bs, c in self._controls.items()}

    def measure(self, network: RoadNetwork, cell_map: CellMap) -> FlowMeasurement | None:
        """The measurement (samples map-matched to segments), or None without trip samples or
        controls."""
        if not self._samples or not self._controls:
            return None
        t_s, avs, segments, offsets_m, speeds = self.trip_samples(network)
        controllers = {
            bs: ControllerPoint(
                c.optimal_speed_mps,
                c.max_controllable_avs,
                c.lanes,
                c.road_area_m2,
                c.allocated_channels,
                c.cell_sum_flow_av_per_min,
            )
            for bs, c in self._controls.items()
        }
        allocation = self._allocation
        channels = (
            dict(zip(allocation.bs_ids, allocation.channels))
            if allocation is not None
            else {bs: c.allocated_channels for bs, c in self._controls.items()}
        )
        lane_width_m = next(iter(self._controls.values())).parameters.lane_width_m
        return measure_flows(
            network,
            cell_map,
            t_s,
            avs,
            segments,
            offsets_m,
            speeds,
            controllers,
            channels,
            lane_width_m,
        )


def _number(value: float, digits: int = 1) -> str:
    return f"{value:.{digits}f}" if math.isfinite(value) else ("∞" if value > 0 else "–")


def format_allocation_objectives(objectives: Sequence[str]) -> str:
    """One line: how many allocations the recording holds, the count of each objective label
    (in order of first use) and the last one's (whose channels the flow predictions take)."""
    if not objectives:
        return "channel allocations: none recorded (predictions use the cell controls' channels)"
    counts = Counter(objectives)
    used = ", ".join(f"{label} ×{n}" for label, n in counts.items())
    return f"channel allocations: {len(objectives)} recorded, objective {used}; the last: {objectives[-1]}"


def format_flows(flows: FlowMeasurement) -> str:
    """Markdown: the cells the AVs drove through, then the roads' flow spreads."""
    lines = [
        f"Traffic flows (Lemma 1, Lemma 2) over {flows.window_s:.0f} s of trips, from the AVs' samples "
        "(measured: AV visits per minute, trip starts included; docs/traffic_measured.md):",
        "| cell | v* (m/s) | N | mean AVs | mean speed (m/s) | measured (AVs/min) "
        "| of them trip starts | m driven per visit | C / (W L) (m) "
        "| eq. (flow) at measured (AVs/min) | L / L as visits count "
        "| eq. (flow) with that L (AVs/min) | Lemma 1 F_m* (AVs/min) |",
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
        "| ---: |",
    ]
    for c in flows.cells:
        if c.mean_avs > 0:
            lines.append(
                f"| {c.bs_id} | {_number(c.optimal_speed_mps)} | {c.max_controllable_avs} "
                f"| {_number(c.mean_avs, 2)} | {_number(c.mean_speed_mps)} "
                f"| {_number(c.measured_av_per_min, 2)} | {_number(c.trip_starts_av_per_min, 2)} "
                f"| {_number(c.driven_per_visit_m, 0)} | {_number(c.lane_length_per_lane_m, 0)} "
                f"| {_number(c.model_at_measured_av_per_min, 2)} | {c.lanes} / {c.entry_lanes} "
                f"| {_number(c.model_entry_lanes_av_per_min, 2)} "
                f"| {_number(c.lemma1_capacity_av_per_min)} |"
            )
    roads = flows.roads
    if roads:
        lines += [
            "",
            f"Flows along the {len(roads)} one-way roads crossing two or more cells "
            "(spread = max / min of a road's flows along its cells; 1 = equal, Lemma 2's condition):",
            "| flows | median spread | roads with spread <= 1.05 |",
            "| --- | ---: | ---: |",
        ]
        for label, per_road in (
            ("measured (AV visits per minute)", [r.measured_av_per_min for r in roads]),
            ("Lemma 2 allocation (predicted)", [r.lemma2_av_per_min for r in roads]),
            ("equal split (predicted)", [r.equal_split_av_per_min for r in roads]),
        ):
            spreads = np.array([spread(f) for f in per_road])
            lines.append(
                f"| {label} | {_number(float(np.median(spreads)), 2)} "
                f"| {np.mean(spreads <= 1.05):.0%} |"
            )
    return "\n".join(lines)
