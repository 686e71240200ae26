"""Odd networks refused up front (docs/networks.md): ``require_usable`` (no trip possible, fewer
RIs than snapped BSs), explicit sites with no road near them, and snapped BSs closer than the
documented minimum."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ccav_core.model.bs_placement import (
    MIN_SNAPPED_SPACING_SHARE,
    closest_pair,
    snap_to_distinct_intersections,
    snapped_min_distance_m,
)
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.model.scenario import load_scenario_text, require_usable, self_contained_yaml
from ccav_core.model.scenario_errors import PlacementError, ScenarioError, UnusableNetworkError
from ccav_core.offline import scenario_check

SMALL = "network: {avenues: 3, streets: 3}\nbase_stations: {count: 2}\n"


def one_ri_network() -> RoadNetwork:
    """One RI and one loop RS around a block back to it (a strongly connected component of one
    RI: the loop)."""
    shape = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 0.0]])
    return RoadNetwork(
        intersection_xy_m=np.zeros((1, 2)),
        segment_from=np.array([0]),
        segment_to=np.array([0]),
        segment_length_m=np.array([341.4]),
        segment_lanes=np.array([1], np.int32),
        segment_speed_limit_mps=np.array([10.0]),
        segment_reverse=np.array([-1]),
        shape_xy_m=shape,
        shape_offsets=np.array([0, 4]),
    )


def test_a_grid_is_usable() -> None:
    require_usable(load_scenario_text(SMALL))


def test_a_one_ri_network_is_refused() -> None:
    scenario = load_scenario_text(SMALL)
    one = dataclasses.replace(scenario, network=one_ri_network())
    with pytest.raises(UnusableNetworkError, match="^base_stations: 2 BSs but only 1 intersect"):
        require_usable(one)  # snapped BSs first: two BSs, one RI
    unsnapped = dataclasses.replace(one, snap_to_intersection=False)
    with pytest.raises(
        UnusableNetworkError,
        match=r"^network: no trip is possible: .* of its 1 RIs \(the largest holds 1 RI;",
    ):
        require_usable(unsnapped)


def test_a_network_without_a_strongly_connected_component_is_refused() -> None:
    # 2 x 2 one-way grid: avenue 0 north, avenue 1 south, street 0 east, street 1 west; RIs 0
    # and 3 are sources, 1 and 2 sinks: no cycle at all.
    scenario = load_scenario_text(
        "network: {avenues: 2, streets: 2, two_way: false}\nbase_stations: {count: 2}\n"
    )
    assert len(scenario.network.components[1]) == 0
    with pytest.raises(UnusableNetworkError, match=r"no RI lies on a cycle; a trip needs two RIs"):
        require_usable(scenario)
    assert scenario_check(scenario)["largest_component"] == 0  # the report itself still works


def test_fewer_ris_than_snapped_bss_is_refused_at_loading_and_by_require_usable() -> None:
    with pytest.raises(PlacementError, match="^base_stations.count: 5 BSs but only 4 inter"):
        load_scenario_text("network: {avenues: 2, streets: 2}\nbase_stations: {count: 5}\n")
    scenario = load_scenario_text("network: {avenues: 3, streets: 3}\nbase_stations: {count: 5}\n")
    small = dataclasses.replace(scenario, network=manhattan_grid(avenues=2, streets=2))
    with pytest.raises(UnusableNetworkError, match="^base_stations: 5 BSs but only 4"):
        require_usable(small)
    require_usable(dataclasses.replace(small, snap_to_intersection=False))


def test_an_explicit_site_with_no_road_near_it_is_refused() -> None:
    base = "network: {avenues: 3, streets: 3}\nbase_stations: {placement: explicit, %s}\n"
    far = "positions_m: [[10, 10], [260, 5000]]"
    with pytest.raises(
        PlacementError,
        match=r"^base_stations.positions_m: BS 1 at \(260.0, 5000.0\) m has no road within 500 m",
    ):
        load_scenario_text(base % far)
    with pytest.raises(PlacementError, match="no road within 20 m"):
        load_scenario_text(base % "positions_m: [[10, 10], [125, 60]], max_road_distance_m: 20")
    assert load_scenario_text(base % f"{far}, max_road_distance_m: 6000").bs_xy_m.shape == (2, 2)
    kept = load_scenario_text(
        base % f"{far}, snap_to_intersection: false, max_road_distance_m: null"
    )
    assert kept.bs_xy_m.tolist() == [[10.0, 10.0], [260.0, 5000.0]]
    again = load_scenario_text(self_contained_yaml(kept))  # a recording's resolved sites reload
    assert again.bs_xy_m.tolist() == kept.bs_xy_m.tolist()
    with pytest.raises(ScenarioError, match="max_road_distance_m: must be a finite number > 0"):
        load_scenario_text(base % "positions_m: [[10, 10]], max_road_distance_m: 0")


def test_snapping_warns_about_bss_closer_than_the_minimum() -> None:
    net = manhattan_grid(avenues=2, streets=2, block_length_m=1000.0, block_width_m=10.0)
    xy = np.array([[0.0, -400.0], [0.0, 400.0]])  # 800 m apart: the minimum is 400 m
    assert snapped_min_distance_m(xy) == MIN_SNAPPED_SPACING_SHARE * 800.0 == 400.0
    ids, notes = snap_to_distinct_intersections(net, xy)
    assert ids.tolist() == [0, 2]  # (0, 0) and (0, 10): 10 m apart
    assert [n for n in notes if "apart, closer than" in n] == [
        "BS 0 and BS 1 snapped 10 m apart, closer than the minimum 400 m "
        "(0.5 of the 800 m between their closest placement positions)"
    ]
    spread = np.array([[0.0, -10.0], [1000.0, 20.0]])
    assert not any("closer than" in n for n in snap_to_distinct_intersections(net, spread)[1])
    scenario = load_scenario_text(
        "network: {avenues: 2, streets: 2, block_length_m: 1000, block_width_m: 10}\n"
        "base_stations: {placement: explicit, positions_m: [[0, -400], [0, 400]]}\n"
    )
    report = scenario_check(scenario)
    assert report["bs_closest_pair"] == [0, 1] and report["bs_closest_distance_m"] == 10.0
    assert report["bs_snapped"] and report["bs_min_distance_m"] == 400.0
    assert any("closer than the minimum 400 m" in w for w in report["warnings"])


def test_closest_pair() -> None:
    xy = np.array([[0.0, 0.0], [100.0, 0.0], [103.0, 4.0], [0.0, 50.0]])
    assert closest_pair(xy) == (1, 2, 5.0)
    unsnapped = load_scenario_text(
        "base_stations: {placement: explicit, snap_to_intersection: false, "
        "positions_m: [[5, 5], [9, 8]]}\n"
    )
    report = scenario_check(unsnapped)
    assert report["bs_closest_distance_m"] == 5.0 and report["bs_min_distance_m"] == 0.0


def test_speed_limits_above_the_fastest_speed_class_are_warned() -> None:
    """A segment driven faster than the fastest speed class lies in no cell
    (ccav_core.cells.speed_classes): ``scenario check`` says how many could be."""
    fast = "network: {avenues: 3, streets: 3, speed_limit_mps: 30}\nbase_stations: {count: 2}\n"
    slow_classes = load_scenario_text(fast + "speed_classes_mps: [5, 10, 15]\n")
    warned = [w for w in scenario_check(slow_classes)["warnings"] if "fastest speed class" in w]
    assert warned == [
        f"{slow_classes.network.n_segments} RSs have an ESM speed or speed limit above the "
        "fastest speed class (15 m/s): driven faster than it, they lie in no cell"
    ]
    covering = load_scenario_text(fast + "speed_classes_mps: [10, 20, 30]\n")
    assert not any("fastest speed class" in w for w in scenario_check(covering)["warnings"])
