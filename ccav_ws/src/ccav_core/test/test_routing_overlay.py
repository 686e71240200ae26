"""The overlay search (ALT with landmark potentials, ``routing.overlay``) is exact: two_layer
equals the oracle on random grids and turn-restricted SUMO
networks, also after incremental updates (which equal a full rebuild and keep only feasible
potentials); slower roads keep every potential."""

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_routing_turns import restricted, sumo_file
from test_routing_two_layer import _assert_same_index, cases, same_time

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.facade import build_snapshot, route, update_snapshot
from ccav_core.routing.oracle import oracle_graph, oracle_route


def assert_oracle(snapshot, queries) -> int:
    """two_layer equals the oracle on every query of every map; returns the routes found."""
    found = 0
    for prepared in snapshot.maps:
        graph = oracle_graph(prepared.layered)
        for start, goal in queries:
            if start == goal:
                continue
            fast = route(snapshot, start, goal, prepared.gamma_mbps)
            best = oracle_route(graph, prepared.layered, start, goal)
            assert (fast.status.name == "OK") == (best is not None), (start, goal)
            if best is not None:
                found += 1
                assert same_time(fast.trip_duration_s, best.trip_duration_s), (start, goal)
    return found


@settings(
    max_examples=120,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(cases())
def test_landmark_search_is_the_oracle_optimum(case):
    network, cells, esm, queries = case
    assert_oracle(build_snapshot(network, esm, [cells]), queries)


def osm_case(net: str, keep: float | None, tmp_path):
    """The model snapshot (gammas 40 and 55) of a SUMO network with 9 BSs and a random ESM, a
    random share ``keep`` of its moves allowed (None: its own rules), and the RIs in its cells
    that lie in the largest strongly connected component."""
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_snapshot

    file = tmp_path / "scenario.yaml"
    file.write_text(
        f"network: {{kind: sumo, path: '{sumo_file(net)}'}}\n"
        "base_stations: {count: 9}\nesm: {kind: random}\n"
    )
    scenario = load_scenario(str(file))
    if keep is not None:
        network = restricted(scenario.network, np.random.default_rng(3), keep=keep, keep_u_turn=0.2)
        scenario = dataclasses.replace(scenario, network=network)
    snapshot = model_snapshot(scenario, [40.0, 55.0])
    covered = np.unique(
        np.concatenate(
            [np.fromiter(c.intersections, np.int64) for c in snapshot.maps[0].cell_map.cells]
        )
    )
    return snapshot, covered[scenario.network.strong_components()[0][covered] == 0]


@pytest.mark.parametrize("net,keep", [("city", None), ("tools/game/DRT/osm.net.xml", 0.7)])
def test_landmark_search_on_turn_restricted_networks(net, keep, tmp_path):
    snapshot, covered = osm_case(net, keep, tmp_path)
    queries = np.random.default_rng(5).choice(covered, size=(60, 2)).tolist()
    assert assert_oracle(snapshot, queries) >= 5


def disc_case(seed: int):
    """A 7 × 8 grid with 7 random disc cells and a random ESM: (rng, network, BS positions,
    radii, ESM, its snapshot, 25 random queries)."""
    rng = np.random.default_rng(seed)
    network = manhattan_grid(avenues=7, streets=8, block_length_m=150.0, block_width_m=100.0)
    bs_xy = rng.uniform((0, 0), (900, 700), size=(7, 2))
    radius = rng.uniform(150.0, 260.0, 7)
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    snapshot = build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])
    queries = rng.integers(0, network.n_intersections, size=(25, 2)).tolist()
    return rng, network, bs_xy, radius, esm, snapshot, queries


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    st.integers(0, 2**32 - 1),
    st.lists(
        st.sampled_from(["shrink", "grow", "move", "slower", "faster"]), min_size=1, max_size=4
    ),
)
def test_incremental_updates_equal_a_rebuild_and_stay_exact(seed, changes):
    rng, network, bs_xy, radius, esm, snapshot, queries = disc_case(seed)
    for change in changes:
        cell = int(rng.integers(7))
        active = snapshot.maps[0].index.overlay.active.sum()
        if change in ("shrink", "grow", "move"):
            if change == "move":
                bs_xy[cell] += rng.uniform(-60, 60, 2)
            else:
                radius[cell] *= 0.75 if change == "shrink" else 1.3
            snapshot = update_snapshot(snapshot, cell_maps=[disc_cell_map(network, bs_xy, radius)])
        else:
            esm = esm.copy()
            segments = sorted(snapshot.maps[0].cell_map.cells[cell].full_segments)[:6]
            esm[segments] *= 0.5 if change == "slower" else 2.0
            snapshot = update_snapshot(snapshot, esm_speeds_mps=esm)
        overlay = snapshot.maps[0].index.overlay
        if change == "slower":  # slower roads never make a potential infeasible
            assert overlay.active.sum() >= active
        rebuilt = build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])
        _assert_same_index(snapshot, rebuilt)
        assert_oracle(snapshot, queries)


def test_a_degraded_small_overlay_is_built_afresh():
    """Moved cells get derived potentials and changed edges can deactivate potentials; a small
    overlay is rebuilt before half of its rows are derived or half its potentials inactive,
    and it stays exact."""
    from ccav_core.routing.overlay import needs_rebuild

    rng, network, bs_xy, radius, esm, snapshot, queries = disc_case(5)
    derived = 0
    for step in range(12):
        bs_xy[step % 7] += rng.uniform(-80, 80, 2)
        snapshot = update_snapshot(snapshot, cell_maps=[disc_cell_map(network, bs_xy, radius)])
        overlay = snapshot.maps[0].index.overlay
        derived = max(derived, overlay.derived_rows)
        assert not needs_rebuild(overlay), step
        assert 2 * overlay.derived_rows <= overlay.live_rows
        assert 2 * overlay.active.sum() >= len(overlay.active)
        assert_oracle(snapshot, queries)
    assert derived > 0  # cells moved, and rows got derived potentials
