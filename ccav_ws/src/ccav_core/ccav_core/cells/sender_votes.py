"""Per-sender limits of the rate-map estimator: one vote per sender per estimator cell, and a
token-bucket rate limit per sender.

An estimator *cell* is one (speed class, bin, BS) counter group of ccav_core.cells.estimator. A
sender (an authenticated AV id) adds at most one report to each cell, whatever it sends, so
one AV cannot outvote the others however much it floods; its further reports there are
duplicate votes. With the estimator's `trim_senders = k`, this gives the breakdown points
stated in RateMapEstimator's docstring and tested in tests/test_security_core.py.

Each vote is kept with the level it counted at, so a sender's votes can be taken back
(`forget`: a revoked AV's reports leave the estimate). Memory: one int64 a vote, the key
(sender, cell, level) in sorted order (17.5 MB after the Manhattan survey), in two levels: a
large main array and a small recent one merged into it when it grows past a quarter of the
main one, so an insert costs O(batch log batch) plus an amortised linear merge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

MIN_RECENT = 1 << 16


class SenderVotes:
    """Sender ids -> indices; each sender's votes (cell and level); each sender's token bucket.
    A vote is a *slot* ``cell * n_levels + level``, as the estimator's flat counter index."""

    def __init__(
        self,
        n_cells: int,
        rate_per_s: float = math.inf,
        burst: float = math.inf,
        n_levels: int = 1,
    ) -> None:
        if not (rate_per_s > 0 and burst >= 1):
            raise ValueError("sender rate limit: rate_per_s must be > 0 and burst >= 1")
        if n_levels < 1:
            raise ValueError("sender votes: n_levels must be >= 1")
        self.n_cells = int(n_cells)
        self.n_levels = int(n_levels)
        self._slots = self.n_cells * self.n_levels  # per sender
        self.rate_per_s = float(rate_per_s)
        self.burst = float(burst)
        self._index: dict[str, int] = {}
        self._tokens = np.zeros(0)
        self._refilled_s = np.zeros(0)
        self._main = np.zeros(0, dtype=np.int64)
        self._recent = np.zeros(0, dtype=np.int64)

    @property
    def n_senders(self) -> int:
        return len(self._index)

    @property
    def senders(self) -> list[str]:
        return list(self._index)

    @property
    def pairs(self) -> int:
        return len(self._main) + len(self._recent)

    @property
    def memory_bytes(self) -> int:
        return int(
            self._main.nbytes + self._recent.nbytes + self._tokens.nbytes + self._refilled_s.nbytes
        )

    def state(self) -> dict[str, NDArray]:
        """Arrays that `restore` takes back (for the estimator's checkpoints)."""
        return {
            "senders": np.array(list(self._index), dtype=str),
            "tokens": self._tokens.copy(),
            "refilled_s": self._refilled_s.copy(),
            "ballots": _merge(self._main, self._recent),  # sender * slots + slot, sorted
        }

    def restore(self, state: dict[str, NDArray]) -> None:
        """Take back a `state()`; raises ValueError (nothing changed) when it does not fit."""
        senders, ballots = (
            [str(s) for s in state["senders"]],
            np.asarray(state["ballots"], dtype=np.int64),
        )
        tokens, refilled = (
            np.asarray(state[k], dtype=np.float64) for k in ("tokens", "refilled_s")
        )
        if (
            len(set(senders)) != len(senders)
            or tokens.shape != (len(senders),)
            or refilled.shape != tokens.shape
        ):
            raise ValueError("sender votes: senders, tokens and refill times must match one to one")
        if len(ballots) and (
            np.any(np.diff(ballots // self.n_levels) <= 0)
            or ballots[0] < 0
            or ballots[-1] >= len(senders) * self._slots
        ):
            raise ValueError(
                "sender votes: ballots must be sorted, one per sender and cell, of known senders"
                " and cells"
            )
        self._index = {s: i for i, s in enumerate(senders)}
        self._tokens, self._refilled_s, self._main, self._recent = (
            tokens,
            refilled,
            ballots,
            ballots[:0],
        )

    def indices(self, senders: Sequence[str]) -> NDArray[np.int64]:
        """Index of each sender (new senders get a full bucket)."""
        index = self._index
        for sender in sorted(set(senders) - index.keys()):
            index[sender] = len(index)
        result = np.fromiter(map(index.__getitem__, senders), dtype=np.int64, count=len(senders))
        grow = len(index) - len(self._tokens)
        if grow > 0:
            self._tokens = np.concatenate([self._tokens, np.full(grow, self.burst)])
            self._refilled_s = np.concatenate([self._refilled_s, np.full(grow, -math.inf)])
        return result

    def within_rate(self, sender: NDArray[np.int64], now_s: float) -> NDArray[np.bool_]:
        """Rows (in order) each sender's bucket admits at time `now_s`; spends their tokens."""
        if not math.isfinite(now_s):
            raise ValueError(f"now_s: must be finite, not {now_s}")
        if math.isinf(self.rate_per_s) and math.isinf(self.burst):
            return np.ones(len(sender), dtype=bool)
        ids, counts = np.unique(sender, return_counts=True)
        elapsed = np.maximum(now_s - self._refilled_s[ids], 0.0)
        tokens = np.minimum(
            self.burst,
            self._tokens[ids] + np.nan_to_num(elapsed * self.rate_per_s, posinf=self.burst),
        )
        allowed = np.minimum(np.floor(tokens), counts)
        self._tokens[ids] = tokens - allowed
        self._refilled_s[ids] = now_s
        return _first_of_each(sender, ids, allowed)

    def first_votes(self, sender: NDArray[np.int64], slot: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Entries that are their sender's first vote on their cell (``slot // n_levels``;
        earlier batches included); records them with their level."""
        pairs = sender * self.n_cells + slot // self.n_levels
        order = np.argsort(pairs, kind="stable")
        ordered = pairs[order]
        first = np.ones(len(pairs), dtype=bool)
        first[1:] = ordered[1:] != ordered[:-1]
        unique, first_row = ordered[first], order[first]
        new = ~(self._voted(self._main, unique) | self._voted(self._recent, unique))
        fresh = np.zeros(len(pairs), dtype=bool)
        fresh[first_row[new]] = True
        ballots = unique[new] * self.n_levels + slot[first_row[new]] % self.n_levels
        self._recent = _merge(self._recent, ballots)
        if len(self._recent) > max(MIN_RECENT, len(self._main) // 4):
            self._main, self._recent = _merge(self._main, self._recent), self._recent[:0]
        return fresh

    def forget(self, senders: Sequence[str]) -> NDArray[np.int64]:
        """Take back every vote of ``senders`` (unknown ones: none); returns their slots, one
        entry per vote, for the caller to uncount. Their token buckets stay."""
        known = sorted(self._index[s] for s in set(senders) if s in self._index)
        slots = []
        for index in known:
            low, high = index * self._slots, (index + 1) * self._slots
            for name in ("_main", "_recent"):
                ballots = getattr(self, name)
                a, b = np.searchsorted(ballots, [low, high])
                slots.append(ballots[a:b] - low)
                setattr(self, name, np.concatenate([ballots[:a], ballots[b:]]))
        return np.concatenate(slots) if slots else np.zeros(0, dtype=np.int64)

    def _voted(self, ballots: NDArray[np.int64], pairs: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Whether each (sender, cell) pair has a ballot in sorted ``ballots``."""
        if not len(ballots):
            return np.zeros(len(pairs), dtype=bool)
        position = np.searchsorted(ballots, pairs * self.n_levels).clip(max=len(ballots) - 1)
        return ballots[position] // self.n_levels == pairs


def _merge(a: NDArray[np.int64], b: NDArray[np.int64]) -> NDArray[np.int64]:
    """The sorted union of two sorted disjoint arrays (timsort merges the two runs in O(n))."""
    return np.sort(np.concatenate([a, b]), kind="stable")


def _first_of_each(
    values: NDArray[np.int64], ids: NDArray[np.int64], allowed: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """True for the first `allowed[i]` occurrences (in order) of each value ids[i]."""
    order = np.argsort(values, kind="stable")
    group = np.searchsorted(ids, values[order])
    start = np.searchsorted(values[order], ids)
    rank = np.arange(len(values)) - start[group]
    keep = np.zeros(len(values), dtype=bool)
    keep[order] = rank < allowed[group]
    return keep
