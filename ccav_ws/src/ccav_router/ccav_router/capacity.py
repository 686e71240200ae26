"""The router's capacity-aware admission: the ROS side of ccav_core.capacity.planner.

Takes each BS's N from its verified /ccav/bs_<id>/cell_control (max_controllable_avs), the
simulated time from the fleet's signed /ccav/sim_clock (the system clock when nobody publishes
one; /clock, which cannot be signed, is not read), books every tracked
route from its AV's progress (re-booked when the AV enters a new segment or is re-routed,
released at its end) and every capacity-aware answer until a tracked goal claims it, and
answers two_layer requests capacity-aware unless the request asks ``capacity_blind`` or the
node's ``capacity_aware`` is false. Counters (refusals, held and detoured answers, bookings
refused by reason) and per-BS bookings (`capacity_bs_<id>`: limit / booked now / peak over the
next 10 min / booked entries per minute over them) go to /diagnostics.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Hashable, Sequence

from rclpy.node import Node

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.bookings import BookingLimits, BookingRefused
from ccav_core.capacity.planner import CapacityPlanner, CapacitySettings
from ccav_core.routing.facade import RouteResult, RoutingSnapshot
from ccav_msgs.msg import CellControl, SimClock
from ccav_ros.conversions import verified_cell_control
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.message_signing import stamp_ns
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS
from ccav_ros.security import Security

ADVANCE_PERIOD_S = 1.0  # expiry sweeps at most this often (simulated time)


class RouterCapacity:
    """Bookings and capacities of one router; thread-safe (one lock)."""

    def __init__(
        self, node: Node, security: Security, diagnostics: DiagnosticCounters, callback_group
    ) -> None:
        self._node, self._security, self._diagnostics = node, security, diagnostics
        self.enabled = declare(node, "capacity_aware")
        settings = CapacitySettings(
            capacity_fraction=declare(node, "capacity_fraction"),
            max_departure_delay_s=declare(node, "max_departure_delay_s"),
            departure_step_s=declare(node, "departure_step_s"),
            max_labels=declare(node, "capacity_max_labels"),
            hold_s=declare(node, "booking_hold_s"),
            booking_ttl_s=declare(node, "booking_ttl_s"),
            margin_s=declare(node, "booking_margin_s"),
            arrival=ArrivalMargin(
                early_per_s=declare(node, "booking_early_per_s"),
                late_per_s=declare(node, "booking_late_per_s"),
            ),
        )
        limits = BookingLimits(max_bookings=declare(node, "max_bookings"))
        self.planner = CapacityPlanner(node.scenario.network, settings, limits)
        self._n_bs = len(node.scenario.bs_xy_m)
        self._lock = threading.Lock()
        self._clock_s: float | None = None
        self._advanced_s = -math.inf
        self._booked_index: dict[Hashable, int] = {}
        for bs_id in range(self._n_bs):
            security.subscribe(
                CellControl,
                f"bs_{bs_id}/cell_control",
                lambda message, topic_bs=bs_id: self._on_control(message, topic_bs),
                MAP_QOS,
                bs_id=bs_id,
                callback_group=callback_group,
            )
        security.subscribe(SimClock, "sim_clock", self._on_clock, 10, callback_group=callback_group)
        node.create_timer(1.0, self._publish_status, callback_group=callback_group)

    # ------------------------------------------------------------------ inputs
    def _on_control(self, message: CellControl, topic_bs_id: int) -> None:
        if not verified_cell_control(message, topic_bs_id, self._n_bs, self._diagnostics):
            return
        if message.lanes == 0:  # a controller without its road yet: no capacity known
            self._diagnostics.increment("capacity_controls_without_road")
            return
        with self._lock:
            self.planner.set_capacity(message.bs_id, message.max_controllable_avs)
            self._sync_counters()

    def _on_clock(self, message: SimClock) -> None:
        now_s = stamp_ns(message.clock) / 1e9
        with self._lock:
            if self._clock_s is not None and now_s < self._clock_s:
                self._diagnostics.increment("rejected_clock_back")
                self._node.get_logger().warn(
                    f"the simulated clock went back {self._clock_s - now_s:.3f} s: kept "
                    f"{self._clock_s:.3f}",
                    throttle_duration_sec=5.0,
                )
                return
            self._clock_s = now_s
            if now_s - self._advanced_s >= ADVANCE_PERIOD_S:
                self._advance(now_s)

    def now_s(self) -> float:
        """Simulated time (/ccav/sim_clock), else the system clock."""
        return self._clock_s if self._clock_s is not None else time.time()

    def _advance(self, now_s: float) -> None:
        try:
            for key in self.planner.advance(now_s):
                self._booked_index.pop(key, None)
        except BookingRefused as error:
            self._diagnostics.increment(f"rejected_{error.reason}")
        self._advanced_s = now_s

    # ------------------------------------------------------------------ answers
    def admit(
        self,
        snapshot: RoutingSnapshot,
        results: Sequence[RouteResult],
        starts: Sequence[int | None],
        goals: Sequence[int | None],
        capacity_blind: Sequence[bool],
    ) -> list[RouteResult]:
        """The capacity-aware answers, in order (CapacityPlanner.admit_batch)."""
        if not self.enabled:
            return list(results)
        requests = [
            (result, start, goal) if not blind and start is not None and goal is not None else None
            for result, start, goal, blind in zip(results, starts, goals, capacity_blind)
        ]
        answers = self.planner.admit_batch(snapshot, results, requests, self.now_s(), self._lock)
        with self._lock:
            self._sync_counters()
        return answers

    @property
    def active(self) -> bool:
        """Whether answers may change: on, and some BS's N is known."""
        return self.enabled and bool(self.planner.capacity_avs)

    # ------------------------------------------------------------------ bookings
    def track(
        self,
        key: Hashable,
        snapshot: RoutingSnapshot,
        gamma_mbps: float,
        segment_ids: Sequence[int],
        index: int,
        offset_m: float,
        stamp_s: float | None = None,
        rebook: bool = False,
        first: bool = False,
    ) -> None:
        """Book a tracked route from its AV's position (RS ``index`` of ``segment_ids``, at
        ``offset_m``): ``first`` (the goal's, claiming its hold), when the AV enters a new RS,
        or with ``rebook``."""
        with self._lock:
            if not (rebook or first) and self._booked_index.get(key) == index:
                return
            self._booked_index[key] = index
            now_s = self.now_s() if stamp_s is None else stamp_s
            self.planner.track(
                key, snapshot, gamma_mbps, segment_ids[index:], offset_m, now_s, first=first
            )
            self._sync_counters()

    def allows(
        self,
        key: Hashable,
        snapshot: RoutingSnapshot,
        gamma_mbps: float,
        segment_ids: Sequence[int],
        index: int,
        offset_m: float,
    ) -> bool:
        """Whether a tracked AV may take this route from its position now: under no full BS
        (its own booking aside); always when capacity-aware routing is off."""
        if not self.active:
            return True
        with self._lock:
            return self.planner.allows(
                key, snapshot, gamma_mbps, segment_ids[index:], offset_m, self.now_s()
            )

    def release(self, key: Hashable) -> None:
        with self._lock:
            self.planner.release(key)
            self._booked_index.pop(key, None)

    def _sync_counters(self) -> None:
        self._diagnostics.counts.update(  # the planner's counters, mirrored
            {
                name: value - self._diagnostics.counts[name]
                for name, value in self.planner.counters.items()
            }
        )

    def _publish_status(self) -> None:
        with self._lock:
            values = self._diagnostics.values
            values["bookings"] = str(len(self.planner.bookings))
            for bs_id, (limit, now, peak, per_min) in self.planner.status().items():
                values[f"capacity_bs_{bs_id}"] = f"{limit} / {now} / {peak} / {per_min:.2f}"
