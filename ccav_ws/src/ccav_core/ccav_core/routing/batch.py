"""Route batches as columns (the /ccav/get_routes form): N answers as one array per field.

Each scalar field of ``RouteResult`` is one array of N entries; each variable-length field (the
intersection, segment and cell sequences, the route polyline) is the concatenation of the N
answers' values plus N + 1 offsets from 0 (CSR): answer i's values are
``values[offsets[i]:offsets[i + 1]]``. Whole arrays cross a process boundary without one object
per answer, which is what makes a batch cheap to serialise. Inputs from a message are checked
(``InvalidBatch``) before use.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.result import RouteResult, RouteStatus, UncoveredStretch

MAX_OFFSET = 2**32 - 1  # offsets travel as uint32
_SEQUENCES = (  # the CSR fields
    "intersection_ids",
    "segment_ids",
    "cell_sequence",
    "bs_sequence",
    "uncovered_stretches",
)
STRETCH_DTYPE = np.dtype(  # an UncoveredStretch as one record
    [
        ("segment_id", np.int64),
        ("start_m", np.float64),
        ("end_m", np.float64),
        ("duration_s", np.float64),
    ]
)


class InvalidBatch(ValueError):
    """Columns that do not make a batch (inconsistent lengths or offsets)."""


def batch_size(lengths: Mapping[str, int], required: Sequence[str]) -> int:
    """N of a batch of request columns: every ``required`` column has N entries, every other one
    N or none (then each request takes the field's default). Raises InvalidBatch otherwise."""
    sizes = {lengths[name] for name in required}
    if len(sizes) != 1:
        raise InvalidBatch(
            "columns " + ", ".join(f"{n} ({lengths[n]})" for n in required) + " differ in length"
        )
    (count,) = sizes
    wrong = [f"{n} ({k})" for n, k in lengths.items() if k not in (0, count)]
    if wrong:
        raise InvalidBatch(f"columns {', '.join(wrong)}: neither {count} entries nor none")
    return count


def offsets_of(lengths: ArrayLike) -> NDArray[np.uint32]:
    """N + 1 CSR offsets from 0 for N value counts."""
    ends = np.cumsum(np.asarray(lengths, dtype=np.int64))
    if len(ends) and ends[-1] > MAX_OFFSET:
        raise InvalidBatch(f"{ends[-1]} values: more than uint32 offsets can index")
    return np.concatenate([[0], ends]).astype(np.uint32)


def split(values: NDArray, offsets: NDArray) -> list[NDArray]:
    """The N slices of a CSR column (views, no copies)."""
    return [values[a:b] for a, b in zip(offsets[:-1].tolist(), offsets[1:].tolist())]


def _check_offsets(name: str, values: NDArray, offsets: NDArray, count: int) -> None:
    if len(offsets) != count + 1 or (count >= 0 and len(offsets) and offsets[0] != 0):
        raise InvalidBatch(f"{name}_offsets: {len(offsets)} entries, expected {count + 1} from 0")
    if np.any(np.diff(offsets.astype(np.int64)) < 0) or offsets[-1] != len(values):
        raise InvalidBatch(f"{name}_offsets: not non-decreasing up to {len(values)} values")


@dataclass(frozen=True, eq=False)
class RouteColumns:
    """N route answers as columns (``RouteResult``'s fields; see the module docstring)."""

    status: NDArray[np.uint8]
    message: list[str]
    algorithm: list[str]
    intersection_ids: NDArray[np.int64]
    intersection_ids_offsets: NDArray[np.uint32]
    segment_ids: NDArray[np.int64]
    segment_ids_offsets: NDArray[np.uint32]
    trip_duration_s: NDArray[np.float64]
    length_m: NDArray[np.float64]
    covered_fraction: NDArray[np.float64]
    cell_sequence: NDArray[np.int32]
    cell_sequence_offsets: NDArray[np.uint32]
    bs_sequence: NDArray[np.int32]
    bs_sequence_offsets: NDArray[np.uint32]
    gamma_used_mbps: NDArray[np.float64]
    planning_time_s: NDArray[np.float64]
    top_layer_paths: NDArray[np.uint32]
    enumeration_truncated: NDArray[np.bool_]
    cell_map_revision: NDArray[np.uint64]
    esm_revision: NDArray[np.uint64]
    uncovered_s: NDArray[np.float64]
    departure_delay_s: NDArray[np.float64]
    uncovered_stretches: NDArray[np.void]  # STRETCH_DTYPE records
    uncovered_stretches_offsets: NDArray[np.uint32]

    def __post_init__(self) -> None:
        count = len(self.status)
        for name in (f.name for f in fields(self)):
            if name in _SEQUENCES:
                _check_offsets(name, getattr(self, name), getattr(self, f"{name}_offsets"), count)
            elif not name.endswith("_offsets") and len(getattr(self, name)) != count:
                raise InvalidBatch(f"{name}: {len(getattr(self, name))} entries, expected {count}")

    def __len__(self) -> int:
        return len(self.status)

    def results(self) -> list[RouteResult]:
        """The N answers as RouteResults (raises ValueError on an unknown status code)."""
        sequences = [
            split(self.intersection_ids, self.intersection_ids_offsets),
            split(self.segment_ids, self.segment_ids_offsets),
            split(self.cell_sequence, self.cell_sequence_offsets),
            split(self.bs_sequence, self.bs_sequence_offsets),
            split(self.uncovered_stretches, self.uncovered_stretches_offsets),
        ]
        columns = zip(
            self.status.tolist(),
            self.message,
            self.algorithm,
            *sequences,
            self.trip_duration_s.tolist(),
            self.length_m.tolist(),
            self.covered_fraction.tolist(),
            self.gamma_used_mbps.tolist(),
            self.planning_time_s.tolist(),
            self.top_layer_paths.tolist(),
            self.enumeration_truncated.tolist(),
            self.cell_map_revision.tolist(),
            self.esm_revision.tolist(),
            self.uncovered_s.tolist(),
            self.departure_delay_s.tolist(),
        )
        return [
            RouteResult(
                status=RouteStatus(row[0]),
                message=row[1],
                algorithm=row[2],
                intersection_ids=tuple(row[3].tolist()),
                segment_ids=tuple(row[4].tolist()),
                cell_sequence=tuple(row[5].tolist()),
                bs_sequence=tuple(row[6].tolist()),
                uncovered_stretches=tuple(UncoveredStretch(*r) for r in row[7].tolist()),
                **dict(zip(_SCALARS, row[8:])),
            )
            for row in columns
        ]


def merged(parts: Sequence[tuple[ArrayLike, RouteColumns]], count: int) -> RouteColumns:
    """The ``count`` answers held by ``parts`` as one RouteColumns: part (positions, columns)
    holds answer ``positions[i]`` as its i-th (every position in exactly one part)."""
    parts = [(np.asarray(p, np.int64), c) for p, c in parts] or [
        (np.zeros(0, np.int64), columns_of([]))
    ]
    positions = np.concatenate([p for p, _ in parts])
    if len(positions) != count or len(np.unique(positions)) != count:
        raise InvalidBatch(f"parts hold {len(positions)} answers, not each of {count} once")
    source = np.empty(count, np.int64)  # answer i is entry source[i] of the parts joined
    source[positions] = np.arange(count)
    columns = [c for _, c in parts]
    values: dict[str, object] = {}
    for name in (f.name for f in fields(RouteColumns)):
        joined = [getattr(c, name) for c in columns]
        if name in ("message", "algorithm"):
            flat = [v for strings in joined for v in strings]
            values[name] = [flat[i] for i in source.tolist()]
        elif name in _SEQUENCES:
            lengths = np.concatenate(
                [np.diff(getattr(c, f"{name}_offsets").astype(np.int64)) for c in columns]
            )
            firsts = (np.cumsum(lengths) - lengths)[source]
            offsets = offsets_of(lengths[source])
            gather = np.repeat(firsts - offsets[:-1], lengths[source]) + np.arange(offsets[-1])
            values[name] = np.concatenate(joined)[gather]
            values[f"{name}_offsets"] = offsets
        elif not name.endswith("_offsets"):
            values[name] = np.concatenate(joined)[source]
    return RouteColumns(**values)


_SCALARS = (  # RouteResult's scalar fields, in the order RouteColumns.results zips them
    "trip_duration_s",
    "length_m",
    "covered_fraction",
    "gamma_used_mbps",
    "planning_time_s",
    "top_layer_paths",
    "enumeration_truncated",
    "cell_map_revision",
    "esm_revision",
    "uncovered_s",
    "departure_delay_s",
)


def columns_of(results: Sequence[RouteResult]) -> RouteColumns:
    """N RouteResults as columns (the inverse of ``RouteColumns.results``)."""

    def concatenated(name: str, dtype) -> tuple[NDArray, NDArray[np.uint32]]:
        sequences = [getattr(r, name) for r in results]
        lengths = np.fromiter(map(len, sequences), np.int64, len(sequences))
        flat = [v for sequence in sequences for v in sequence]
        if dtype is STRETCH_DTYPE:
            flat = [(s.segment_id, s.start_m, s.end_m, s.duration_s) for s in flat]
        return np.array(flat, dtype).reshape(len(flat)), offsets_of(lengths)

    def column(name: str, dtype) -> NDArray:
        return np.fromiter((getattr(r, name) for r in results), dtype, len(results))

    intersections, intersection_offsets = concatenated("intersection_ids", np.int64)
    segments, segment_offsets = concatenated("segment_ids", np.int64)
    cells, cell_offsets = concatenated("cell_sequence", np.int32)
    bss, bs_offsets = concatenated("bs_sequence", np.int32)
    stretches, stretch_offsets = concatenated("uncovered_stretches", STRETCH_DTYPE)
    return RouteColumns(
        status=np.fromiter((r.status.value for r in results), np.uint8, len(results)),
        message=[r.message for r in results],
        algorithm=[r.algorithm for r in results],
        intersection_ids=intersections,
        intersection_ids_offsets=intersection_offsets,
        segment_ids=segments,
        segment_ids_offsets=segment_offsets,
        trip_duration_s=column("trip_duration_s", np.float64),
        length_m=column("length_m", np.float64),
        covered_fraction=column("covered_fraction", np.float64),
        cell_sequence=cells,
        cell_sequence_offsets=cell_offsets,
        bs_sequence=bss,
        bs_sequence_offsets=bs_offsets,
        gamma_used_mbps=column("gamma_used_mbps", np.float64),
        planning_time_s=column("planning_time_s", np.float64),
        top_layer_paths=column("top_layer_paths", np.uint32),
        enumeration_truncated=column("enumeration_truncated", np.bool_),
        cell_map_revision=column("cell_map_revision", np.uint64),
        esm_revision=column("esm_revision", np.uint64),
        uncovered_s=column("uncovered_s", np.float64),
        departure_delay_s=column("departure_delay_s", np.float64),
        uncovered_stretches=stretches,
        uncovered_stretches_offsets=stretch_offsets,
    )


@dataclass(frozen=True, eq=False)
class SegmentShapes:
    """Every RS's shape after its first point as one CSR table, so a batch's route polylines
    are one gather: a route's polyline is its first RI, then each segment's shape after its
    first point (empty when there is no route)."""

    points_m: NDArray[np.float64]  # (k, 2)
    offsets: NDArray[np.int64]  # n_segments + 1
    intersection_xy_m: NDArray[np.float64]

    @classmethod
    def of(cls, network: RoadNetwork) -> SegmentShapes:
        """From the network's shape CSR (every segment's polyline has at least two points)."""
        tails = np.ones(len(network.shape_xy_m), dtype=bool)
        tails[network.shape_offsets[:-1]] = False
        return cls(
            np.asarray(network.shape_xy_m, dtype=np.float64)[tails],
            network.shape_offsets.astype(np.int64) - np.arange(network.n_segments + 1),
            np.asarray(network.intersection_xy_m, dtype=np.float64),
        )

    def polylines(self, columns: RouteColumns) -> tuple[NDArray[np.float64], NDArray[np.uint32]]:
        """The answers' polylines as one (k, 2) array and N + 1 offsets."""
        segments = columns.segment_ids
        tail_lengths = self.offsets[segments + 1] - self.offsets[segments]
        route_of_segment = np.repeat(
            np.arange(len(columns)), np.diff(columns.segment_ids_offsets.astype(np.int64))
        )
        has_start = np.diff(columns.intersection_ids_offsets.astype(np.int64)) > 0
        counts = has_start + np.bincount(
            route_of_segment, weights=tail_lengths, minlength=len(columns)
        ).astype(np.int64)
        offsets = offsets_of(counts)
        points = np.empty((int(offsets[-1]), 2))
        firsts = offsets[:-1][has_start].astype(np.int64)
        starts = columns.intersection_ids[columns.intersection_ids_offsets[:-1][has_start]]
        points[firsts] = self.intersection_xy_m[starts]
        tails = np.ones(len(points), dtype=bool)
        tails[firsts] = False
        ends = np.cumsum(tail_lengths)
        gather = np.arange(int(ends[-1]) if len(ends) else 0) + np.repeat(
            self.offsets[segments] - (ends - tail_lengths), tail_lengths
        )
        points[tails] = self.points_m[gather]
        return points, offsets
