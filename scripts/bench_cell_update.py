"""End-to-end freshness: from the rate reports that change a cell to the first route answered on it.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_cell_update.py [--rounds N]
              [--recompute-period-s S] [--scenario F]

A rate-map process and a router process run (the scenario's default, Manhattan); this process
probes them. It first seeds the rate map: every bin of every segment far above gamma from its
nearest BS, at the speed the ESM drives that segment, and waits until the rate map's published
maps reflect every report it took (its /diagnostics ``reports_judged``); the seeded cells must
hold every segment (checked). Each round erases one more cell (largest first): its covered segments get a batch of
rate reports far below gamma (every bin, from MIN_SAMPLES AVs); the clock starts when the batch
is published. Printed per round: when the new cell map
(/ccav/cell_maps/gamma_<g>, new revision) arrived here, and when the first GetRoute answer
computed on it (cell_map_revision) came back, with GetRoute calls sent back to back meanwhile.
Baselines of the same run: the GetRoute round trip on an unchanged map (p50) and the rate map's
debounce (recompute_period_s), which bounds how soon it may recompute.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import time

import numpy as np

MIN_SAMPLES = 10  # the estimator's default: reports a bin needs before it counts
STALLED_S = 60.0  # the seeding gives up when the rate map's counts did not move for this long


def start(package: str, executable: str, name: str, **parameters) -> subprocess.Popen:
    from ccav_bringup.launcher import NodeSpec, find_executable

    spec = NodeSpec(package, executable, "", name, parameters=parameters)
    return subprocess.Popen(
        [find_executable(package, executable), *spec.ros_args()],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


class Probe:
    """Cell-map subscriber, rate-report publisher and GetRoute client in one node."""

    def __init__(self, gamma_mbps: float, scenario: str) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray

        from ccav_core.model.scenario import load_scenario
        from ccav_msgs.msg import GammaCellMap, RateReportArray
        from ccav_msgs.srv import GetRoute
        from ccav_ros.conversions import gamma_topic
        from ccav_ros.qos import MAP_QOS, REPORT_QOS

        rclpy.init()
        self.scenario = load_scenario(scenario or None)
        self.gamma_mbps = gamma_mbps
        self.node = rclpy.create_node("bench_cell_update", namespace="/ccav")
        self.maps: list[tuple[float, GammaCellMap]] = []  # (arrival time, message)
        self.node.create_subscription(
            GammaCellMap,
            gamma_topic(gamma_mbps),
            lambda m: self.maps.append((time.perf_counter(), m)),
            MAP_QOS,
        )
        self.reports = self.node.create_publisher(
            RateReportArray, "rate_report_batches", REPORT_QOS
        )
        self.client = self.node.create_client(GetRoute, "get_route")
        self.request_type = GetRoute.Request
        self.ratemap_status: dict[str, str] = {}  # the rate map's last /diagnostics values
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 100)

    def _on_diagnostics(self, message) -> None:
        for status in message.status:
            if status.name == "/ccav/ratemap":
                self.ratemap_status = {v.key: v.value for v in status.values}

    def ratemap_count(self, key: str) -> int:
        return int(self.ratemap_status.get(key, 0))

    def wait_judged(self, sent: int, stalled_s: float) -> None:
        """Until the rate map has taken ``sent`` more reports than it had and its published
        maps reflect every report it accepted (its /diagnostics ``reports_judged``), giving up
        when neither its reports nor its judged count moved for ``stalled_s``."""
        received = self.ratemap_count("reports_received") + sent
        progress, moved = None, time.perf_counter()
        while True:
            now = (self.ratemap_count("reports_received"), self.ratemap_count("reports_judged"))
            if now[0] >= received and now[1] == self.ratemap_count("reports_accepted"):
                return
            if now != progress:
                progress, moved = now, time.perf_counter()
            elif time.perf_counter() - moved > stalled_s:
                raise SystemExit(
                    f"the rate map stalled: {now[0]:,} reports received of {received:,}, "
                    f"{now[1]:,} judged of {self.ratemap_count('reports_accepted'):,} accepted"
                )
            self.spin(0.1)

    def spin(self, seconds: float) -> None:
        import rclpy

        deadline = time.perf_counter() + seconds
        while time.perf_counter() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.01)

    def wait(self, predicate, timeout_s: float) -> bool:
        import rclpy

        deadline = time.perf_counter() + timeout_s
        while time.perf_counter() < deadline:
            if predicate():
                return True
            rclpy.spin_once(self.node, timeout_sec=0.01)
        return predicate()

    def call(self, start: int, goal: int):
        """One GetRoute round trip: (response, time it came back)."""
        request = self.request_type(
            start_intersection=start, goal_intersection=goal, gamma_mbps=self.gamma_mbps
        )
        future = self.client.call_async(request)
        self.wait(future.done, 30.0)
        return future.result(), time.perf_counter()

    def cell_map(self):
        from ccav_ros.conversions import cell_map_from_msg

        return cell_map_from_msg(self.maps[-1][1], self.scenario.network.segment_length_m)

    def nearest_bs(self, segments: np.ndarray) -> np.ndarray:
        network = self.scenario.network
        xy = network.point_at(segments, network.segment_length_m[segments] / 2)
        distance = np.linalg.norm(xy[:, None, :] - self.scenario.bs_xy_m[None, :, :], axis=2)
        return np.argmin(distance, axis=1)

    def publish_reports(self, bs_ids: np.ndarray, segments: np.ndarray, rate_mbps: float) -> int:
        """MIN_SAMPLES reports (from as many AVs) at the centre of every bin of each segment,
        from its BS, at one rate and the segment's ESM speed, in batches of at most the rate
        map's batch size; returns how many."""
        from ccav_core.trust.validation import DEFAULT_MAX_BATCH_REPORTS
        from ccav_msgs.msg import RateReportArray

        network, bin_m = self.scenario.network, self.scenario.bin_length_m
        length = network.segment_length_m[segments]
        bins = np.maximum(np.ceil(length / bin_m).astype(np.int64), 1)
        seg, bs = np.repeat(segments, bins), np.repeat(bs_ids, bins)
        first = np.repeat(np.cumsum(bins) - bins, bins)
        offset = np.minimum(
            (np.arange(len(seg)) - first + 0.5) * bin_m, network.segment_length_m[seg]
        )
        seg, bs, offset = (np.repeat(a, MIN_SAMPLES) for a in (seg, bs, offset))
        xy = network.point_at(seg, offset)
        avs = [f"probe_{i % MIN_SAMPLES}" for i in range(len(seg))]
        for lo in range(0, len(seg), DEFAULT_MAX_BATCH_REPORTS):
            hi = min(lo + DEFAULT_MAX_BATCH_REPORTS, len(seg))
            self.reports.publish(
                RateReportArray(
                    av_ids=avs[lo:hi],
                    bs_ids=bs[lo:hi].tolist(),
                    x_m=xy[lo:hi, 0].tolist(),
                    y_m=xy[lo:hi, 1].tolist(),
                    segment_ids=seg[lo:hi].tolist(),
                    offsets_m=offset[lo:hi].tolist(),
                    speeds_mps=self.scenario.esm_speeds_mps[seg[lo:hi]].tolist(),
                    rates_mbps=[rate_mbps] * (hi - lo),
                    stamps_ns=[time.time_ns()] * (hi - lo),
                )
            )
        return len(seg)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--recompute-period-s", type=float, default=0.1)
    parser.add_argument("--gamma", type=float, default=55.0)
    parser.add_argument("--scenario", default="")
    arguments = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    extra = {"scenario": arguments.scenario} if arguments.scenario else {}
    processes = [
        start(
            "ccav_ratemap",
            "ratemap_node",
            "ratemap",
            recompute_period_s=arguments.recompute_period_s,
            **extra,
        ),
        start("ccav_router", "router_node", "router", **extra),
    ]
    try:
        probe = Probe(arguments.gamma, arguments.scenario)
        probe.wait(lambda: probe.reports.get_subscription_count() > 0, 120)
        probe.wait(lambda: bool(probe.ratemap_status), 120)  # its first /diagnostics
        # Seed: every segment well above gamma from its nearest BS (Voronoi-like cells).
        every = np.arange(probe.scenario.network.n_segments)
        sent = probe.publish_reports(probe.nearest_bs(every), every, 10 * arguments.gamma)
        probe.wait_judged(sent, STALLED_S)

        def held() -> int:  # segments wholly in some cell of the latest map
            return len(set().union(*(c.full_segments for c in probe.cell_map().cells)))

        if not probe.maps or held() != len(every):
            raise SystemExit(
                f"the seeded cell map holds {held() if probe.maps else 0} of {len(every)} "
                f"segments ({probe.ratemap_count('reports_accepted'):,} reports accepted of "
                f"{sent:,} sent)"
            )
        if not probe.wait(probe.client.service_is_ready, 120):
            raise SystemExit("no router's get_route within 120 s")
        cells = probe.cell_map().cells
        ranked = sorted(range(len(cells)), key=lambda c: -len(cells[c].full_segments))
        covered = sorted(cells[ranked[0]].intersections)
        start_ri, goal_ri = covered[0], covered[-1]
        baseline = []
        for _ in range(20):
            began = time.perf_counter()
            probe.call(start_ri, goal_ri)
            baseline.append(time.perf_counter() - began)
        print(
            f"load average {os.getloadavg()[0]:.1f}; {len(cells)} cells at {arguments.gamma:g} "
            f"Mbit/s holding all {len(every)} segments; baseline GetRoute round trip p50 "
            f"{np.median(baseline) * 1e3:.1f} ms; rate-map debounce "
            f"{arguments.recompute_period_s * 1e3:.0f} ms"
        )
        for round_index, cell_id in enumerate(ranked[: arguments.rounds]):
            segments = np.array(sorted(cells[cell_id].full_segments), dtype=np.int64)
            covered = sorted(cells[cell_id].intersections)
            start_ri, goal_ri = covered[0], covered[-1]
            revision = probe.maps[-1][1].revision
            rate = 1.0
            began = time.perf_counter()
            probe.publish_reports(np.full(len(segments), cells[cell_id].bs_id), segments, rate)
            first = None
            while time.perf_counter() - began < 30.0:
                response, answered = probe.call(start_ri, goal_ri)
                if response is not None and response.cell_map_revision > revision:
                    first = answered
                    break
            arrived = next((t for t, m in probe.maps if m.revision > revision), math.nan)
            if first is None:
                print(f"round {round_index}: cell {cell_id} erased: no new map in 30 s")
                continue
            print(
                f"round {round_index}: cell {cell_id} ({len(segments)} RSs) erased by reports at "
                f"{rate:g} Mbit/s -> new map here "
                f"{(arrived - began) * 1e3:.0f} ms, first route on it {(first - began) * 1e3:.0f} ms "
                f"(map -> route {(first - arrived) * 1e3:.0f} ms, "
                f"{(first - arrived) / np.median(baseline):.1f}x the baseline round trip)"
            )
            probe.spin(2 * arguments.recompute_period_s + 0.5)
    finally:
        for process in processes:
            process.terminate()
        for process in processes:
            process.wait(timeout=30)


if __name__ == "__main__":
    main()
