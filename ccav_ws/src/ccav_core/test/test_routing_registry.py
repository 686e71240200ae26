"""The routing algorithm registry: every entry satisfies the protocol, bad entries are refused,
and a new algorithm is one object the facade serves without any other change."""

from types import SimpleNamespace

import numpy as np
import pytest

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.road_path import road_path_from_segments
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing import facade
from ccav_core.routing.algorithm import Solution
from ccav_core.routing.facade import RouteStatus, build_snapshot, route
from ccav_core.routing.registry import (
    ALGORITHMS,
    BUILTIN,
    DEFAULT_ALGORITHM,
    PAPER_COMPARISON,
    RegistryError,
    build_registry,
)


@pytest.fixture(scope="module")
def snapshot():
    network = manhattan_grid(avenues=4, streets=6, block_length_m=200.0, block_width_m=100.0)
    cells = disc_cell_map(network, [(300.0, 250.0)], 260.0, gamma_mbps=55.0)
    return build_snapshot(network, np.full(network.n_segments, 10.0), [cells])


def test_builtin_algorithms_in_the_papers_order():
    assert list(ALGORITHMS)[: len(BUILTIN)] == [
        "two_layer",
        "two_layer_paper",
        "shortest_time",
        "greedy",
        "greedy_cc",
    ]
    assert PAPER_COMPARISON == (
        "two_layer",
        "shortest_time",
        "greedy",
        "greedy_cc",
    )  # section III-B
    assert DEFAULT_ALGORITHM == "two_layer"
    assert {n for n, a in ALGORITHMS.items() if a.is_cc} == {"two_layer", "two_layer_paper"}
    assert {n for n, a in ALGORITHMS.items() if not a.uses_cells} == {"shortest_time", "greedy"}


def test_every_registered_algorithm_answers_through_the_facade(snapshot):
    ends = sorted(snapshot.maps[0].cell_map.cells[0].intersections)
    for name in ALGORITHMS:
        result = route(snapshot, ends[0], ends[-1], 55.0, name, seed=3)
        assert result.status is RouteStatus.OK and result.algorithm == name, result.message


@pytest.mark.parametrize(
    "bad, message",
    [
        (
            SimpleNamespace(
                name="x",
                label="X",
                is_cc="yes",
                uses_cells=True,
                in_paper_comparison=False,
                no_route_reason="r",
                solve=lambda *a: None,
            ),
            "is_cc must be a bool",
        ),
        (
            SimpleNamespace(
                name="x",
                label="X",
                is_cc=True,
                uses_cells=True,
                in_paper_comparison=False,
                no_route_reason="r",
            ),
            "solve must be callable",
        ),
        (
            SimpleNamespace(
                name="",
                label="X",
                is_cc=True,
                uses_cells=True,
                in_paper_comparison=False,
                no_route_reason="r",
                solve=lambda *a: None,
            ),
            "name must not be empty",
        ),
    ],
)
def test_malformed_entries_are_refused(bad, message):
    with pytest.raises(RegistryError, match=message):
        build_registry([bad])


def test_a_name_registered_twice_is_refused():
    with pytest.raises(RegistryError, match="registered twice"):
        build_registry([*BUILTIN, BUILTIN[0]])


class StraightOnly:
    """A toy plugin: drives only the first segment out of start, if it reaches the goal."""

    name = "straight_only"
    label = "Straight only"
    is_cc = False
    uses_cells = False
    in_paper_comparison = False
    no_route_reason = "the goal is not one segment away"

    def solve(self, snapshot, prepared, query):
        network = snapshot.network
        hops = [
            s
            for s in range(network.n_segments)
            if network.segment_from[s] == query.start and network.segment_to[s] == query.goal
        ]
        path = (
            road_path_from_segments(network, snapshot.esm_speeds_mps, query.start, hops[:1])
            if hops
            else None
        )
        return Solution(path)


def test_a_new_algorithm_is_one_object(snapshot, monkeypatch):
    monkeypatch.setattr(facade, "ALGORITHMS", build_registry([*BUILTIN, StraightOnly()]))
    network = snapshot.network
    a, b = int(network.segment_from[0]), int(network.segment_to[0])
    found = route(snapshot, a, b, 55.0, "straight_only")
    assert found.status is RouteStatus.OK and found.segment_ids == (0,)
    far = route(snapshot, 0, network.n_intersections - 1, 55.0, "straight_only")
    assert far.status is RouteStatus.NO_ROUTE and far.message.startswith(
        "the goal is not one segment away"
    )
