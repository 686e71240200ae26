"""Application-level security over ROS: a rogue participant on the DDS domain cannot steer routing.
Each test runs the attack with security on (it fails) and off (it works: the test could fail)."""

from __future__ import annotations

import dataclasses
import math
import os
import signal
import subprocess
import time

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from conftest import SMALL_SCENARIO, spin_until
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message

from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core import checkpoint
from ccav_core.cells.bins import BinLayout
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import SegmentCoverage
from ccav_core.model.scenario import load_scenario
from ccav_core.trust import envelope, identities, key_files
from ccav_msgs.msg import EffectiveSpeedMap, GammaCell, GammaCellMap, RateReport, RateReportArray
from ccav_msgs.msg import SegmentCoverage as SegmentCoverageMsg
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import cell_map_to_msg, esm_to_msg, gamma_topic
from ccav_ros.message_signing import mac_batch, mac_report, signed_map_bytes
from ccav_ros.qos import MAP_QOS, STREAM_QOS

pytestmark = pytest.mark.ros
SCENARIO = load_scenario(str(SMALL_SCENARIO))
MODES = ("on", "off")


def start_node(tmp_path, package: str, executable: str, name: str, security: str, **parameters):
    keys = key_files.provision(
        tmp_path / "keys", identities.av_ids(4), range(len(SCENARIO.bs_xy_m))
    )
    spec = NodeSpec(
        package,
        executable,
        "",
        name,
        parameters={
            "scenario": str(SMALL_SCENARIO),
            "security": security,
            "keys_dir": str(keys),
            **parameters,
        },
    )
    process = subprocess.Popen(
        [find_executable(package, executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=open(tmp_path / f"{name}.log", "w"),
        stderr=subprocess.STDOUT,
    )
    return process, keys


def stop_node(process, tmp_path, name: str) -> None:
    process.terminate()
    assert process.wait(timeout=30) == 0, (tmp_path / f"{name}.log").read_text()


def now_stamp() -> Time:
    """The wall clock, which the nodes' clocks are: stamps far behind it are stale."""
    seconds, nanoseconds = divmod(time.time_ns(), 1_000_000_000)
    return Time(sec=seconds, nanosec=nanoseconds)


def counters(diagnostics: list, node: str) -> dict[str, str]:
    mine = [s for s in diagnostics if s.name == node]
    return {kv.key: kv.value for kv in mine[-1].values} if mine else {}


@pytest.mark.parametrize("security", MODES)
def test_forged_cell_maps_and_esm_are_ignored_by_the_router(ros_probe, tmp_path, security) -> None:
    """The genuine (signed) cells cover part of the map; an ordinary node publishes a cell map
    claiming everything is covered (unsigned, self-signed, signed by another role) and an ESM of
    1 m/s. With security on the router keeps answering on the genuine map and ESM."""
    process, keys = start_node(
        tmp_path, "ccav_router", "router_node", "router", security, anonymous_clients=True
    )
    try:
        diagnostics = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        client = ros_probe.create_client(GetRoute, "/ccav/get_route")
        assert spin_until(ros_probe, client.service_is_ready, what="the router service")
        ratemap_key = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
        genuine = {
            g: cells_from_model(
                SCENARIO.network,
                SCENARIO.radio_model(),
                SCENARIO.bs_xy_m,
                SCENARIO.esm_speeds_mps,
                g,
                SCENARIO.epsilon,
                SCENARIO.bin_length_m,
                revision=1,
                cell_rule="paper",  # BS 0's cell leaves RIs in no cell: the goal below
            )
            for g in SCENARIO.gamma_levels_mbps
        }
        publishers = {
            g: ros_probe.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(g)}", MAP_QOS)
            for g in genuine
        }
        stamp = ros_probe.get_clock().now().to_msg()
        genuine_bytes = {
            g: signed_map_bytes(
                cell_map_to_msg(cells, stamp, SCENARIO.bin_length_m, 0),
                f"/ccav/{gamma_topic(g)}",
                "ratemap",
                ratemap_key,
            )
            for g, cells in genuine.items()
        }
        for g, raw in genuine_bytes.items():
            publishers[g].publish(raw)
        covered = genuine[55.0].cells[0].intersections
        start, goal = (
            min(covered),
            next(
                i
                for i in range(SCENARIO.network.n_intersections)
                if not any(i in c.intersections for c in genuine[55.0].cells)
            ),
        )

        def ask(until=lambda response: True, what: str = "a route response") -> GetRoute.Response:
            deadline = time.monotonic() + 30.0
            while time.monotonic() < deadline:
                future = client.call_async(
                    GetRoute.Request(
                        start_intersection=start, goal_intersection=goal, gamma_mbps=55.0
                    )
                )
                response = spin_until(
                    ros_probe, lambda f=future: f.done() and f.result(), what="a route response"
                )
                if until(response):
                    return response
            raise AssertionError(f"timed out waiting for {what}")

        # answered on the gamma-55 map itself: a gamma-55 request is answered on the smallest
        # gamma >= 55 the router holds, so the gamma-70 map alone would answer it too; the
        # forgeries below would then replace the genuine map in the publisher's history (depth
        # 1) before the router's reader matched it, and its replay would be taken as new
        genuine_answer = ask(
            lambda r: (r.cell_map_revision, r.gamma_used_mbps) == (1, 55.0), "the genuine map"
        )
        assert genuine_answer.status != GetRoute.Response.STATUS_OK  # the goal lies in no cell
        everything = tuple(
            SegmentCoverage(s, 0.0, float(SCENARIO.network.segment_length_m[s]))
            for s in range(SCENARIO.network.n_segments)
        )
        forged_cells = dataclasses.replace(
            genuine[55.0],
            revision=99,
            cells=tuple(
                dataclasses.replace(
                    cell,
                    segments=everything,
                    full_segments=frozenset(range(SCENARIO.network.n_segments)),
                    intersections=frozenset(range(SCENARIO.network.n_intersections)),
                )
                if cell.bs_id == 0
                else cell
                for cell in genuine[55.0].cells
            ),
        )
        later = ros_probe.get_clock().now().to_msg()
        unsigned = cell_map_to_msg(forged_cells, later, SCENARIO.bin_length_m, 0)
        unsigned.key_id, unsigned.signature = "ratemap", bytes(64)
        topic_55 = f"/ccav/{gamma_topic(55.0)}"
        forgeries = [
            unsigned,
            signed_map_bytes(
                cell_map_to_msg(forged_cells, later, SCENARIO.bin_length_m, 0),
                topic_55,
                "ratemap",
                Ed25519PrivateKey.generate(),
            ),  # the rogue's own key
            signed_map_bytes(
                cell_map_to_msg(forged_cells, later, SCENARIO.bin_length_m, 0),
                topic_55,
                "allocator",
                key_files.load_signing_key(key_files.signing_key_path(keys, "allocator")),
            ),  # another role's
            genuine_bytes[40.0],  # the genuine gamma-40 map replayed on gamma 55's topic
        ]
        esm = ros_probe.create_publisher(EffectiveSpeedMap, "/ccav/esm", MAP_QOS)
        slow = esm_to_msg(np.full(SCENARIO.network.n_segments, 1.0), 7, later)
        slow.key_id, slow.signature = "allocator", bytes(64)
        esm.publish(slow)
        if security == "on":
            for count, forged in enumerate(
                forgeries, 1
            ):  # one at a time: the map topics keep the last only
                publishers[55.0].publish(forged)
                spin_until(
                    ros_probe,
                    lambda count=count: (
                        int(
                            counters(diagnostics, "/ccav/router").get(
                                "rejected_forged_GammaCellMap", 0
                            )
                        )
                        == count
                    ),
                    what=f"forged map {count} counted",
                )
            # The genuine gamma-55 map replayed: its signer_sequence does not rise. The forged
            # map signed by the rate map's (stolen) key but expired. A map far above the size
            # bound (the 21 x 50,000 segments), refused before it is decoded.
            expired = signed_map_bytes(
                cell_map_to_msg(forged_cells, later, SCENARIO.bin_length_m, 0),
                topic_55,
                "ratemap",
                ratemap_key,
                lifetime_s=-1.0,
            )
            huge = GammaCellMap(
                cells=[
                    GammaCell(
                        cell_id=i,
                        segments=[SegmentCoverageMsg(segment_id=0, end_m=1.0)] * 50_000,
                    )
                    for i in range(21)
                ]
            )
            for raw, reason in (
                (genuine_bytes[55.0], "replayed"),
                (expired, "expired"),
                (signed_map_bytes(huge, topic_55, "ratemap", ratemap_key), "oversized"),
            ):
                publishers[55.0].publish(raw)
                spin_until(
                    ros_probe,
                    lambda reason=reason: (
                        int(
                            counters(diagnostics, "/ccav/router").get(
                                f"rejected_{reason}_GammaCellMap", 0
                            )
                        )
                        == 1
                    ),
                    what=f"the {reason} map counted",
                )
            answer = ask()
            assert (answer.status, answer.cell_map_revision, answer.esm_revision) == (
                genuine_answer.status,
                1,
                0,
            )
            assert (
                int(counters(diagnostics, "/ccav/router")["rejected_forged_EffectiveSpeedMap"]) == 1
            )
            assert counters(diagnostics, "/ccav/router")["security"] == "on"
        else:  # the attack works: the rogue's map is taken as-is
            publishers[55.0].publish(forgeries[0])
            answer = ask(
                lambda r: r.cell_map_revision == 99 and r.esm_revision == 7, "the forged map"
            )
            assert answer.status == GetRoute.Response.STATUS_OK and answer.covered_fraction == 1.0
            assert answer.esm_revision == 7
            assert spin_until(
                ros_probe,
                lambda: counters(diagnostics, "/ccav/router").get("security"),
                what="the router's diagnostics",
            ).startswith("OFF")
        # parameter services answer anyone: with security on a running node refuses changes
        future = AsyncParameterClient(ros_probe, "/ccav/router").set_parameters(
            [Parameter("snap_tolerance_m", value=1e6)]
        )
        result = spin_until(
            ros_probe, lambda: future.done() and future.result(), what="set_parameters"
        ).results[0]
        assert result.successful == (security == "off"), result.reason
    finally:
        stop_node(process, tmp_path, "router")


def batch_of(rows: int, av_ids: list[str], rate_mbps: float, bs: int = 0) -> RateReportArray:
    x, y = SCENARIO.network.intersection_xy_m[5] + np.array([40.0, 0.0])  # on the road east of RI 5
    batch = RateReportArray(
        av_ids=av_ids,
        bs_ids=[bs] * rows,
        x_m=[float(x)] * rows,
        y_m=[float(y)] * rows,
        segment_ids=[-1] * rows,
        offsets_m=[math.nan] * rows,
        speeds_mps=[10.0] * rows,
        rates_mbps=[rate_mbps] * rows,
        stamps_ns=[0] * rows,
    )
    batch.header.frame_id, batch.header.stamp = "map", now_stamp()
    return batch


@pytest.mark.parametrize("security", MODES)
def test_a_checkpoint_written_by_another_process_is_not_loaded(ros_probe, tmp_path, security):
    """A local process writes a well-formed estimator checkpoint (valid checksum, no signature)
    where the rate map keeps its own. With security on the rate map refuses it (counted, logged)
    and starts empty; on a clean stop it writes its own, signed by its key. With security off
    the file is loaded (the attack works)."""
    path = tmp_path / "ratemap_estimator.ckpt"
    forged_reports = 1234
    checkpoint.save(
        path, "ratemap_estimator", {"reports_accepted": np.array(forged_reports)}, {}
    )  # not even a valid estimator state: only the signature check may refuse it first
    process, keys = start_node(
        tmp_path,
        "ccav_ratemap",
        "ratemap_node",
        "ratemap",
        security,
        checkpoint_path=str(path),
        checkpoint_period_s=0.5,
    )
    diagnostics = []
    ros_probe.create_subscription(
        DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
    )
    expected = (
        "rejected_checkpoint_signature" if security == "on" else "rejected_checkpoint_content"
    )
    try:
        spin_until(
            ros_probe,
            lambda: int(counters(diagnostics, "/ccav/ratemap").get(expected, 0)) == 1,
            what=f"{expected} counted",
        )
    finally:
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0, (tmp_path / "ratemap.log").read_text()
    trust = key_files.load_trust(keys / key_files.TRUST_FILE)
    if security == "on":
        assert "ignoring checkpoint (signature)" in (tmp_path / "ratemap.log").read_text()
        arrays, _ = checkpoint.load(
            path, "ratemap_estimator", lambda data, sig: trust.verify("ratemap", data, sig)
        )  # its own, signed
        assert int(arrays["reports_accepted"]) == 0


@pytest.mark.parametrize("security", MODES)
def test_the_rate_map_takes_only_authentic_fresh_reports(ros_probe, tmp_path, security) -> None:
    """A signed batch of 3 AVs is taken; its replay, a report of an unknown AV, a report with a
    bad MAC, a replayed single report and an unsigned flood of 75 Mbit/s are rejected and
    counted; the published map is signed by the rate map and built on the genuine reports only."""
    process, keys = start_node(
        tmp_path,
        "ccav_ratemap",
        "ratemap_node",
        "ratemap",
        security,
        min_samples=3,
        recompute_period_s=0.2,
    )
    try:
        keyring = key_files.load_keyring(keys / key_files.KEYRING_FILE)
        trust = key_files.load_trust(keys / key_files.TRUST_FILE)
        maps, raw_maps, diagnostics = [], [], []

        def on_map(raw: bytes) -> None:
            raw_maps.append(raw)
            maps.append(deserialize_message(raw, GammaCellMap))

        ros_probe.create_subscription(
            GammaCellMap, "/ccav/cell_maps/gamma_55", on_map, MAP_QOS, raw=True
        )
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        single = ros_probe.create_publisher(RateReport, "/ccav/rate_reports", STREAM_QOS)
        batches = ros_probe.create_publisher(
            RateReportArray, "/ccav/rate_report_batches", STREAM_QOS
        )
        spin_until(
            ros_probe,
            lambda: single.get_subscription_count() and batches.get_subscription_count(),
            what="the rate map's subscriptions",
        )
        honest = mac_batch(
            batch_of(3, identities.av_ids(3), 80.0), "bs_0", 10, keyring.relays["bs_0"]
        )
        batches.publish(honest)
        batches.publish(honest)  # replayed as recorded
        x, y = SCENARIO.network.intersection_xy_m[5] + np.array([40.0, 0.0])

        def report(av: str, sequence: int, key: bytes) -> RateReport:
            message = RateReport(
                av_id=av, bs_id=0, segment_id=-1, offset_m=math.nan, speed_mps=10.0, rate_mbps=80.0
            )
            message.position.x, message.position.y = float(x), float(y)
            message.header.stamp = now_stamp()
            return mac_report(message, sequence, key)

        good = report("av_0003", 5, keyring.avs["av_0003"])
        for message in (
            good,
            good,
            report("mallory", 1, bytes(32)),
            report("av_0000", 99, bytes(32)),
        ):
            single.publish(message)
        batches.publish(batch_of(5000, ["av_0001"] * 5000, 75.0, bs=1))  # unsigned flood
        sent = 3 + 3 + 4 + 5000
        expected = (
            {
                "reports_accepted": 4,
                "rejected_auth_replayed": 4,
                "rejected_auth_unknown_sender": 5001,
                "rejected_auth_bad_mac": 1,
            }
            if security == "on"
            else {"reports_accepted": sent}
        )
        spin_until(
            ros_probe,
            lambda: all(
                int(counters(diagnostics, "/ccav/ratemap").get(k, -1)) == v
                for k, v in expected.items()
            ),
            what=f"counters {expected}",
        )
        cell_map = spin_until(ros_probe, lambda: maps and maps[-1], what="a cell map")
        if security == "on":
            # Built on the genuine reports only: the batch's 3, then (if a recompute came after it
            # and changed the cells: a map is republished only then) the single report's 4th.
            assert {m.reports_used for m in maps} <= {3, 4}
            assert cell_map.key_id == "ratemap"
            assert (
                envelope.check_bytes(
                    raw_maps[-1], "/ccav/cell_maps/gamma_55", "ratemap", trust, 10**7
                )
                is None
            )
        else:
            assert len(cell_map.signature) == 0
        assert process.poll() is None
    finally:
        stop_node(process, tmp_path, "ratemap")


@pytest.mark.parametrize("security", MODES)
def test_a_rogue_flood_and_a_zero_rate_denial_do_not_change_the_cells(
    ros_probe, tmp_path, security
) -> None:
    """The rate map's attacks of docs/security.md over ROS: after an honest signed survey, a rogue
    node floods 75 Mbit/s reports for BS 0 into the dead bins next to its cell and zero-rate reports
    over BS 1's cell. With security on they are rejected and the cells stay; with security off both
    cells change."""
    process, keys = start_node(
        tmp_path,
        "ccav_ratemap",
        "ratemap_node",
        "ratemap",
        security,
        min_samples=3,
        recompute_period_s=0.2,
    )
    try:
        relay = key_files.load_keyring(keys / key_files.KEYRING_FILE).relays["bs_0"]
        maps, diagnostics = [], []
        ros_probe.create_subscription(
            GammaCellMap, "/ccav/cell_maps/gamma_55", maps.append, MAP_QOS
        )
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        batches = ros_probe.create_publisher(
            RateReportArray, "/ccav/rate_report_batches", STREAM_QOS
        )
        spin_until(ros_probe, batches.get_subscription_count, what="the rate map's subscription")
        truth = cells_from_model(
            SCENARIO.network,
            SCENARIO.radio_model(),
            SCENARIO.bs_xy_m,
            SCENARIO.esm_speeds_mps,
            55.0,
            SCENARIO.epsilon,
            SCENARIO.bin_length_m,
        )
        layout = BinLayout(SCENARIO.network, SCENARIO.bin_length_m)
        bins = np.arange(layout.n_bins)
        covered = {b: np.zeros(len(bins), dtype=bool) for b in (0, 1)}
        for b in (0, 1):
            for cover in (c for cell in truth.cells if cell.bs_id == b for c in cell.segments):
                covered[b] |= (
                    (layout.bin_segment == cover.segment_id)
                    & (layout.bin_start_m >= cover.start_m - 1e-6)
                    & (layout.bin_end_m <= cover.end_m + 1e-6)
                )

        def rows(
            chosen: np.ndarray, bs: int, rates: np.ndarray, senders: list[str]
        ) -> RateReportArray:
            segment = layout.bin_segment[chosen]
            batch = RateReportArray(
                av_ids=senders,
                bs_ids=[bs] * len(chosen),
                x_m=[0.0] * len(chosen),
                y_m=[0.0] * len(chosen),
                segment_ids=segment.tolist(),
                offsets_m=(0.5 * (layout.bin_start_m[chosen] + layout.bin_end_m[chosen])).tolist(),
                speeds_mps=SCENARIO.esm_speeds_mps[segment].tolist(),
                rates_mbps=rates.tolist(),
                stamps_ns=[0] * len(chosen),
            )
            batch.header.frame_id, batch.header.stamp = "map", now_stamp()
            return batch

        for sequence, av in enumerate(
            identities.av_ids(3), 1
        ):  # the survey: the model's verdict, one vote per bin and BS
            for b in (0, 1):
                batches.publish(
                    mac_batch(
                        rows(bins, b, np.where(covered[b], 80.0, 20.0), [av] * len(bins)),
                        "bs_0",
                        2 * sequence + b,
                        relay,
                    )
                )
        honest_count = 3 * 2 * len(bins)
        honest = spin_until(
            ros_probe,
            lambda: maps and maps[-1].reports_used == honest_count and maps[-1],
            what="the surveyed cells",
        )

        def held_m(message: GammaCellMap) -> list[float]:  # road held by each BS's cells
            return [sum(c.covered_length_m for c in message.cells if c.bs_id == b) for b in (0, 1)]

        lengths = held_m(honest)
        assert lengths[0] > 0 and lengths[1] > 0
        dead = np.flatnonzero(~covered[0])  # the 200 dead bins nearest BS 0, 100 reports each
        nearest = dead[
            np.argsort(np.hypot(*(layout.bin_center_xy_m[dead] - SCENARIO.bs_xy_m[0]).T))[:200]
        ]
        flood = np.resize(nearest, 20_000)
        denial = np.resize(np.flatnonzero(covered[1]), 20_000)
        batches.publish(rows(flood, 0, np.full(len(flood), 75.0), ["av_0001"] * len(flood)))
        batches.publish(rows(denial, 1, np.zeros(len(denial)), ["av_0002"] * len(denial)))
        if security == "on":
            spin_until(
                ros_probe,
                lambda: (
                    counters(diagnostics, "/ccav/ratemap").get("rejected_auth_unknown_sender")
                    == "40000"
                ),
                what="the attack rejected",
            )
            settled = time.monotonic() + 1.0  # five recompute periods later
            spin_until(ros_probe, lambda: time.monotonic() > settled, what="five recompute periods")
            assert held_m(maps[-1]) == lengths
            assert maps[-1].revision == honest.revision
        else:
            attacked = spin_until(  # both cells changed, in one map or in two recomputes
                ros_probe,
                lambda: (
                    held_m(maps[-1])[0] > lengths[0]
                    and held_m(maps[-1])[1] < lengths[1]
                    and maps[-1]
                ),
                timeout_s=90.0,
                what="the attack taken",
            )
            assert honest_count < attacked.reports_used <= honest_count + 40_000
        assert process.poll() is None
    finally:
        stop_node(process, tmp_path, "ratemap")
