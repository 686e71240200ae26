"""Route services bounded before decoding (docs/security.md): the route services' request types
are bounded, and with the graph's Fast DDS profile (config/nodes_fastdds.xml) the router's
request readers refuse a larger request at its first fragment, so the node never takes or
decodes it; a request within the bounds from the same rogue writer is taken and refused as
unsigned, and genuine clients are answered."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys
import time

import pytest
from conftest import SMALL_SCENARIO, spin_until
from diagnostic_msgs.msg import DiagnosticArray
from test_security_ros import SCENARIO, counters, stop_node

from ccav_bringup.graph import bounded_memory_environment
from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core.trust import identities, key_files
from ccav_msgs.msg import RouteRequests
from ccav_msgs.srv import GetRoute, GetRoutes
from ccav_ros.message_signing import sign_client_request

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))
from rogue_request import RawRequestWriter, route_batch_cdr

pytestmark = pytest.mark.ros
OVERSIZED_BYTES = 50_000_000  # a 50 MB GetRoutes request: the type's bound is 1.4 MB
WITHIN_BOUND_BYTES = 64_000  # 8,000 entries of its first column
FAST_DDS_REFUSAL = r"payload size of '(\d+)' bytes is larger than the history payload size"


def start_router(tmp_path: pathlib.Path) -> tuple[subprocess.Popen, pathlib.Path]:
    """A secure router in the graph's environment (its Fast DDS profile), logging to
    ``tmp_path``/router.log."""
    keys = key_files.provision(
        tmp_path / "keys", identities.av_ids(4), range(len(SCENARIO.bs_xy_m))
    )
    spec = NodeSpec(
        "ccav_router",
        "router_node",
        "",
        "router",
        parameters={"scenario": str(SMALL_SCENARIO), "security": "on", "keys_dir": str(keys)},
    )
    process = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env={**os.environ, **bounded_memory_environment()},
        stdout=open(tmp_path / "router.log", "w"),
        stderr=subprocess.STDOUT,
    )
    return process, keys


@pytest.mark.slow
def test_an_oversized_route_batch_is_refused_before_the_router_takes_it(ros_probe, tmp_path):
    process, keys = start_router(tmp_path)
    try:
        diagnostics: list = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        batch = ros_probe.create_client(GetRoutes, "/ccav/get_routes")
        assert spin_until(ros_probe, batch.service_is_ready, 60.0, "the batch service")
        rogue = RawRequestWriter(ros_probe, GetRoutes, "/ccav/get_routes")
        try:
            spin_until(ros_probe, rogue.matched, 60.0, "the rogue writer's match")
            rogue.write(route_batch_cdr(OVERSIZED_BYTES))
            rogue.write(route_batch_cdr(WITHIN_BOUND_BYTES))  # after it, on the same writer
            refused = spin_until(
                ros_probe,
                lambda: counters(diagnostics, "/ccav/router").get("rejected_client_unsigned"),
                60.0,
                "the router's refusal of the rogue's request within the bounds",
            )
        finally:
            rogue.close()
        # the oversized request came first on the same reliable writer, so it was dealt with
        # by then: refused by Fast DDS, never taken (else counted unsigned too)
        assert int(refused) == 1
        log = (tmp_path / "router.log").read_text()
        sizes = [int(size) for size in re.findall(FAST_DDS_REFUSAL, log)]
        assert sizes and min(sizes) >= OVERSIZED_BYTES - 64, log[-2000:]

        key = key_files.load_keyring(keys / key_files.KEYRING_FILE).clients[identities.CLI_CLIENT]
        request = GetRoutes.Request(
            requests=RouteRequests(start_intersection=[0], goal_intersection=[1], gamma_mbps=[55.0])
        )
        signed = sign_client_request(
            request, identities.CLI_CLIENT, "/ccav/get_routes", time.time_ns(), key
        )
        future = batch.call_async(signed)
        answer = spin_until(ros_probe, lambda: future.done() and future.result(), 60.0, "answer")
        assert answer.status == GetRoutes.Response.STATUS_OK
    finally:
        stop_node(process, tmp_path, "router")


def unbounded(field_type: str) -> bool:
    """A string or a sequence without an upper bound in it (rosidl's field type names)."""
    return bool(
        re.search(r"\bstring(?!<)", field_type) or re.search(r"sequence<[^,]*>$", field_type)
    )


def test_route_request_types_are_bounded() -> None:
    """Every request field has a bound (a field without one would make the type's bound its
    fixed part: every real request refused); the batch's bound is max_batch_routes' maximum."""
    from rclpy.serialization import serialize_message

    from ccav_msgs.action import TrackRoute
    from ccav_ros.parameter_table import spec

    assert unbounded("string") and unbounded("sequence<uint8>")
    assert unbounded("sequence<string, 10>") and not unbounded("sequence<string<64>, 10>")
    for request in (GetRoute.Request, GetRoutes.Request, TrackRoute.Goal, RouteRequests):
        for name, kind in request.get_fields_and_field_types().items():
            assert not unbounded(kind), (request, name, kind)
    max_batch = spec("router", "max_batch_routes")
    assert max_batch.max == 10_000
    serialize_message(RouteRequests(start_intersection=[0] * max_batch.max))
    with pytest.raises(RuntimeError, match="serialize"):  # rclpy's RMWError: no client sends it
        serialize_message(RouteRequests(start_intersection=[0] * (max_batch.max + 1)))
