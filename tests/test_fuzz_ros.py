"""Fuzzing over ROS: generated reports, batches, cell maps and route requests sent to a running rate
map and router (separate processes). Both stay alive, every route request is answered with a
status code, and the rate map's /diagnostics account for every report sent: a message above its
type's size bound is refused undecoded (counted as one rejected_oversized_<kind> message: its
reports cannot be counted), every other one's reports are received, and received == accepted +
rejected by reason + dropped + queued.
"""

from __future__ import annotations

import os
import subprocess

import pytest
from conftest import SMALL_SCENARIO, pid_alive, spin_until
from diagnostic_msgs.msg import DiagnosticArray
from fuzz_strategies import SCENARIO, batches, cell_maps, reports, route_requests
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rclpy.serialization import serialize_message

from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core.trust.envelope import MessageSizeBounds, report_array_max_bytes
from ccav_core.trust.validation import REPORT_COLUMNS
from ccav_msgs.msg import GammaCellMap, RateReport, RateReportArray
from ccav_msgs.srv import GetRoute
from ccav_ros.qos import MAP_QOS, REPORT_QOS

pytestmark = pytest.mark.ros
MAX_BATCH_REPORTS = 25  # the rate map's max_batch_reports here


def start(package: str, executable: str, name: str, log, **parameters) -> subprocess.Popen:
    spec = NodeSpec(
        package, executable, "", name, parameters={"scenario": str(SMALL_SCENARIO), **parameters}
    )
    return subprocess.Popen(
        [find_executable(package, executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=log,
        stderr=subprocess.STDOUT,
    )


def report_count(message) -> int:
    """Reports a message carries, as the rate map counts them (a malformed batch: its longest column)."""
    return (
        1
        if isinstance(message, RateReport)
        else max(len(getattr(message, c)) for c in REPORT_COLUMNS)
    )


def test_nodes_survive_generated_traffic(ros_probe, tmp_path) -> None:
    log = open(tmp_path / "nodes.log", "w")
    processes = [
        start(
            "ccav_ratemap",
            "ratemap_node",
            "ratemap",
            log,
            recompute_period_s=0.2,
            max_batch_reports=25,
        ),
        start("ccav_router", "router_node", "router", log),
    ]
    try:
        status: dict[str, dict[str, str]] = {}
        ros_probe.create_subscription(
            DiagnosticArray,
            "/diagnostics",
            lambda m: status.update(
                {s.name: {kv.key: kv.value for kv in s.values} for s in m.status}
            ),
            10,
        )
        single = ros_probe.create_publisher(RateReport, "/ccav/rate_reports", REPORT_QOS)
        batch = ros_probe.create_publisher(RateReportArray, "/ccav/rate_report_batches", REPORT_QOS)
        cells = ros_probe.create_publisher(GammaCellMap, "/ccav/cell_maps/gamma_55", MAP_QOS)
        client = ros_probe.create_client(GetRoute, "/ccav/get_route")
        spin_until(
            ros_probe,
            lambda: (
                single.get_subscription_count()
                and batch.get_subscription_count()
                and cells.get_subscription_count()
                and client.service_is_ready()
            ),
            what="the nodes' endpoints",
        )
        sent = [0]
        oversized = {"RateReport": 0, "RateReportArray": 0}  # messages refused undecoded
        max_bytes = {
            "RateReport": MessageSizeBounds.of(SCENARIO.network, len(SCENARIO.bs_xy_m)).max_bytes(
                "RateReport"
            ),
            "RateReportArray": report_array_max_bytes(MAX_BATCH_REPORTS),
        }

        @settings(
            max_examples=25,
            deadline=None,
            suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
        )
        @given(
            st.lists(reports() | batches(), max_size=15),
            st.lists(route_requests(), max_size=3),
            cell_maps(),
        )
        def fuzz(report_messages, requests, cell_map) -> None:
            for message in report_messages:
                (single if isinstance(message, RateReport) else batch).publish(message)
                kind = type(message).__name__
                if len(serialize_message(message)) > max_bytes[kind]:
                    oversized[kind] += 1
                else:
                    sent[0] += report_count(message)
            cells.publish(cell_map)
            futures = [client.call_async(request) for request in requests]
            spin_until(
                ros_probe,
                lambda: all(f.done() for f in futures),
                timeout_s=20,
                what="route responses",
            )
            for future in futures:
                assert future.result().status != GetRoute.Response.STATUS_INTERNAL_ERROR, (
                    future.result().message
                )
            assert all(pid_alive(p.pid) for p in processes)

        fuzz()
        assert sent[0] > 0

        def balanced() -> bool:
            counts = {k: int(v) for k, v in status.get("/ccav/ratemap", {}).items() if v.isdigit()}
            rejected = sum(  # in reports (the oversized messages' count is in messages)
                v
                for k, v in counts.items()
                if k.startswith("rejected_")
                and k != "rejected_esm"
                and k.removeprefix("rejected_oversized_") not in oversized
            )
            return (
                counts.get("reports_received") == sent[0]
                and counts.get("queued_reports") == 0
                and counts["reports_received"]
                == counts["reports_accepted"] + rejected + counts["dropped_queue_full"]
                and counts.get("lost_messages", 0) == 0
                and all(counts.get(f"rejected_oversized_{k}", 0) == n for k, n in oversized.items())
            )

        spin_until(
            ros_probe,
            balanced,
            timeout_s=20,
            what=f"the rate map to account for all {sent[0]} reports",
        )

        def router_refused_maps() -> int:  # by content, or by their gamma's topic
            router = status.get("/ccav/router", {})
            return int(router.get("rejected_cell_map", "0")) + int(
                router.get("rejected_wrong_topic", "0")
            )

        spin_until(ros_probe, router_refused_maps, what="the router to count refused cell maps")
        future = client.call_async(
            GetRoute.Request(start_intersection=0, goal_intersection=3, gamma_mbps=55.0)
        )
        spin_until(ros_probe, future.done, what="a valid route request's answer")
        assert future.result().status != GetRoute.Response.STATUS_INTERNAL_ERROR
        assert all(p.poll() is None for p in processes)
    finally:
        for process in processes:
            process.terminate()
        codes = [process.wait(timeout=30) for process in processes]
        assert codes == [0, 0], (tmp_path / "nodes.log").read_text()[-3000:]
