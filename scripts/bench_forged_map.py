"""CPU the composed cell controllers spend on a forged cell map (docs/security.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_forged_map.py [--domain ID]
       [--small-pages] [--repeats N] [--node controllers|router|ratemap|allocator|fleet]
       [--fastdds-profile FILE]

Runs, in this process, one CellControllerNode per BS of the Manhattan scenario (21) on one
single-threaded executor with security on (fresh keys), in the launcher's environment (Fast DDS
profile and allocator settings: ccav_bringup.graph.bounded_memory_environment, which the script
runs itself again in; --small-pages: without its GLIBC_TUNABLES, i.e. without transparent huge
pages for glibc's mmapped buffers; --fastdds-profile FILE: that Fast DDS profile instead of the
launcher's, for an A/B of DDS settings), as the launcher's controllers container does. A publisher
process sends on /ccav/cell_maps/gamma_55, one after another: the genuine model cell map signed
by the rate map's key (the baseline: what a real map costs), a forged map of 21 x 5,000 segments
(2.6 MB, within Manhattan's size bound: refused by its signature) and --repeats (5) times one of
21 x 50,000 segments (24 MB, above the bound: refused by its size). For each, from its
publication until all 21 controllers have taken or counted it:

- its cost: the CPU of the process's DDS threads (receiving, reassembling; from
  /proc/self/task/*/schedstat) plus that of the main thread's executor turn that took it and ran
  the controllers on it (screen, counting; for the genuine map, their geometry), and of that
  turn, the rcl take (Fast DDS's take, rmw's copy) and Python's garbage collections (which
  any turn may run);
- the process's CPU over the window, which also counts the executor's other turns meanwhile
  (the controllers' timers: 1-3 ms a turn, mostly the wait-set rebuild over 21 nodes), and the
  process's idle CPU over as long, from its rate over 2 s before the first map.

Then the take alone, A/B in this run, on the 24 MB map (the publisher's last sample, which a
late-joining reader gets): rclpy's raw take (the previous path: rmw's copy into its buffer,
rclpy's into bytes) and ccav_ros.raw_take's bounded take (dropped by rmw uncopied), each on a new
subscription's reader with its DDS reassembly. For reference, the cost of the path before raw
takes: decoding the map, then the field-wise canonical encoding its signature check needed.

--node NODE (other than the default, the composed controllers): that node alone in this process
(security on, Manhattan, one single-threaded executor), made --rounds (2) times with the path
before bounded takes (rclpy's raw take, which copies the message into Python bytes, then the
size check: ccav_ros.bounded.subscribe_bytes replaced by PREVIOUS_PATH) and as many times with
its bounded subscriptions, alternately; each time it is sent --repeats 24 MB messages above
their kind's bound on one of its topics (a forged cell map, or to the rate map a report batch)
and each one's cost is measured as above (DDS threads plus the executor turn that refused it).
Prints each path's median and max and the same-run ratio after / before.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import pathlib
import statistics
import sys
import tempfile
import time

SCENARIO = "manhattan"
TOPIC = "/ccav/cell_maps/gamma_55"
BATCH_TOPIC = "/ccav/rate_report_batches"
OVERSIZED_BATCH_REPORTS = 1_000_000  # 24 MB of report batch, above the bound at 100,000 reports
# --node: the node's class, its topic for the 24 MB message, that message's kind
NODES = {
    "router": ("ccav_router.router_node", "RouterNode", TOPIC, "GammaCellMap"),
    "ratemap": ("ccav_ratemap.ratemap_node", "RateMapNode", BATCH_TOPIC, "RateReportArray"),
    "allocator": ("ccav_cell_controller.allocator_node", "AllocatorNode", TOPIC, "GammaCellMap"),
    "fleet": ("ccav_sim.fleet_node", "FleetNode", TOPIC, "GammaCellMap"),
}


POLL_S = 0.01  # poll period of a late-joining reader's take, and of the first warm-up
TURN_TIMEOUT_S = 1.0  # an executor turn runs the first ready callback (a timer, the message)
MATCH_S = 1.0  # --node: a new node's reader and the publisher's writer discover each other


def thread_cpu_ns() -> dict[str, int]:
    """CPU time [ns] of each thread of this process so far, by thread id ("main": the main)."""
    times = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{tid}/schedstat") as stat:
                times["main" if int(tid) == os.getpid() else tid] = int(stat.read().split()[0])
        except OSError:  # the thread ended
            continue
    return times


def threads_s(before: dict[str, int], after: dict[str, int]) -> float:
    """CPU [s] of the threads other than the main one between two thread_cpu_ns()."""
    return sum(ns - before.get(tid, 0) for tid, ns in after.items() if tid != "main") / 1e9


class TurnParts:
    """CPU [s] spent in rcl takes and in garbage collections since the last reset()."""

    def __init__(self) -> None:
        import gc

        from ccav_ros import raw_take

        self.take_s = self.gc_s = 0.0
        self._gc_started = 0.0
        rcl_take = raw_take._rcl.rcl_take_serialized_message

        def timed_take(*arguments) -> int:
            started = time.thread_time()
            try:
                return rcl_take(*arguments)
            finally:
                self.take_s += time.thread_time() - started

        raw_take._rcl.rcl_take_serialized_message = timed_take
        gc.callbacks.append(self._on_gc)

    def _on_gc(self, phase: str, _info: dict) -> None:
        if phase == "start":
            self._gc_started = time.thread_time()
        else:
            self.gc_s += time.thread_time() - self._gc_started

    def reset(self) -> None:
        self.take_s = self.gc_s = 0.0


def forged_map(segments_per_cell: int):
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage

    return GammaCellMap(
        gamma_mbps=55.0,
        cells=[
            GammaCell(
                cell_id=i,
                bs_id=i,
                segments=[SegmentCoverage(segment_id=0, end_m=1.0)] * segments_per_cell,
            )
            for i in range(21)
        ],
    )


def publish(domain_id: int, keys_dir: str, repeats: int, go, sent, done) -> None:
    """Publishes the maps (the 24 MB one ``repeats`` times), each when ``go`` is set, and stays
    until ``done`` is (its own process: late joiners get the last map)."""
    import rclpy
    from builtin_interfaces.msg import Time
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
    from rclpy.node import Node

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.trust import key_files
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import cell_map_to_msg
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS

    scenario = load_scenario(SCENARIO)
    (cells,) = model_cell_maps(scenario, [55.0])
    genuine = signed_map_bytes(
        cell_map_to_msg(cells, Time(sec=1), scenario.bin_length_m, 0),
        TOPIC,
        "ratemap",
        key_files.load_signing_key(key_files.signing_key_path(keys_dir, "ratemap")),
    )
    rogue = Ed25519PrivateKey.generate()
    messages = [
        genuine,
        signed_map_bytes(forged_map(5_000), TOPIC, "ratemap", rogue),
        *[signed_map_bytes(forged_map(50_000), TOPIC, "ratemap", rogue)] * repeats,
    ]
    rclpy.init(domain_id=domain_id)
    node = Node("bench_forger")
    publisher = node.create_publisher(GammaCellMap, TOPIC, MAP_QOS)
    for raw in messages:
        go.wait()
        go.clear()
        publisher.publish(raw)
        sent.put(len(raw))
    done.wait()
    node.destroy_node()
    rclpy.shutdown()


def take_alone(node, how: str, max_bytes: int) -> tuple[float, float, int]:
    """A new subscription of ``node`` on TOPIC takes the publisher's last map, ``how`` "rclpy"
    (its raw take) or "bounded" (ccav_ros.raw_take): (DDS threads' CPU [s] from the
    subscription until the take, the take's CPU [s], the size it reports)."""
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.qos import MAP_QOS
    from ccav_ros.raw_take import RawTaker, TakenGroup

    before = thread_cpu_ns()
    subscription = node.create_subscription(
        GammaCellMap, TOPIC, lambda _raw: None, MAP_QOS, raw=True, callback_group=TakenGroup()
    )
    taker = RawTaker(subscription, max_bytes)
    while True:
        started = time.thread_time()
        if how == "rclpy":
            with subscription.handle:
                taken = subscription.handle.take_message(GammaCellMap, True)
            size = len(taken[0]) if taken else 0
            del taken  # freeing the bytes is part of the take
        else:
            size = sum(size for _, size in taker.take_bounded(1))
        take_s = time.thread_time() - started
        if size:
            break
        time.sleep(POLL_S)
    dds_s = threads_s(before, thread_cpu_ns())
    taker.close()
    node.destroy_subscription(subscription)
    return dds_s, take_s, size


def oversized_batch():
    from ccav_msgs.msg import RateReportArray

    return RateReportArray(
        key_id="bs_0", rates_mbps=[1.0] * OVERSIZED_BATCH_REPORTS, x_m=[0.0] * 2_000_000
    )


def publish_oversized(domain_id: int, topic: str, kind: str, go, sent, done) -> None:
    """Publishes one 24 MB message of ``kind`` on ``topic`` each time ``go`` is set, until
    ``done`` is (its own process)."""
    import rclpy
    from rclpy.node import Node
    from rclpy.serialization import serialize_message

    from ccav_msgs.msg import GammaCellMap, RateReportArray
    from ccav_ros.qos import MAP_QOS, REPORT_QOS

    message_type, qos = {
        "GammaCellMap": (GammaCellMap, MAP_QOS),
        "RateReportArray": (RateReportArray, REPORT_QOS),
    }[kind]
    raw = serialize_message(forged_map(50_000) if kind == "GammaCellMap" else oversized_batch())
    rclpy.init(domain_id=domain_id)
    node = Node("bench_forger")
    publisher = node.create_publisher(message_type, topic, qos)
    while not done.is_set():
        if go.wait(timeout=0.1):
            go.clear()
            while publisher.get_subscription_count() == 0:  # a new reader, not yet matched
                time.sleep(POLL_S)
            publisher.publish(raw)
            sent.put(len(raw))
    node.destroy_node()
    rclpy.shutdown()


def previous_path(node, message_type, topic, on_bytes, qos, max_bytes, counters, create=None,
                  callback_group=None, **options):  # fmt: skip
    """The path before bounded takes, for ccav_ros.bounded.subscribe_bytes's callers: rclpy's
    raw take (rmw's copy into its serialized message, rclpy's into bytes), then the size check."""
    from ccav_ros.bounded import refuse

    bound = max_bytes if callable(max_bytes) else lambda: max_bytes
    kind = message_type.__name__

    def on_raw(raw: bytes) -> None:
        if len(raw) > bound():
            refuse(counters(), kind, "oversized", topic, f"{len(raw):,} bytes")
        else:
            on_bytes(raw)

    factory = create or node.create_subscription
    return factory(
        message_type, topic, on_raw, qos, raw=True, callback_group=callback_group, **options
    )


def bench_node(arguments, keys_dir: pathlib.Path) -> None:
    """--node: the node alone, its 24 MB messages' cost with the previous path and with bounded
    takes, alternately in this run (see the module docstring)."""
    import importlib

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    import ccav_ros.bounded
    import ccav_ros.security
    import ccav_ros.shared_subscription

    module, class_name, topic, kind = NODES[arguments.node]
    node_class = getattr(importlib.import_module(module), class_name)
    bounded_path = ccav_ros.bounded.subscribe_bytes
    patched = (ccav_ros.bounded, ccav_ros.security, ccav_ros.shared_subscription)
    spawn = multiprocessing.get_context("spawn")
    go, sent, done = spawn.Event(), spawn.Queue(), spawn.Event()
    publisher = spawn.Process(
        target=publish_oversized, args=(arguments.domain, topic, kind, go, sent, done)
    )
    publisher.start()
    context = Context()
    rclpy.init(context=context, domain_id=arguments.domain)
    counter = f"rejected_oversized_{kind}"
    costs: dict[str, list[float]] = {"before": [], "after": []}
    published = 0
    print(f"--node {arguments.node}: {kind} on {topic}, security on, Fast DDS profile "
          f"{os.environ['FASTRTPS_DEFAULT_PROFILES_FILE']}, GLIBC_TUNABLES "
          f"{os.environ.get('GLIBC_TUNABLES', '(none)')}; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    try:
        for round_ in range(arguments.rounds):
            for path in ("before", "after"):
                for module_ in patched:
                    module_.subscribe_bytes = previous_path if path == "before" else bounded_path
                node = node_class(
                    context=context,
                    namespace="/ccav",
                    parameter_overrides=[
                        Parameter("scenario", value=SCENARIO),
                        Parameter("security", value="on"),
                        Parameter("keys_dir", value=str(keys_dir)),
                    ],
                )
                executor = SingleThreadedExecutor(context=context)
                executor.add_node(node)
                subscription = next(s for s in node.subscriptions if s.topic_name == topic)
                matched_s = time.monotonic() + MATCH_S
                while subscription.get_publisher_count() == 0 or time.monotonic() < matched_s:
                    executor.spin_once(timeout_sec=POLL_S)
                counts = node._diagnostics.counts
                # a late joiner of a map topic first gets the last one published
                joined = 1 if published and kind == "GammaCellMap" else 0
                while counts[counter] < joined:
                    executor.spin_once(timeout_sec=POLL_S)
                for k in range(1, arguments.repeats + 1):
                    threads = thread_cpu_ns()
                    go.set()
                    while True:
                        started = time.thread_time()
                        executor.spin_once(timeout_sec=TURN_TIMEOUT_S)
                        turn_s = time.thread_time() - started
                        if counts[counter] == joined + k:
                            break
                    dds_s = threads_s(threads, thread_cpu_ns())
                    size = sent.get(timeout=60)
                    published += 1
                    costs[path].append(dds_s + turn_s)
                    print(f"  round {round_ + 1} {path:<6} #{k}: {size / 1e6:5.2f} MB, cost "
                          f"{costs[path][-1] * 1e3:6.1f} ms (DDS threads {dds_s * 1e3:5.1f}, "
                          f"its turn {turn_s * 1e3:5.1f}); load {os.getloadavg()[0]:.1f}")  # fmt: skip
                executor.shutdown()
                node.destroy_node()
    finally:
        for module_ in patched:
            module_.subscribe_bytes = bounded_path
        done.set()
        publisher.join()
        rclpy.shutdown(context=context)
    medians = {path: statistics.median(values) for path, values in costs.items()}
    for path, values in costs.items():
        label = "rclpy raw take" if path == "before" else "bounded take"
        print(f"  {path} ({label}): median {medians[path] * 1e3:.1f} ms, "
              f"max {max(values) * 1e3:.1f} ms of {len(values)}")  # fmt: skip
    print(f"  after / before (medians): {medians['after'] / medians['before']:.2f}; "
          f"load {os.getloadavg()[0]:.1f}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 47)))
    parser.add_argument(
        "--small-pages", action="store_true", help="without the launcher's GLIBC_TUNABLES"
    )
    parser.add_argument("--repeats", type=int, default=5, help="times the 24 MB map is sent")
    parser.add_argument("--fastdds-profile", help="a Fast DDS XML profile instead of ccav's")
    parser.add_argument("--node", choices=["controllers", *NODES], default="controllers")
    parser.add_argument("--rounds", type=int, default=2, help="--node: rounds of both paths")
    arguments = parser.parse_args()

    from ccav_bringup.graph import bounded_memory_environment

    environment = bounded_memory_environment()
    if arguments.small_pages:
        environment.pop("GLIBC_TUNABLES")
    if arguments.fastdds_profile:
        environment["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(
            pathlib.Path(arguments.fastdds_profile).resolve()
        )
    wanted = os.environ | environment
    if arguments.small_pages:
        wanted.pop("GLIBC_TUNABLES", None)
    if wanted != dict(os.environ):  # the allocator's settings are read at the start: run again
        os.execve(sys.executable, [sys.executable, *sys.argv], wanted)

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.serialization import deserialize_message, serialize_message

    import ccav_cell_controller.cell_controller_node as controller
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import identities, key_files
    from ccav_core.trust.envelope import MessageSizeBounds
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.message_signing import canonical_bytes

    keys_dir = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_keys_")) / "keys"
    scenario = load_scenario(SCENARIO)
    n_bs = len(scenario.bs_xy_m)
    key_files.provision(keys_dir, identities.av_ids(1), range(n_bs))
    if arguments.node != "controllers":
        bench_node(arguments, keys_dir)
        return
    spawn = multiprocessing.get_context("spawn")
    go, sent, done = spawn.Event(), spawn.Queue(), spawn.Event()
    publisher = spawn.Process(
        target=publish, args=(arguments.domain, str(keys_dir), arguments.repeats, go, sent, done)
    )
    publisher.start()
    context = Context()
    rclpy.init(context=context, domain_id=arguments.domain)
    executor = SingleThreadedExecutor(context=context)
    nodes = [
        controller.CellControllerNode(
            context=context,
            namespace="/ccav",
            parameter_overrides=[
                Parameter("scenario", value=SCENARIO),
                Parameter("bs_id", value=bs_id),
                Parameter("security", value="on"),
                Parameter("keys_dir", value=str(keys_dir)),
            ],
        )
        for bs_id in range(n_bs)
    ]
    for node in nodes:
        executor.add_node(node)
    parts = TurnParts()

    def taken(counter: str | None, count: int) -> bool:
        if counter is None:  # the genuine map: every controller has its geometry
            return all(node._geometry is not None for node in nodes)
        return all(node._diagnostics.counts[counter] == count for node in nodes)

    pages = "4 KiB pages" if arguments.small_pages else "huge pages for large buffers"
    profile = os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"]
    print(
        f"{n_bs} composed controllers, security on, the launcher's environment ({pages}, "
        f"Fast DDS profile {profile}); "
        f"load {os.getloadavg()[0]:.1f}"
    )
    costs = {}
    try:
        warm_until = time.monotonic() + 3.0  # discovery
        while time.monotonic() < warm_until:
            executor.spin_once(timeout_sec=POLL_S)
        idle_cpu_s, idle_wall_s = time.process_time(), time.monotonic()
        while time.monotonic() < idle_wall_s + 2.0:
            executor.spin_once(timeout_sec=TURN_TIMEOUT_S)
        idle_rate = (time.process_time() - idle_cpu_s) / (time.monotonic() - idle_wall_s)
        print(f"  idle: {idle_rate * 1e3:.0f} ms of CPU a second")
        for what, counter, count in (
            ("genuine map", None, 1),
            ("forged 21 x 5,000 segments", "rejected_forged_GammaCellMap", 1),
            *[
                (f"forged 21 x 50,000 segments #{k}", "rejected_oversized_GammaCellMap", k)
                for k in range(1, arguments.repeats + 1)
            ],
        ):
            threads = thread_cpu_ns()
            cpu_s, wall_s, turns = time.process_time(), time.monotonic(), 0
            go.set()
            while True:
                started = time.thread_time()
                parts.reset()
                executor.spin_once(timeout_sec=TURN_TIMEOUT_S)
                turn_s = time.thread_time() - started
                if taken(counter, count):
                    break
                turns += 1
            cpu_s, wall_s = time.process_time() - cpu_s, time.monotonic() - wall_s
            dds_s = threads_s(threads, thread_cpu_ns())
            size = sent.get(timeout=60)
            costs[what] = dds_s + turn_s
            print(f"  {what:<28} {size / 1e6:5.2f} MB: cost {costs[what] * 1e3:7.1f} ms "
                  f"(DDS threads {dds_s * 1e3:5.1f}, its executor turn {turn_s * 1e3:7.1f}: "
                  f"rcl take {parts.take_s * 1e3:5.1f}, GC {parts.gc_s * 1e3:5.1f}); "
                  f"window {wall_s * 1e3:5.0f} ms: process CPU {cpu_s * 1e3:7.1f} ms "
                  f"({turns} other turns {(cpu_s - costs[what]) * 1e3:6.1f}), idle "
                  f"{idle_rate * wall_s * 1e3:6.1f} ms; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
    genuine = costs["genuine map"]
    forged = [cost for what, cost in costs.items() if "50,000" in what]
    print(f"  forged 24 MB: median {statistics.median(forged) * 1e3:.1f} ms, "
          f"max {max(forged) * 1e3:.1f} ms of {arguments.repeats}; "
          f"median / genuine map: {statistics.median(forged) / genuine:.3f}; "
          f"forged 2.6 MB / genuine map: {costs['forged 21 x 5,000 segments'] / genuine:.3f}")  # fmt: skip
    node = Node("bench_take", context=context)
    bound = MessageSizeBounds.of(scenario.network, n_bs).max_bytes("GammaCellMap")
    takes = {how: take_alone(node, how, bound) for how in ("rclpy", "bounded")}
    for how, (dds_s, take_s, size) in takes.items():
        print(f"  the 24 MB map on a new reader, {how} take: DDS threads {dds_s * 1e3:5.1f} ms, "
              f"take {take_s * 1e3:5.1f} ms ({size / 1e6:.2f} MB); "
              f"load {os.getloadavg()[0]:.1f}")  # fmt: skip
    print(f"  bounded / rclpy take: {takes['bounded'][1] / takes['rclpy'][1]:.2f}")
    node.destroy_node()
    rclpy.shutdown(context=context)
    done.set()
    publisher.join()
    raw = serialize_message(forged_map(50_000))
    started = time.process_time()
    canonical_bytes(deserialize_message(raw, GammaCellMap))
    before_s = time.process_time() - started
    print(f"  path before raw takes on the 24 MB map (decode + canonical encoding, once): "
          f"{before_s * 1e3:.0f} ms; load {os.getloadavg()[0]:.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
