"""The chunked sequence and the bulk comparison of tuples the per-cell state is updated with."""

import platform

import pytest

from ccav_core import chunked
from ccav_core.chunked import Chunked, changed_items


def test_chunked_replaced_copies_only_the_changed_chunks(monkeypatch):
    monkeypatch.setattr(chunked, "CHUNK_BITS", 2)  # chunks of 4 items
    items = [object() for _ in range(10)]
    seq = Chunked(items)
    assert (
        len(seq) == 10
        and list(seq) == items
        and seq[-1] is items[9]
        and seq[2:4] == (items[2], items[3])
    )
    with pytest.raises(IndexError):
        seq[10]
    new = object()
    copy = seq.replaced({5: new})
    assert list(copy) == items[:5] + [new] + items[6:] and list(seq) == items  # seq unchanged
    shared = [a is b for a, b in zip(seq._chunks, copy._chunks)]
    assert shared == [True, False, True]
    with pytest.raises(IndexError):
        seq.replaced({10: new})


def test_changed_items_compares_by_value_and_reads_cpython_tuples():
    old = tuple(frozenset({i}) for i in range(600))
    new = list(old)
    new[3] = frozenset({3})  # another object, equal: unchanged
    new[7] = frozenset({-7})
    new[599] = frozenset()
    assert changed_items(old, tuple(new)) == [7, 599]
    assert changed_items(old, old) == []
    assert (platform.python_implementation() == "CPython") == chunked._TUPLE_ADDRESSES
