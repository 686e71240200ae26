"""The cost of CCAV's application-level security (docs/security.md), in process, on the default
scenario.

Prints: reports/s ingested by the estimator without and with the sender limits, and with the
relayed batch's HMAC checked too (one survey trace per batch, map-matched); single-report HMAC
checks per second; and per-message sign / verify times (canonical encoding + Ed25519) of each
signed map type. With --trim, also what `trim_senders` costs in accuracy without liars: the
cells estimated from the demo's whole survey (10 passes, noisy reports, one AV per trace; or
--passes N) with trim_senders 0, 1 and 2 against the radio model's. With --states, what signing
the fleet's AV states costs: per state, the fleet's serialization before (unsigned) and its
signing now, and a consumer's decoding before and its check of the bytes (Ed25519 and freshness)
then decoding now, and the share of one core both take at STATES_PER_S. Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_security.py [--trim [--passes N]] [--states]
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import statistics
import time

import numpy as np
from builtin_interfaces.msg import Time
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from cryptography.hazmat.primitives.serialization import Encoding, PublicFormat

from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import cells_from_model, model_covered_bins
from ccav_core.cells.types import covered_length_agreement
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps
from ccav_core.sim.fleet import survey_traces
from ccav_core.sim.trip import measure
from ccav_core.trust import authenticators, canonical, envelope, key_files
from ccav_msgs.msg import CellControl, ChannelAllocation, RateReport, RateReportArray
from ccav_ros.conversions import cell_map_to_msg, esm_to_msg
from ccav_ros.message_signing import (
    batch_bytes,
    mac_batch,
    mac_report,
    report_bytes,
    signed_map_bytes,
)

ROUNDS = 7
STATES_PER_S = 500  # the fleet's AV states while it drives on Manhattan (shared_subscription)


def best_of(function, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return min(times)


def main() -> None:
    scenario = load_scenario()
    radio = scenario.radio_model()
    traces = survey_traces(scenario.network, scenario.speed_classes_mps, 1, scenario.bin_length_m)
    m = measure(radio, next(traces), np.random.default_rng(0), 2, 0.0)
    n = len(m.bs_id)
    relay_key = bytes(range(32))
    batch = RateReportArray(
        av_ids=["av_0001"] * n,
        bs_ids=m.bs_id.astype(np.int32).tolist(),
        x_m=m.xy_m[:, 0].tolist(),
        y_m=m.xy_m[:, 1].tolist(),
        segment_ids=[-1] * n,
        offsets_m=[math.nan] * n,
        speeds_mps=m.speed_mps.tolist(),
        rates_mbps=m.rate_mbps.tolist(),
        stamps_ns=[0] * n,
    )

    def estimator() -> RateMapEstimator:
        return RateMapEstimator(
            scenario.network,
            scenario.bs_xy_m,
            scenario.bin_length_m,
            scenario.speed_classes_mps,
            scenario.gamma_levels_mbps,
            scenario.min_samples,
            sender_rate_per_s=1000.0,
            sender_burst=1e9,
        )

    def ingestion(senders: bool, verify: bool):
        """A function ingesting four batches (each of another, new sender) into one estimator."""
        target = estimator()
        checker = authenticators.ReportAuthenticator(
            key_files.Keyring({"av_0001": relay_key}, {"bs_0": relay_key})
        )
        fresh = itertools.count(2)  # sequence numbers, and senders never seen before
        tags = {}
        for sequence in range(2, 2 + 4 * ROUNDS):  # the relay's tags, made before the clock runs
            batch.sequence = sequence
            tags[sequence] = canonical.hmac_tag(relay_key, batch_bytes(batch))

        def run() -> None:
            for _ in range(4):
                i = next(fresh)
                if verify:
                    batch.sequence = i
                    assert (
                        checker.check_batch("bs_0", batch_bytes(batch), tags[i], i, 0, batch.av_ids)
                        is None
                    )
                target.add_reports(
                    batch.bs_ids,
                    batch.x_m,
                    batch.y_m,
                    batch.speeds_mps,
                    batch.rates_mbps,
                    batch.segment_ids,
                    batch.offsets_m,
                    [f"av_{i}"] * n if senders else None,
                    float(i),
                )

        return run

    modes = {
        "plain": ingestion(False, False),
        "limited": ingestion(True, False),
        "verified": ingestion(True, True),
    }
    best = dict.fromkeys(modes, math.inf)
    for _ in range(ROUNDS):  # interleaved, so that load from elsewhere hits every mode alike
        for mode, run in modes.items():
            best[mode] = min(best[mode], best_of(run, 1))
    plain, limited, verified = (4 * n / best[mode] for mode in modes)
    print(
        f"ingestion, map-matched batches of {n:,} reports (one survey trace each), best of {ROUNDS} interleaved:"
    )
    print(f"  no sender limits, no MAC check (security off): {plain:,.0f} reports/s")
    print(
        f"  sender votes and rate limits:                   {limited:,.0f} reports/s ({limited / plain:.2f}x)"
    )
    print(
        f"  + relay HMAC-SHA256 check of each batch:        {verified:,.0f} reports/s ({verified / plain:.2f}x)"
    )
    mac_batch(batch, "bs_0", 1, relay_key)
    assert canonical.hmac_ok(relay_key, batch_bytes(batch), bytes(batch.mac))
    batch_s = best_of(
        lambda: canonical.hmac_ok(relay_key, batch_bytes(batch), bytes(batch.mac)), 20
    )
    print(f"  the batch check alone: {batch_s * 1e3:.2f} ms per {n:,}-row batch")

    report = RateReport(
        av_id="av_0001", bs_id=3, segment_id=-1, offset_m=math.nan, speed_mps=10.0, rate_mbps=60.0
    )
    mac_report(report, 7, relay_key)
    count = 20_000
    single_s = best_of(
        lambda: [
            canonical.hmac_ok(relay_key, report_bytes(report), bytes(report.mac))
            for _ in range(count)
        ],
        3,
    )
    print(
        f"single RateReport HMAC check: {single_s / count * 1e6:.1f} us ({count / single_s:,.0f} reports/s)"
    )

    key = Ed25519PrivateKey.generate()
    trust = key_files.TrustStore(
        {"ratemap": key.public_key().public_bytes(Encoding.Raw, PublicFormat.Raw)}
    )
    stamp = Time(sec=1)
    (cells,) = model_cell_maps(scenario, [scenario.gamma_mbps])
    k_bs = len(scenario.bs_xy_m)
    messages = {
        "GammaCellMap (Manhattan, 21 cells)": cell_map_to_msg(
            cells, stamp, scenario.bin_length_m, 0
        ),
        "EffectiveSpeedMap": esm_to_msg(scenario.esm_speeds_mps, 1, stamp),
        "ChannelAllocation": ChannelAllocation(
            bs_ids=list(range(k_bs)), channels=[0.5] * k_bs, cell_flows_av_per_min=[1.0] * k_bs
        ),
        "CellControl": CellControl(bs_id=1, optimal_speed_mps=22.5),
    }
    print("per message, serialization + Ed25519 over the bytes (median of 50):")
    for name, message in messages.items():
        sign_times, verify_times = [], []
        for _ in range(50):
            started = time.perf_counter()
            raw = signed_map_bytes(message, "/ccav/topic", "ratemap", key)
            sign_times.append(time.perf_counter() - started)
            started = time.perf_counter()
            assert envelope.check_bytes(raw, "/ccav/topic", "ratemap", trust, len(raw)) is None
            verify_times.append(time.perf_counter() - started)
        print(
            f"  {name:<36} sign {statistics.median(sign_times) * 1e3:6.3f} ms  "
            f"verify {statistics.median(verify_times) * 1e3:6.3f} ms  ({len(raw):,} bytes)"
        )


def state_signing() -> None:
    """The --states figures (median of interleaved rounds, microseconds per AV state)."""
    from rclpy.serialization import deserialize_message, serialize_message

    from ccav_bringup.view_scene import av_sample_from_cdr
    from ccav_msgs.msg import AvState

    key = Ed25519PrivateKey.generate()
    trust = key_files.TrustStore(
        {"fleet": key.public_key().public_bytes(Encoding.Raw, PublicFormat.Raw)}
    )
    topic, count = "/ccav/av_states", 2_000
    state = AvState(av_id="av_0001", trip_id=7, segment_id=1234, offset_m=56.0, speed_mps=11.2)
    raw = signed_map_bytes(state, topic, "fleet", key)
    freshness = envelope.Freshness()

    def consume(decode) -> None:
        assert envelope.check_bytes(raw, topic, "fleet", trust, 4_096) is None
        freshness.last_sequence = -1  # the same bytes each time: fresh for the measurement
        assert freshness.admit(raw, "fleet", 0) is None
        decode(raw)

    modes = {
        "fleet: serialize (before)": lambda: serialize_message(state),
        "fleet: serialize and sign (now)": lambda: signed_map_bytes(state, topic, "fleet", key),
        "controllers: decode (before)": lambda: deserialize_message(raw, AvState),
        "controllers: check, decode (now)": lambda: consume(
            lambda data: deserialize_message(data, AvState)
        ),
        "view: read the CDR (before)": lambda: av_sample_from_cdr(raw),
        "view: check, read the CDR (now)": lambda: consume(av_sample_from_cdr),
    }
    rounds: dict[str, list[float]] = {mode: [] for mode in modes}
    for _ in range(ROUNDS):  # interleaved, so that load from elsewhere hits every mode alike
        for mode, run in modes.items():
            started = time.perf_counter()
            for _ in range(count):
                run()
            rounds[mode].append((time.perf_counter() - started) / count * 1e6)
    print(
        f"AV states ({len(raw)} bytes signed), median of {ROUNDS} interleaved rounds of "
        f"{count:,}; load average {os.getloadavg()[0]:.1f}:"
    )
    names = list(modes)
    for before, now in zip(names[::2], names[1::2]):
        before_us, now_us = (statistics.median(rounds[m]) for m in (before, now))
        print(f"  {before:<34} {before_us:6.1f} us")
        print(
            f"  {now:<34} {now_us:6.1f} us ({now_us / before_us:.1f}x; at {STATES_PER_S} "
            f"states/s {now_us * STATES_PER_S / 1e4:.1f} % of a core, "
            f"+{(now_us - before_us) * STATES_PER_S / 1e4:.1f} %)"
        )


def trim_accuracy(passes: int) -> None:
    scenario = load_scenario()
    radio = scenario.radio_model()
    rng = np.random.default_rng(1)
    estimators = {
        k: RateMapEstimator(
            scenario.network,
            scenario.bs_xy_m,
            scenario.bin_length_m,
            scenario.speed_classes_mps,
            scenario.gamma_levels_mbps,
            10,
            trim_senders=k,
        )
        for k in (0, 1, 2)
    }
    for i, trace in enumerate(
        survey_traces(scenario.network, scenario.speed_classes_mps, passes, scenario.bin_length_m)
    ):
        m = measure(radio, trace, rng, 2, 0.0)
        for estimator in estimators.values():
            estimator.add_reports(
                m.bs_id,
                m.xy_m[:, 0],
                m.xy_m[:, 1],
                m.speed_mps,
                m.rate_mbps,
                senders=[f"survey_{i}"] * len(m.bs_id),
            )
    esm, gamma, epsilon = scenario.esm_speeds_mps, scenario.gamma_mbps, scenario.epsilon
    model = cells_from_model(
        scenario.network, radio, scenario.bs_xy_m, esm, gamma, epsilon, scenario.bin_length_m
    )
    truth = model_covered_bins(estimators[0].layout, radio, esm, gamma, epsilon)
    print(
        f"accuracy without liars ({passes} survey passes, gamma {gamma:g}, "
        f"{truth.sum():,} covered bin-BS pairs in the model):"
    )
    for k, estimator in estimators.items():
        covered = estimator.covered_bins(gamma, epsilon, esm)
        agreement = covered_length_agreement(
            scenario.network, estimator.cells(gamma, epsilon, esm), model
        )
        print(
            f"  trim_senders {k}: covered length agreement {agreement:.2%}; covered where the model is not "
            f"{(covered & ~truth).sum():,}, not covered where it is {(~covered & truth).sum():,}"
        )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--trim", action="store_true", help="also measure trim_senders' cost with no liars"
    )
    parser.add_argument(
        "--passes", type=int, default=10, help="survey passes of the --trim measurement"
    )
    parser.add_argument(
        "--states", action="store_true", help="only the cost of signing the fleet's AV states"
    )
    arguments = parser.parse_args()
    if arguments.states:
        state_signing()
    else:
        main()
    if arguments.trim:
        trim_accuracy(arguments.passes)
