"""Lemma 1 in traffic, one recording measured twice: by this tree's measured_flows and by the one
of a git revision (default e86f340, before visits were counted once; docs/traffic_measured.md).

Both get the same inputs: `ccav eval`'s own TrafficMessages.measure (the recorded trips' samples
map-matched, the last cell controls and allocation), run once with the revision's
measure_flows and ControllerPoint in place of this tree's.
Prints per cell the measured flow before and after, eq. (flow) at the measured point, the
distance per visit beside C / (W L), L beside L as the visits count it, and F_m*. Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/flows_before_after.py bags/ccav_<time>.mcap [--before e86f340]
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from ccav_bringup import traffic_eval
from ccav_bringup.evaluate import SCENARIO_TOPIC, read_recording
from ccav_core.model.scenario import load_scenario_text
from ccav_core.sim import measured_flows
from ccav_ros.conversions import cell_map_from_msg

MODULE_PATH = "ccav_ws/src/ccav_core/ccav_core/sim/measured_flows.py"


def measurement_at(revision: str, root: Path):
    """measured_flows as it was at ``revision`` (imported from ``git show``; its own imports
    resolve to this tree's ccav_core)."""
    source = subprocess.run(
        ["git", "-C", str(root), "show", f"{revision}:{MODULE_PATH}"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    path = Path(tempfile.mkdtemp()) / "measured_flows_before.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("measured_flows_before", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def read(bag: Path):
    """The scenario's network, the trips' cell map and the recording's flow messages."""
    recording = read_recording([bag])
    if recording.scenario_text is None or not recording.trips:
        sys.exit(f"{bag}: no scenario or no trip results (record a `ccav demo` run)")
    network = load_scenario_text(recording.scenario_text, f"{bag}:{SCENARIO_TOPIC}").network
    message = recording.last_cell_map(recording.trips[0].gamma_mbps)
    return network, cell_map_from_msg(message, network.segment_length_m), recording.traffic


def measure_with(module, traffic, network, cell_map):
    """TrafficMessages.measure with ``module``'s measure_flows and ControllerPoint."""
    names = ("measure_flows", "ControllerPoint")
    kept = {name: getattr(traffic_eval, name) for name in names}
    try:
        for name in names:
            setattr(traffic_eval, name, getattr(module, name))
        measurement = traffic.measure(network, cell_map)
    finally:
        for name, value in kept.items():
            setattr(traffic_eval, name, value)
    if measurement is None:
        sys.exit("no trip samples or cell controls in the recording")
    return measurement


def summary(name: str, ratios: np.ndarray) -> str:
    return (
        f"{name}: mean {ratios.mean():.2f}, median {np.median(ratios):.2f}, "
        f"range {ratios.min():.2f}-{ratios.max():.2f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", type=Path)
    parser.add_argument("--before", default="e86f340", help="git revision (default e86f340)")
    arguments = parser.parse_args()
    root = Path(__file__).resolve().parents[1]
    network, cell_map, traffic = read(arguments.bag)
    before = measure_with(measurement_at(arguments.before, root), traffic, network, cell_map)
    after = measure_with(measured_flows, traffic, network, cell_map)
    print(f"{arguments.bag}: {after.window_s:.0f} s of trips")
    print(
        f"| cell | N | N̄ | v̄ (m/s) | measured {arguments.before} (AVs/min) | measured now "
        "| of them trip starts | m per visit | C / (W L) (m) | eq. (flow) at (N̄, v̄) "
        "| before / eq. | now / eq. | L / L as visits count | eq. (flow) with that L "
        "| now / it | F_m* | now / F_m* |"
    )
    print("| ---: " * 17 + "|")
    rows = []
    for b, a in zip(before.cells, after.cells):
        if a.mean_avs <= 0:
            continue
        model, model_lanes = a.model_at_measured_av_per_min, a.model_entry_lanes_av_per_min
        rows.append(
            (
                b.measured_av_per_min / model,
                a.measured_av_per_min / model,
                a.measured_av_per_min / model_lanes,
                a.measured_av_per_min / a.lemma1_capacity_av_per_min,
            )
        )
        print(
            f"| {a.bs_id} | {a.max_controllable_avs} | {a.mean_avs:.2f} | {a.mean_speed_mps:.1f} "
            f"| {b.measured_av_per_min:.2f} | {a.measured_av_per_min:.2f} "
            f"| {a.trip_starts_av_per_min:.2f} | {a.driven_per_visit_m:.0f} "
            f"| {a.lane_length_per_lane_m:.0f} | {model:.2f} | {rows[-1][0]:.2f} "
            f"| {rows[-1][1]:.2f} | {a.lanes} / {a.entry_lanes} | {model_lanes:.2f} "
            f"| {rows[-1][2]:.2f} | {a.lemma1_capacity_av_per_min:.1f} | {rows[-1][3]:.0%} |"
        )
    ratios = np.array(rows)
    for k, name in enumerate(
        ("before / eq. (flow)", "now / eq. (flow)", "now / eq. (flow) with L as visits count")
    ):
        print(summary(name, ratios[:, k]))
    print(summary("now / F_m*", ratios[:, 3]))
    for label, measurement in ((arguments.before, before), ("now", after)):
        spreads = [measured_flows.spread(r.measured_av_per_min) for r in measurement.roads]
        if spreads:
            print(
                f"roads ({label}): {len(spreads)}, median measured spread "
                f"{np.median(spreads):.2f}, finite for {np.mean(np.isfinite(spreads)):.0%}"
            )


if __name__ == "__main__":
    main()
