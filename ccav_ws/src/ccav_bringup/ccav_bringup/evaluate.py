"""Replay evaluation: trips, metrics and figures from one MCAP recording alone (no live nodes).

Reads /ccav/trip_results (also the tracked trips' re-routes by reason and the coverage and trips
they saved against keeping their first routes), the /ccav/track_route action as recorded
(goals, feedback, results: the re-routes by algorithm and reason, ``ActionRecord``), the
last /ccav/cell_maps/gamma_<g> and /ccav/scenario (the scenario
YAML the fleet ran, with its road network file and BS sites embedded: the bag needs no other
file); messages are taken in file order, so evaluating the same bag twice gives identical numbers.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import pathlib
import statistics
from collections.abc import Callable, Sequence

from ccav_bringup.bag import MessageDecoder, bag_info, iter_raw_messages, recorded_definitions
from ccav_bringup.progress import Status
from ccav_bringup.recorded_trust import format_signatures, recorded_signatures
from ccav_bringup.traffic_eval import (
    TrafficMessages,
    format_allocation_objectives,
    format_flows,
    plot_flow_measurement,
)
from ccav_bringup.view_scene import (
    CELL_MAPS_PREFIX,
    FEEDBACK_TOPIC,
    RESULT_EVENT_TOPIC,
    SEND_GOAL_EVENT_TOPIC,
)
from ccav_core.capacity.measured import (
    CapacityMeasurement,
    format_capacity,
    load_over_time,
    measure_capacity,
    measured_stays,
)
from ccav_core.cctc.association import serving_association
from ccav_core.cells.types import CellMap
from ccav_core.errors import CcavError
from ccav_core.experiments.flow_figure import plot_capacity_load
from ccav_core.experiments.metrics import (
    SUMMARY_CSV_COLUMNS,
    AlgorithmSummary,
    TripOutcome,
    format_table,
    summarise,
    summary_csv_rows,
)
from ccav_core.experiments.plots import plot_cdfs, plot_route_map
from ccav_core.model.scenario import Scenario, load_scenario_text
from ccav_core.model.scenario_errors import ScenarioError
from ccav_core.routing.tracking import track_reason_name
from ccav_core.sim.fleet import is_success
from ccav_core.sim.measured_flows import FlowMeasurement
from ccav_core.trust.envelope import RecordedSignatures
from ccav_ros.conversions import cell_map_from_msg, gamma_topic

TRIP_TOPIC = "/ccav/trip_results"
SCENARIO_TOPIC = "/ccav/scenario"
TRACK_ACTION = "/ccav/track_route/_action"


class NotAnEvaluableBag(CcavError):
    """The recording has no trip results, no scenario, or a scenario that cannot be loaded alone."""


@dataclasses.dataclass(frozen=True)
class TrackingSummary:
    """One algorithm's tracked trips (TripResult.tracked, a route found): their re-routes by
    reason, P_c as driven against P_c had each kept its first route (the fleet judges both
    under the same time-varying radio model), and the trips the re-routes saved or lost."""

    algorithm: str
    tracked_trips: int
    rerouted_trips: int
    reroutes_by_reason: dict[str, int]  # Reason name (lower case) -> re-routes taken
    covered_fraction: tuple[float, float]  # (mean, median) P_c of the re-routed trips, driven
    first_route_covered_fraction: tuple[float, float]  # the same trips on their first routes
    saved_trips: int  # covered all the way as driven, not on the first route
    lost_trips: int  # covered all the way on the first route, not as driven

    @property
    def reroutes(self) -> int:
        return sum(self.reroutes_by_reason.values())

    @property
    def coverage_saved(self) -> float:
        """Mean P_c of the re-routed trips as driven minus on their first routes (NaN: none)."""
        return self.covered_fraction[0] - self.first_route_covered_fraction[0]


def tracking_summaries(trips) -> list[TrackingSummary]:
    """One TrackingSummary per algorithm with tracked trips among these TripResults."""
    summaries = []
    for algorithm in sorted({t.algorithm for t in trips if t.tracked}):
        tracked = [t for t in trips if t.algorithm == algorithm and t.tracked and t.route_found]
        rerouted = [t for t in tracked if t.reroutes]
        by_reason: dict[str, int] = {}
        for t in rerouted:
            for code in t.reroute_reasons:
                name = track_reason_name(code)
                by_reason[name] = by_reason.get(name, 0) + 1
        first_success = [is_success(t.first_route_covered_fraction) for t in tracked]
        summaries.append(
            TrackingSummary(
                algorithm,
                len(tracked),
                len(rerouted),
                dict(sorted(by_reason.items())),
                _mean_median([t.covered_fraction for t in rerouted]),
                _mean_median([t.first_route_covered_fraction for t in rerouted]),
                sum(t.success and not first for t, first in zip(tracked, first_success)),
                sum(first and not t.success for t, first in zip(tracked, first_success)),
            )
        )
    return summaries


@dataclasses.dataclass
class ActionRecord:
    """/ccav/track_route as recorded (ccav_ros.action_introspection): each goal's algorithm
    (its send_goal event), its re-routes by reason (feedback with route_revision > 0) and the
    goals that ended (get_result events)."""

    algorithm_of_goal: dict[bytes, str] = dataclasses.field(default_factory=dict)
    reroutes: dict[bytes, list[str]] = dataclasses.field(default_factory=dict)
    results: int = 0

    @staticmethod
    def wants(topic: str) -> bool:
        """Whether the topic is one of the action's."""
        return topic in (FEEDBACK_TOPIC, SEND_GOAL_EVENT_TOPIC, RESULT_EVENT_TOPIC)

    def take(self, topic: str, message) -> None:
        """Fold one (decoded) message of a topic it ``wants`` in."""
        if topic == FEEDBACK_TOPIC:
            goal = bytes(message.goal_id.uuid)
            self.reroutes.setdefault(goal, [])
            if message.feedback.route_revision > 0:
                self.reroutes[goal].append(track_reason_name(message.feedback.reason))
        elif topic == SEND_GOAL_EVENT_TOPIC:
            for request in message.request:
                self.algorithm_of_goal[bytes(request.goal_id.uuid)] = (
                    request.goal.algorithm or "two_layer"
                )
        else:
            self.results += len(message.response)

    def by_algorithm(self) -> dict[str, dict[str, int]]:
        """Algorithm ("?" without its goal event) -> re-route reason -> re-routes."""
        table: dict[str, dict[str, int]] = {}
        for goal, reasons in self.reroutes.items():
            counts = table.setdefault(self.algorithm_of_goal.get(goal, "?"), {})
            for reason in reasons:
                counts[reason] = counts.get(reason, 0) + 1
        return dict(sorted(table.items()))


def format_action_record(record: ActionRecord) -> str:
    """`ccav eval`'s line on the recorded /ccav/track_route goals and their re-routes."""
    if not record.reroutes and not record.algorithm_of_goal:
        return f"{TRACK_ACTION}: no goals or feedback recorded"
    parts = [
        f"{name} {sum(counts.values())} ("
        + (", ".join(f"{n} {reason}" for reason, n in sorted(counts.items())) or "none")
        + ")"
        for name, counts in record.by_algorithm().items()
    ]
    return (
        f"{TRACK_ACTION} as recorded: {len(record.algorithm_of_goal)} goals, "
        f"{len(record.reroutes)} with feedback, {record.results} results; re-routes by "
        f"algorithm: {'; '.join(parts) or 'none'}"
    )


def _mean_median(values: list[float]) -> tuple[float, float]:
    if not values:
        return math.nan, math.nan
    return statistics.fmean(values), statistics.median(values)


def format_tracking(summary: TrackingSummary) -> str:
    """`ccav eval`'s lines for one algorithm's tracked trips."""
    reasons = ", ".join(f"{n} {name}" for name, n in summary.reroutes_by_reason.items())
    line = (
        f"{summary.algorithm}: {summary.tracked_trips} tracked trips, {summary.reroutes} "
        f"re-routes ({reasons or 'none'}) in {summary.rerouted_trips} trips"
    )
    if not summary.rerouted_trips:
        return line
    (mean, median), (first_mean, first_median) = (
        summary.covered_fraction,
        summary.first_route_covered_fraction,
    )
    return (
        f"{line}; their P_c as driven mean {mean:.1%}, median {median:.1%} vs "
        f"{first_mean:.1%}, {first_median:.1%} on their first routes (coverage saved "
        f"{100 * summary.coverage_saved:+.1f} points); trips saved {summary.saved_trips}, "
        f"lost {summary.lost_trips} (covered all the way as driven / on the first route only)"
    )


@dataclasses.dataclass(frozen=True)
class Evaluation:
    summaries: list[AlgorithmSummary]
    outcomes: list[TripOutcome]
    figures: list[pathlib.Path]
    gamma_mbps: float
    flows: FlowMeasurement | None = None  # Lemma 1 / 2 in traffic (the fleet's AV states)
    tracking: list[TrackingSummary] = dataclasses.field(default_factory=list)
    actions: ActionRecord = dataclasses.field(default_factory=ActionRecord)
    capacity: CapacityMeasurement | None = None  # AVs under each BS against its N
    malformed: dict[str, int] = dataclasses.field(default_factory=dict)  # topic -> skipped
    signatures: RecordedSignatures = dataclasses.field(
        default_factory=lambda: RecordedSignatures(None)
    )
    allocation_objectives: tuple[str, ...] = ()  # every channel allocation's label, in order


@dataclasses.dataclass
class Recording:
    """What the evaluation reads of a recording, in file order: the trip results, the last
    scenario, the flow and action messages, every cell map (kept as CDR: large, decoded on
    demand) and the messages that could not be decoded (``decoder.malformed``)."""

    trips: list = dataclasses.field(default_factory=list)
    scenario_text: str | None = None
    traffic: TrafficMessages = dataclasses.field(default_factory=TrafficMessages)
    actions: ActionRecord = dataclasses.field(default_factory=ActionRecord)
    cell_maps: dict[str, list[tuple[str, bytes]]] = dataclasses.field(default_factory=dict)
    decoder: MessageDecoder = dataclasses.field(default_factory=MessageDecoder)
    signatures: RecordedSignatures = dataclasses.field(
        default_factory=lambda: RecordedSignatures(None)
    )

    def last_cell_map(self, gamma_mbps: float):
        """The last cell map of this gamma that decodes (None: none)."""
        topic = f"/ccav/{gamma_topic(gamma_mbps)}"
        for type_name, data in reversed(self.cell_maps.get(topic, [])):
            if (message := self.decoder.decode(topic, type_name, data)) is not None:
                return message
        return None


def read_recording(
    bags: Sequence[pathlib.Path | str],
    progress: Callable[[Status], None] | None = None,
    signatures: RecordedSignatures | None = None,
) -> Recording:
    """Read the files of one run in order; `progress` is told how much has been read (MB). With
    `signatures` (verifying: recorded_trust.recorded_signatures), a signed topic's message that
    is not genuine is skipped and counted there before it is decoded."""
    recording = Recording(
        decoder=MessageDecoder(recorded_definitions(bags[0]) if bags else None),
        signatures=signatures or RecordedSignatures(None),
    )
    sizes_mb = [pathlib.Path(path).stat().st_size / 1e6 for path in bags]

    def reading(index: int) -> Callable[[int], None] | None:
        if progress is None:
            return None
        return lambda position: progress(
            Status(
                "evaluation",
                round(sum(sizes_mb[:index]) + position / 1e6, 1),
                round(sum(sizes_mb), 1),
                "MB read",
                "replaying the recording",
            )
        )

    traffic, actions = recording.traffic, recording.actions
    for topic, type_name, data, _log, _publish in (
        m for index, path in enumerate(bags) for m in iter_raw_messages(path, reading(index))
    ):
        if not recording.signatures.genuine(topic, data, type_name):
            continue
        taker = traffic if traffic.wants(topic) else actions if actions.wants(topic) else None
        if taker is None and topic not in (TRIP_TOPIC, SCENARIO_TOPIC):
            if topic.startswith(CELL_MAPS_PREFIX):
                recording.cell_maps.setdefault(topic, []).append((type_name, data))
            continue
        message = recording.decoder.decode(topic, type_name, data)  # None: counted, skipped
        if message is None:
            continue
        if taker is not None:
            taker.take(topic, message)
        elif topic == TRIP_TOPIC:
            recording.trips.append(message)
        else:
            recording.scenario_text = message.data
    return recording


def evaluate(
    bag: pathlib.Path | str | Sequence[pathlib.Path | str],
    output_dir: pathlib.Path,
    progress: Callable[[Status], None] | None = None,
    trust_file: pathlib.Path | None = None,
) -> Evaluation:
    """Evaluate one recording, or the files of one run in order (a restarted recorder's splits);
    `progress` is told how much of the recording has been read (MB), e.g. a ProgressDisplay's
    update. The signed topics are verified with `trust_file` (default: the run's, beside the
    first file, when it exists; else nothing is verified and the evaluation says so)."""
    bags = [bag] if isinstance(bag, (str, pathlib.Path)) else list(bag)
    signatures = recorded_signatures(bags[0], trust_file)  # KeyFileError: main
    recording = read_recording(bags, progress, signatures)
    scenario = _recorded_scenario(bags, recording)
    trips = recording.trips
    gamma_mbps = trips[0].gamma_mbps
    outcomes = [
        TripOutcome(t.algorithm, t.route_found, t.trip_duration_s, t.covered_fraction)
        for t in trips
    ]
    summaries = summarise(outcomes)
    output_dir.mkdir(parents=True, exist_ok=True)
    figures = plot_cdfs(outcomes, output_dir, gamma_mbps)
    flows = capacity = None
    last_map = recording.last_cell_map(gamma_mbps)
    if last_map is not None:
        cell_map = cell_map_from_msg(last_map, scenario.network.segment_length_m)
        flows = recording.traffic.measure(scenario.network, cell_map)
        capacity, load_figures = _measured_capacity(recording, scenario, cell_map, output_dir)
        figures += load_figures
        if flows is not None and flows.cells:
            figures.append(plot_flow_measurement(flows, output_dir / "lemma_flows.png"))
        figures += _route_map(trips, scenario, cell_map, gamma_mbps, output_dir)
    with open(output_dir / "summary.csv", "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(SUMMARY_CSV_COLUMNS)
        writer.writerows(summary_csv_rows(summaries))
    return Evaluation(
        summaries,
        outcomes,
        figures,
        gamma_mbps,
        flows,
        tracking_summaries(trips),
        recording.actions,
        capacity,
        dict(sorted(recording.decoder.malformed.items())),
        recording.signatures,
        recording.traffic.allocation_objectives(),
    )


def _recorded_scenario(bags: Sequence[pathlib.Path | str], recording: Recording) -> Scenario:
    """The scenario the recording's fleet ran; NotAnEvaluableBag without trip results (refused
    by their signatures, lost with a torn file's last chunk, or never recorded) or without a
    loadable scenario."""
    trips, scenario_text = recording.trips, recording.scenario_text
    refused_trips = sum(n for (t, _), n in recording.signatures.refused.items() if t == TRIP_TOPIC)
    if not trips and refused_trips:
        raise NotAnEvaluableBag(
            f"{bags[0]}: no genuine trip result: {refused_trips} refused by their signature "
            f"({format_signatures(recording.signatures)}); is the trust file this run's?"
        )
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
        return load_scenario_text(scenario_text, f"{bags[0]}:{SCENARIO_TOPIC}")
    except ScenarioError as error:  # e.g. a bag recorded before scenarios were self-contained
        raise NotAnEvaluableBag(  # unverified, it may be a rogue's: say so
            f"{bags[0]}: the recorded scenario cannot be loaded: {error} "
            f"({format_signatures(recording.signatures)})"
        ) from error


def _measured_capacity(
    recording: Recording,
    scenario: Scenario,
    cell_map: CellMap,
    output_dir: pathlib.Path,
) -> tuple[CapacityMeasurement | None, list[pathlib.Path]]:
    """The AVs under each BS against its N, from the fleet's trip samples, and its load figure
    (None and no figure without samples or cell controls)."""
    traffic, network = recording.traffic, scenario.network
    t_s, avs, segments, offsets_m, _speeds = traffic.trip_samples(network)
    if not (len(t_s) and traffic.capacity_avs()):
        return None, []
    stays = measured_stays(serving_association(network, cell_map), t_s, avs, segments, offsets_m)
    capacity = measure_capacity(
        stays, traffic.capacity_avs(), [t.origin_wait_s for t in recording.trips]
    )
    figure = plot_capacity_load(
        {"this run": load_over_time(stays, traffic.capacity_avs())},
        output_dir / "capacity_load.png",
    )
    return capacity, [figure]


def _route_map(
    trips: list,
    scenario: Scenario,
    cell_map: CellMap,
    gamma_mbps: float,
    output_dir: pathlib.Path,
) -> list[pathlib.Path]:
    """The route map of the first trip every algorithm found a route for ([] when none did)."""
    by_trip: dict[int, dict[str, list[int]]] = {}
    for t in trips:
        if t.route_found:
            by_trip.setdefault(t.trip_id, {})[t.algorithm] = list(t.segment_ids)
    algorithms = {t.algorithm for t in trips}
    query = next(
        (trip for trip, routes in sorted(by_trip.items()) if set(routes) == algorithms), None
    )
    if query is None:
        return []
    first = next(t for t in trips if t.trip_id == query)
    return [
        plot_route_map(
            scenario.network,
            cell_map,
            scenario.bs_xy_m,
            by_trip[query],
            output_dir / "route_map.png",
            f"Trip {query}: RI {first.start_intersection} to RI {first.goal_intersection}, "
            f"gamma = {gamma_mbps:g} Mbit/s",
        )
    ]


def print_evaluation(evaluation: Evaluation, complete: bool = True) -> None:
    """The evaluation's table, flows, re-routes and figures; `complete` False (a run stopped
    before the fleet's end) marks the figures as those of a PARTIAL run."""
    partial = "" if complete else " (PARTIAL run: stopped before the fleet's last trip)"
    print(f"gamma = {evaluation.gamma_mbps:g} Mbit/s, {len(evaluation.outcomes)} trips{partial}")
    print(format_table(evaluation.summaries))
    if evaluation.flows is not None and evaluation.flows.cells:
        print(format_flows(evaluation.flows))
        print(format_allocation_objectives(evaluation.allocation_objectives))
    print(
        format_capacity(evaluation.capacity)
        if evaluation.capacity is not None
        else "capacity: not measured (the bag holds no trip samples, cell map or cell controls)"
    )
    for summary in evaluation.tracking:
        print(format_tracking(summary))
    if not any(summary.reroutes for summary in evaluation.tracking):
        print("re-routes: none")
    print(format_action_record(evaluation.actions))
    print(format_signatures(evaluation.signatures))
    if evaluation.malformed:
        print(
            "malformed messages skipped (not decodable as their topic's type): "
            + ", ".join(f"{topic} {n}" for topic, n in evaluation.malformed.items())
        )
    for path in evaluation.figures:
        print(f"figure: {path}")
