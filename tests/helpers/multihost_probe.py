"""Test helper process, the "other host": surveys the scenario, then routes over /ccav/get_route.

usage: multihost_probe.py SCENARIO [--timeout S]
Publishes a full survey (every road, every speed class, min_samples passes; the radio model's
rates at GPS positions, as the fleet's survey) on /ccav/rate_report_batches once the rate map
subscribes, waits for the gamma cell map that counts every one of those reports, then asks
/ccav/get_route (until it answers on that map) for a route between the two most distant
intersections of the largest cell.
Prints one JSON line {reports_sent, reports_used, status, segments, cell_map_revision}.
"""

import argparse
import json
import math
import sys
import time

import numpy as np
import rclpy

from ccav_core.model.scenario import load_scenario
from ccav_core.sim.fleet import survey_traces
from ccav_core.sim.trip import measure
from ccav_msgs.msg import GammaCellMap, RateReport, RateReportArray
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import gamma_topic
from ccav_ros.qos import MAP_QOS, SERVICE_QOS, STREAM_QOS


def spin_until(node, predicate, deadline: float, what: str):
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        value = predicate()
        if value:
            return value
    print(f"multihost_probe: timed out waiting for {what}", file=sys.stderr)
    sys.exit(3)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("scenario")
    parser.add_argument("--timeout", type=float, default=60.0)
    arguments = parser.parse_args()
    deadline = time.monotonic() + arguments.timeout
    scenario = load_scenario(arguments.scenario)
    radio, rng = scenario.radio_model(), np.random.default_rng(0)
    rclpy.init()
    node = rclpy.create_node("multihost_probe", namespace="/ccav")
    reports = node.create_publisher(RateReportArray, "rate_report_batches", STREAM_QOS)
    maps: list[GammaCellMap] = []
    node.create_subscription(GammaCellMap, gamma_topic(scenario.gamma_mbps), maps.append, MAP_QOS)
    router = node.create_client(GetRoute, "get_route", qos_profile=SERVICE_QOS)
    spin_until(
        node,
        lambda: reports.get_subscription_count() >= 1,
        deadline,
        "the rate map across the link",
    )
    sent = 0
    for trace in survey_traces(
        scenario.network, scenario.speed_classes_mps, scenario.min_samples, scenario.bin_length_m
    ):
        m = measure(radio, trace, rng)
        n = len(m.bs_id)
        reports.publish(
            RateReportArray(
                av_ids=["survey"] * n,
                bs_ids=m.bs_id.astype(np.int32).tolist(),
                x_m=m.xy_m[:, 0].tolist(),
                y_m=m.xy_m[:, 1].tolist(),
                segment_ids=[RateReport.NO_SEGMENT] * n,
                offsets_m=[math.nan] * n,
                speeds_mps=m.speed_mps.tolist(),
                rates_mbps=m.rate_mbps.tolist(),
                stamps_ns=(m.t_s * 1e9).astype(np.int64).tolist(),
            )
        )
        sent += n
        rclpy.spin_once(node, timeout_sec=0.0)
    cell_map = spin_until(
        node,
        lambda: next((c for c in maps if c.reports_used >= sent), None),
        deadline,
        f"a cell map counting all {sent} reports",
    )
    cell = max(cell_map.cells, key=lambda c: len(c.intersection_ids))
    xy = scenario.network.intersection_xy_m[list(cell.intersection_ids)]
    far = np.unravel_index(
        np.argmax(np.linalg.norm(xy[:, None] - xy[None, :], axis=2)), (len(xy), len(xy))
    )
    start, goal = (int(cell.intersection_ids[i]) for i in far)
    spin_until(node, router.service_is_ready, deadline, "/ccav/get_route across the link")
    while True:  # until the router answers on that cell map (it may receive it after us)
        future = router.call_async(
            GetRoute.Request(
                start_intersection=start, goal_intersection=goal, gamma_mbps=scenario.gamma_mbps
            )
        )
        response = spin_until(node, lambda f=future: f.done() and f.result(), deadline, "the route")
        if response.cell_map_revision >= cell_map.revision or time.monotonic() > deadline:
            break
        time.sleep(0.1)
    print(
        json.dumps(
            {
                "reports_sent": sent,
                "reports_used": cell_map.reports_used,
                "status": response.status,
                "start": start,
                "goal": goal,
                "segments": list(response.segment_ids),
                "covered_fraction": response.covered_fraction,
                "cell_map_revision": response.cell_map_revision,
            }
        ),
        flush=True,
    )
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
