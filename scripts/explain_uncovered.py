"""Why a recorded CC trip missed P_c = 100 % (docs/cells.md, "Figures"): each unsuccessful trip
of an algorithm (default two_layer) re-driven from the recording alone, at the last recorded
ESM with Remark 3's profile, as the fleet drives it. Prints the re-driven P_c beside the
recorded one and, per uncovered sample, its bin, its distance from the bin's centre, the speed
driven there and the best BS's P(rate > gamma) at that speed and at the speed class the
estimator judges the bin's segment at (the slowest class at or above its ESM speed). Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/explain_uncovered.py bags/ccav_<time>.mcap [--algorithm two_layer]
"""

from __future__ import annotations

import argparse

import numpy as np

from ccav_bringup.bag import iter_raw_messages
from ccav_bringup.evaluate import SCENARIO_TOPIC, read_recording
from ccav_core.cells.bins import BinLayout
from ccav_core.cells.speed_classes import judged_class
from ccav_core.model.scenario import load_scenario_text
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2
from ccav_core.sim.trip import (
    best_coverage_probability,
    covered_fraction,
    drive,
)

ESM_TOPIC = "/ccav/esm"


def last_esm_mps(bag: str, recording, n_segments: int) -> np.ndarray:
    """The speeds of the last ESM message recorded (a full map: every segment)."""
    speeds = None
    for topic, type_name, data, _log, _publish in iter_raw_messages(bag):
        if topic == ESM_TOPIC and (message := recording.decoder.decode(topic, type_name, data)):
            speeds = np.zeros(n_segments)
            speeds[np.asarray(message.segment_ids)] = message.speeds_mps
    if speeds is None:
        raise SystemExit(f"{bag}: no {ESM_TOPIC} message")
    return speeds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bag")
    parser.add_argument("--algorithm", default="two_layer")
    args = parser.parse_args()
    recording = read_recording([args.bag])
    if recording.scenario_text is None:
        raise SystemExit(f"{args.bag}: no {SCENARIO_TOPIC} message")
    scenario = load_scenario_text(recording.scenario_text, f"{args.bag}:{SCENARIO_TOPIC}")
    network, radio = scenario.network, scenario.radio_model()
    layout = BinLayout(network, scenario.bin_length_m)
    esm_mps = last_esm_mps(args.bag, recording, network.n_segments)
    classes_mps = np.asarray(scenario.speed_classes_mps, dtype=np.float64)
    # NaN: faster than every class, so not covered by the cells
    judged_mps = np.append(classes_mps, np.nan)[judged_class(esm_mps, classes_mps)]
    trips = [t for t in recording.trips if t.algorithm == args.algorithm and t.route_found]
    missed = [t for t in trips if not t.success]
    print(
        f"{args.algorithm}: {len(trips)} routes, {len(missed)} with P_c < 100 %; "
        f"{int(np.isnan(judged_mps).sum())} segments faster than every speed class"
    )
    for trip in missed:
        gamma = trip.gamma_mbps
        trace = drive(
            network, list(trip.segment_ids), esm_mps, scenario.bin_length_m,
            REMARK3_ACCELERATION_MPS2,
        )  # fmt: skip
        driven = best_coverage_probability(radio, trace.xy_m, trace.speed_mps, gamma)
        uncovered = np.flatnonzero(driven < 1.0 - scenario.epsilon)
        pc = covered_fraction(radio, trace, gamma, scenario.epsilon)
        print(
            f"{trip.av_id}: P_c recorded {100 * trip.covered_fraction:.3f} %, "
            f"re-driven {100 * pc:.3f} %"
        )
        bins = layout.bin_index(trace.segment_id[uncovered], trace.offset_m[uncovered])
        centre_m = np.linalg.norm(layout.bin_center_xy_m[bins] - trace.xy_m[uncovered], axis=1)
        at_class = best_coverage_probability(
            radio, layout.bin_center_xy_m[bins], judged_mps[layout.bin_segment[bins]], gamma
        )
        for row, sample in enumerate(uncovered.tolist()):
            segment = int(trace.segment_id[sample])
            print(
                f"  bin {int(bins[row])} (segment {segment}, {centre_m[row]:.1e} m from its "
                f"centre): P {driven[sample]:.3f} at {trace.speed_mps[sample]:.2f} m/s driven, "
                f"{at_class[row]:.3f} at its class {judged_mps[segment]:g} m/s "
                f"(ESM {esm_mps[segment]:.2f} m/s)"
            )


if __name__ == "__main__":
    main()
