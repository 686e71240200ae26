"""Replay evaluation: trips, metrics and figures from one MCAP recording alone (no live nodes).

Reads /ccav/trip_results (also the re-routes of tracked trips and the coverage they saved), the
last /ccav/cell_maps/gamma_<g> and /ccav/scenario (the scenario
YAML the fleet ran, with its road network file and BS sites embedded: the bag needs no other
file); messages are taken in file order, so evaluating the same bag twice gives identical numbers.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import pathlib
from collections.abc import Sequence

from rclpy.serialization import deserialize_message

from ccav_bringup.bag import bag_info, iter_raw_messages
from ccav_bringup.traffic_eval import TrafficMessages, format_flows, plot_flow_measurement
from ccav_core.errors import CcavError
from ccav_core.experiments.metrics import AlgorithmSummary, TripOutcome, format_table, summarise
from ccav_core.experiments.plots import plot_cdfs, plot_route_map
from ccav_core.model.scenario import ScenarioError, load_scenario_text
from ccav_core.sim.measured_flows import FlowMeasurement
from ccav_ros.conversions import cell_map_from_msg, gamma_topic
from ccav_ros.interfaces import interface_class

TRIP_TOPIC = "/ccav/trip_results"
SCENARIO_TOPIC = "/ccav/scenario"


class NotAnEvaluableBag(CcavError):
    """The recording has no trip results, no scenario, or a scenario that cannot be loaded alone."""


@dataclasses.dataclass(frozen=True)
class RerouteSummary:
    """Re-routes of one algorithm's tracked trips (TripResult.reroutes) and the coverage they
    saved: mean P_c of the re-routed trips as driven minus had they kept their first route."""

    algorithm: str
    rerouted_trips: int
    reroutes: int
    mean_covered_fraction: float  # of the re-routed trips, as driven
    mean_first_route_covered_fraction: float  # the same trips on their first routes

    @property
    def coverage_saved(self) -> float:
        return self.mean_covered_fraction - self.mean_first_route_covered_fraction


def reroute_summaries(trips) -> list[RerouteSummary]:
    """One RerouteSummary per algorithm of the TripResults (zeros and NaN when none re-routed)."""
    summaries = []
    for algorithm in sorted({t.algorithm for t in trips}):
        rerouted = [t for t in trips if t.algorithm == algorithm and t.route_found and t.reroutes]
        mean = (lambda values: sum(values) / len(values)) if rerouted else (lambda _v: math.nan)
        summaries.append(
            RerouteSummary(
                algorithm,
                len(rerouted),
                sum(t.reroutes for t in rerouted),
                mean([t.covered_fraction for t in rerouted]),
                mean([t.first_route_covered_fraction for t in rerouted]),
            )
        )
    return summaries


@dataclasses.dataclass(frozen=True)
class Evaluation:
    summaries: list[AlgorithmSummary]
    outcomes: list[TripOutcome]
    figures: list[pathlib.Path]
    gamma_mbps: float
    flows: FlowMeasurement | None = None  # Lemma 1 / 2 in traffic (the fleet's AV states)
    reroutes: list[RerouteSummary] = dataclasses.field(default_factory=list)


def evaluate(
    bag: pathlib.Path | str | Sequence[pathlib.Path | str], output_dir: pathlib.Path
) -> Evaluation:
    """Evaluate one recording, or the files of one run in order (a restarted recorder's splits)."""
    bags = [bag] if isinstance(bag, (str, pathlib.Path)) else list(bag)
    trips, scenario_text, cell_messages = [], None, {}
    traffic = TrafficMessages()
    for topic, type_name, data, _log, _publish in (
        m for path in bags for m in iter_raw_messages(path)
    ):
        if traffic.take(topic, type_name, data):
            continue
        if topic == TRIP_TOPIC:
            trips.append(deserialize_message(data, interface_class(type_name)))
        elif topic == SCENARIO_TOPIC:
            scenario_text = deserialize_message(data, interface_class(type_name)).data
        elif topic.startswith("/ccav/cell_maps/"):
            cell_messages[topic] = (type_name, data)  # the last one counts
    if not trips or scenario_text is None:
        torn = [
            path for path in bags if not bag_info(path).complete
        ]  # a killed recorder lost its last chunk
        if torn:
            raise NotAnEvaluableBag(
                f"{torn[0]}: a torn recording (no summary or footer) without {TRIP_TOPIC} and "
                f"{SCENARIO_TOPIC}; `ccav bag recover {torn[0]}` rewrites what it holds into "
                "a complete file, and a `ccav demo` run that ends by itself records them"
            )
        raise NotAnEvaluableBag(
            f"{', '.join(map(str, bags))}: needs {TRIP_TOPIC} and {SCENARIO_TOPIC} "
            "(record a `ccav demo` run)"
        )
    try:
        scenario = load_scenario_text(scenario_text, f"{bags[0]}:{SCENARIO_TOPIC}")
    except ScenarioError as error:  # e.g. a bag recorded before scenarios were self-contained
        raise NotAnEvaluableBag(
            f"{bags[0]}: the recorded scenario cannot be loaded: {error}"
        ) from error
    gamma_mbps = trips[0].gamma_mbps
    outcomes = [
        TripOutcome(t.algorithm, t.route_found, t.trip_duration_s, t.covered_fraction)
        for t in trips
    ]
    summaries = summarise(outcomes)
    output_dir.mkdir(parents=True, exist_ok=True)
    figures = plot_cdfs(outcomes, output_dir, gamma_mbps)
    topic = f"/ccav/{gamma_topic(gamma_mbps)}"
    flows = None
    if topic in cell_messages:
        type_name, data = cell_messages[topic]
        cell_map = cell_map_from_msg(
            deserialize_message(data, interface_class(type_name)), scenario.network.segment_length_m
        )
        flows = traffic.measure(scenario.network, cell_map)
        if flows is not None and flows.cells:
            figures.append(plot_flow_measurement(flows, output_dir / "lemma_flows.png"))
        by_trip: dict[int, dict[str, list[int]]] = {}
        for t in trips:
            if t.route_found:
                by_trip.setdefault(t.trip_id, {})[t.algorithm] = list(t.segment_ids)
        algorithms = {t.algorithm for t in trips}
        query = next(
            (trip for trip, routes in sorted(by_trip.items()) if set(routes) == algorithms), None
        )
        if query is not None:
            first = next(t for t in trips if t.trip_id == query)
            figures.append(
                plot_route_map(
                    scenario.network,
                    cell_map,
                    scenario.bs_xy_m,
                    by_trip[query],
                    output_dir / "route_map.png",
                    f"Trip {query}: RI {first.start_intersection} to RI {first.goal_intersection}, "
                    f"gamma = {gamma_mbps:g} Mbit/s",
                )
            )
    with open(output_dir / "summary.csv", "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow([f.name for f in dataclasses.fields(AlgorithmSummary)])
        writer.writerows(dataclasses.astuple(s) for s in summaries)
    return Evaluation(summaries, outcomes, figures, gamma_mbps, flows, reroute_summaries(trips))


def print_evaluation(evaluation: Evaluation) -> None:
    print(f"gamma = {evaluation.gamma_mbps:g} Mbit/s, {len(evaluation.outcomes)} trips")
    print(format_table(evaluation.summaries))
    if evaluation.flows is not None and evaluation.flows.cells:
        print(format_flows(evaluation.flows))
    for r in evaluation.reroutes:
        if r.reroutes:
            print(
                f"{r.algorithm}: {r.reroutes} re-routes in {r.rerouted_trips} trips; their mean "
                f"P_c {r.mean_covered_fraction:.1%} vs {r.mean_first_route_covered_fraction:.1%} "
                f"on their first routes (coverage saved {100 * r.coverage_saved:+.1f} points)"
            )
    if not any(r.reroutes for r in evaluation.reroutes):
        print("re-routes: none")
    for path in evaluation.figures:
        print(f"figure: {path}")
