"""The rate-map estimator: gamma-rate cells from AV rate reports alone (paper, section II-B).

Reports that name their segment are binned there; reports without one are map-matched to the
nearest segment and, when its reverse shares the same centre line (the grid generator's two-way
roads), counted for both directions, since reports carry no heading and the radio model depends on
position and speed only. SUMO networks draw each direction on its own side, so there the nearest
segment is the driving direction.

The estimator keeps, per speed class, per bin, per BS, G + 1 uint32 counters (G = number of gamma
levels): counts[..., k] = reports whose rate exceeds exactly the k lowest levels, so
P(rate > gamma_g) = sum_{k > g} counts[..., k] / sum_k counts[..., k]; bins with fewer than
``min_samples`` reports at the class are unknown, hence not covered. A report is counted at the
fastest class at or below its speed and a segment judged at the slowest class at or above its
ESM speed, its estimate capped by the class below (ccav_core.cells.speed_classes); a segment
faster than every class is not covered.
(uint32 counters wrap after 4.29e9 reports per bin, BS, class and level.)
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.sender_votes import SenderVotes
from ccav_core.cells.speed_classes import judged_class, report_class
from ccav_core.cells.types import (
    CellMap,
    RateMapError,
    check_gamma_epsilon,
)
from ccav_core.model.arrays import check_speeds, frozen
from ccav_core.model.cell_rule import DEFAULT_CELL_RULE, CellRule
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.trust.validation import MapBounds


class RateMapEstimator:
    """Estimates gamma-rate cells from AV rate reports alone (paper, section II-B).

    State: ``counts`` uint32 (S, n_bins, K, G + 1) for S speed classes and G gamma levels (see
    the module docstring), i.e. 4 S K (G + 1) bytes per bin (1008 B, 36.8 MB in all for the
    default scenario). Reports are binned at the fastest speed class at or below their speed;
    a segment's bins are judged at the slowest class at or above its ESM speed (none above the
    fastest class: not covered, ``segments_above_classes``), capped by the estimate at the class
    below, where the reports driven at the ESM speed count.

    Robustness to lying senders (docs/security.md; ccav_core.cells.sender_votes): reports that name
    their senders give each sender one vote per (speed class, bin, BS) and spend its token bucket
    (`sender_rate_per_s`, `sender_burst`); a bin's estimate leaves out its `trim_senders` lowest and
    its `trim_senders` highest votes (``trimmed_votes``). Breakdown point, for k = trim_senders and
    a bin with at least min_samples honest votes H: whatever up to k liars vote there, the estimate
    lies between P(H without its k highest votes) and P(H without its k lowest votes), so k liars
    cannot uncover a bin that the first shows covered, nor cover one that the second shows uncovered
    (docs/security.md states the false-coverage cost without liars). A bin with n < min_samples
    honest votes needs min_samples - n liars to be judged at all. Reports without senders (trusted
    bulk input) are counted as they come.
    """

    REJECTION_REASONS = (
        "malformed_batch",
        "invalid_bs",
        "invalid_value",
        "out_of_bounds",
        "invalid_segment",
        "invalid_offset",
        "off_network",
    )

    def __init__(
        self,
        network: RoadNetwork,
        bs_xy_m: ArrayLike,
        bin_length_m: float = 10.0,
        speed_classes_mps: ArrayLike = (10.0, 20.0, 30.0),
        gamma_levels_mbps: ArrayLike = (40.0, 55.0, 70.0),
        min_samples: int = 10,
        match_tolerance_m: float = 20.0,
        trim_senders: int = 0,
        sender_rate_per_s: float = np.inf,
        sender_burst: float = np.inf,
        cell_rule: str | CellRule = DEFAULT_CELL_RULE,
        handover_tolerance_m: float = 0.0,
    ) -> None:
        speeds = np.sort(np.asarray(speed_classes_mps, dtype=np.float64).ravel())
        gammas = np.sort(np.asarray(gamma_levels_mbps, dtype=np.float64).ravel())
        if (
            len(speeds) == 0
            or not (np.isfinite(speeds) & (speeds >= 0)).all()
            or (np.diff(speeds) <= 0).any()
        ):
            raise RateMapError("speed_classes_mps: must be distinct finite speeds >= 0")
        if (
            len(gammas) == 0
            or not (np.isfinite(gammas) & (gammas > 0)).all()
            or (np.diff(gammas) <= 0).any()
        ):
            raise RateMapError("gamma_levels_mbps: must be distinct finite rates > 0")
        if int(min_samples) != min_samples or min_samples < 1:
            raise RateMapError("min_samples: must be an integer >= 1")
        if not match_tolerance_m > 0:
            raise RateMapError("match_tolerance_m: must be > 0")
        if int(trim_senders) != trim_senders or trim_senders < 0:
            raise RateMapError("trim_senders: must be an integer >= 0")
        self.layout = BinLayout(network, bin_length_m)
        self._builder = CellBuilder(self.layout, bs_xy_m, cell_rule, handover_tolerance_m)
        self.speed_classes_mps = frozen(speeds)
        self.gamma_levels_mbps = frozen(gammas)
        self.min_samples = int(min_samples)
        self.match_tolerance_m = float(match_tolerance_m)
        self._bounds = MapBounds.of(network, self.match_tolerance_m)
        self.counts = np.zeros(
            (len(speeds), self.layout.n_bins, self._builder.n_bs, len(gammas) + 1), dtype=np.uint32
        )
        self.trim_senders = int(trim_senders)
        try:
            self.votes = SenderVotes(
                self.counts[..., 0].size,
                sender_rate_per_s,
                sender_burst,
                n_levels=self.counts.shape[-1],
            )
        except ValueError as error:
            raise RateMapError(str(error)) from None
        self.rejections: Counter[str] = Counter({reason: 0 for reason in self.REJECTION_REASONS})
        self.reports_accepted = 0
        self.revision = 0  # increases with every batch that adds data

    @property
    def network(self) -> RoadNetwork:
        return self.layout.network

    @property
    def bs_xy_m(self) -> NDArray[np.float64]:
        return self._builder.bs_xy_m

    @property
    def memory_bytes(self) -> int:
        """Bytes of estimator state (the counters)."""
        return int(self.counts.nbytes)

    @property
    def bytes_per_bin(self) -> int:
        return int(self.counts[:, 0].nbytes) if self.layout.n_bins else 0

    def segments_above_classes(self, esm_speeds_mps: ArrayLike) -> int:
        """How many segments the ESM drives faster than the fastest speed class (not covered:
        no class holds reports at their speed)."""
        speed = check_speeds(esm_speeds_mps, self.network.n_segments, RateMapError)
        return int(
            (judged_class(speed, self.speed_classes_mps) == len(self.speed_classes_mps)).sum()
        )

    def add_reports(
        self,
        bs_index: ArrayLike,
        x_m: ArrayLike,
        y_m: ArrayLike,
        speed_mps: ArrayLike,
        rate_mbps: ArrayLike,
        segment_id: ArrayLike | None = None,
        offset_m: ArrayLike | None = None,
        senders: Sequence[str] | None = None,
        now_s: float = 0.0,
    ) -> int:
        """Ingest a batch (1-D arrays of equal length); returns the number accepted.

        ``senders`` (one id per row) turns on the per-sender limits (class docstring), with the
        token buckets refilled up to ``now_s``.

        Rows with ``segment_id`` >= 0 and a finite ``offset_m`` are binned directly; the others
        (segment -1 / NaN offset, or no arrays given) are map-matched from (x_m, y_m) and credited
        also to a coincident reverse segment (reports carry no heading). Bad rows are counted
        in ``rejections`` by reason, never raised.
        """
        batch = self._batch_columns(bs_index, x_m, y_m, speed_mps, rate_mbps, segment_id, offset_m)
        if batch is None:
            return 0
        bs, x, y, speed, rate, segment, offset = batch
        n = len(bs)
        if senders is not None and len(senders) != n:
            self.rejections["malformed_batch"] += max(n, len(senders))
            return 0
        ok = self._valid_rows(bs, speed, rate, segment)
        direct, seg, offset = self._locate(ok, x, y, segment, offset)
        rows = np.flatnonzero(ok)
        if senders is not None:
            sender = self.votes.indices(senders)
            within = self.votes.within_rate(sender[rows], now_s)
            self._reject_senders("rate_limited", int((~within).sum()))
            rows = rows[within]
        all_rows, flat = self._counter_slots(rows, direct, seg, offset, bs, speed, rate)
        if senders is not None:  # one vote per sender per (speed class, bin, BS)
            first = self.votes.first_votes(sender[all_rows], flat)
            flat, voted = flat[first], np.unique(all_rows[first])
            self._reject_senders("duplicate_vote", len(rows) - len(voted))
            rows = voted
        np.add.at(self.counts.reshape(-1), flat, 1)
        self.reports_accepted += len(rows)
        self.revision += bool(len(rows))
        return len(rows)

    def _batch_columns(
        self,
        bs_index: ArrayLike,
        x_m: ArrayLike,
        y_m: ArrayLike,
        speed_mps: ArrayLike,
        rate_mbps: ArrayLike,
        segment_id: ArrayLike | None,
        offset_m: ArrayLike | None,
    ) -> tuple[NDArray[np.float64], ...] | None:
        """The batch as float columns (bs, x, y, speed, rate, segment, offset; segment -1 and
        offset NaN when not given), or None when it is malformed (counted)."""
        try:
            columns = [
                np.asarray(c, dtype=np.float64).ravel()
                for c in (bs_index, x_m, y_m, speed_mps, rate_mbps)
            ]
            n = len(columns[0])
            segment = (
                np.full(n, -1.0)
                if segment_id is None
                else np.asarray(segment_id, dtype=np.float64).ravel()
            )
            offset = (
                np.full(n, np.nan)
                if offset_m is None
                else np.asarray(offset_m, dtype=np.float64).ravel()
            )
        except (TypeError, ValueError):
            self.rejections["malformed_batch"] += _batch_length(bs_index)
            return None
        if any(len(c) != n for c in (*columns, segment, offset)):
            self.rejections["malformed_batch"] += max(len(c) for c in (*columns, segment, offset))
            return None
        return (*columns, segment, offset)

    def _valid_rows(
        self,
        bs: NDArray[np.float64],
        speed: NDArray[np.float64],
        rate: NDArray[np.float64],
        segment: NDArray[np.float64],
    ) -> NDArray[np.bool_]:
        """The rows with a known BS, usable speed and rate, and a valid segment (or none)."""
        net, k_bs = self.network, self._builder.n_bs
        ok = np.ones(len(bs), dtype=bool)
        for reason, bad in (
            ("invalid_bs", ~((bs >= 0) & (bs < k_bs) & (bs == np.floor(bs)))),
            (
                "invalid_value",
                ~(np.isfinite(speed) & (speed >= 0) & np.isfinite(rate) & (rate >= 0)),
            ),
            (
                "invalid_segment",
                ~((segment == np.floor(segment)) & (segment >= -1) & (segment < net.n_segments))
                & ~np.isnan(segment),
            ),
        ):
            self._reject(reason, bad, ok)
        return ok

    def _locate(
        self,
        ok: NDArray[np.bool_],
        x: NDArray[np.float64],
        y: NDArray[np.float64],
        segment: NDArray[np.float64],
        offset: NDArray[np.float64],
    ) -> tuple[NDArray[np.bool_], NDArray[np.int64], NDArray[np.float64]]:
        """(direct, segment, offset) of every row: the rows that name their segment at a valid
        offset, and the others map-matched from (x, y); rows out of bounds or off the network
        are dropped from ``ok``."""
        net, tolerance = self.network, self.match_tolerance_m
        direct = ok & (segment >= 0) & np.isfinite(offset)
        seg = np.where(direct, segment, 0).astype(np.int64)
        length = net.segment_length_m[seg]
        inside = (offset >= -tolerance) & (offset <= length + tolerance)
        self._reject("invalid_offset", direct & ~inside, ok)
        direct &= ok
        self._reject(
            "out_of_bounds", ~direct & ~self._bounds.contains(x, y), ok
        )  # before any geometry
        matched = np.flatnonzero(ok & ~direct)
        if len(matched):
            m_seg, m_off, _ = net.project(np.column_stack([x[matched], y[matched]]), tolerance)
            off_network = np.zeros(len(ok), dtype=bool)
            off_network[matched[m_seg < 0]] = True
            self._reject("off_network", off_network, ok)
            seg[matched] = m_seg.clip(0)
            offset = offset.copy()  # never write into the caller's array
            offset[matched] = m_off
        return direct, seg, offset

    def _counter_slots(
        self,
        rows: NDArray[np.int64],
        direct: NDArray[np.bool_],
        seg: NDArray[np.int64],
        offset: NDArray[np.float64],
        bs: NDArray[np.float64],
        speed: NDArray[np.float64],
        rate: NDArray[np.float64],
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(row, flat counter index) of every count the accepted ``rows`` add: map-matched rows
        also count for a reverse segment on the same centre line (reports carry no heading)."""
        net = self.network
        twin = rows[~direct[rows] & net.coincides_with_reverse[seg[rows]]]
        all_rows = np.concatenate([rows, twin])
        all_seg = np.concatenate([seg[rows], net.segment_reverse[seg[twin]]])
        all_off = np.concatenate([offset[rows], net.segment_length_m[seg[twin]] - offset[twin]])
        bins = self.layout.bin_index(all_seg, all_off)
        level = np.searchsorted(
            self.gamma_levels_mbps, rate[all_rows], side="left"
        )  # levels below rate
        shape = self.counts.shape
        flat = (
            (report_class(speed[all_rows], self.speed_classes_mps) * shape[1] + bins) * shape[2]
            + bs[all_rows].astype(np.int64)
        ) * shape[3] + level
        return all_rows, flat

    def forget_senders(self, senders: Sequence[str]) -> int:
        """Take back every vote ``senders`` gave (e.g. AVs whose keys were revoked): the counts
        are then those of the same reports without theirs. Returns the votes taken back."""
        slots = self.votes.forget(senders)
        if len(slots):
            np.subtract.at(self.counts.reshape(-1), slots, np.uint32(1))
            self.revision += 1
        return len(slots)

    def _reject_senders(self, reason: str, count: int) -> None:
        """Sender-limit rejections (rate_limited, duplicate_vote): counted once they occur."""
        if count:
            self.rejections[reason] += count

    def _reject(self, reason: str, bad: NDArray[np.bool_], ok: NDArray[np.bool_]) -> None:
        """Count the still-accepted rows that are ``bad`` under ``reason`` and drop them from ``ok``."""
        bad = bad & ok
        self.rejections[reason] += int(bad.sum())
        ok &= ~bad

    def _esm_counts(
        self, esm_speeds_mps: ArrayLike
    ) -> tuple[NDArray[np.uint32], NDArray[np.uint32]]:
        """(n_bins, K, G + 1) counters at the class each bin's segment is judged at (zero above
        the fastest class) and at the class its ESM speed's reports are counted at."""
        speed = check_speeds(esm_speeds_mps, self.network.n_segments, RateMapError)
        n_classes, bins = len(self.speed_classes_mps), np.arange(self.layout.n_bins)
        judged = judged_class(speed, self.speed_classes_mps)[self.layout.bin_segment]
        above = self.counts[np.minimum(judged, n_classes - 1), bins]
        above[judged == n_classes] = 0  # faster than every class: no reports at its speed
        reported = report_class(speed, self.speed_classes_mps)[self.layout.bin_segment]
        return above, self.counts[reported, bins]

    def sample_counts(self, esm_speeds_mps: ArrayLike) -> NDArray[np.int64]:
        """(n_bins, K) reports behind each bin's estimate: the fewer of its two classes'."""
        above, below = self._esm_counts(esm_speeds_mps)
        return np.minimum(_sum_levels(above, 0), _sum_levels(below, 0))

    def coverage_estimate(
        self, gamma_mbps: float, esm_speeds_mps: ArrayLike
    ) -> NDArray[np.float64]:
        """(n_bins, K) estimated P(rate > gamma) at the ESM speed: the lower of the estimates at
        the class judged and the class below (``speed_classes``); NaN where a bin is unknown at
        either (< min_samples)."""
        level = self._level(gamma_mbps)
        return np.minimum(
            *(self._class_estimate(counts, level) for counts in self._esm_counts(esm_speeds_mps))
        )

    def _class_estimate(self, counts: NDArray[np.uint32], level: int) -> NDArray[np.float64]:
        """(n_bins, K) P(rate > gamma level) from one class's counters; NaN where unknown."""
        total, above = _sum_levels(counts, 0), _sum_levels(counts, level + 1)
        kept, above = trimmed_votes(total, above, self.trim_senders)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where((total >= self.min_samples) & (kept > 0), above / kept, np.nan)

    def covered_bins(
        self, gamma_mbps: float, epsilon: float, esm_speeds_mps: ArrayLike
    ) -> NDArray[np.bool_]:
        """(n_bins, K) covered mask the cells are built from (unknown bins are not covered)."""
        check_gamma_epsilon(gamma_mbps, epsilon)
        with np.errstate(invalid="ignore"):
            return self.coverage_estimate(gamma_mbps, esm_speeds_mps) >= 1.0 - epsilon

    def cells(
        self, gamma_mbps: float, epsilon: float, esm_speeds_mps: ArrayLike, esm_revision: int = 0
    ) -> CellMap:
        """Estimated gamma-rate cells; ``revision`` is the estimator's data revision."""
        covered = self.covered_bins(gamma_mbps, epsilon, esm_speeds_mps)
        return self._builder.build(covered, gamma_mbps, epsilon, self.revision, esm_revision)

    def _level(self, gamma_mbps: float) -> int:
        match = np.flatnonzero(np.isclose(self.gamma_levels_mbps, gamma_mbps, rtol=0, atol=1e-9))
        if len(match) != 1:
            raise RateMapError(
                f"gamma_mbps: {gamma_mbps} is not one of the gamma levels "
                f"{self.gamma_levels_mbps.tolist()}"
            )
        return int(match[0])

    # ------------------------------------------------------------------ checkpoints
    def state(self) -> dict[str, NDArray]:
        """The whole estimator state as arrays (for ccav_core.checkpoint), with the configuration
        it belongs to (speed classes, gamma levels, BSs, bins), which `restore` checks."""
        return {
            "counts": self.counts,
            "reports_accepted": np.int64(self.reports_accepted),
            "revision": np.int64(self.revision),
            "rejection_reasons": np.array(list(self.rejections), dtype=np.str_),
            "rejection_counts": np.array(list(self.rejections.values()), dtype=np.int64),
            "speed_classes_mps": self.speed_classes_mps,
            "gamma_levels_mbps": self.gamma_levels_mbps,
            "bs_xy_m": self.bs_xy_m,
            "bin_segment": self.layout.bin_segment,
            **{f"votes_{name}": value for name, value in self.votes.state().items()},
        }

    def restore(self, state: dict[str, NDArray]) -> None:
        """Replace the state by one `state()` returned, all or nothing; `RateMapError` (and no
        change) when it is incomplete or belongs to another configuration."""
        mine = self.state()
        if set(state) != set(mine):
            raise RateMapError(f"state: fields {sorted(set(state) ^ set(mine))} missing or unknown")
        for name in ("speed_classes_mps", "gamma_levels_mbps", "bs_xy_m", "bin_segment"):
            if not np.array_equal(state[name], mine[name]):
                raise RateMapError(
                    f"state: {name} differs from this estimator's (another scenario)"
                )
        counts = state["counts"]
        reasons, rejected = state["rejection_reasons"], state["rejection_counts"]
        if (
            counts.shape != self.counts.shape
            or counts.dtype != self.counts.dtype
            or reasons.shape != rejected.shape
            or (rejected < 0).any()
            or int(state["reports_accepted"]) < 0
            or int(state["revision"]) < 0
        ):
            raise RateMapError("state: counters of the wrong shape, type or sign")
        try:  # the sender votes last: they raise before changing anything
            self.votes.restore(
                {
                    name.removeprefix("votes_"): value
                    for name, value in state.items()
                    if name.startswith("votes_")
                }
            )
        except ValueError as error:
            raise RateMapError(f"state: {error}") from None
        self.counts = counts.copy()
        self.reports_accepted = int(state["reports_accepted"])
        self.revision = int(state["revision"])
        self.rejections = Counter({reason: 0 for reason in self.REJECTION_REASONS})
        self.rejections.update(dict(zip(reasons.tolist(), rejected.tolist(), strict=True)))


def trimmed_votes(
    total: NDArray[np.int64], above: NDArray[np.int64], k: int
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(kept, above gamma among them) once a bin's k lowest and then k highest votes are left
    out (a symmetric trimmed estimate: k liars can neither lower nor raise it past the honest
    votes' own estimates with their k highest or k lowest votes left out)."""
    if not k:
        return total, above
    below = total - above
    low = np.minimum(total, k)  # the k lowest: below gamma first
    above = above - np.maximum(low - below, 0)
    high = np.minimum(total - low, k)  # then the k highest: above gamma first
    return total - low - high, above - np.minimum(high, above)


def _sum_levels(counts: NDArray[np.uint32], first: int) -> NDArray[np.int64]:
    """sum_{k >= first} counts[..., k], level by level (numpy reductions over a short last axis
    are several times slower)."""
    total = np.zeros(counts.shape[:-1], dtype=np.int64)
    for k in range(first, counts.shape[-1]):
        total += counts[..., k]
    return total


def _batch_length(column: object) -> int:
    try:
        return len(column)  # type: ignore[arg-type]
    except TypeError:
        return 1
