"""Blocking service calls that survive the reply path's discovery.

Right after a client discovers a server (`service_is_ready`), the server's reply writer may not
yet be matched to the client's reply reader, and a response sent then is lost. A call therefore
resends its request when no answer came within `attempt_timeout_s` (the fleet does the same
asynchronously, counting `route_request_retries`). A request rmw refuses to write (Fast DDS,
under load) counts as one attempt.
"""

from __future__ import annotations

from typing import Any

from rclpy._rclpy_pybind11 import RCLError
from rclpy.client import Client
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

CALL_ATTEMPTS = 3


def call_with_retries(
    node: Node,
    client: Client,
    request: Any,
    attempt_timeout_s: float = 5.0,
    attempts: int = CALL_ATTEMPTS,
) -> Any | None:
    """Send `request` up to `attempts` times, spinning `node` (on its own context) meanwhile;
    the response, or None when none came."""
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        for _ in range(attempts):
            try:
                future = client.call_async(request)
            except RCLError:  # rmw refused the write (under load): as a request lost on the way
                executor.spin_once(timeout_sec=attempt_timeout_s / 10)
                continue
            executor.spin_until_future_complete(future, timeout_sec=attempt_timeout_s)
            if future.done():
                return future.result()
            client.remove_pending_request(future)
        return None
    finally:
        executor.remove_node(node)
