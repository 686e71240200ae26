"""Recorder throughput: messages/s written without loss, from a separate publisher process.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_recorder.py [--seconds S]
              [--publishers N] [--rates R1,R2,...] [--runs K]

For each offered rate, a publisher process (or N of them, sharing the rate) sends small
ccav_msgs/RateReport messages for S seconds (with the QoS of rate reports, REPORT_QOS) to a
recorder process; the bag is then counted: lost = sent - recorded, next to the loss the
recorder itself counted (`lost`: gaps in the writers' sequence numbers, and `lost_dds`: DDS's
message-lost events, from the recorder's closing log line) and the recorder process's CPU time
per recorded message (all threads, from /proc, start-up excluded), the publishers' CPU time per
message sent, and the 1-minute load average after the run (other jobs on the machine); each
rate is measured K times and every run is printed. The publishers send pre-serialised CDR
(rclpy publishes bytes without converting a message; 4,096 distinct reports, cycled) in bursts
(of at most MAX_BURST) paced to the offered rate, so one process offers far more than a
message-object loop; "achieved" is what they really sent per second. Each publisher first
sends one warm-up message and waits until the recorder acknowledged it (the recorder's reader
ignores what a writer sent before it matched that writer), and is counted from the next one.
Baselines measured in the same run: the MCAP writer alone (same messages, in-process, no DDS),
so the figure is also a ratio; and a floor before each recorder run, the same publishers into a
take-only subscriber process (the recorder's reader QoS, rclpy's raw take, nothing written),
which shows what DDS and the take alone cost on this machine (`--no-floor` leaves it out).
"""

from __future__ import annotations

import argparse
import itertools
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time
from typing import NamedTuple

RATES_HZ = (5_000, 10_000, 20_000, 50_000, 75_000, 100_000)
MAX_BURST = 1_000  # messages per burst at most: a starved publisher catches up in steps, never
# in one burst larger than its writer history (Fast DDS keeps at most 5,000 samples a writer)


WARM_UP_AV_ID = "warm-up"
# how its av_id appears in CDR (length with the NUL, then the text), whatever the other bytes:
# the CDR of two equal messages can differ in its padding (uninitialised bytes)
WARM_UP_CDR_STRING = b"\x08\x00\x00\x00" + WARM_UP_AV_ID.encode() + b"\x00"


def publish(rate_hz: float, seconds: float) -> None:
    import rclpy
    from rclpy.duration import Duration
    from rclpy.serialization import serialize_message

    from ccav_msgs.msg import RateReport
    from ccav_ros.qos import REPORT_QOS

    rclpy.init()
    node = rclpy.create_node(f"bench_publisher_{os.getpid()}", namespace="/ccav")
    publisher = node.create_publisher(RateReport, "rate_reports", REPORT_QOS)
    while publisher.get_subscription_count() < 1:
        rclpy.spin_once(node, timeout_sec=0.05)
    # the recorder's reader may match this writer later than this writer matched it, and a
    # volatile reader ignores what was sent before: a warm-up message, acknowledged only once
    # the reader has matched, starts the counted stream after that (the count leaves it out)
    publisher.publish(RateReport(av_id=WARM_UP_AV_ID))
    publisher.wait_for_all_acked(Duration(seconds=30))
    count = int(rate_hz * seconds)
    reports = [
        serialize_message(
            RateReport(av_id="av", bs_id=1, segment_id=i, speed_mps=10.0, rate_mbps=55.0)
        )
        for i in range(4096)
    ]
    start, start_cpu_s, sent = time.monotonic(), time.process_time(), 0
    while sent < count:  # bursts: every message due by now, then a short sleep
        due = min(count, int((time.monotonic() - start) * rate_hz) + 1, sent + MAX_BURST)
        for index in range(sent, due):
            publisher.publish(reports[index & 4095])
        sent = due
        if sent < count:
            time.sleep(0.0005)
    elapsed_s, used_cpu_s = time.monotonic() - start, time.process_time() - start_cpu_s
    print(f"{count} {elapsed_s:.3f} {used_cpu_s:.3f}", flush=True)
    # every message delivered before the writer goes (a loss is then always followed by a
    # recorded message of this writer, so the recorder sees the gap)
    publisher.wait_for_all_acked(Duration(seconds=30))
    node.destroy_node()
    rclpy.shutdown()


def take_only(depth: int) -> None:
    """The floor: take every message as the recorder's reader would, write nothing; on SIGINT
    print (stderr) how many counted messages were taken (warm-ups left out)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions

    from ccav_msgs.msg import RateReport

    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("bench_take_only", namespace="/ccav")
    qos = QoSProfile(  # what the recorder asks of a reliable, volatile topic
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    )
    taken = [0]

    def on_message(data: bytes) -> None:  # this one, then every other ready message
        handle = subscription.handle
        with handle:
            while data is not None:
                taken[0] += WARM_UP_CDR_STRING not in data
                message = handle.take_message(RateReport, True)
                data = message and message[0]

    subscription = node.create_subscription(RateReport, "rate_reports", on_message, qos, raw=True)
    stopped = []
    signal.signal(signal.SIGINT, lambda *_: stopped.append(True))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print("recording", file=sys.stderr, flush=True)
    while not stopped:
        executor.spin_once(timeout_sec=0.1)
    print(f"taken={taken[0]}", file=sys.stderr, flush=True)
    node.destroy_node()
    rclpy.shutdown()


def writer_baseline(count: int, directory: pathlib.Path) -> float:
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter
    from ccav_msgs.msg import RateReport

    data = serialize_message(RateReport(av_id="av", bs_id=1, speed_mps=10.0, rate_mbps=55.0))
    writer = BagWriter(directory / "baseline.mcap")
    writer.add_topic("/ccav/rate_reports", "ccav_msgs/msg/RateReport")
    start = time.perf_counter()
    for index in range(count):
        writer.write("/ccav/rate_reports", data, index, index)
    writer.close()
    return count / (time.perf_counter() - start)


def cpu_s(pid: int) -> float:
    """User + system CPU time of a process so far [s] (all its threads: DDS's too)."""
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def recorder_counts(log: str) -> tuple[int, int] | None:
    """(lost, lost_dds) from the recorder's closing log line (None: no such line)."""
    found = re.search(r"lost=(\d+) lost_dds=(\d+)", log)
    return (int(found[1]), int(found[2])) if found else None


class Run(NamedTuple):
    sent: int
    recorded: int
    achieved_hz: float
    counted: tuple[int, int] | None  # the recorder's (lost, lost_dds)
    recorder_cpu_s: float
    publisher_cpu_s: float  # of the publishing loops, all publishers


def measure(
    rate_hz: int,
    seconds: float,
    directory: pathlib.Path,
    publishers: int,
    floor: bool,
    publisher_profile: str | None,
) -> Run:
    """One run into the recorder, or (``floor``) into the take-only subscriber; the publishers
    load ``publisher_profile`` (a Fast DDS profiles file), if given."""
    from ccav_bringup.bag import iter_raw_messages
    from ccav_bringup.launcher import NodeSpec, find_executable
    from ccav_bringup.recorder_node import READER_DEPTH  # the floor's reader keeps as much

    bag = directory / f"rate_{rate_hz}_{time.monotonic_ns()}.mcap"
    spec = NodeSpec(
        "ccav_bringup", "recorder_node", "", "recorder", parameters={"output": str(bag)}
    )
    log_path = bag.with_suffix(".log")
    command = (
        [sys.executable, __file__, "--take-only", str(READER_DEPTH)]
        if floor
        else [find_executable(spec.package, spec.executable), *spec.ros_args()]
    )
    recorder = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=open(log_path, "w"))
    deadline = time.monotonic() + 60
    while "recording" not in log_path.read_text() and time.monotonic() < deadline:
        time.sleep(0.05)  # started: its start-up CPU is not counted below
    running = []
    publisher_environment = dict(os.environ)
    if publisher_profile:
        publisher_environment["FASTRTPS_DEFAULT_PROFILES_FILE"] = publisher_profile
    try:  # no process outlives a failed run
        started_cpu_s = cpu_s(recorder.pid)
        running = [
            subprocess.Popen(
                [
                    sys.executable,
                    __file__,
                    "--publish",
                    str(rate_hz / publishers),
                    "--seconds",
                    str(seconds),
                ],
                stdout=subprocess.PIPE,
                text=True,
                env=publisher_environment,
            )
            for _ in range(publishers)
        ]
        outputs = [p.communicate()[0].split() for p in running]
        run_cpu_s = cpu_s(recorder.pid) - started_cpu_s
        recorder.send_signal(signal.SIGINT)
        recorder.wait(timeout=60)
    finally:
        for process in (recorder, *running):
            if process.poll() is None:
                process.kill()
                process.wait()
    sent = sum(int(out[0]) for out in outputs)
    elapsed_s = max(float(out[1]) for out in outputs)
    publisher_cpu_s = sum(float(out[2]) for out in outputs)
    log = log_path.read_text()
    if floor:
        taken = re.search(r"taken=(\d+)", log)
        recorded = int(taken[1]) if taken else 0
    else:
        recorded = sum(
            topic == "/ccav/rate_reports" and WARM_UP_CDR_STRING not in data
            for topic, _type, data, _log_ns, _publish_ns in iter_raw_messages(bag)
        )
    counted = recorder_counts(log)
    return Run(sent, recorded, sent / elapsed_s, counted, run_cpu_s, publisher_cpu_s)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument(
        "--publishers", type=int, default=1, help="publisher processes sharing each rate"
    )
    parser.add_argument(
        "--rates",
        type=lambda text: [int(r) for r in text.split(",")],
        default=list(RATES_HZ),
        help="offered rates, comma-separated [msg/s]",
    )
    parser.add_argument("--runs", type=int, default=1, help="runs of each rate (all printed)")
    parser.add_argument(
        "--no-floor", action="store_true", help="no take-only run before each recorder run"
    )
    parser.add_argument(
        "--publisher-profile", help="Fast DDS profiles file the publishers load (an A/B)"
    )
    parser.add_argument("--publish", type=float, help=argparse.SUPPRESS)
    parser.add_argument("--take-only", type=int, help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.publish:
        publish(arguments.publish, arguments.seconds)
        return
    if arguments.take_only:
        take_only(arguments.take_only)
        return
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", "77")  # a domain of its own: set ROS_DOMAIN_ID
    with tempfile.TemporaryDirectory() as temporary:
        directory = pathlib.Path(temporary)
        baseline_hz = writer_baseline(100_000, directory)
        print(f"baseline: MCAP writer alone, in-process: {baseline_hz:,.0f} msg/s")
        print(
            f"{'into':>9} {'offered msg/s':>14} {'achieved':>10} {'sent':>8} {'recorded':>9} {'lost':>6} "
            f"{'counted lost':>13} {'DDS lost':>9} {'subscriber CPU us/msg':>22} "
            f"{'publisher CPU us/msg':>21} {'ratio to baseline':>18} {'load':>5}"
        )
        best = 0.0
        for rate_hz in arguments.rates:
            for _run, floor in itertools.product(
                range(arguments.runs), [True, False][arguments.no_floor :]
            ):
                run = measure(
                    rate_hz,
                    arguments.seconds,
                    directory,
                    arguments.publishers,
                    floor,
                    arguments.publisher_profile,
                )
                lost = run.sent - run.recorded
                if lost == 0 and not floor:
                    best = max(best, run.achieved_hz)
                counted_lost, dds_lost = run.counted or ("-", "-")
                print(
                    f"{'take-only' if floor else 'recorder':>9} "
                    f"{rate_hz:>14,} {run.achieved_hz:>10,.0f} {run.sent:>8} {run.recorded:>9} "
                    f"{lost:>6} {counted_lost:>13} {dds_lost:>9} "
                    f"{run.recorder_cpu_s / max(run.recorded, 1) * 1e6:>22.1f} "
                    f"{run.publisher_cpu_s / run.sent * 1e6:>21.1f} "
                    f"{run.achieved_hz / baseline_hz:>18.3f} {os.getloadavg()[0]:>5.1f}",
                    flush=True,
                )
        print(
            f"highest rate recorded without loss: {best:,.0f} msg/s ({best / baseline_hz:.3f} of the writer baseline)"
        )


if __name__ == "__main__":
    main()
