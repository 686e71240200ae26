"""CCAV's ROS messages as the bytes that are signed, and signed without a node: the HMAC-tagged
rate reports and relayed batches (ccav_core.trust.canonical), the canonical encoding of
tracked-route goals, progress and route requests (``canonical_bytes``), and maps signed for a
topic (ccav_core.trust.envelope). ccav_ros.security.Security applies them in the nodes; tests
and attack scripts use them to forge and replay."""

from __future__ import annotations

import array
import struct
import time

import numpy as np
from rclpy.serialization import serialize_message

from ccav_core.trust import canonical, envelope, identities
from ccav_msgs.msg import AvState, RateReport, RateReportArray


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def report_bytes(report: RateReport) -> bytes:
    p = report.position
    return canonical.report_bytes(
        report.av_id,
        report.header.frame_id,
        stamp_ns(report.header.stamp),
        report.bs_id,
        (p.x, p.y, p.z),
        report.segment_id,
        report.offset_m,
        report.speed_mps,
        report.rate_mbps,
        report.sequence,
    )


def batch_bytes(batch: RateReportArray) -> bytes:
    return canonical.batch_bytes(
        batch.key_id,
        batch.header.frame_id,
        stamp_ns(batch.header.stamp),
        batch.sequence,
        batch.av_ids,
        {name: getattr(batch, name) for name, _ in canonical.BATCH_COLUMNS},
    )


def canonical_bytes(message) -> bytes:
    """Deterministic encoding of a ROS message without its `signature` field: the type name,
    then every field in declaration order (numbers little-endian fixed width, strings and
    sequences length-prefixed)."""
    parts = [f"{type(message).__module__}.{type(message).__name__}\0".encode()]
    for name in message.get_fields_and_field_types():
        if name != "signature":
            _encode(getattr(message, name), parts)
    return b"".join(parts)


def _encode(value, parts: list[bytes]) -> None:
    if hasattr(value, "get_fields_and_field_types"):
        for name in value.get_fields_and_field_types():
            _encode(getattr(value, name), parts)
    elif isinstance(value, bool):
        parts.append(b"\1" if value else b"\0")
    elif isinstance(value, int):
        parts.append(value.to_bytes(9, "little", signed=True))
    elif isinstance(value, float):
        parts.append(struct.pack("<d", value))
    elif isinstance(value, str):
        parts.append(canonical.text_bytes(value))
    elif isinstance(value, (bytes, array.array, np.ndarray)):
        data = value.tobytes() if not isinstance(value, bytes) else value
        parts += [struct.pack("<I", len(data)), data]
    else:  # a sequence of strings or messages
        parts.append(struct.pack("<I", len(value)))
        for item in value:
            _encode(item, parts)


def signed_map_bytes(
    message, topic: str, role: str, key, sequence: int | None = None, lifetime_s: float = 600.0
) -> bytes:
    """The serialized ``message`` signed by ``key`` (an Ed25519 private key) as ``role`` for
    ``topic`` (what Security.publish publishes; tests and attack scripts use it to forge and
    replay). ``sequence``: the signer_sequence (default: the wall clock in ns)."""
    sequence = time.time_ns() if sequence is None else sequence
    expires_ns = time.time_ns() + int(lifetime_s * 1e9)
    message.key_id, message.signer_sequence = role, sequence
    message.expires.sec, message.expires.nanosec = divmod(expires_ns, 1_000_000_000)
    message.signature = envelope.placeholder_signature()
    return envelope.seal(serialize_message(message), topic, role, sequence, expires_ns, key.sign)


def sign_client_request(request, client_id: str, service: str, sequence: int, key: bytes):
    """``request`` (GetRoute or GetRoutes) with key_id, sequence and the HMAC of route client
    ``client_id``'s ``key`` over the service name and its canonical bytes (what
    ccav_core.trust.authenticators.ClientAuthenticator checks)."""
    request.key_id, request.sequence = client_id, sequence
    request.signature = canonical.hmac_tag(
        key, canonical.text_bytes(service) + canonical_bytes(request)
    )
    return request


def mac_av_message(message, av_key_id: str, sequence: int, key: bytes):
    """A TrackRoute goal or a progress AvState with key_id, its sequence (an AvState's
    signer_sequence) and the HMAC of keyring AV ``av_key_id``'s ``key`` over canonical_bytes
    (what ccav_core.trust.authenticators.TrackAuthenticator checks)."""
    message.key_id = av_key_id
    if isinstance(message, AvState):
        message.signer_sequence = sequence
    else:
        message.sequence = sequence
    message.signature = canonical.hmac_tag(key, canonical_bytes(message))
    return message


def mac_report(report: RateReport, sequence: int, key: bytes) -> RateReport:
    report.sequence = sequence
    report.mac = canonical.hmac_tag(key, report_bytes(report))
    return report


def mac_batch(batch: RateReportArray, relay: str, sequence: int, key: bytes) -> RateReportArray:
    batch.key_id, batch.sequence = relay, sequence
    batch.mac = canonical.hmac_tag(key, batch_bytes(batch))
    return batch


def relay_of(bs_ids) -> str:
    """The BS that relays a batch: the one most of its rows measured."""
    counts = np.bincount(np.asarray(bs_ids, dtype=np.int64).clip(0))
    return identities.relay_id(int(counts.argmax()) if len(counts) else 0)
