"""Many routes in one compiled pass (``facade.route_many``, ``two_layer_batch``) answer exactly
what ``route`` answers, field for field: on random grids, on turn-restricted OSM networks,
after incremental updates (patched query index, tables appended to the pool) and when the
table pool grows; older snapshots keep answering on the arrays they were given."""

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from test_routing_overlay import osm_case
from test_routing_turns import restricted_cases
from test_routing_two_layer import cases

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing import two_layer_batch
from ccav_core.routing.facade import RouteStatus, build_snapshot, route, route_many, update_snapshot


def answered_alike(snapshot, queries) -> list:
    """route_many's answers equal route's (all but planning_time_s); returns them."""
    many = route_many(snapshot, queries).results()
    assert len(many) == len(queries)
    for query, answer in zip(queries, many):
        alone = route(snapshot, *query)
        for name in alone.__dataclass_fields__:
            a, b = getattr(answer, name), getattr(alone, name)
            assert name == "planning_time_s" or a == b or (a != a and b != b), (query, name)
    return many


def all_pairs(n: int, algorithms=("",)) -> list[tuple]:
    return [(s, g, 55.0, a) for s in range(n) for g in range(n) for a in algorithms]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_many_routes_equal_single_routes_on_random_grids(case):
    network, cells, esm, _ = case
    snapshot = build_snapshot(network, esm, [cells])
    answered_alike(snapshot, all_pairs(network.n_intersections))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(restricted_cases())
def test_many_routes_equal_single_routes_with_move_restrictions(case):
    network, cells, esm, _ = case
    snapshot = build_snapshot(network, esm, [cells])
    answered_alike(snapshot, all_pairs(network.n_intersections))


@pytest.mark.parametrize("net,keep", [("city", None), ("tools/game/DRT/osm.net.xml", 0.7)])
def test_many_routes_on_osm_networks(net, keep, tmp_path):
    snapshot, covered = osm_case(net, keep, tmp_path)
    rng = np.random.default_rng(7)
    pairs = rng.choice(covered, size=(1000, 2)).tolist()
    pairs += rng.integers(0, snapshot.network.n_intersections, size=(100, 2)).tolist()
    queries = [(s, g, gamma, a) for s, g in pairs for gamma, a in ((55.0, ""), (40.0, "two_layer"))]
    queries += [(0, 1, 55.0, "shortest_time"), (-1, 2, 55.0, ""), (0, 1, 99.0, "")]
    many = answered_alike(snapshot, queries)
    assert sum(a.status is RouteStatus.OK for a in many) >= 50


def test_updates_and_a_growing_pool_keep_every_snapshot_exact(monkeypatch):
    monkeypatch.setattr(two_layer_batch, "POOL_MARGIN", 16)  # a pool that must grow
    rng = np.random.default_rng(11)
    network = manhattan_grid(avenues=7, streets=8, block_length_m=150.0, block_width_m=100.0)
    bs_xy = rng.uniform((0, 0), (900, 700), size=(7, 2))
    radius = rng.uniform(150.0, 260.0, 7)
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    snapshots = [build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])]
    queries = [(int(s), int(g), 55.0, "") for s, g in rng.integers(0, 56, size=(300, 2))]
    same = snapshots[0].maps[0].cell_map  # republished unchanged: the update rebuilds no cell
    snapshots.append(
        update_snapshot(snapshots[0], cell_maps=[dataclasses.replace(same, revision=2)])
    )
    pool = snapshots[0].maps[0].index.table_pool
    arrays = []
    for step in range(8):
        answered_alike(snapshots[-1], queries)
        arrays.append(snapshots[-1].maps[0].index.flat.floats)
        cell = step % 7
        if step % 2:
            radius[cell] *= 0.8
            changed = update_snapshot(
                snapshots[-1], cell_maps=[disc_cell_map(network, bs_xy, radius)]
            )
        else:
            esm = esm.copy()
            esm[sorted(snapshots[-1].maps[0].cell_map.cells[cell].full_segments)[:5]] *= 0.5
            changed = update_snapshot(snapshots[-1], esm_speeds_mps=esm)
        assert changed.maps[0].index.table_pool is pool  # shared along the updates
        snapshots.append(changed)
    assert len({id(a) for a in arrays}) > 1, "the pool never grew"
    for snapshot in snapshots:  # every one still answers on its own arrays
        answered_alike(snapshot, queries[:60])
    # every snapshot passes the kernel the same argument types: it never compiles while serving
    assert len(two_layer_batch._route_many.signatures) == 1, two_layer_batch._route_many.signatures


def test_the_kernel_sums_like_numpy():
    """Durations are summed in the kernel as numpy sums them, bit for bit, at every length."""
    rng = np.random.default_rng(4)
    for n in [*range(300), 1000, 4097]:
        values = rng.uniform(0.1, 100.0, n + 4) * rng.choice([1e-3, 1.0, 1e3], n + 4)
        first = int(rng.integers(0, 4))
        assert (
            0.0 + two_layer_batch._pairwise_sum(values, first, n) == values[first : first + n].sum()
        )
