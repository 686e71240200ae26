"""The live cell-map path at city scale: one changed cell as a GammaCellMap, publish to first route.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_live_map.py [--size 1e6]
              [--rounds N] [--seed S]

The network and cells are bench_routing's synthetic ones (``--size`` 1e4, 1e5 or 1e6 RIs; at
10^6 a 632 x 1581 grid, about 37k disc cells at 55 Mbit/s). One process, one rclpy node: a
publisher and a subscriber on a private topic with the cell maps' QoS (reliable, transient local,
over DDS on loopback). It publishes the full map, then ``--rounds`` maps each with one more cell
losing one road (bench_routing.drop_one_road). The publisher does what the rate map does
(``cell_revisions``: an unchanged cell keeps its GammaCell.revision and its GammaCell message
of the previous map); the subscriber does what the router does (its subscription takes the
bytes, decodes them, and ``CellMapStream.accept`` reads the cells' revisions from the bytes in one
compiled walk: only the changed cells are converted and validated, then ``update_snapshot``) and
answers one route inside the changed cell on the new snapshot.

Printed per map, in ms from the publish call: the message built (cell_map_to_msg), published
(rclpy serializes it), received (the bytes' callback starts: DDS delivery), decoded (rclpy's
deserialization), converted + validated (and the time of each: ``cell_map_from_msg``,
``check_cell_map``; the rest is ``accept``'s revision comparison), snapshot ready, first route,
the CPU time of this thread in accept and in update_snapshot (on a loaded machine the wall time
of a few milliseconds is mostly waiting for a core), and the time the cyclic garbage collector
took up to the decoded message, in accept, in update_snapshot and in the route; and the
process's resident set once the full map is routable (what a router holds at this size, beside
the publisher's copy of the map). Baselines of the same run on the same received message: the
cells' ids and revisions read from the bytes vs from every decoded cell (``message_column``,
what accept does without the bytes), the full conversion and validation of every cell (what
the router did before per-cell revisions) and ``update_snapshot`` on its result (every cell a
new object, compared by value), and ``update_snapshot`` in process with the publisher's changed
cell object in the previous map (bench_routing's figure; after a collection of the baselines'
garbage).
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "ccav_ws" / "src" / "ccav_core" / "bench"))

TOPIC = "bench_live_map/cells"


class GcPauses:
    """Time the cyclic garbage collector spends, per round (``gc.callbacks``)."""

    def __init__(self) -> None:
        self.seconds, self._began = 0.0, 0.0
        gc.callbacks.append(self._on_collection)

    def _on_collection(self, phase: str, info: dict) -> None:
        if phase == "start":
            self._began = time.perf_counter()
        else:
            self.seconds += time.perf_counter() - self._began

    def take_s(self) -> float:
        """Seconds collected since the last call."""
        seconds, self.seconds = self.seconds, 0.0
        return seconds


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--size", default="1e6", choices=("1e4", "1e5", "1e6"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    arguments = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

    import rclpy
    from bench_routing import GRIDS, drop_one_road, grid_case, load_average
    from peak_rss import MIB, PeakRss, rss_bytes
    from rclpy.serialization import deserialize_message

    import ccav_ros.conversions
    from ccav_core.cells.cdr_index import cell_index_from_cdr
    from ccav_core.routing.facade import build_snapshot, route, update_snapshot
    from ccav_core.trust.validation import MapBounds, check_cell_map
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import (
        CellMapStream,
        cell_map_from_msg,
        cell_map_to_msg,
        cell_revisions,
        message_column,
    )
    from ccav_ros.qos import MAP_QOS

    began = time.perf_counter()
    network, esm, (cell_map,) = grid_case(*GRIDS[arguments.size], arguments.seed)
    cell_map = dataclasses.replace(cell_map, revision=1)  # the rate map's first revision
    bs_xy_m = np.array([c.bs_xy_m for c in cell_map.cells])
    bounds = MapBounds.of(network, 50.0)
    snapshot = build_snapshot(network, esm)  # the router's state before any map
    print(
        f"[{arguments.size}] {network.n_intersections} RIs, {len(cell_map.cells)} cells; "
        f"network, cells and empty snapshot in {time.perf_counter() - began:.1f} s"
    )

    rclpy.init()
    node = rclpy.create_node("bench_live_map")
    stream = CellMapStream(network, bs_xy_m)
    received: list[tuple[float, bytes]] = []  # as the router's subscription: the bytes
    node.create_subscription(
        GammaCellMap,
        TOPIC,
        lambda raw: received.append((time.perf_counter(), raw)),
        MAP_QOS,
        raw=True,
    )
    publisher = node.create_publisher(GammaCellMap, TOPIC, MAP_QOS)
    while publisher.get_subscription_count() == 0:
        rclpy.spin_once(node, timeout_sec=0.05)

    by_size = sorted(
        range(len(cell_map.cells)), key=lambda c: -len(cell_map.cells[c].full_segments)
    )
    published, revisions, message = None, (), None
    probe = PeakRss()  # times conversion and validation inside stream.accept
    collecting = GcPauses()
    maps = [cell_map]
    for bs_id in by_size:  # each round: one more cell loses one road
        if len(maps) > arguments.rounds:
            break
        changed = drop_one_road(maps[-1], bs_id, network)
        if changed is not None:
            maps.append(changed)

    def baselines(
        raw,
        wired,
        previous,
        sent,
        changed_ids,
        accept_s: float,
        update_s: float,
        update_cpu_s: float,
    ) -> None:
        i0 = time.perf_counter()
        cell_index_from_cdr(raw, len(wired.cells))
        i1 = time.perf_counter()
        for field, dtype in (("cell_id", np.int64), ("bs_id", np.int64), ("revision", np.uint64)):
            message_column(wired.cells, field, dtype)
        i2 = time.perf_counter()
        print(
            f"  baselines: the cells' ids and revisions from the bytes {(i1 - i0) * 1e3:.2f} ms, "
            f"from every decoded cell {(i2 - i1) * 1e3:.2f} ms (ratio {(i1 - i0) / (i2 - i1):.3f})"
        )
        b0 = time.perf_counter()
        full = check_cell_map(
            cell_map_from_msg(wired, network.segment_length_m), network, bs_xy_m, bounds
        )
        b1 = time.perf_counter()
        update_snapshot(previous, cell_maps=[full])  # every cell a new object: by value
        by_value_s = time.perf_counter() - b1
        before = previous.maps[0].cell_map.cells  # in process: the publisher's changed cells
        in_process = tuple(sent.cells[i] if i in changed_ids else c for i, c in enumerate(before))
        in_process_map = dataclasses.replace(sent, cells=in_process)
        gc.collect()  # not timed: the collection the full conversion's garbage would trigger
        b2, cpu2 = time.perf_counter(), time.thread_time()
        update_snapshot(previous, cell_maps=[in_process_map])
        b3, cpu3 = time.perf_counter(), time.thread_time()
        print(
            f"  full conversion + validation {(b1 - b0) * 1e3:.0f} ms (ratio "
            f"reused / full {accept_s / (b1 - b0):.5f}); update_snapshot on it "
            f"{by_value_s * 1e3:.1f} ms; in-process update_snapshot {(b3 - b2) * 1e3:.1f} ms, "
            f"CPU {(cpu3 - cpu2) * 1e3:.1f} ms (ratio live / in process {update_s / (b3 - b2):.2f}, "
            f"CPU {update_cpu_s / (cpu3 - cpu2):.2f})"
        )

    try:
        for round_index, sent in enumerate(maps):
            collecting.take_s()
            t0 = time.perf_counter()
            revisions = cell_revisions(published, revisions, sent)
            stamp = node.get_clock().now().to_msg()
            message = cell_map_to_msg(sent, stamp, 10.0, 0, revisions, message)
            t1 = time.perf_counter()
            publisher.publish(message)
            t2 = time.perf_counter()
            published = sent
            while not received:
                rclpy.spin_once(node, timeout_sec=0.05)
            t3, raw = received.pop()
            wired = deserialize_message(raw, GammaCellMap)  # as Security.subscribe decodes it
            t3d = time.perf_counter()
            delivery_gc_s = collecting.take_s()
            c3 = time.thread_time()
            with (
                probe.watch(ccav_ros.conversions, "cell_map_from_msg", "conversion"),
                probe.watch(ccav_ros.conversions, "check_cell_map", "validation"),
            ):
                accepted = stream.accept(wired, bounds, raw)
            t4, c4 = time.perf_counter(), time.thread_time()
            accept_gc_s = collecting.take_s()
            previous = snapshot
            snapshot = update_snapshot(snapshot, cell_maps=[accepted])
            t5, c5 = time.perf_counter(), time.thread_time()
            update_gc_s = collecting.take_s()
            changed_ids = [i for i, r in enumerate(revisions) if r == sent.revision]
            inside = sorted(accepted.cells[changed_ids[0]].intersections)
            answer = route(snapshot, inside[0], inside[-1], 55.0)
            t6 = time.perf_counter()
            label = "full map" if round_index == 0 else f"cell {changed_ids[0]} changed"
            print(
                f"round {round_index} ({label}, {stream.converted} cells converted): message "
                f"built {(t1 - t0) * 1e3:.0f}, published {(t2 - t0) * 1e3:.0f}, received "
                f"{(t3 - t0) * 1e3:.0f}, decoded {(t3d - t0) * 1e3:.0f}, converted + validated "
                f"{(t4 - t0) * 1e3:.1f} (+{(t4 - t3d) * 1e3:.1f}, CPU {(c4 - c3) * 1e3:.1f}: conversion "
                f"{probe.last_s('conversion') * 1e3:.1f}, validation "
                f"{probe.last_s('validation') * 1e3:.1f}), snapshot ready {(t5 - t0) * 1e3:.1f} "
                f"(+{(t5 - t4) * 1e3:.1f}, CPU {(c5 - c4) * 1e3:.1f}), first route "
                f"{(t6 - t0) * 1e3:.1f} (+{(t6 - t5) * 1e3:.1f}, {answer.status.name}) ms; "
                f"garbage collections: up to the decoded message {delivery_gc_s * 1e3:.1f}, in "
                f"accept {accept_gc_s * 1e3:.1f}, in update_snapshot {update_gc_s * 1e3:.1f}, "
                f"in the route {collecting.take_s() * 1e3:.1f} ms; {load_average()}"
            )
            if round_index == 0:
                print(f"  resident set with the map routable: {rss_bytes() / MIB:.0f} MiB")
            if round_index:
                baselines(raw, wired, previous, sent, changed_ids, t4 - t3d, t5 - t4, c5 - c4)
            f0 = time.perf_counter()
            del wired, raw  # as the router's callback returns: the received message's objects freed
            print(f"  received message freed in {(time.perf_counter() - f0) * 1e3:.0f} ms")
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == "__main__":
    main()
