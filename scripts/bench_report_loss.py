"""Rate-report loss: accepted/sent at increasing rates, rate map and recorder in the same run.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_report_loss.py [--seconds S] [--scenario F]

A publisher process sends valid, map-matched rate reports (positions at segment midpoints) for
S seconds at each offered rate: singles on /ccav/rate_reports, then batches of BATCH_SIZE on
/ccav/rate_report_batches. A rate-map process and a recorder process (restarted per rate, one
bag each) listen; the rate map's counters come from /diagnostics. Then the worst stall: one
batch of 100,000 reports, ingested in slices (the default) and whole (slice = batch), with the
longest single callback the rate map reports (max_ingest_slice_ms). "counted lost": reports in
the messages the rate map's DDS reader reported lost (lost_messages on /diagnostics).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

SINGLE_RATES_HZ = (1_000, 2_000, 5_000, 10_000)
BATCH_SIZE = 1_000
BATCH_RATES_HZ = (10, 50, 100, 200)  # batches per second: 10k to 200k reports/s
STALL_BATCH = 100_000
SLICE_REPORTS = 10_000  # the rate map's default ingest_slice_reports


def report_columns(n: int, scenario: str):
    import numpy as np

    from ccav_core.model.scenario import load_scenario

    network = load_scenario(scenario or None).network
    segments = np.arange(n) % network.n_segments
    xy = network.point_at(segments, network.segment_length_m[segments] / 2)
    return xy, (np.arange(n) % len(load_scenario(scenario or None).bs_xy_m)).astype(np.int32)


def publish(kind: str, rate_hz: float, seconds: float, batch_size: int, scenario: str) -> None:
    """Publisher process: `rate_hz` messages per second for `seconds`; prints sent reports."""
    import math

    import rclpy

    from ccav_msgs.msg import RateReport, RateReportArray
    from ccav_ros.qos import REPORT_QOS

    rclpy.init()
    node = rclpy.create_node("bench_report_publisher", namespace="/ccav")
    single = kind == "single"
    publisher = node.create_publisher(
        RateReport if single else RateReportArray,
        "rate_reports" if single else "rate_report_batches",
        REPORT_QOS,
    )
    while publisher.get_subscription_count() < 2:  # the rate map and the recorder
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(1.0)
    count = max(1, int(rate_hz * seconds))
    xy, bs = report_columns(count if single else batch_size, scenario)
    if not single:
        n = batch_size
        batch = RateReportArray(
            av_ids=["bench"] * n,
            bs_ids=bs.tolist(),
            x_m=xy[:, 0].tolist(),
            y_m=xy[:, 1].tolist(),
            segment_ids=[-1] * n,
            offsets_m=[math.nan] * n,
            speeds_mps=[10.0] * n,
            rates_mbps=[60.0] * n,
            stamps_ns=[0] * n,
        )
    start = time.monotonic()
    for index in range(count):
        if single:
            message = RateReport(
                av_id="bench",
                bs_id=int(bs[index]),
                segment_id=-1,
                offset_m=math.nan,
                speed_mps=10.0,
                rate_mbps=60.0,
            )
            message.position.x, message.position.y = float(xy[index, 0]), float(xy[index, 1])
            publisher.publish(message)
        else:
            publisher.publish(batch)
        lag_s = start + (index + 1) / rate_hz - time.monotonic()
        if lag_s > 0:
            time.sleep(lag_s)
    elapsed_s = time.monotonic() - start
    publisher.wait_for_all_acked()
    print(f"{count * (1 if single else batch_size)} {count} {elapsed_s:.3f}", flush=True)
    node.destroy_node()
    rclpy.shutdown()


class Graph:
    """The rate map (kept) and a recorder (one per measurement) as processes; a probe on /diagnostics."""

    def __init__(self, scenario: str, directory: pathlib.Path, slice_reports: int) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray

        from ccav_bringup.launcher import NodeSpec, find_executable

        self.scenario, self.directory, self._find = scenario, directory, find_executable
        self._spec = NodeSpec
        self.ratemap = self._start(
            "ccav_ratemap",
            "ratemap_node",
            "ratemap",
            scenario=scenario,
            ingest_slice_reports=slice_reports,
            max_batch_reports=STALL_BATCH,
        )
        rclpy.init()
        self.node = rclpy.create_node("bench_report_probe")
        self.status: dict[str, str] = {}
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 100)
        self.wait(lambda: "reports_received" in self.status, 60)

    def _start(self, package: str, executable: str, name: str, **parameters) -> subprocess.Popen:
        spec = self._spec(package, executable, "", name, parameters=parameters)
        return subprocess.Popen(
            [self._find(package, executable), *spec.ros_args()],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )

    def _on_diagnostics(self, message) -> None:
        for status in message.status:
            if status.name == "/ccav/ratemap":
                self.status = {kv.key: kv.value for kv in status.values}

    def counter(self, key: str) -> int:
        return int(self.status.get(key, "0"))

    def wait(self, predicate, timeout_s: float) -> bool:
        import rclpy

        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.05)
            if predicate():
                return True
        return False

    def measure(self, kind: str, rate_hz: float, seconds: float, batch_size: int = 1) -> dict:
        from ccav_bringup.bag import bag_info

        bag = self.directory / f"{kind}_{rate_hz}.mcap"
        recorder = self._start("ccav_bringup", "recorder_node", "recorder", output=str(bag))
        received, accepted = self.counter("reports_received"), self.counter("reports_accepted")
        lost = self.counter("lost_messages")
        publisher = subprocess.Popen(
            [
                sys.executable,
                __file__,
                "--publish",
                kind,
                str(rate_hz),
                "--seconds",
                str(seconds),
                "--batch-size",
                str(batch_size),
                "--scenario",
                self.scenario,
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        while publisher.poll() is None:
            self.wait(lambda: False, 0.2)  # keep the probe's /diagnostics reader drained
        sent, messages, elapsed_s = publisher.stdout.read().split()
        sent = int(sent)
        self.wait(
            lambda: (
                self.counter("reports_received")
                - received
                + (self.counter("lost_messages") - lost) * batch_size
                >= sent
                and self.status.get("queued_reports") == "0"
            ),
            10 + seconds,
        )
        self.wait(lambda: False, 1.2)  # one more diagnostics period
        recorder.send_signal(signal.SIGINT)
        recorder.wait(timeout=60)
        topic = "/ccav/rate_reports" if kind == "single" else "/ccav/rate_report_batches"
        recorded = {t.topic: t.message_count for t in bag_info(bag).topics}.get(
            topic, 0
        ) * batch_size
        return dict(
            sent=sent,
            achieved=sent / float(elapsed_s),
            accepted=self.counter("reports_accepted") - accepted,
            received=self.counter("reports_received") - received,
            recorded=recorded,
            lost=(self.counter("lost_messages") - lost) * batch_size,
        )

    def stall(self) -> tuple[float, float]:
        """Longest single ingestion step (wall ms, CPU ms) after one STALL_BATCH batch."""
        self.measure("batch", 1, 1, STALL_BATCH)
        return (
            float(self.status.get("max_ingest_slice_ms", "nan")),
            float(self.status.get("max_ingest_slice_cpu_ms", "nan")),
        )

    def close(self) -> None:
        self.ratemap.send_signal(signal.SIGINT)
        self.ratemap.wait(timeout=60)
        self.node.destroy_node()
        import rclpy

        rclpy.shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--scenario", default="", help="scenario YAML (default: Manhattan)")
    parser.add_argument("--publish", nargs=2, help=argparse.SUPPRESS)
    parser.add_argument("--batch-size", type=int, default=BATCH_SIZE, help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.publish:
        publish(
            arguments.publish[0],
            float(arguments.publish[1]),
            arguments.seconds,
            arguments.batch_size,
            arguments.scenario,
        )
        return
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", "77")
    with tempfile.TemporaryDirectory() as temporary:
        directory = pathlib.Path(temporary)
        graph = Graph(arguments.scenario, directory, slice_reports=SLICE_REPORTS)
        print(
            f"{'kind':>7} {'offered reports/s':>18} {'achieved':>9} {'sent':>8} {'rate map accepted/sent':>23} "
            f"{'recorder recorded/sent':>23} {'counted lost':>12}"
        )
        try:
            plan = [("single", r, 1) for r in SINGLE_RATES_HZ] + [
                ("batch", r, BATCH_SIZE) for r in BATCH_RATES_HZ
            ]
            for kind, rate_hz, size in plan:
                m = graph.measure(kind, rate_hz, arguments.seconds, size)
                print(
                    f"{kind:>7} {rate_hz * size:>18,} {m['achieved']:>9,.0f} {m['sent']:>8} "
                    f"{m['accepted']:>9} ({m['accepted'] / m['sent']:6.1%})      "
                    f"{m['recorded']:>9} ({m['recorded'] / m['sent']:6.1%}) {m['lost']:>12}",
                    flush=True,
                )
            print(
                f"rate map: lost_messages {graph.counter('lost_messages')}, "
                f"dropped_queue_full {graph.counter('dropped_queue_full')}, longest cell recompute step (one gamma) "
                f"{graph.status.get('max_recompute_step_ms', '?')} ms "
                f"({graph.status.get('max_recompute_step_cpu_ms', '?')} ms CPU)"
            )
            sliced_ms = graph.stall()
        finally:
            graph.close()
        whole = Graph(arguments.scenario, directory, slice_reports=STALL_BATCH)
        try:
            whole_ms = whole.stall()
        finally:
            whole.close()
        print(
            f"worst stall, one batch of {STALL_BATCH:,} map-matched reports: {sliced_ms[0]:.0f} ms "
            f"({sliced_ms[1]:.0f} ms CPU) in slices of {SLICE_REPORTS:,} (default), {whole_ms[0]:.0f} ms "
            f"({whole_ms[1]:.0f} ms CPU) ingested whole"
        )


if __name__ == "__main__":
    main()
