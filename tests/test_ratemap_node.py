"""The rate-map node rejects and counts bad reports, keeps serving, and publishes cell maps."""

from __future__ import annotations

import math
import os
import subprocess

import numpy as np
import pytest
from conftest import SMALL_SCENARIO, spin_until
from diagnostic_msgs.msg import DiagnosticArray

from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core.model.scenario import load_scenario
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap, RateReport, RateReportArray
from ccav_ratemap.ratemap_node import TRIM_AFTER_REPORTS
from ccav_ros.qos import MAP_QOS, STREAM_QOS

pytestmark = pytest.mark.ros


def report(x: float, y: float, bs: int = 0, rate: float = 60.0, speed: float = 10.0) -> RateReport:
    message = RateReport(
        av_id="av",
        bs_id=bs,
        segment_id=RateReport.NO_SEGMENT,
        offset_m=math.nan,
        speed_mps=speed,
        rate_mbps=rate,
    )
    message.position.x, message.position.y = x, y
    return message


def test_bad_reports_are_counted_and_the_map_keeps_coming(ros_probe, tmp_path) -> None:
    scenario = load_scenario(str(SMALL_SCENARIO))
    spec = NodeSpec(
        "ccav_ratemap",
        "ratemap_node",
        "",
        "ratemap",
        parameters={"scenario": str(SMALL_SCENARIO), "recompute_period_s": 0.2},
    )
    process = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=open(tmp_path / "ratemap.log", "w"),
        stderr=subprocess.STDOUT,
    )
    try:
        maps, diagnostics = [], []
        ros_probe.create_subscription(
            GammaCellMap, "/ccav/cell_maps/gamma_55", maps.append, MAP_QOS
        )
        ros_probe.create_subscription(
            DiagnosticArray,
            "/diagnostics",
            lambda m: diagnostics.extend(s for s in m.status if s.name == "/ccav/ratemap"),
            10,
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
        x, y = scenario.network.intersection_xy_m[5] + np.array(
            [40.0, 0.0]
        )  # on the road east of RI 5
        for bad in (
            report(x, y, rate=math.nan),
            report(x, y, rate=-3.0),
            report(x, y, speed=math.inf),
            report(x, y, bs=99),
            report(1e5, 1e5),
        ):
            single.publish(bad)
        batches.publish(
            RateReportArray(
                bs_ids=[0, 1],
                x_m=[x],
                y_m=[y, y],
                speeds_mps=[10.0, 10.0],
                rates_mbps=[50.0, 50.0],
                segment_ids=[-1, -1],
                offsets_m=[math.nan, math.nan],
                stamps_ns=[0, 0],
            )
        )
        good = 30
        batches.publish(
            RateReportArray(
                bs_ids=[0] * good,
                x_m=[x] * good,
                y_m=[y] * good,
                speeds_mps=[10.0] * good,
                rates_mbps=[80.0] * good,
                segment_ids=[-1] * good,
                offsets_m=[math.nan] * good,
                stamps_ns=[0] * good,
                av_ids=["a"] * good,
            )
        )

        def counters() -> dict[str, int]:
            return (
                {kv.key: int(kv.value) for kv in diagnostics[-1].values if kv.value.isdigit()}
                if diagnostics
                else {}
            )

        spin_until(
            ros_probe,
            lambda: (
                counters().get("reports_accepted") == good
                and maps
                and maps[-1].reports_used == good
            ),
            what="the good batch accepted and a map published",
        )
        c = counters()
        assert c["rejected_invalid_value"] == 3 and c["rejected_invalid_bs"] == 1
        assert c["rejected_out_of_bounds"] == 1 and c["rejected_malformed_batch"] == 2
        cell_map = maps[-1]
        assert cell_map.gamma_mbps == 55.0  # 30 reports make no bin known: no cell yet
        assert all(0 <= c.bs_id < len(scenario.bs_xy_m) for c in cell_map.cells)
        # an ESM faster than the fastest speed class on three segments: counted (not covered)
        esm = ros_probe.create_publisher(EffectiveSpeedMap, "/ccav/esm", MAP_QOS)
        fastest = scenario.speed_classes_mps[-1]
        esm.publish(
            EffectiveSpeedMap(
                revision=1, segment_ids=[0, 1, 2], speeds_mps=[fastest + 1.0, fastest * 2, 99.0]
            )
        )
        spin_until(
            ros_probe,
            lambda: counters().get("esm_segments_above_speed_classes") == 3,
            what="the segments above the fastest speed class counted",
        )
        # a burst as large as a survey trace's: once ingested, the freed heap goes back
        burst = TRIM_AFTER_REPORTS
        batches.publish(
            RateReportArray(
                bs_ids=[0] * burst,
                x_m=[x] * burst,
                y_m=[y] * burst,
                speeds_mps=[10.0] * burst,
                rates_mbps=[80.0] * burst,
                segment_ids=[-1] * burst,
                offsets_m=[math.nan] * burst,
                stamps_ns=[0] * burst,
                av_ids=["b"] * burst,
            )
        )
        spin_until(
            ros_probe,
            lambda: "max_heap_trim_ms" in {kv.key for kv in diagnostics[-1].values},
            what="the heap trimmed after the burst",
        )
        assert counters()["reports_accepted"] == good + burst
        assert process.poll() is None  # still serving
    finally:
        process.terminate()
        assert process.wait(timeout=30) == 0, (tmp_path / "ratemap.log").read_text()
