"""Canonical byte encodings of what CCAV authenticates with an HMAC, and the HMAC-SHA256 tag
over them (pure: no rclpy).

- rate reports: HMAC-SHA256 with the AV's own secret key (the keyring, shared by the AV and the
  rate map) over ``report_bytes``, every field of the report and its sequence number;
- batches relayed by a BS (RateReportArray): HMAC-SHA256 with that BS's relay key over
  ``batch_bytes``, every column, the header, the relay id and the sequence number.

Tracked routes and route requests are tagged the same way over the ROS message's canonical
encoding (ccav_ros.message_signing.canonical_bytes), which builds on ``text_bytes``.
"""

from __future__ import annotations

import hashlib
import hmac
import struct
from collections.abc import Sequence

import numpy as np

MAC_BYTES = 32  # HMAC-SHA256


def text_bytes(value: str) -> bytes:
    data = value.encode("utf-8", "surrogatepass")
    return struct.pack("<I", len(data)) + data


def report_bytes(
    av_id: str,
    frame_id: str,
    stamp_ns: int,
    bs_id: int,
    xyz_m: Sequence[float],
    segment_id: int,
    offset_m: float,
    speed_mps: float,
    rate_mbps: float,
    sequence: int,
) -> bytes:
    """Canonical encoding of one RateReport (every field, the sequence number; fixed-width
    little-endian numbers, length-prefixed strings, a domain tag)."""
    return b"".join(
        (
            b"ccav/RateReport/1\0",
            text_bytes(av_id),
            text_bytes(frame_id),
            struct.pack(
                "<qiddd qddd Q",
                int(stamp_ns),
                int(bs_id),
                *map(float, xyz_m),
                int(segment_id),
                float(offset_m),
                float(speed_mps),
                float(rate_mbps),
                int(sequence),
            ),
        )
    )


BATCH_COLUMNS = (
    ("bs_ids", "<i4"),
    ("x_m", "<f8"),
    ("y_m", "<f8"),
    ("segment_ids", "<i8"),
    ("offsets_m", "<f8"),
    ("speeds_mps", "<f8"),
    ("rates_mbps", "<f8"),
    ("stamps_ns", "<i8"),
)


def batch_bytes(
    key_id: str,
    frame_id: str,
    stamp_ns: int,
    sequence: int,
    senders: Sequence[str],
    columns: dict[str, object],
) -> bytes:
    """Canonical encoding of a RateReportArray: relay id, header, sequence, the av_ids (count,
    their lengths, their bytes), then every column length-prefixed (`columns` keyed as
    BATCH_COLUMNS)."""
    names = [a.encode("utf-8", "surrogatepass") for a in senders]
    parts = [
        b"ccav/RateReportArray/1\0",
        text_bytes(key_id),
        text_bytes(frame_id),
        struct.pack("<qQI", int(stamp_ns), int(sequence), len(names)),
        np.fromiter(map(len, names), dtype="<u4", count=len(names)).tobytes(),
        *names,
    ]
    for name, dtype in BATCH_COLUMNS:
        column = np.asarray(columns[name], dtype=dtype)
        parts += [struct.pack("<I", len(column)), column.tobytes()]
    return b"".join(parts)


def hmac_tag(key: bytes, data: bytes) -> bytes:
    return hmac.new(key, data, hashlib.sha256).digest()


def hmac_ok(key: bytes, data: bytes, tag: bytes) -> bool:
    return len(tag) == MAC_BYTES and hmac.compare_digest(hmac_tag(key, data), tag)
