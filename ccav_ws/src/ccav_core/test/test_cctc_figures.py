"""Tests of the paper's CCTC numerical results (Figs. traffic_020 and traffic_040)."""

from __future__ import annotations

import csv
import pathlib
from collections import defaultdict

import numpy as np
import pytest

from ccav_core.experiments.cctc_figures import (
    ALPHAS,
    CARRIER_FREQUENCIES_HZ,
    MESSAGE_LOADS,
    ThroughputPoint,
    paper_parameters,
    road_network_throughput_av_per_min,
    traffic_020_points,
    write_figures,
)

APPROACHES = ("naive", "lemma1", "lemma1_2")


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> list[pathlib.Path]:
    return write_figures(tmp_path_factory.mktemp("figures"))


def series(points: list[ThroughputPoint], x_field: str) -> dict[tuple[str, float], np.ndarray]:
    """Throughputs by (approach, alpha), ordered by the x field."""
    grouped: dict[tuple[str, float], list[tuple[float, float]]] = defaultdict(list)
    for p in points:
        grouped[(p.approach, p.alpha)].append((getattr(p, x_field), p.throughput_av_per_min))
    return {key: np.array([y for _, y in sorted(values)]) for key, values in grouped.items()}


def read_points(path: pathlib.Path) -> list[ThroughputPoint]:
    with path.open(newline="") as stream:
        return [
            ThroughputPoint(
                row["approach"],
                float(row["alpha"]),
                float(row["f_c_hz"]),
                float(row["lambda_m_t_m"]),
                float(row["throughput_av_per_min"]),
            )
            for row in csv.DictReader(stream)
        ]


def test_throughputs_by_hand() -> None:
    # f_c = 1 GHz, alpha = 2, q = 0.25: v* = 22.48443 m/s, N = 10; per channel both cells carry
    # kappa = 60 * 2 * 3 * 10 * v* / 12000 = 6.745330 AV/min (green: 4 lanes, twice the area).
    # Use Lemma 1: equal split 5 + 5: horizontal min(5 kappa, 5 kappa / 2) + vertical 5 kappa / 2.
    # Use Lemma 1 & 2: B_r = 10/3: 2 * 10/3 kappa. Naive: v*/2, N = 13: kappa' = 0.39 v* / 2 = 4.384465.
    params = paper_parameters(2.0, 1e9, 0.25)
    assert road_network_throughput_av_per_min("lemma1", params) == pytest.approx(
        5 * 6.745330305, rel=1e-9
    )
    lemma1_2 = road_network_throughput_av_per_min("lemma1_2", params)
    assert lemma1_2 == pytest.approx(20 / 3 * 6.745330305, rel=1e-9)
    assert road_network_throughput_av_per_min("naive", params) == pytest.approx(
        5 * 4.384464698, rel=1e-9
    )
    with pytest.raises(ValueError, match="approach"):
        road_network_throughput_av_per_min("lemma2", params)


def test_write_figures_files_and_csv_layout(written: list[pathlib.Path]) -> None:
    names = [p.name for p in written]
    assert names == ["traffic_020.png", "traffic_020.csv", "traffic_040.png", "traffic_040.csv"]
    for path in written:
        assert path.is_file() and path.stat().st_size > 0
        if path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            with path.open(newline="") as stream:
                header = next(csv.reader(stream))
            assert header == [
                "approach",
                "alpha",
                "f_c_hz",
                "lambda_m_t_m",
                "throughput_av_per_min",
            ]
    by_name = {p.name: p for p in written}
    points_020 = read_points(by_name["traffic_020.csv"])
    points_040 = read_points(by_name["traffic_040.csv"])
    assert len(points_020) == 3 * len(ALPHAS) * len(CARRIER_FREQUENCIES_HZ)
    assert len(points_040) == 3 * len(ALPHAS) * len(MESSAGE_LOADS)
    assert {p.approach for p in points_020 + points_040} == set(APPROACHES)
    assert {p.lambda_m_t_m for p in points_020} == {0.25}
    assert {p.f_c_hz for p in points_040} == {1e9}
    assert points_020 == traffic_020_points()  # the CSV holds the computed data, losslessly


def test_trends_against_carrier_frequency_and_alpha(written: list[pathlib.Path]) -> None:
    points = read_points(written[1])
    by_series = series(points, "f_c_hz")
    for approach in APPROACHES:
        curves = [by_series[(approach, alpha)] for alpha in ALPHAS]
        for curve in curves:
            assert np.all(np.diff(curve) < 0)  # falls with f_c
        for lower, higher in zip(curves, curves[1:]):
            assert np.all(higher < lower)  # falls with alpha
    # Lemma 1 & 2 gains 33.3 % over Lemma 1, which beats the naive approach everywhere
    for alpha in ALPHAS:
        ratio = by_series[("lemma1_2", alpha)] / by_series[("lemma1", alpha)]
        assert ratio == pytest.approx(np.full_like(ratio, 4 / 3), rel=1e-9)
        assert np.all(by_series[("naive", alpha)] < by_series[("lemma1", alpha)])
    # all approaches scale with 1 / (alpha f_c): doubling f_c halves the throughput
    params = paper_parameters(5.0, 2e9, 0.25)
    for approach in APPROACHES:
        assert road_network_throughput_av_per_min(approach, params) == pytest.approx(
            road_network_throughput_av_per_min(approach, paper_parameters(5.0, 1e9, 0.25)) / 2,
            rel=1e-9,
        )


def test_trends_against_message_load(written: list[pathlib.Path]) -> None:
    by_series = series(read_points(written[3]), "lambda_m_t_m")
    for alpha in ALPHAS:
        assert np.all(np.diff(by_series[("lemma1", alpha)]) < 0)
        assert np.all(np.diff(by_series[("lemma1_2", alpha)]) < 0)
        naive = by_series[("naive", alpha)]
        assert np.all(np.diff(naive) <= 1e-12)  # non-increasing, with the floor's steps
        # "unsmooth": the naive curve's slope changes, unlike Lemma 1's straight line (1 - q) v*
        assert np.ptp(np.diff(naive)) > 10 * np.ptp(np.diff(by_series[("lemma1", alpha)]))
        assert np.all(naive < by_series[("lemma1", alpha)])
