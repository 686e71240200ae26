"""Which overruns of N a capacity-aware run had, and why (docs/capacity.md, "Where the
overruns come from"): from a recording alone.

Each AV's stays as driven (``ccav eval``'s capacity line: ``capacity.measured``) are set beside
the stays its route was planned with at its departure (``capacity.stays.route_stays`` at the ESM
in force then; the router's first booking of a tracked route). Prints

- the arrival error: driven minus planned entry of each stay, against the planned lead (entry -
  departure), as quantiles;
- every interval where a BS holds more AVs than its N, split by what put the extra AVs there:
  *late* (an AV still under the BS after its planned exit), *early* (before its planned entry),
  *unplanned* (under a BS its planned route never enters: a re-route, or map matching at a
  junction), or *as planned* (every AV inside its planned stay: the plan itself was above N);
  and the same against the N in force at each time;
- the *as planned* ones split again (``as_planned_cause``), from what the bag shows of each
  AV's admission: its answer (GetRoutes service events: the N of every BS in force while its
  batch was answered, the fleet's clock standing meanwhile), its hold (a track goal on the
  same route before the hold expired), its re-routes (TrackRoute feedback), the cell map in
  force at its departure, and the others' bookings when the last of them was admitted (holds,
  or re-booked from their last progress report);
- the router's capacity counters (and its client-budget deferrals) from its last /diagnostics.

    . scripts/env.sh && .venv/bin/python scripts/capacity_overruns.py BAG [--margin-s 2]
        [--hold-s 60]
"""

from __future__ import annotations

import argparse
import bisect
import re
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ccav_bringup.bag import MessageDecoder, iter_raw_messages, recorded_definitions
from ccav_bringup.evaluate import read_recording
from ccav_core.capacity.measured import measured_stays
from ccav_core.capacity.stays import route_stays
from ccav_core.cctc.association import serving_association
from ccav_core.model.scenario import load_scenario_text
from ccav_core.routing.tracking import Reason
from ccav_ros.conversions import cell_map_from_msg, esm_from_msg, gamma_topic

CONTROL = re.compile(r"^/ccav/bs_(\d+)/cell_control$")
REQUEST_RECEIVED, RESPONSE_SENT = 1, 2  # service_msgs/ServiceEventInfo event types
ROUTER_COUNTERS = re.compile(
    r"booking_overruns|reroutes_|capacity_|refused_no_capacity|holds_|tracks_without_hold|"
    r"bookings_expired|track_result|readmi|deferred_client"
)


@dataclass
class BagHistory:
    """What the router saw, in simulated seconds (each message at its arrival: a bag's log time
    on the fleet's /ccav/sim_clock; the header stamps of cell controls and maps are wall time,
    and a controller re-publishes its N with the stamp of its last change)."""

    esms: list = field(default_factory=list)  # (t_s, ESM)
    controls: dict = field(default_factory=lambda: defaultdict(list))  # BS -> [(t_s, N)]
    controls_log: dict = field(default_factory=lambda: defaultdict(list))  # BS -> [(log ns, N)]
    cell_maps: dict = field(default_factory=lambda: defaultdict(list))  # topic -> [(t_s, msg)]
    # (t_s, route segment ids, departure delay s, (log ns of the request, of the answer)):
    # a batch is answered while the fleet's clock stands, an N may change in between
    answers: list = field(default_factory=list)
    goals: dict = field(default_factory=dict)  # (av_id, trip_id) -> (t_s, route segment ids)
    reroutes: dict = field(default_factory=lambda: defaultdict(list))  # av_id -> [(t_s, reason)]
    progress: dict = field(default_factory=lambda: defaultdict(list))  # av_id -> [(t_s, RS, m)]
    router: dict = field(default_factory=dict)  # the router's last /diagnostics values


def read_history(bag: str, n_segments: int, base_esm) -> BagHistory:
    decoder = MessageDecoder(recorded_definitions(bag))
    clock_log_ns, clock_s, pending = [], [], []
    history = BagHistory()
    goal_av: dict[bytes, str] = {}
    requested_ns: dict[tuple[bytes, int], int] = {}
    for topic, type_name, data, log_ns, _pub in iter_raw_messages(bag):
        if topic == "/ccav/sim_clock":
            message = decoder.decode(topic, type_name, data)
            if message is not None:
                clock_log_ns.append(log_ns)
                clock_s.append(message.clock.sec + message.clock.nanosec * 1e-9)
        elif topic == "/diagnostics":
            message = decoder.decode(topic, type_name, data)
            for status in message.status if message is not None else ():
                if "router" in status.name:
                    history.router.update({v.key: v.value for v in status.values})
        elif (
            topic in ("/ccav/esm", "/ccav/get_routes/_service_event", "/ccav/track_progress")
            or topic.startswith("/ccav/track_route/_action/")
            or topic.startswith("/ccav/cell_maps/")
            or CONTROL.match(topic)
        ):
            message = decoder.decode(topic, type_name, data)
            if message is not None:
                pending.append((log_ns, topic, message))
    order = np.argsort(clock_log_ns, kind="stable")
    log_ns_sorted, sim_s = np.asarray(clock_log_ns)[order], np.asarray(clock_s)[order]
    sim_s = np.maximum.accumulate(sim_s)
    for log_ns, topic, message in pending:
        t_s = float(np.interp(log_ns, log_ns_sorted, sim_s))
        if topic == "/ccav/esm":
            history.esms.append((t_s, esm_from_msg(message, n_segments, base_esm)))
        elif CONTROL.match(topic):
            if message.lanes > 0:
                history.controls[message.bs_id].append((t_s, message.max_controllable_avs))
                history.controls_log[message.bs_id].append((log_ns, message.max_controllable_avs))
        elif topic.startswith("/ccav/cell_maps/"):
            history.cell_maps[topic].append((t_s, message))
        elif topic == "/ccav/get_routes/_service_event":
            call = (bytes(message.info.client_gid), message.info.sequence_number)
            if message.info.event_type == REQUEST_RECEIVED:
                requested_ns[call] = log_ns
            elif message.info.event_type == RESPONSE_SENT and message.response:
                window_ns = (requested_ns.pop(call, log_ns), log_ns)
                r = message.response[0].responses
                bounds = list(r.segment_ids_offsets)
                for k, status in enumerate(r.status):
                    if status == 0 and k + 1 < len(bounds):
                        route = tuple(r.segment_ids[bounds[k] : bounds[k + 1]].tolist())
                        delay_s = float(r.departure_delay_s[k])
                        history.answers.append((t_s, route, delay_s, window_ns))
        elif topic.endswith("send_goal/_service_event"):
            if message.info.event_type == REQUEST_RECEIVED and message.request:
                request = message.request[0]
                goal = request.goal
                goal_av[bytes(request.goal_id.uuid)] = goal.av_id
                key = (goal.av_id, int(goal.trip_id))
                history.goals.setdefault(key, (t_s, tuple(goal.segment_ids)))
        elif topic.endswith("_action/feedback"):
            av_id = goal_av.get(bytes(message.goal_id.uuid))
            if av_id is not None and message.feedback.route_revision > 0:
                history.reroutes[av_id].append((t_s, int(message.feedback.reason)))
        elif topic == "/ccav/track_progress":
            history.progress[message.av_id].append((t_s, message.segment_id, message.offset_m))
    return history


def in_force(history, t_s: float, default):
    """The value of a [(time, value)] history (in time order) in force at ``t_s``."""
    times = [t for t, _v in history]
    k = bisect.bisect_right(times, t_s) - 1
    return history[k][1] if k >= 0 else default


def n_during(history_log, window_ns: tuple[int, int] | None, default: int) -> int:
    """The highest N of a [(log ns, N)] history in force at some time of ``window_ns`` (the
    router reads N per answer of a batch); ``default`` without a window."""
    if window_ns is None:
        return default
    start_ns, end_ns = window_ns
    values = [n for t, n in history_log if start_ns <= t <= end_ns]
    return max([in_force(history_log, start_ns, default), *values])


def reporting_trips(trips, avs, segments) -> dict:
    """Reporting AV id -> its trip result (with security on an AV reports under a keyring id,
    not its trip's name): the routed trip whose route holds most of the AV's sampled segments."""
    sampled = defaultdict(set)
    for av, segment in zip(avs.tolist(), segments.tolist()):
        sampled[av].add(segment)
    routed = [t for t in trips if t.route_found]
    pairs = sorted(
        (
            (-len(seen & set(t.segment_ids)) / len(seen), av, k)
            for av, seen in sampled.items()
            for k, t in enumerate(routed)
        ),
    )
    taken_avs, taken_trips, out = set(), set(), {}
    for score, av, k in pairs:
        if score < -0.5 and av not in taken_avs and k not in taken_trips:
            taken_avs.add(av)
            taken_trips.add(k)
            out[av] = routed[k]
    return out


@dataclass(frozen=True)
class PresentAv:
    """One AV under a BS in an interval above N, as its admission and bookings left it."""

    n_at_admission: int  # the BS's N when the AV's route was answered
    held: bool  # its track claimed the hold of its answer (else booked unchecked, from progress)
    rerouted_unchecked: bool  # re-routed before now for a reason the router does not check
    # (not ``faster``: a re-route off the cells or to fewer uncovered seconds is coverage first)
    map_agrees: bool  # the plan under the cell map in force at its departure holds it here too
    hold_agrees: bool  # so does its hold: the route departing when answered (+ its delay)


AS_PLANNED_CAUSES = (
    "N dropped after admission",
    "track without a hold",
    "re-route never capacity-checked",
    "association (the cell map changed)",
    "departed off its hold (re-booked from progress)",
    "others re-timed from progress after admission",
    "the booking's own window",
)


def as_planned_cause(present: Sequence[PresentAv], n_now: int, booked_then: int | None) -> str:
    """Why AVs each inside their planned stay are more than ``n_now``, first cause that holds:
    the N at some admission would have held them; an AV booked without a capacity check (no
    hold, an unchecked re-route); an AV whose plan needs the later cell map to be here; an AV
    whose hold was not here (it departed off the held time: its re-booking from progress moved
    it in, unchecked); else, with ``booked_then`` the others the router had booked here when
    the last of them was admitted (None: unknown), re-timing from progress moved them in after
    (fewer than N then), or the admission let the last in beside N bookings (its own window)."""
    if len(present) <= max(av.n_at_admission for av in present) and n_now < len(present):
        return AS_PLANNED_CAUSES[0]
    if not all(av.held for av in present):
        return AS_PLANNED_CAUSES[1]
    if any(av.rerouted_unchecked for av in present):
        return AS_PLANNED_CAUSES[2]
    if not all(av.map_agrees for av in present):
        return AS_PLANNED_CAUSES[3]
    if not all(av.hold_agrees for av in present):
        return AS_PLANNED_CAUSES[4]
    if booked_then is not None and booked_then < n_now:
        return AS_PLANNED_CAUSES[5]
    return AS_PLANNED_CAUSES[6]


def holds_at(stays, bs_id: int, t_s: float, margin_s: float) -> bool:
    return any(
        s.bs_id == bs_id and s.entry_s - margin_s <= t_s < s.exit_s + margin_s for s in stays
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("--margin-s", type=float, default=2.0, help="booking margin each end")
    parser.add_argument("--hold-s", type=float, default=60.0, help="the router's booking_hold_s")
    args = parser.parse_args()
    recording = read_recording([args.bag])
    scenario = load_scenario_text(recording.scenario_text, args.bag)
    network = scenario.network
    base_esm = np.asarray(scenario.esm_speeds_mps)
    cell_map = cell_map_from_msg(
        recording.last_cell_map(scenario.gamma_mbps), network.segment_length_m
    )
    association = serving_association(network, cell_map)
    history = read_history(args.bag, network.n_segments, base_esm)
    maps = history.cell_maps.get(f"/ccav/{gamma_topic(scenario.gamma_mbps)}", [])
    associations: dict[int, object] = {}

    def association_at(t_s: float):
        message = in_force(maps, t_s, None)
        if message is None:
            return association
        if message.revision not in associations:
            associations[message.revision] = serving_association(
                network, cell_map_from_msg(message, network.segment_length_m)
            )
        return associations[message.revision]

    last_n = recording.traffic.capacity_avs()
    t_s, avs, segments, offsets_m, _speeds = recording.traffic.trip_samples(network)
    driven = measured_stays(association, t_s, avs, segments, offsets_m)
    departure = {}
    for av, t in zip(avs.tolist(), t_s.tolist()):
        departure[av] = min(t, departure.get(av, np.inf))
    trips = reporting_trips(recording.trips, avs, segments)
    planned, planned_then, hold_plan, admitted_s, held, route_of = {}, {}, {}, {}, {}, {}
    admitted_ns = {}
    goal_of = {av: (t, route) for (av, _trip), (t, route) in history.goals.items()}
    for av, trip in trips.items():
        esm = in_force(history.esms, departure[av], base_esm)
        planned[av] = route_stays(association, network, esm, trip.segment_ids, departure[av])
        planned_then[av] = route_stays(
            association_at(departure[av]), network, esm, trip.segment_ids, departure[av]
        )
        goal_s, route = goal_of.get(av, (departure[av], tuple(trip.segment_ids)))
        route_of[av] = route
        answered = [  # the answer its track could claim: same route, hold not yet expired
            (t, delay_s, window_ns)
            for t, r, delay_s, window_ns in history.answers
            if r == route and t + delay_s + args.hold_s >= goal_s and t <= goal_s
        ]
        held[av] = bool(answered)
        answer_s, delay_s, admitted_ns[av] = max(answered) if answered else (goal_s, 0.0, None)
        admitted_s[av] = answer_s
        hold_plan[av] = route_stays(  # as the router booked it: departing when answered + held
            association_at(answer_s),
            network,
            in_force(history.esms, answer_s, base_esm),
            trip.segment_ids,
            answer_s + delay_s,
        )

    def booked_at(av, t_s: float):
        """AV ``av``'s booking as the router had it at ``t_s`` (None: not booked yet): from its
        last progress report before then, else its hold (departing as answered); an AV whose
        answer is not in the bag is not booked."""
        if av not in admitted_s or admitted_s[av] > t_s:
            return None
        reports = [r for r in history.progress.get(av, ()) if r[0] <= t_s]
        route = route_of[av]
        if not reports or reports[-1][1] not in route:
            return hold_plan[av]
        report_s, segment, offset_m = reports[-1]
        return route_stays(
            association_at(report_s),
            network,
            in_force(history.esms, report_s, base_esm),
            route[route.index(segment) :],
            report_s,
            offset_m,
        )

    # arrival error of each driven stay against its planned stay (same BS, nearest entry)
    errors, leads = [], []
    matched = {}  # (av, index in driven) -> planned stay
    for k, (av, stay) in enumerate(driven):
        options = [p for p in planned.get(av, ()) if p.bs_id == stay.bs_id]
        if not options:
            continue
        best = min(options, key=lambda p: abs(p.entry_s - stay.entry_s))
        matched[k] = best
        errors.append(stay.entry_s - best.entry_s)
        leads.append(best.entry_s - departure[av])
    errors, leads = np.array(errors), np.array(leads)
    print(f"{len(driven)} driven stays of {len(planned)} trips, {len(errors)} matched to plan")
    for lo, hi in ((0, 60), (60, 180), (180, 360), (360, 1e9)):
        sel = (leads >= lo) & (leads < hi)
        if sel.any():
            q = np.quantile(errors[sel], [0.01, 0.1, 0.5, 0.9, 0.99])
            print(
                f"  lead {lo:.0f}-{hi:.0f} s: {sel.sum()} stays, entry error (driven - planned)"
                f" p1/p10/p50/p90/p99 {' / '.join(f'{v:+.0f}' for v in q)} s; late > margin "
                f"{np.mean(errors[sel] > args.margin_s):.0%}, early {np.mean(errors[sel] < -args.margin_s):.0%}"
            )
    exit_errors = np.array([driven[k][1].exit_s - p.exit_s for k, p in matched.items()])
    if len(exit_errors):
        q = np.quantile(exit_errors, [0.01, 0.5, 0.99])
        print(f"  exit error p1/p50/p99 {' / '.join(f'{v:+.0f}' for v in q)} s")

    # overrun intervals and what put the extra AVs there
    by_bs = defaultdict(list)
    for k, (_av, stay) in enumerate(driven):
        by_bs[stay.bs_id].append(k)
    causes, as_planned = defaultdict(float), defaultdict(float)
    above_last = above_in_force = 0.0
    for bs, rows in sorted(by_bs.items()):
        n_last = last_n.get(bs)
        if n_last is None:
            continue
        times = np.unique(
            np.concatenate([[driven[k][1].entry_s, driven[k][1].exit_s] for k in rows])
        )
        for a, b in zip(times[:-1], times[1:]):
            mid = 0.5 * (a + b)
            present = [k for k in rows if driven[k][1].entry_s <= mid < driven[k][1].exit_s]
            n_now = in_force(history.controls.get(bs, []), mid, n_last)
            if len(present) > n_now:
                above_in_force += b - a
            if len(present) <= n_last:
                continue
            above_last += b - a
            kinds = []
            for k in present:
                p = matched.get(k)
                if p is None:
                    kinds.append("unplanned")
                elif mid >= p.exit_s + args.margin_s:
                    kinds.append("late")
                elif mid < p.entry_s - args.margin_s:
                    kinds.append("early")
                else:
                    kinds.append("as planned")
            off = sorted({kind for kind in kinds if kind != "as planned"})
            cause = "+".join(off) if kinds.count("as planned") <= n_last else "as planned"
            causes[cause] += b - a
            if cause == "as planned":
                avs_here = [driven[k][0] for k in present]
                last_av = max(avs_here, key=lambda av: admitted_s.get(av, -np.inf))
                if last_av in admitted_s:
                    then_s = admitted_s[last_av]
                    booked_then = sum(
                        1
                        for av in avs_here
                        if av != last_av
                        and (stays := booked_at(av, then_s)) is not None
                        and holds_at(stays, bs, mid, args.margin_s)
                    )
                else:
                    booked_then = None
                records = [
                    PresentAv(
                        n_at_admission=n_during(
                            history.controls_log.get(bs, []), admitted_ns.get(av), n_now
                        ),
                        held=held.get(av, False),
                        rerouted_unchecked=any(
                            t <= mid and reason != Reason.FASTER
                            for t, reason in history.reroutes.get(av, ())
                        ),
                        map_agrees=av in planned_then
                        and holds_at(planned_then[av], bs, mid, args.margin_s),
                        hold_agrees=av in hold_plan
                        and holds_at(hold_plan[av], bs, mid, args.margin_s),
                    )
                    for av in avs_here
                ]
                as_planned[as_planned_cause(records, n_now, booked_then)] += b - a
    print(
        f"cell-seconds above N: {above_last:.0f} against each BS's last N, "
        f"{above_in_force:.0f} against the N in force at the time"
    )
    for cause, seconds in sorted(causes.items(), key=lambda item: -item[1]):
        print(f"  {cause}: {seconds:.0f} cell-seconds")
        if cause == "as planned":
            for reason in AS_PLANNED_CAUSES:
                print(f"    {reason}: {as_planned.get(reason, 0.0):.0f}")
    changes = {bs: [n for _t, n in h] for bs, h in history.controls.items()}
    dropped = {bs: (min(ns), max(ns)) for bs, ns in changes.items() if min(ns) != max(ns)}
    print(f"BSs whose N changed during the run (min, max): {dropped or 'none'}")
    print(
        "router: "
        + ", ".join(
            f"{k} {v}" for k, v in sorted(history.router.items()) if ROUTER_COUNTERS.match(k)
        )
    )


if __name__ == "__main__":
    main()
