"""Capacity-aware admission: the router's bookings, and routes that never fill a BS beyond N.

``CapacityPlanner`` holds the bookings (``bookings.Bookings``) of every tracked route and of
every capacity-aware answer not yet tracked (a *hold*, kept ``hold_s`` past its departure so
that the answers of one batch, and of back-to-back requests, see each other; the first tracked
goal driving that route claims it), and each BS's capacity: ``capacity_fraction`` x N (the
KPI N_Gamma^{v*}(B) its cell controller publishes; a BS without a published N is not limited).

``admit`` turns a capacity-blind answer into a capacity-aware one: the answer itself when its
stays (``stays.route_stays``, at the ESM speeds from the departure) meet no window where a BS is
full, else the earliest-arrival CC route that does (``search.earliest_feasible_walk`` over the
cell-layered expansion, departures held at the origin in ``departure_step_s`` steps up to
``max_departure_delay_s``), else NO_CAPACITY. Without bookings or limits the answer is
unchanged: the paper's tables do not move.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import Counter, deque
from collections.abc import Hashable, Iterable, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass
from itertools import count

import numpy as np
from numpy.typing import NDArray

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.bookings import ALWAYS, BookingLimits, BookingRefused, Bookings
from ccav_core.capacity.search import (
    EdgeOccupancy,
    SearchBudgetExceeded,
    TimedWalk,
    allowed,
    earliest_feasible_walk,
)
from ccav_core.capacity.stays import Stay, UndrivableRoute, route_stays
from ccav_core.cctc.association import Association, serving_association
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.facade import (
    GAMMA_TOLERANCE_MBPS,
    MapRouting,
    RoutingSnapshot,
    found_result,
)
from ccav_core.routing.layered import LayeredCells
from ccav_core.routing.result import RouteResult, RouteStatus

CAPACITY_AWARE_ALGORITHM = "two_layer"  # the CC optimum: what the search generalises
MAX_ADMISSION_PASSES = 3  # a batch admitted again at most this often while N drops


@dataclass(frozen=True)
class CapacitySettings:
    capacity_fraction: float = 1.0  # of N a route may fill a BS to
    max_departure_delay_s: float = 300.0  # arrival at most this much later than capacity-blind
    departure_step_s: float = 10.0  # held departures: multiples of this
    max_labels: int = 20_000  # search bound (then NO_CAPACITY, counted)
    hold_s: float = 60.0  # an untracked answer stays booked this long past its departure
    booking_ttl_s: float = 60.0  # a tracked booking outlives its planned arrival this long
    margin_s: float = 2.0  # every booked stay is held this much longer at each end (headway,
    # and the fleets' 1 s sampling: an AV booked to enter as another leaves is seen with it)
    arrival: ArrivalMargin = ArrivalMargin()  # booked stays widen with their lead


class CapacityGraph:
    """One map's cell-layered expansion as a timed graph: CSR by tail, each piece's BS parts."""

    def __init__(self, layered: LayeredCells, association: Association) -> None:
        columns = layered.expanded_columns()
        order = np.lexsort((columns["head"], columns["tail"]))
        self.layered = layered
        self.association = association
        self.total = int(layered.node_offset[-1])
        self.n = layered.network.n_intersections
        size = self.total + 2 * self.n
        self.heads = columns["head"][order]
        self.time_s = columns["time_s"][order]
        self.segment = columns["segment"][order]
        self.start_m = columns["start_m"][order]
        self.end_m = columns["end_m"][order]
        tails = columns["tail"][order]
        self.indptr = np.searchsorted(tails, np.arange(size + 1))
        self._tails = tails
        self._size = size
        self._occupancy: dict[int, EdgeOccupancy] = {}
        self._edges_of_bs: dict[int, NDArray[np.int64]] | None = None

    def occupancy(self, edge: int) -> EdgeOccupancy:
        """The BS parts of an edge: (BS, start fraction, end fraction) of its time."""
        parts = self._occupancy.get(edge)
        if parts is None:
            parts = ()
            segment = int(self.segment[edge])
            if segment >= 0:
                a_m, b_m = float(self.start_m[edge]), float(self.end_m[edge])
                runs = self.association.runs
                for k in self.association.segment_run_indices(segment):
                    lo, hi = max(runs[k].start_m, a_m), min(runs[k].end_m, b_m)
                    if hi > lo and b_m > a_m:
                        parts += (
                            (runs[k].bs_id, (lo - a_m) / (b_m - a_m), (hi - a_m) / (b_m - a_m)),
                        )
            self._occupancy[edge] = parts
        return parts

    def edges_of_bs(self, bs_id: int) -> NDArray[np.int64]:
        """The edges with a part under BS ``bs_id`` (built once for all BSs)."""
        if self._edges_of_bs is None:
            by_bs: dict[int, list[int]] = {}
            for edge in np.flatnonzero(self.segment >= 0).tolist():
                for bs, _a, _b in self.occupancy(edge):
                    by_bs.setdefault(bs, []).append(edge)
            self._edges_of_bs = {bs: np.array(e, np.int64) for bs, e in by_bs.items()}
        return self._edges_of_bs.get(bs_id, np.zeros(0, np.int64))

    def time_to_target_s(self, target: int, barred: Iterable[int]) -> NDArray[np.float64]:
        """Capacity-blind time to ``target`` from every node without the edges of the
        ``barred`` BSs (always full: N = 0): A*'s lower bound, exact where nothing is full."""
        from scipy.sparse import csr_array  # here: the nodes start without scipy
        from scipy.sparse.csgraph import dijkstra

        keep = np.ones(len(self.heads), dtype=bool)
        for bs_id in barred:
            keep[self.edges_of_bs(bs_id)] = False
        reverse = csr_array(  # explicit zeros are zero-cost edges for csgraph
            (self.time_s[keep], (self.heads[keep], self._tails[keep])), shape=(self._size,) * 2
        )
        return dijkstra(reverse, indices=target)

    def search(
        self,
        start: int,
        goal: int,
        depart_s: float,
        latest_arrival_s: float,
        full,
        settings: CapacitySettings,
    ) -> TimedWalk | None:
        target = self.total + self.n + goal
        barred = [bs for bs, windows in full.items() if windows is ALWAYS]
        time_to_target_s = self.time_to_target_s(target, barred)
        return earliest_feasible_walk(
            self.indptr,
            self.heads,
            self.time_s,
            self.occupancy,
            self.total + start,
            target,
            depart_s,
            full,
            time_to_target_s,
            latest_arrival_s,
            settings.departure_step_s,
            settings.max_labels,
            settings.arrival,
        )


class CapacityPlanner:
    """Bookings, capacities and capacity-aware answers (not thread-safe: one lock outside)."""

    def __init__(
        self,
        network: RoadNetwork,
        settings: CapacitySettings = CapacitySettings(),
        limits: BookingLimits | None = None,
    ) -> None:
        self.network = network
        self.settings = settings
        self.bookings = Bookings(limits or BookingLimits())
        self.capacity_avs: dict[int, int] = {}  # BS -> N (cell controls)
        self.counters: Counter[str] = Counter()
        self.limit_drops = 0  # how often a BS's N went down
        self._holds: dict[tuple[int, ...], deque[Hashable]] = {}
        self._hold_serials = count()
        self._associations: dict[int, tuple[object, Association]] = {}
        self._graphs: dict[int, CapacityGraph] = {}

    # ------------------------------------------------------------------ inputs
    def set_capacity(self, bs_id: int, max_avs: int) -> None:
        """A BS's N; one that drops is counted (``limit_drops``: answers admitted under the old
        N and not yet sent are admitted again), and so are its bookings now above it."""
        bs_id, n = int(bs_id), max(int(max_avs), 0)
        old = self.capacity_avs.get(bs_id)
        self.capacity_avs[bs_id] = n
        if old is None or n >= old:
            return
        self.limit_drops += 1
        self.counters["capacity_n_dropped"] += 1
        now_s = self.bookings.now_s if math.isfinite(self.bookings.now_s) else -math.inf
        if self.bookings.peak(bs_id, now_s, math.inf) > self.limits()[bs_id]:
            self.counters["capacity_overbooked_by_n_drop"] += 1

    def limits(self) -> dict[int, int]:
        """BS -> the AVs a route may find it holding at most (exclusive): floor(fraction N)."""
        fraction = self.settings.capacity_fraction
        return {bs: math.floor(fraction * n + 1e-9) for bs, n in self.capacity_avs.items()}

    def association(self, cell_map) -> Association:
        """The serving association of ``cell_map`` (cached by identity: maps are immutable)."""
        cached = self._associations.get(id(cell_map))
        if cached is None or cached[0] is not cell_map:
            if len(self._associations) >= 8:
                self._associations.clear()
                self._graphs.clear()
            cached = self._associations[id(cell_map)] = (
                cell_map,
                serving_association(self.network, cell_map),
            )
        return cached[1]

    def _graph(self, prepared: MapRouting) -> CapacityGraph:
        layered = prepared.layered
        graph = self._graphs.get(layered.serial)
        if graph is None:
            graph = self._graphs[layered.serial] = CapacityGraph(
                layered, self.association(prepared.cell_map)
            )
        return graph

    def advance(self, now_s: float) -> list[Hashable]:
        """The clock: bookings that expired or ended are dropped (BookingRefused on a jump back)."""
        gone = self.bookings.advance(now_s)
        if gone:
            self.counters["bookings_expired"] += sum(1 for k in gone if not _is_hold(k))
            self.counters["holds_expired"] += sum(1 for k in gone if _is_hold(k))
            self._forget_holds(gone)
        return gone

    # ------------------------------------------------------------------ answers
    def admit(
        self,
        snapshot: RoutingSnapshot,
        result: RouteResult,
        start: int,
        goal: int,
        depart_s: float,
        exclude: Hashable | None = None,
    ) -> RouteResult:
        """The capacity-aware answer for a capacity-blind ``result`` departing at ``depart_s``
        (module docstring); with ``exclude``, that goal's own booking does not count."""
        if result.status is not RouteStatus.OK or result.algorithm != CAPACITY_AWARE_ALGORITHM:
            return result
        limits = self.limits()
        full = self.bookings.full(limits, exclude, self.settings.margin_s) if limits else {}
        if not full:
            return result
        prepared = _map_of(snapshot, result.gamma_used_mbps)
        association = self.association(prepared.cell_map)
        stays = self._stays(snapshot, association, result.segment_ids, depart_s)
        if stays is not None and all(
            allowed(full.get(s.bs_id), s.entry_s, s.exit_s) for s in stays
        ):
            return result
        began = time.perf_counter()
        try:
            latest_s = depart_s + result.trip_duration_s + self.settings.max_departure_delay_s
            walk = self._graph(prepared).search(
                start, goal, depart_s, latest_s, full, self.settings
            )
        except SearchBudgetExceeded as error:
            self.counters["capacity_search_budget"] += 1
            return _no_capacity(result, str(error))
        if walk is None:
            self.counters["refused_no_capacity"] += 1
            return _no_capacity(
                result,
                "every CC route departing within "
                f"{self.settings.max_departure_delay_s:g} s enters a BS at its capacity",
            )
        path = prepared.layered.path_of_expanded(start, np.asarray(walk.nodes[1:-1], np.int64))
        delay_s = walk.depart_s - depart_s
        self.counters["capacity_rerouted" if delay_s == 0 else "capacity_held"] += 1
        answer = found_result(snapshot, prepared, result.algorithm, True, path, 0, False, "", began)
        return dataclasses.replace(
            answer,
            message=f"{answer.message}, capacity-aware (held {delay_s:g} s, "
            f"{walk.labels_expanded} labels)",
            departure_delay_s=delay_s,
            planning_time_s=result.planning_time_s + answer.planning_time_s,
        )

    def admit_batch(
        self,
        snapshot: RoutingSnapshot,
        results: Sequence[RouteResult],
        requests: Sequence[tuple[RouteResult, int, int] | None],
        depart_s: float,
        lock: AbstractContextManager,
    ) -> list[RouteResult]:
        """The answers of one batch (``requests[k]``: capacity-blind answer, start, goal; None:
        ``results[k]`` as it is), admitted and held in order, each under ``lock`` (N
        may change in between); admitted again from the first, their holds released, while an
        N dropped during the pass (at most ``MAX_ADMISSION_PASSES``: a batch can take a minute
        of wall time at load, and its answers are not sent before its end)."""
        with lock:
            drops = self.limit_drops
        passes = 0
        while True:
            passes += 1
            answers, holds = list(results), []
            for k, request in enumerate(requests):
                if request is not None:
                    with lock:
                        answers[k] = self.admit(snapshot, *request, depart_s)
                        holds.append(self.hold(snapshot, answers[k], depart_s))
            with lock:
                if self.limit_drops == drops or passes == MAX_ADMISSION_PASSES:
                    return answers
                drops = self.limit_drops
                self.release_holds(holds)
                self.counters["capacity_batch_readmitted"] += 1

    def _stays(
        self,
        snapshot,
        association,
        segment_ids: Sequence[int],
        depart_s: float,
        offset_m: float = 0.0,
    ) -> tuple[Stay, ...] | None:
        """The stays to book for a route driven from ``depart_s`` (the AV waits until then, or
        is on the road now), widened for the arrival error from then on; None: undrivable."""
        try:
            stays = route_stays(
                association, self.network, snapshot.esm_speeds_mps, segment_ids, depart_s, offset_m
            )
        except UndrivableRoute:
            self.counters["undrivable_booking"] += 1
            return None
        return self.settings.arrival.widened(stays, depart_s)

    def _stays_at(
        self, snapshot, gamma_mbps: float, segment_ids, depart_s: float, offset_m: float = 0.0
    ) -> tuple[Stay, ...] | None:
        """``_stays`` under the association of the map serving ``gamma_mbps`` (None: no map)."""
        try:
            prepared = _map_of(snapshot, gamma_mbps)
        except LookupError:
            return None
        return self._stays(
            snapshot, self.association(prepared.cell_map), segment_ids, depart_s, offset_m
        )

    # ------------------------------------------------------------------ bookings
    def hold(
        self, snapshot: RoutingSnapshot, result: RouteResult, depart_s: float
    ) -> Hashable | None:
        """Book an answer until a tracked goal claims it (or ``hold_s`` past its departure);
        the hold's key (None: nothing booked)."""
        if result.status is not RouteStatus.OK or not self.capacity_avs or not result.segment_ids:
            return None
        departure_s = depart_s + result.departure_delay_s
        stays = self._stays_at(snapshot, result.gamma_used_mbps, result.segment_ids, departure_s)
        if stays is None:
            return None
        key = ("hold", next(self._hold_serials))
        if not self._book(key, stays, departure_s + self.settings.hold_s):
            return None
        self._holds.setdefault(tuple(result.segment_ids), deque()).append(key)
        return key

    def release_holds(self, keys: Iterable[Hashable | None]) -> None:
        """Drop the holds of answers not sent (they are admitted again)."""
        gone = [key for key in keys if key is not None and self.bookings.release(key)]
        self._forget_holds(gone)

    def track(
        self,
        key: Hashable,
        snapshot: RoutingSnapshot,
        gamma_mbps: float,
        segment_ids: Sequence[int],
        offset_m: float,
        now_s: float,
        *,
        first: bool,
    ) -> None:
        """Book a tracked goal from its AV's position (start of ``segment_ids`` at ``offset_m``
        at ``now_s``); the ``first`` time, the hold of the same route departing closest to now
        is claimed instead (its times kept: the AV departed as held, its goal may arrive later).
        A booking that ended before its AV did (late past its booked arrival) is booked again
        from the AV's progress (``bookings_renewed``), not counted as a track without a hold."""
        if first:
            claimed = self._claim(tuple(segment_ids), now_s)
            self.counters["holds_claimed" if claimed is not None else "tracks_without_hold"] += 1
            if claimed is not None:  # the AV departs when its hold said (the goal may lag)
                self._book(key, claimed, claimed[-1].exit_s + self.settings.booking_ttl_s)
                return
        elif key not in self.bookings:
            self.counters["bookings_renewed"] += 1
        stays = self._stays_at(snapshot, gamma_mbps, segment_ids, now_s, offset_m)
        # kept until the planned arrival (progress may lag at high simulation rates) plus the
        # grace period; a silent AV's track ends on the router's progress timeout first
        expires_s = (stays[-1].exit_s if stays else now_s) + self.settings.booking_ttl_s
        if stays is not None and self._book(key, stays, expires_s):
            self._count_overruns(stays)

    def _count_overruns(self, stays: Sequence[Stay]) -> None:
        """A re-booked route (the AV's actual progress) that takes a BS above its limit is an
        overrun: counted, never refused (the AV is on the road)."""
        limits = self.limits()
        for stay in stays:
            limit = limits.get(stay.bs_id)
            if (
                limit is not None
                and self.bookings.peak(stay.bs_id, stay.entry_s, stay.exit_s) > limit
            ):
                self.counters["booking_overruns"] += 1

    def allows(
        self,
        key: Hashable,
        snapshot: RoutingSnapshot,
        gamma_mbps: float,
        segment_ids: Sequence[int],
        offset_m: float,
        now_s: float,
    ) -> bool:
        """Whether goal ``key``'s AV, at ``offset_m`` on the first of ``segment_ids`` now, may
        drive them under no full BS (its own booking aside)."""
        limits = self.limits()
        full = self.bookings.full(limits, key, self.settings.margin_s) if limits else {}
        if not full:
            return True
        stays = self._stays_at(snapshot, gamma_mbps, segment_ids, now_s, offset_m)
        return stays is None or all(allowed(full.get(s.bs_id), s.entry_s, s.exit_s) for s in stays)

    def release(self, key: Hashable) -> None:
        self.bookings.release(key)

    def _book(self, key: Hashable, stays: Sequence[Stay], expires_s: float) -> bool:
        try:
            self.bookings.book(key, stays, expires_s)
        except BookingRefused as error:
            self.counters[f"rejected_{error.reason}"] += 1
            return False
        return True

    def _claim(self, segment_ids: tuple[int, ...], now_s: float) -> tuple[Stay, ...] | None:
        """Release and return the hold of this route departing closest to ``now_s`` (several
        AVs may be held on one route, at different departures)."""
        keys = [k for k in self._holds.get(segment_ids, ()) if k in self.bookings]
        if not keys:
            self._holds.pop(segment_ids, None)
            return None

        def departure_gap_s(key: Hashable) -> float:
            stays = self.bookings.stays(key)
            return abs(stays[0].entry_s - now_s) if stays else math.inf

        key = min(keys, key=departure_gap_s)
        stays = self.bookings.stays(key)
        self.bookings.release(key)
        keys.remove(key)
        if keys:
            self._holds[segment_ids] = deque(keys)
        else:
            del self._holds[segment_ids]
        return stays

    def _forget_holds(self, gone: Sequence[Hashable]) -> None:
        if any(_is_hold(k) for k in gone):
            for route_key in [
                r for r, keys in self._holds.items() if not any(k in self.bookings for k in keys)
            ]:
                del self._holds[route_key]

    def status(self, horizon_s: float = 600.0) -> dict[int, tuple[int, int, int, float]]:
        """BS -> (limit, booked now, peak booked over the next ``horizon_s``, booked entries per
        minute over it: what F_m limits)."""
        now_s = self.bookings.now_s if math.isfinite(self.bookings.now_s) else 0.0
        return {
            bs: (
                limit,
                self.bookings.occupancy(bs, now_s),
                self.bookings.peak(bs, now_s, now_s + horizon_s),
                60.0 * self.bookings.entries(bs, now_s, now_s + horizon_s) / horizon_s,
            )
            for bs, limit in sorted(self.limits().items())
        }


def _is_hold(key: Hashable) -> bool:
    return isinstance(key, tuple) and len(key) == 2 and key[0] == "hold"


def _map_of(snapshot: RoutingSnapshot, gamma_mbps: float) -> MapRouting:
    for prepared in snapshot.maps:
        if abs(prepared.gamma_mbps - gamma_mbps) <= GAMMA_TOLERANCE_MBPS:
            return prepared
    for prepared in snapshot.maps:  # a tracked goal's gamma: the smallest map serving it
        if prepared.gamma_mbps >= gamma_mbps - GAMMA_TOLERANCE_MBPS:
            return prepared
    raise LookupError(f"no cell map serves gamma {gamma_mbps:g} Mbit/s")


def _no_capacity(result: RouteResult, message: str) -> RouteResult:
    return RouteResult(
        RouteStatus.NO_CAPACITY,
        message,
        result.algorithm,
        gamma_used_mbps=result.gamma_used_mbps,
        planning_time_s=result.planning_time_s,
        cell_map_revision=result.cell_map_revision,
        esm_revision=result.esm_revision,
    )
