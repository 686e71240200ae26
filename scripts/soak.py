"""Soak: >= 100,000 fuzzed messages to the running graph; crashes, rejections by reason, worst stall.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/soak.py [--messages N] [--scenario F] [--attach]

Starts `ccav launch --simulate` (fleet kept alive after its trips, no recording; the router
answers unsigned route requests, `anonymous_clients`) on the scenario
(default: the small test grid), unless --attach (use the graph already running on this
ROS_DOMAIN_ID). Sends N messages of every type a CCAV node subscribes to (rate reports and
batches, cell maps, ESM, cell controls, channel allocations, AV states) and GetRoute requests,
each mostly valid with hostile fields mixed in (NaN, infinities, 1e300, out-of-range ids, short
columns, oversized batches, strings up to 1 MB). Meanwhile a probe calls GetRoute with a valid
request every 0.2 s and times it. Prints: crashes (node processes that left the graph or a
launcher that stopped; must be 0), rejections by reason per node (from /diagnostics), the
probe's worst and p99 latency and the rate map's longest ingestion/recompute step.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter

import yaml

REPO = pathlib.Path(__file__).resolve().parents[1]
SMALL = REPO / "tests" / "data" / "small_grid.yaml"
PROBE_PERIOD_S = 0.2
MAX_OUTSTANDING_CALLS = 8  # fuzzed route requests in flight (like 8 concurrent clients)


class Fuzzer:
    """Random messages, mostly valid, with one hostile field in about half of them."""

    def __init__(self, scenario, seed: int) -> None:
        self.rng = random.Random(seed)
        self.net = scenario.network
        self.n_bs = len(scenario.bs_xy_m)

    def float_(self, valid: float) -> float:
        r = self.rng.random()
        if r < 0.5:
            return valid
        return self.rng.choice(
            [
                math.nan,
                math.inf,
                -math.inf,
                1e300,
                -1e300,
                -1.0,
                0.0,
                1e-300,
                1e154,
                self.rng.uniform(-1e6, 1e6),
            ]
        )

    def int_(self, valid: int, bits: int = 63) -> int:
        if self.rng.random() < 0.6:
            return valid
        return self.rng.choice(
            [
                -1,
                -2,
                2 ** (bits - 1) - 1,
                -(2 ** (bits - 1)),
                valid + 1000,
                self.rng.randrange(-50, 50),
            ]
        )

    def name(self) -> str:
        r = self.rng.random()
        if r < 0.9:
            return self.rng.choice(["av_1", "two_layer", "greedy", "", "shortest_time", "ünïcødé"])
        return "x" * self.rng.choice([65, 1000, 100_000, 1_000_000 if r > 0.999 else 10_000])

    def xy(self) -> tuple[float, float]:
        i = self.rng.randrange(self.net.n_intersections)
        x, y = self.net.intersection_xy_m[i]
        return self.float_(float(x) + self.rng.uniform(-30, 30)), self.float_(
            float(y) + self.rng.uniform(-30, 30)
        )

    def report(self):
        from ccav_msgs.msg import RateReport

        message = RateReport(
            av_id=self.name(),
            bs_id=self.int_(self.rng.randrange(self.n_bs), 32),
            segment_id=self.int_(-1),
            offset_m=self.float_(math.nan),
            speed_mps=self.float_(self.rng.choice([10.0, 20.0, 30.0])),
            rate_mbps=self.float_(self.rng.uniform(0, 120)),
        )
        message.position.x, message.position.y = self.xy()
        return message

    def batch(self):
        from ccav_msgs.msg import RateReportArray

        n = self.rng.choice([0, 1, 10, 100, 500]) if self.rng.random() < 0.995 else 150_000
        lengths = [n] * 9
        if self.rng.random() < 0.2:
            lengths[self.rng.randrange(9)] = max(0, n + self.rng.choice([-1, 1, -n]))
        xy = [self.xy() for _ in range(min(n, 500))] or [(0.0, 0.0)]

        def column(values: list, k: int) -> list:
            return (values * (k // max(1, len(values)) + 1))[:k]

        return RateReportArray(
            av_ids=column([self.name() if self.rng.random() < 0.01 else "av"], lengths[0]),
            bs_ids=column(
                [self.int_(self.rng.randrange(self.n_bs), 32) for _ in range(5)], lengths[1]
            ),
            x_m=column([p[0] for p in xy], lengths[2]),
            y_m=column([p[1] for p in xy], lengths[3]),
            segment_ids=column([self.int_(-1)], lengths[4]),
            offsets_m=column([self.float_(math.nan)], lengths[5]),
            speeds_mps=column([self.float_(10.0), 20.0], lengths[6]),
            rates_mbps=column([self.float_(60.0), 40.0], lengths[7]),
            stamps_ns=column([0], lengths[8]),
        )

    def cell_map(self, valid):
        import copy

        from ccav_msgs.msg import CoreNode, SegmentCoverage

        message = copy.deepcopy(valid)
        cell = self.rng.choice(message.cells)
        what = self.rng.randrange(6)
        if what == 0:
            cell.segments.append(
                SegmentCoverage(
                    segment_id=self.int_(0), start_m=self.float_(0.0), end_m=self.float_(5.0)
                )
            )
        elif what == 1:
            cell.intersection_ids.append(self.int_(0))
        elif what == 2:
            core = CoreNode(
                neighbour_cell_id=self.int_(0, 32),
                intersection_id=self.int_(0),
                segment_id=self.int_(-1),
                offset_m=self.float_(math.nan),
            )
            core.position.x, core.position.y = self.xy()
            cell.core_nodes.append(core)
        elif what == 3:
            cell.bs_id = self.int_(cell.bs_id, 32)
        elif what == 4:
            message.gamma_mbps, message.epsilon = (
                self.float_(message.gamma_mbps),
                self.float_(message.epsilon),
            )
        else:
            message.cells = message.cells[:-1]
        return message

    def esm(self):
        from ccav_msgs.msg import EffectiveSpeedMap

        n = self.rng.choice([0, 1, 5])
        return EffectiveSpeedMap(
            revision=self.rng.randrange(2**32),
            segment_ids=[self.int_(self.rng.randrange(self.net.n_segments)) for _ in range(n)],
            speeds_mps=[self.float_(-1.0) for _ in range(n + self.rng.choice([0, 0, 1]))],
        )

    def control(self, bs_id: int):
        from ccav_msgs.msg import CellControl

        message = CellControl(
            bs_id=self.int_(bs_id, 32),
            optimal_speed_mps=self.float_(-1.0),
            lanes=self.int_(-1, 32),
            road_area_m2=self.float_(-1.0),
            allocated_channels=self.float_(1.0),
        )
        message.parameters.alpha = self.float_(message.parameters.alpha)
        return message

    def allocation(self):
        from ccav_msgs.msg import ChannelAllocation

        n = self.rng.choice([0, 1, self.n_bs])
        return ChannelAllocation(
            objective=self.name()[:100],
            bs_ids=[self.int_(i, 32) for i in range(n)],
            channels=[
                self.float_(-1.0) for _ in range(n + self.rng.choice([0, 0, -1 if n else 0, 1]))
            ],
        )

    def av_state(self):
        from ccav_msgs.msg import AvState

        return AvState(
            av_id=self.name(), serving_bs_id=self.int_(0, 32), speed_mps=self.float_(10.0)
        )

    def request(self):
        from ccav_msgs.srv import GetRoute

        n = self.net.n_intersections
        request = GetRoute.Request(
            start_intersection=self.int_(self.rng.randrange(n)),
            goal_intersection=self.int_(self.rng.randrange(n)),
            gamma_mbps=self.float_(55.0),
            algorithm=self.name(),
            allow_gamma_relaxation=self.rng.random() < 0.5,
            seed=self.rng.randrange(2**32),
            max_top_layer_paths=self.rng.choice([0, 10, 2**32 - 1]),
        )
        for point in (request.start_position, request.goal_position):
            point.x, point.y = self.xy()
        return request


def probe(scenario_path: str) -> None:
    """Probe process: a valid GetRoute every PROBE_PERIOD_S until SIGINT; prints each latency in
    ms (-1: unanswered within 10 s). A process of its own, so the fuzzer never delays it."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from ccav_core.model.scenario import load_scenario
    from ccav_msgs.srv import GetRoute

    network = load_scenario(scenario_path).network
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    node = rclpy.create_node("ccav_soak_probe")
    client = node.create_client(GetRoute, "/ccav/get_route")
    client.wait_for_service(timeout_sec=60)
    request = GetRoute.Request(
        start_intersection=0,
        goal_intersection=network.n_intersections - 1,
        gamma_mbps=load_scenario(scenario_path).gamma_mbps,
    )
    latencies_ms = []
    while not stop:
        started = time.perf_counter()
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
        if future.done():
            latencies_ms.append(1e3 * (time.perf_counter() - started))
        else:
            client.remove_pending_request(future)
            latencies_ms.append(-1.0)
        time.sleep(PROBE_PERIOD_S)
    print(" ".join(f"{v:.2f}" for v in latencies_ms), flush=True)
    node.destroy_node()
    rclpy.shutdown()


def start_graph(scenario: str, directory: pathlib.Path) -> subprocess.Popen:
    from ccav_bringup.graph import default_params_file

    params = yaml.safe_load(default_params_file().read_text())
    params["/ccav/fleet"]["ros__parameters"].update(trips_per_algorithm=2, exit_when_done=False)
    # the fuzzed and probe route requests are unsigned: answered, so that they reach the routing
    params["/ccav/router"]["ros__parameters"]["anonymous_clients"] = True
    params_file = directory / "params.yaml"
    params_file.write_text(yaml.safe_dump(params))
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "ccav_bringup.cli",
            "launch",
            "--simulate",
            "--no-record",
            "--scenario",
            scenario,
            "--params-file",
            str(params_file),
        ],
        stdout=open(directory / "launcher.log", "w"),
        stderr=subprocess.STDOUT,
    )


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--messages", type=int, default=100_000)
    parser.add_argument("--scenario", default=str(SMALL))
    parser.add_argument(
        "--attach", action="store_true", help="fuzz the graph already running on this domain"
    )
    parser.add_argument("--seed", type=int, default=9)
    parser.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    if arguments.probe:
        probe(arguments.scenario)
        return

    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import MultiThreadedExecutor

    from ccav_core.cells.model_cells import cells_from_model
    from ccav_core.model.scenario import load_scenario
    from ccav_msgs.msg import (
        AvState,
        CellControl,
        ChannelAllocation,
        EffectiveSpeedMap,
        GammaCellMap,
        RateReport,
        RateReportArray,
    )
    from ccav_msgs.srv import GetRoute
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.qos import MAP_QOS, REPORT_QOS, SERVICE_QOS, STREAM_QOS

    scenario = load_scenario(arguments.scenario)
    directory = pathlib.Path(tempfile.mkdtemp(prefix="ccav_soak_"))
    launcher = None if arguments.attach else start_graph(arguments.scenario, directory)
    rclpy.init()
    node = rclpy.create_node("ccav_soak")
    status: dict[str, dict[str, str]] = {}
    node.create_subscription(
        DiagnosticArray,
        "/diagnostics",
        lambda m: status.update({s.name: {kv.key: kv.value for kv in s.values} for s in m.status}),
        1000,
    )
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()

    def graph_nodes() -> set[str]:
        return {
            f"{ns.rstrip('/')}/{name}"
            for name, ns in node.get_node_names_and_namespaces()
            if ns.startswith("/ccav")
        }

    expected = {"/ccav/ratemap", "/ccav/router", "/ccav/allocator", "/ccav/fleet"}
    deadline = time.monotonic() + 120
    while not expected <= graph_nodes() and time.monotonic() < deadline:
        time.sleep(0.2)
    client = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
    if not client.wait_for_service(timeout_sec=60):
        sys.exit("soak: no /ccav/get_route service")
    time.sleep(2.0)
    before = graph_nodes()
    print(f"graph: {len(before)} nodes; sending {arguments.messages:,} fuzzed messages", flush=True)

    g = scenario.gamma_mbps
    publishers = {
        "report": node.create_publisher(RateReport, "/ccav/rate_reports", REPORT_QOS),
        "batch": node.create_publisher(RateReportArray, "/ccav/rate_report_batches", REPORT_QOS),
        "cell_map": node.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(g)}", MAP_QOS),
        "esm": node.create_publisher(EffectiveSpeedMap, "/ccav/esm", MAP_QOS),
        "allocation": node.create_publisher(ChannelAllocation, "/ccav/channel_allocation", MAP_QOS),
        "av_state": node.create_publisher(AvState, "/ccav/av_states", STREAM_QOS),
    }
    controls = [
        node.create_publisher(CellControl, f"/ccav/bs_{i}/cell_control", MAP_QOS)
        for i in range(len(scenario.bs_xy_m))
    ]
    valid_map = cell_map_to_msg(
        cells_from_model(
            scenario.network,
            scenario.radio_model(),
            scenario.bs_xy_m,
            scenario.esm_speeds_mps,
            g,
            scenario.epsilon,
            scenario.bin_length_m,
        ),
        node.get_clock().now().to_msg(),
        scenario.bin_length_m,
        0,
    )
    fuzz = Fuzzer(scenario, arguments.seed)
    kinds = (
        ["report"] * 60
        + ["batch"] * 10
        + ["av_state"] * 8
        + ["request"] * 8
        + ["cell_map"] * 4
        + ["esm"] * 4
        + ["control"] * 3
        + ["allocation"] * 3
    )
    sent: Counter[str] = Counter()
    pending: list = []
    failed_calls = 0
    prober = subprocess.Popen(
        [sys.executable, __file__, "--probe", "--scenario", arguments.scenario],
        stdout=subprocess.PIPE,
        text=True,
    )
    time.sleep(3.0)  # the probe discovers the service before the fuzzing starts
    started = time.monotonic()
    for index in range(arguments.messages):
        kind = fuzz.rng.choice(kinds)
        sent[kind] += 1
        if kind == "request":
            pending = [f for f in pending if not f.done()]
            while len(pending) >= MAX_OUTSTANDING_CALLS:
                time.sleep(0.005)
                pending = [f for f in pending if not f.done()]
            pending.append(client.call_async(fuzz.request()))
        elif kind == "control":
            bs_id = fuzz.rng.randrange(len(controls))
            controls[bs_id].publish(fuzz.control(bs_id))
        elif kind == "cell_map":
            publishers[kind].publish(fuzz.cell_map(valid_map))
        else:
            publishers[kind].publish(getattr(fuzz, kind)())
        if index % 10_000 == 0 and index:
            print(f"  {index:,} sent ({time.monotonic() - started:.0f} s)", flush=True)
    deadline = time.monotonic() + 30
    while any(not f.done() for f in pending) and time.monotonic() < deadline:
        time.sleep(0.05)
    failed_calls = sum(not f.done() for f in pending)
    for publisher in (*publishers.values(), *controls):
        publisher.wait_for_all_acked()
    time.sleep(3.0)  # two diagnostics periods after the last message
    prober.send_signal(signal.SIGINT)
    latencies_ms = sorted(float(v) for v in prober.communicate(timeout=30)[0].split())
    probe_failures = sum(v < 0 for v in latencies_ms)
    latencies_ms = [v for v in latencies_ms if v >= 0]
    elapsed_s = time.monotonic() - started
    after = graph_nodes()
    crashed = sorted(before - after)
    launcher_status = None if launcher is None else launcher.poll()
    print(
        f"\nsent {sum(sent.values()):,} messages in {elapsed_s:.0f} s: "
        + ", ".join(f"{k} {v:,}" for k, v in sorted(sent.items()))
    )
    print(
        f"crashes: {len(crashed) + (launcher_status is not None)}"
        + (f" (left the graph: {crashed})" if crashed else "")
        + (f" (launcher exited {launcher_status})" if launcher_status is not None else "")
    )
    print(f"route requests without an answer: {failed_calls}")
    print("rejections by reason (from /diagnostics):")
    totals: dict[str, Counter[str]] = {}
    for name, values in sorted(status.items()):
        group = "/ccav/bs_*/cell_controller" if name.endswith("/cell_controller") else name
        for key, value in values.items():
            if (
                key.startswith(("rejected_", "dropped_", "lost_", "requests_"))
                and value.isdigit()
                and int(value)
            ):
                totals.setdefault(group, Counter())[key] += int(value)
    for group, counts in totals.items():
        print(f"  {group}: " + ", ".join(f"{k} {v:,}" for k, v in sorted(counts.items())))
    ratemap = status.get("/ccav/ratemap", {})
    if latencies_ms:
        p99 = latencies_ms[min(len(latencies_ms) - 1, int(0.99 * len(latencies_ms)))]
        print(
            f"worst stall: probe GetRoute latency max {latencies_ms[-1]:.0f} ms, p99 {p99:.0f} ms, "
            f"median {latencies_ms[len(latencies_ms) // 2]:.1f} ms over {len(latencies_ms)} calls "
            f"({probe_failures} unanswered in 10 s); rate map longest step: ingestion "
            f"{ratemap.get('max_ingest_slice_ms', '?')} ms ({ratemap.get('max_ingest_slice_cpu_ms', '?')} ms CPU), "
            f"recompute step {ratemap.get('max_recompute_step_ms', '?')} ms "
            f"({ratemap.get('max_recompute_step_cpu_ms', '?')} ms CPU)"
        )
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    if launcher is not None:
        launcher.send_signal(signal.SIGINT)
        launcher.wait(timeout=120)
    sys.exit(1 if crashed or launcher_status is not None else 0)


if __name__ == "__main__":
    main()
