"""The packaged OSM-derived city, live: the whole graph finds Two-Layer routes that stay covered,
and the recording, moved to another folder, evaluates from the file alone."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys

import pytest
from conftest import ccav
from rclpy.serialization import deserialize_message

from ccav_bringup.bag import iter_raw_messages
from ccav_ros.interfaces import interface_class

pytestmark = pytest.mark.ros
TRIPS = 4


def test_city_demo_finds_covered_two_layer_routes_and_its_moved_bag_evaluates(
    ros_domain, tmp_path
) -> None:
    recorded = tmp_path / "run" / "city.mcap"
    result = ccav(
        "demo",
        "--scenario",
        "city",
        "--trips",
        str(TRIPS),
        "--bag",
        str(recorded),
        "--output",
        str(tmp_path / "figures"),
        timeout_s=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    agreement = re.search(
        r"covered road length agreement with the radio model's cells: ([0-9.]+)%", result.stderr
    )
    assert agreement and float(agreement.group(1)) >= 90.0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    bag = elsewhere / "copy.mcap"
    shutil.move(recorded, bag)
    trips = [
        deserialize_message(data, interface_class(type_name))
        for topic, type_name, data, _log, _publish in iter_raw_messages(bag)
        if topic == "/ccav/trip_results"
    ]
    two_layer = [t for t in trips if t.algorithm == "two_layer"]
    assert len(two_layer) == TRIPS
    found = [t for t in two_layer if t.route_found]
    assert found, "no Two-Layer route found live on the city"
    assert all(
        t.covered_fraction == 1.0 and t.success for t in found
    )  # ground truth: covered all the way
    evaluation = subprocess.run(
        [sys.executable, "-m", "ccav_bringup.cli", "eval", bag.name, "--output", "out"],
        cwd=elsewhere,
        env=dict(os.environ),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert evaluation.returncode == 0, evaluation.stderr[-3000:]
    assert (
        "| Two Layer | 4 |" in evaluation.stdout and (elsewhere / "out" / "route_map.png").is_file()
    )
