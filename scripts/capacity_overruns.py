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
  and the same against the N in force at each time (a BS whose N dropped after admission);
- the router's capacity counters (and its client-budget deferrals) from its last /diagnostics.

    . scripts/env.sh && .venv/bin/python scripts/capacity_overruns.py BAG [--margin-s 4]
"""

from __future__ import annotations

import argparse
import bisect
import re
from collections import defaultdict

import numpy as np

from ccav_bringup.bag import MessageDecoder, iter_raw_messages, recorded_definitions
from ccav_bringup.evaluate import read_recording
from ccav_core.capacity.measured import measured_stays
from ccav_core.capacity.stays import route_stays
from ccav_core.cctc.association import serving_association
from ccav_core.model.scenario import load_scenario_text
from ccav_ros.conversions import cell_map_from_msg, esm_from_msg

CONTROL = re.compile(r"^/ccav/bs_(\d+)/cell_control$")
ROUTER_COUNTERS = re.compile(
    r"booking_overruns|reroutes_|capacity_|refused_no_capacity|holds_|tracks_without_hold|"
    r"bookings_expired|track_result|readmi|deferred_client"
)


def stamp_s(header) -> float:
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def histories(bag: str, n_segments: int, base_esm):
    """The ESMs and each BS's N over time (header stamps), and the router's last diagnostics."""
    decoder = MessageDecoder(recorded_definitions(bag))
    esms, controls, router = [], defaultdict(list), {}
    for topic, type_name, data, _log, _pub in iter_raw_messages(bag):
        if topic == "/ccav/esm":
            message = decoder.decode(topic, type_name, data)
            esms.append((stamp_s(message.header), esm_from_msg(message, n_segments, base_esm)))
        elif CONTROL.match(topic):
            message = decoder.decode(topic, type_name, data)
            if message.lanes > 0:
                controls[message.bs_id].append(
                    (stamp_s(message.header), message.max_controllable_avs)
                )
        elif topic == "/diagnostics":
            message = decoder.decode(topic, type_name, data)
            for status in message.status:
                if "router" in status.name:
                    router.update({v.key: v.value for v in status.values})
    return esms, controls, router


def in_force(history, t_s: float, default):
    times = [t for t, _v in history]
    k = bisect.bisect_right(times, t_s) - 1
    return history[k][1] if k >= 0 else default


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("--margin-s", type=float, default=4.0, help="booking margin each end")
    args = parser.parse_args()
    recording = read_recording([args.bag])
    scenario = load_scenario_text(recording.scenario_text, args.bag)
    network = scenario.network
    cell_map = cell_map_from_msg(
        recording.last_cell_map(scenario.gamma_mbps), network.segment_length_m
    )
    association = serving_association(network, cell_map)
    esms, controls, router = histories(
        args.bag, network.n_segments, np.asarray(scenario.esm_speeds_mps)
    )
    last_n = recording.traffic.capacity_avs()
    t_s, avs, segments, offsets_m, _speeds = recording.traffic.trip_samples(network)
    driven = measured_stays(association, t_s, avs, segments, offsets_m)
    departure = {}
    for av, t in zip(avs.tolist(), t_s.tolist()):
        departure[av] = min(t, departure.get(av, np.inf))
    trips = reporting_trips(recording.trips, avs, segments)
    planned = {}
    for av, trip in trips.items():
        esm = in_force(esms, departure[av], np.asarray(scenario.esm_speeds_mps))
        planned[av] = route_stays(association, network, esm, trip.segment_ids, departure[av])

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
    causes = defaultdict(float)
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
            n_now = in_force(controls.get(bs, []), mid, n_last)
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
            if len(present) > n_now and n_now < n_last:
                cause += " (N dropped)"
            causes[cause] += b - a
    print(
        f"cell-seconds above N: {above_last:.0f} against each BS's last N, "
        f"{above_in_force:.0f} against the N in force at the time"
    )
    for cause, seconds in sorted(causes.items(), key=lambda item: -item[1]):
        print(f"  {cause}: {seconds:.0f} cell-seconds")
    changes = {bs: [n for _t, n in h] for bs, h in controls.items()}
    dropped = {bs: (min(ns), max(ns)) for bs, ns in changes.items() if min(ns) != max(ns)}
    print(f"BSs whose N changed during the run (min, max): {dropped or 'none'}")
    print(
        "router: "
        + ", ".join(f"{k} {v}" for k, v in sorted(router.items()) if ROUTER_COUNTERS.match(k))
    )


if __name__ == "__main__":
    main()
