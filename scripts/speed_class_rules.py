"""What each way of judging a segment between two speed classes holds, by the radio model at bin
centres (docs/cells.md, "Speed classes"): at one ESM speed v* on every segment, the (bin, BS)
pairs, bins and road covered at v* itself (the definition), at the nearest class, at the slowest
class at or above v* (the estimator's rule) and by interpolating P linearly between the classes
around v*, and how many of them v* does not cover. Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/speed_class_rules.py SCENARIO [--v-star 11.24] [--gamma 55]
"""

from __future__ import annotations

import argparse

import numpy as np

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.speed_classes import judged_class
from ccav_core.model.scenario import load_scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("--v-star", type=float, default=11.24, help="ESM speed [m/s]")
    parser.add_argument("--gamma", type=float, default=None, help="[Mbit/s]; the scenario's")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    gamma = scenario.gamma_mbps if args.gamma is None else args.gamma
    classes = np.asarray(scenario.speed_classes_mps, dtype=np.float64)
    above = int(judged_class(args.v_star, classes))
    if not 0 < above < len(classes):
        raise SystemExit(f"--v-star {args.v_star}: not between two of the classes {classes}")
    low, high = classes[above - 1], classes[above]
    radio, layout = scenario.radio_model(), BinLayout(scenario.network, scenario.bin_length_m)
    bs, xy = np.arange(radio.n_bs)[None, :], layout.bin_center_xy_m[:, None, :]

    def probability(speed_mps: float) -> np.ndarray:
        return radio.coverage_probability(bs, xy, np.full((len(xy), 1), speed_mps), gamma)

    p_low, p_v, p_high = probability(low), probability(args.v_star), probability(high)
    weight = (args.v_star - low) / (high - low)
    interpolated = (1 - weight) * p_low + weight * p_high
    nearest = p_low if args.v_star - low <= high - args.v_star else p_high
    length_m = layout.bin_end_m - layout.bin_start_m
    truth = p_v >= 1 - scenario.epsilon
    print(
        f"{scenario.name}: v* {args.v_star:g} m/s between the classes {low:g} and {high:g} "
        f"m/s, gamma {gamma:g} Mbit/s; {layout.n_bins} bins, {length_m.sum():,.0f} m of road"
    )
    print(
        "| rule | (bin, BS) pairs covered | of them not covered at v* | bins covered by some "
        "BS | of them not at v* | road covered by some BS |"
    )
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, p in (
        ("the radio model at v*", p_v),
        (f"nearest class ({low if nearest is p_low else high:g} m/s)", nearest),
        (f"slowest class at or above ({high:g} m/s)", p_high),
        (f"linear interpolation of {low:g} and {high:g} m/s", interpolated),
    ):
        covered = p >= 1 - scenario.epsilon
        print(
            f"| {name} | {covered.sum():,} | {(covered & ~truth).sum():,} | "
            f"{covered.any(1).sum():,} | {(covered.any(1) & ~truth.any(1)).sum():,} | "
            f"{length_m[covered.any(1)].sum():,.0f} m |"
        )
    error = interpolated - p_v
    print(
        f"interpolated P - P at v*: above on {100 * (error > 0).mean():.0f} % of the pairs, "
        f"by up to {error.max():.3f}; below by up to {-error.min():.3f}"
    )


if __name__ == "__main__":
    main()
