"""The cells' ids, BS ids and revisions of a serialized ccav_msgs/GammaCellMap, read from its CDR
in one compiled walk (``cell_index_from_cdr``), so that a receiver compares the revisions of
10^4-10^5 cells as arrays without touching a decoded cell object.

The walk follows the field order of GammaCellMap.msg, GammaCell.msg, SegmentCoverage.msg and
CoreNode.msg in little-endian XCDR1 (what rmw_fastrtps writes: alignment to the field's size,
counted from the payload after the 4-byte encapsulation; a sequence's elements are aligned only
when it has any), and jumps over each sequence by its length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.kernels import kernel

CDR_LE = b"\x00\x01"  # the encapsulation id of little-endian XCDR1
SEGMENT_COVERAGE_BYTES = 24  # segment_id, start_m, end_m
# CoreNode: neighbour_cell_id, 4 padding bytes, intersection_id, segment_id, offset_m, position
CORE_NODE_BYTES = 56


class MalformedCellMapCdr(ValueError):
    """Bytes that are not a little-endian XCDR1 GammaCellMap."""


@dataclass(frozen=True)
class CellIndex:
    """Per cell of the map, in its order: GammaCell.cell_id, bs_id and revision."""

    cell_ids: NDArray[np.int64]
    bs_ids: NDArray[np.int64]
    revisions: NDArray[np.uint64]
    map_revision: int


@kernel
def _aligned(at, size):
    """``at`` moved on to a multiple of ``size`` (a power of 2) counted from the payload."""
    return at + ((4 - at) & (size - 1))


@kernel
def _u32(data, at):
    """The little-endian uint32 at ``at``."""
    value = np.int64(0)
    for i in range(4):
        value |= np.int64(data[at + i]) << (8 * i)
    return value


@kernel
def _i32(data, at):
    """The little-endian int32 at ``at``."""
    value = _u32(data, at)
    return value - (np.int64(1) << 32) if value >= (np.int64(1) << 31) else value


@kernel
def _u64(data, at):
    """The little-endian uint64 at ``at``."""
    value = np.uint64(0)
    for i in range(8):
        value |= np.uint64(data[at + i]) << np.uint64(8 * i)
    return value


@kernel
def _walk_cells(data, ints, words):
    """Fills ``ints`` (n, 2: cell_id, bs_id) and ``words`` (n + 1: the map's revision, then
    each cell's) from the CDR ``data`` (uint8); returns the cell count, -1 when the bytes end
    early, -2 when there are more cells than ``ints`` holds."""
    size = len(data)
    at = 12  # encapsulation, header.stamp
    if at + 4 > size:
        return -1
    at += 4 + _u32(data, at)  # header.frame_id
    at = _aligned(at, 8)
    if at + 48 + 4 > size:
        return -1
    words[0] = _u64(data, at)  # revision
    at += 48  # revision, gamma_mbps, epsilon, bin_length_m, esm_revision, reports_used
    n_cells = _u32(data, at)
    at += 4
    if n_cells > len(ints):
        return -2
    for c in range(n_cells):
        at = _aligned(at, 4)
        if at + 8 > size:
            return -1
        ints[c, 0], ints[c, 1] = _i32(data, at), _i32(data, at + 4)
        at = _aligned(at + 8, 8) + 40  # bs_position, gamma_mbps, epsilon
        for element_bytes in (8, SEGMENT_COVERAGE_BYTES):  # intersection_ids, segments
            at = _aligned(at, 4)
            if at + 4 > size:
                return -1
            count = _u32(data, at)
            at += 4
            if count:
                at = _aligned(at, 8) + count * element_bytes
        at = _aligned(at, 4)
        if at + 4 > size:
            return -1
        count = _u32(data, at)  # core_nodes
        at += 4
        if count:  # each an int32, 8-aligned 8-byte fields after it: 56 bytes, the first 52
            # when its int32 ends 8-aligned
            at += count * CORE_NODE_BYTES - (4 if (at - 4) & 7 == 4 else 0)
        at = _aligned(at, 8) + 8  # covered_length_m
        if at + 8 > size:
            return -1
        words[c + 1] = _u64(data, at)
        at += 8
    return n_cells


def cell_index_from_cdr(raw: bytes, max_cells: int) -> CellIndex:
    """The CellIndex of serialized GammaCellMap ``raw``; raises MalformedCellMapCdr when it is
    not little-endian XCDR1, ends early or lists more than ``max_cells`` cells."""
    if raw[:2] != CDR_LE:
        raise MalformedCellMapCdr("not little-endian XCDR1")
    data = np.frombuffer(raw, np.uint8)
    ints = np.zeros((max_cells, 2), np.int64)
    words = np.zeros(max_cells + 1, np.uint64)
    n_cells = _walk_cells(data, ints, words)
    if n_cells == -1:
        raise MalformedCellMapCdr("the cells end before the message's last cell")
    if n_cells == -2:
        raise MalformedCellMapCdr(f"more than {max_cells} cells")
    return CellIndex(
        ints[:n_cells, 0].copy(),
        ints[:n_cells, 1].copy(),
        words[1 : n_cells + 1],
        int(words[0]),
    )
