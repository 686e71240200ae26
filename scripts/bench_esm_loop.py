"""The ESM loop under two stolen keys, in process (docs/security.md), on a packaged scenario.

The demo's survey (10 passes at every speed class, noisy reports, one AV per trace), then two
stolen AV keys report zero rates for every BS on every bin at the speed class the honest ESM
(11.2 m/s) is judged at (ccav_core.cells.speed_classes: 20 m/s of 10, 20, 30). Prints,
for trim_senders 0 and 2: the road the cells hold before and after the attack, and the ESM loop
(ccav_core.cctc.esm_loop, a turn every 5 s for 2 h) undamped and through EsmDamper (defaults):
ESM changes, reversals, and the changes in the last hour. Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_esm_loop.py [--scenario NAME]
"""

from __future__ import annotations

import argparse
from functools import cache

import numpy as np

from ccav_core.cctc.cell_kpi import controller_parameters
from ccav_core.cctc.esm_damping import EsmDamper
from ccav_core.cctc.esm_loop import esm_proposal
from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.speed_classes import judged_class
from ccav_core.cells.types import CellMap
from ccav_core.model.scenario import load_scenario
from ccav_core.sim.fleet import survey_traces
from ccav_core.sim.trip import measure

TURN_S, TURNS = 5.0, 1440
HONEST_ESM_MPS = 11.2  # every cell's v* about 11.2 m/s


def held_km(cell_map: CellMap) -> float:
    return sum(cell.covered_length_m for cell in cell_map.cells) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default=None)
    scenario = load_scenario(parser.parse_args().scenario)
    network = scenario.network
    parameters = controller_parameters(scenario.radio.carrier_frequency_hz)
    gamma, epsilon = scenario.gamma_mbps, scenario.epsilon
    for trim in (0, 2):
        estimator = RateMapEstimator(
            network,
            scenario.bs_xy_m,
            scenario.bin_length_m,
            scenario.speed_classes_mps,
            scenario.gamma_levels_mbps,
            10,
            trim_senders=trim,
        )
        radio, rng = scenario.radio_model(), np.random.default_rng(1)
        for i, trace in enumerate(
            survey_traces(network, scenario.speed_classes_mps, 10, scenario.bin_length_m)
        ):
            m = measure(radio, trace, rng, 2, 0.0)
            estimator.add_reports(
                m.bs_id, m.xy_m[:, 0], m.xy_m[:, 1], m.speed_mps, m.rate_mbps,
                senders=[f"survey_{i}"] * len(m.bs_id),
            )  # fmt: skip
        esm = np.full(network.n_segments, HONEST_ESM_MPS)
        attacked_mps = scenario.speed_classes_mps[
            int(judged_class(HONEST_ESM_MPS, scenario.speed_classes_mps))
        ]
        honest_km = held_km(estimator.cells(gamma, epsilon, esm))
        layout, k_bs = estimator.layout, len(scenario.bs_xy_m)
        bs = np.tile(np.arange(k_bs), layout.n_bins)
        xy = np.repeat(layout.bin_center_xy_m, k_bs, axis=0)
        for stolen in ("av_0003", "av_0004"):
            estimator.add_reports(
                bs, xy[:, 0], xy[:, 1], np.full(len(bs), attacked_mps), np.zeros(len(bs)),
                np.repeat(layout.bin_segment, k_bs),
                np.repeat(0.5 * (layout.bin_start_m + layout.bin_end_m), k_bs),
                [stolen] * len(bs),
            )  # fmt: skip
        attacked_km = held_km(estimator.cells(gamma, epsilon, esm))

        @cache
        def proposal(esm_bytes: bytes, estimator=estimator) -> bytes:
            esm = np.frombuffer(esm_bytes)
            return esm_proposal(estimator, parameters, gamma, epsilon, esm).tobytes()

        print(
            f"trim_senders {trim}: cells hold {honest_km:.1f} km honest, {attacked_km:.1f} km "
            f"under two stolen keys (ESM {HONEST_ESM_MPS:g} m/s, class {attacked_mps:g} m/s)"
        )
        for damper in (None, EsmDamper(network.n_segments)):
            esm, changes, last_hour = np.full(network.n_segments, HONEST_ESM_MPS), 0, 0
            for turn in range(1, TURNS + 1):
                proposed = np.frombuffer(proposal(esm.tobytes()))
                new = proposed if damper is None else damper.update(proposed, turn * TURN_S)
                changed = not np.array_equal(new, esm)
                changes += changed
                last_hour += changed and turn > TURNS // 2
                esm = new
            name = "undamped" if damper is None else "damped  "
            reversals = "" if damper is None else f", {damper.reversals} segment reversals"
            print(
                f"  {name}: {changes} ESM changes in 2 h ({last_hour} in the last hour){reversals}"
                f"; speeds now {sorted({round(float(v), 1) for v in esm})} m/s"
            )


if __name__ == "__main__":
    main()
