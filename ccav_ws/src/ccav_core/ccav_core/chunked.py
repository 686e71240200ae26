"""``Chunked``, an immutable sequence whose copy with a few items replaced shares the rest,
and ``changed_items``, the positions where two equally long tuples differ, found without
touching the items that are the same objects: the containers the per-cell routing state and
the cell maps are updated in at the cost of the changed cells, not of the cell count.
"""

from __future__ import annotations

import ctypes
import itertools
import operator
import platform
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

T = TypeVar("T")
CHUNK_BITS = 8  # Chunked: 2**CHUNK_BITS items per chunk


class Chunked(Sequence[T], Generic[T]):
    """An immutable sequence stored as a tuple of chunks of 2**CHUNK_BITS items. ``replaced``
    copies only the chunks it changes and shares the others, so updating a few of 10^4-10^5
    per-cell objects costs those chunks: a tuple copy would write every item's reference
    count (a cache miss per cell object)."""

    __slots__ = ("_chunks", "_length")

    def __init__(self, items: Iterable[T] = ()):
        items = tuple(items)
        size = 1 << CHUNK_BITS
        self._chunks = tuple(items[i : i + size] for i in range(0, len(items), size))
        self._length = len(items)

    def __len__(self) -> int:
        return self._length

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self)[index]
        index = operator.index(index)
        if index < 0:
            index += self._length
        if not 0 <= index < self._length:
            raise IndexError("Chunked index out of range")
        return self._chunks[index >> CHUNK_BITS][index & ((1 << CHUNK_BITS) - 1)]

    def __iter__(self) -> Iterator[T]:
        return itertools.chain.from_iterable(self._chunks)

    def __repr__(self) -> str:
        return f"Chunked(<{self._length} items>)"

    def replaced(self, items: Mapping[int, T]) -> Chunked[T]:
        """A copy with ``items[i]`` at position i (0 <= i < len), sharing untouched chunks."""
        chunks = list(self._chunks)
        edited: dict[int, list] = {}
        for index, item in items.items():
            if not 0 <= index < self._length:
                raise IndexError("Chunked index out of range")
            chunk = index >> CHUNK_BITS
            if chunk not in edited:
                edited[chunk] = list(chunks[chunk])
            edited[chunk][index & ((1 << CHUNK_BITS) - 1)] = item
        for chunk, values in edited.items():
            chunks[chunk] = tuple(values)
        copy = Chunked.__new__(Chunked)
        copy._chunks, copy._length = tuple(chunks), self._length
        return copy


def _tuple_addresses(items: tuple) -> NDArray[np.uintp]:
    """The items' addresses (CPython's ``id``), read from the tuple's own item array: no item
    is touched (iterating writes each item's reference count)."""
    array = (ctypes.c_size_t * len(items)).from_address(id(items) + tuple.__basicsize__)
    return np.ctypeslib.as_array(array) if len(items) else np.zeros(0, np.uintp)


def _reads_tuple_addresses() -> bool:
    """Whether ``_tuple_addresses`` reads this interpreter's tuples right (CPython layout)."""
    if platform.python_implementation() != "CPython":
        return False
    probe = tuple(object() for _ in range(3))
    return _tuple_addresses(probe).tolist() == [id(item) for item in probe]


_TUPLE_ADDRESSES = _reads_tuple_addresses()


def changed_items(old: tuple, new: tuple) -> list[int]:
    """Positions where two tuples of equal length hold unequal items. Candidates are the
    positions holding different objects, found by comparing the tuples' item addresses in
    bulk (on CPython; elsewhere every position); only those items are compared by value."""
    if old is new:
        return []
    if _TUPLE_ADDRESSES:
        candidates = np.flatnonzero(_tuple_addresses(old) != _tuple_addresses(new)).tolist()
    else:
        candidates = range(len(new))
    return [i for i in candidates if old[i] is not new[i] and old[i] != new[i]]
