"""Estimator checkpoints: an exact round trip; torn, corrupt, foreign or old files are refused whole."""

from __future__ import annotations

import hashlib
import io
import json
import os
import pathlib

import numpy as np
import pytest

from ccav_core import checkpoint
from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.types import RateMapError
from ccav_core.checkpoint import CheckpointError
from ccav_core.model.roadnet import manhattan_grid

GRID = manhattan_grid(3, 4, 250.0, 100.0)
BS_XY_M = [[0.0, 0.0], [500.0, 300.0]]
ESM = np.full(GRID.n_segments, 10.0)
KIND = "ratemap_estimator"


def estimator_with_reports(seed: int = 0, n: int = 4000) -> RateMapEstimator:
    estimator = RateMapEstimator(
        GRID, BS_XY_M, 10.0, (10.0, 20.0, 30.0), (40.0, 55.0, 70.0), min_samples=3
    )
    rng = np.random.default_rng(seed)
    segment = rng.integers(0, GRID.n_segments, n)
    offset = rng.uniform(0, 1, n) * GRID.segment_length_m[segment]
    xy = GRID.point_at(segment, offset)
    rate = rng.uniform(30.0, 90.0, n)
    estimator.add_reports(
        rng.integers(0, 2, n), xy[:, 0], xy[:, 1], rng.choice([10.0, 20.0], n), rate
    )
    estimator.add_reports([5], [0.0], [0.0], [10.0], [60.0])  # one rejection (invalid_bs)
    return estimator


def test_round_trip_restores_the_estimator_exactly(tmp_path: pathlib.Path) -> None:
    original = estimator_with_reports()
    path = tmp_path / "state" / "ratemap.ckpt"
    checkpoint.save(path, KIND, original.state(), {"cell_map_revision": 7})
    arrays, metadata = checkpoint.load(path, KIND)
    restored = estimator_with_reports(seed=1, n=10)  # other data, to be replaced whole
    restored.restore(arrays)
    assert metadata == {"cell_map_revision": 7}
    np.testing.assert_array_equal(restored.counts, original.counts)
    assert (restored.reports_accepted, restored.revision) == (
        original.reports_accepted,
        original.revision,
    )
    assert restored.rejections == original.rejections and restored.rejections["invalid_bs"] == 1
    assert restored.cells(55.0, 0.05, ESM) == original.cells(55.0, 0.05, ESM)
    assert restored.cells(55.0, 0.05, ESM).cells  # not trivially empty
    assert [p.name for p in path.parent.iterdir()] == ["ratemap.ckpt"]  # no temporary left


def _rewrite_header(path: pathlib.Path, **changes) -> None:
    header_line, _, payload = path.read_bytes().partition(b"\n")
    header = {**json.loads(header_line), **changes}
    path.write_bytes(json.dumps(header).encode() + b"\n" + payload)


@pytest.mark.parametrize(
    "damage, reason",
    [
        (lambda p: p.write_bytes(p.read_bytes()[:-100]), "corrupt"),  # torn write
        (
            lambda p: p.write_bytes(p.read_bytes()[:-1] + bytes([p.read_bytes()[-1] ^ 1])),
            "checksum",
        ),
        (lambda p: p.write_bytes(b"\x00garbage" * 100), "corrupt"),
        (lambda p: p.write_bytes(b""), "corrupt"),
        (lambda p: _rewrite_header(p, version=checkpoint.FORMAT_VERSION + 1), "version"),
        (lambda p: _rewrite_header(p, kind="router"), "kind"),
        (lambda p: p.unlink(), "missing"),
    ],
)
def test_a_damaged_checkpoint_is_refused_with_its_reason(
    tmp_path: pathlib.Path, damage, reason
) -> None:
    path = tmp_path / "ratemap.ckpt"
    checkpoint.save(path, KIND, estimator_with_reports().state())
    damage(path)
    with pytest.raises(CheckpointError) as error:
        checkpoint.load(path, KIND)
    assert error.value.reason == reason


@pytest.mark.parametrize("payload", [b"PK\x03\x04 not really a zip", "pickle"])
def test_a_checksummed_payload_that_is_no_plain_npz_is_refused(
    tmp_path: pathlib.Path, payload
) -> None:
    """A correct checksum over a payload that is not an npz, or needs unpickling, loads nothing."""
    if payload == "pickle":
        buffer = io.BytesIO()
        np.savez(buffer, counts=np.array([{"a": 1}], dtype=object))
        payload = buffer.getvalue()
    path = tmp_path / "ratemap.ckpt"
    header = {
        "format": checkpoint.FORMAT,
        "version": checkpoint.FORMAT_VERSION,
        "kind": KIND,
        "payload_bytes": len(payload),
        "sha256": hashlib.sha256(payload).hexdigest(),
    }
    path.write_bytes(json.dumps(header).encode() + b"\n" + payload)
    with pytest.raises(CheckpointError) as error:
        checkpoint.load(path, KIND)
    assert error.value.reason == "corrupt"


def test_state_of_another_configuration_is_refused_and_nothing_changes() -> None:
    state = estimator_with_reports().state()
    other = RateMapEstimator(
        GRID, [[0.0, 0.0]], 10.0, (10.0, 20.0, 30.0), (40.0, 55.0, 70.0), min_samples=3
    )
    with pytest.raises(RateMapError, match="bs_xy_m"):
        other.restore(state)
    target = estimator_with_reports(seed=2, n=50)
    before = target.counts.copy()
    for broken in (
        {k: v for k, v in state.items() if k != "revision"},
        {**state, "counts": state["counts"][:, :-1]},
        {**state, "counts": state["counts"].astype(np.int64)},
        {**state, "reports_accepted": np.int64(-1)},
    ):
        with pytest.raises(RateMapError):
            target.restore(broken)
        np.testing.assert_array_equal(target.counts, before)
        assert target.reports_accepted == 50


def test_a_failed_write_keeps_the_previous_checkpoint(tmp_path: pathlib.Path, monkeypatch) -> None:
    path = tmp_path / "ratemap.ckpt"
    first = estimator_with_reports()
    checkpoint.save(path, KIND, first.state())

    def crash(*_args) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError):
        checkpoint.save(path, KIND, estimator_with_reports(seed=3).state())
    arrays, _ = checkpoint.load(path, KIND)
    np.testing.assert_array_equal(arrays["counts"], first.counts)
    assert [p.name for p in tmp_path.iterdir()] == ["ratemap.ckpt"]


def test_sender_votes_survive_a_checkpoint(tmp_path: pathlib.Path) -> None:
    """After a restart an AV that already voted on a bin cannot vote on it again."""

    def one_sender_report(estimator: RateMapEstimator) -> int:
        return estimator.add_reports(
            [0], [0.0], [50.0], [10.0], [60.0], senders=["av_0001"], now_s=1.0
        )

    original = RateMapEstimator(
        GRID,
        BS_XY_M,
        10.0,
        (10.0, 20.0, 30.0),
        (40.0, 55.0, 70.0),
        min_samples=3,
        sender_rate_per_s=10.0,
        sender_burst=100.0,
    )
    assert one_sender_report(original) == 1
    path = tmp_path / "ratemap.ckpt"
    checkpoint.save(path, KIND, original.state(), {})
    restored = RateMapEstimator(
        GRID,
        BS_XY_M,
        10.0,
        (10.0, 20.0, 30.0),
        (40.0, 55.0, 70.0),
        min_samples=3,
        sender_rate_per_s=10.0,
        sender_burst=100.0,
    )
    restored.restore(checkpoint.load(path, KIND)[0])
    assert one_sender_report(restored) == 0 and restored.rejections["duplicate_vote"] == 1
    np.testing.assert_array_equal(restored.counts, original.counts)


def test_a_signed_checkpoint_loads_only_with_a_genuine_signature(tmp_path) -> None:
    """With a verifier, a checkpoint another local process wrote (valid checksum, no or a
    foreign signature) or edited (metadata changed) is refused whole, reason ``signature``."""
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey

    from ccav_core.trust.key_files import TrustStore

    own, rogue = Ed25519PrivateKey.generate(), Ed25519PrivateKey.generate()
    trust = TrustStore({"ratemap": own.public_key().public_bytes_raw()})

    def verifier(data: bytes, signature: bytes) -> bool:
        return trust.verify("ratemap", data, signature)

    arrays, metadata = {"counts": np.arange(6)}, {"cell_map_revision": 4}
    path = tmp_path / "state.ckpt"
    checkpoint.save(path, KIND, arrays, metadata, own.sign)
    loaded, meta = checkpoint.load(path, KIND, verifier)
    np.testing.assert_array_equal(loaded["counts"], arrays["counts"])
    assert meta == metadata
    assert checkpoint.load(path, KIND)[1] == metadata  # readable without a verifier too

    def refused(path: pathlib.Path) -> str:
        with pytest.raises(CheckpointError) as error:
            checkpoint.load(path, KIND, verifier)
        return error.value.reason

    checkpoint.save(tmp_path / "unsigned.ckpt", KIND, arrays, metadata)
    checkpoint.save(tmp_path / "rogue.ckpt", KIND, arrays, metadata, rogue.sign)
    assert refused(tmp_path / "unsigned.ckpt") == refused(tmp_path / "rogue.ckpt") == "signature"
    header, payload = path.read_bytes().split(b"\n", 1)
    edited = json.loads(header)
    edited["metadata"]["cell_map_revision"] = 99
    (tmp_path / "edited.ckpt").write_bytes(json.dumps(edited).encode() + b"\n" + payload)
    assert refused(tmp_path / "edited.ckpt") == "signature"
    edited = json.loads(header)
    edited["signature"] = "not hex"
    (tmp_path / "garbled.ckpt").write_bytes(json.dumps(edited).encode() + b"\n" + payload)
    assert refused(tmp_path / "garbled.ckpt") == "signature"
