"""Test helper process: publishes known CCAV traffic, then calls the router.

usage: publisher.py COUNT [--calls N] [--rate-hz R]
Publishes a transient-local CellControl first (before any recorder may be up), then COUNT
RateReports with offset_m = index, then N GetRoute calls; prints 'done' and lingers until
SIGINT/SIGTERM so transient-local data stays available.
"""

import argparse
import signal
import sys
import time

import rclpy

from ccav_msgs.msg import CellControl, RateReport
from ccav_msgs.srv import GetRoute
from ccav_ros.qos import MAP_QOS, STREAM_QOS


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("count", type=int)
    parser.add_argument("--calls", type=int, default=0)
    parser.add_argument("--rate-hz", type=float, default=0.0, help="0: as fast as possible")
    parser.add_argument("--wait-subscribers", type=int, default=1)
    arguments = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node("test_publisher", namespace="/ccav")
    control = node.create_publisher(CellControl, "bs_7/cell_control", MAP_QOS)
    control.publish(CellControl(bs_id=7, optimal_speed_mps=12.5, max_controllable_avs=10))
    reports = node.create_publisher(RateReport, "rate_reports", STREAM_QOS)
    deadline = time.monotonic() + 30
    while (
        reports.get_subscription_count() < arguments.wait_subscribers
        and time.monotonic() < deadline
    ):
        rclpy.spin_once(node, timeout_sec=0.05)
    period_s = 1.0 / arguments.rate_hz if arguments.rate_hz > 0 else 0.0
    start = time.monotonic()
    for index in range(arguments.count):
        reports.publish(
            RateReport(
                av_id="av_1",
                bs_id=2,
                segment_id=index,
                offset_m=float(index),
                speed_mps=10.0,
                rate_mbps=55.0 + index % 7,
            )
        )
        if period_s:
            time.sleep(max(0.0, start + (index + 1) * period_s - time.monotonic()))
    client = node.create_client(GetRoute, "get_route")
    while (
        arguments.calls
        and node.count_subscribers("/ccav/get_route/_service_event") < 1
        and time.monotonic() < deadline
    ):  # the recorder records calls once it subscribed
        rclpy.spin_once(node, timeout_sec=0.05)
    if arguments.calls:
        time.sleep(1.0)  # and once the router's event writer has matched the recorder's reader
    for call in range(arguments.calls):
        if not client.wait_for_service(timeout_sec=20):
            print("no router", flush=True)
            sys.exit(2)
        future = client.call_async(
            GetRoute.Request(start_intersection=call, goal_intersection=5, gamma_mbps=55.0)
        )
        rclpy.spin_until_future_complete(node, future, timeout_sec=10)
        print(f"call {call} status {future.result().status}", flush=True)
    print("done", flush=True)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    while not stop:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
