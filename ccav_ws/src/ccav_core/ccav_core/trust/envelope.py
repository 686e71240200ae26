"""Signed messages checked on their bytes, before they are decoded (pure: no rclpy).

A signed message (the maps GammaCellMap, EffectiveSpeedMap, ChannelAllocation, CellControl,
and the fleet's TripResult, AvState, Scenario and SimClock: SIGNED_KINDS) ends in
``uint64 signer_sequence``, ``builtin_interfaces/Time expires``, ``string key_id`` and ``uint8[]
signature``. Its signer serializes it with a signature of SIGNATURE_BYTES zero bytes, signs
``signed_data(topic, body)``, where ``body`` is that serialization without the signature's
bytes, and publishes ``body + signature`` as the serialized message. A receiver gets exactly
those bytes (a raw take), so it can refuse a message before any decoding work:

1. size: above its type's bound (``MessageSizeBounds``): O(1);
2. form: not little-endian CDR, or not ending in a SIGNATURE_BYTES-long ``uint8[]``;
3. signature: not by the role that owns the topic over (the topic, the body): one Ed25519
   verification, linear in the size. The topic is in the signed bytes, so a genuine message
   replayed on another topic (another gamma, another BS) fails here;

4. freshness (``Freshness``, on the envelope's fields read from the end of the bytes): its
   key_id is that role, its signer_sequence is above the last one accepted on this subscription
   (a replay of an older genuine message) and it has not expired (a replay after its time, to a
   receiver that never saw the newer ones);

and only then decode it. Signing bytes instead of fields also lets ``ccav eval``
verify the recorded CDR as it is.
"""

from __future__ import annotations

import re
import struct
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ccav_core.trust.canonical import text_bytes
from ccav_core.trust.identities import ALLOCATOR_ROLE, FLEET_ROLE, RATEMAP_ROLE, controller_role
from ccav_core.trust.key_files import SIGNATURE_BYTES, TrustStore
from ccav_core.trust.validation import DEFAULT_MAX_BATCH_REPORTS

if TYPE_CHECKING:
    from ccav_core.model.roadnet import RoadNetwork

SIGNED_TAG = b"ccav/signed-map/2\0"
CDR_LITTLE_ENDIAN = (b"\x00\x01", b"\x00\x07")  # CDR_LE, PL_CDR2_LE (rmw encapsulation ids)
SIGNATURE_PREFIX = struct.pack("<I", SIGNATURE_BYTES)  # the uint8[]'s length, then its bytes
TRAILER_BYTES = len(SIGNATURE_PREFIX) + SIGNATURE_BYTES
SIGNED_KINDS = (
    "GammaCellMap",
    "EffectiveSpeedMap",
    "ChannelAllocation",
    "CellControl",
    "TripResult",
    "AvState",
    "Scenario",
    "SimClock",
)
# reasons a signed message is refused (counters rejected_<reason>_<Kind>)
BYTE_REASONS = ("oversized", "unsigned", "forged")
FIELD_REASONS = ("wrong_signer", "replayed", "expired")


_SIGNED_TOPIC = re.compile(
    r"/(?:(?P<map>cell_maps/gamma_[^/]+)|(?P<allocator>esm|channel_allocation)"
    r"|bs_(?P<bs>\d+)/cell_control|(?P<fleet>trip_results|av_states|scenario|sim_clock))$"
)


def signer_of_topic(topic: str) -> str | None:
    """The role that signs what a CCAV topic carries (its full name, in any namespace); None
    for a topic that is not signed."""
    match = _SIGNED_TOPIC.search(topic)
    if match is None:
        return None
    if match["map"]:
        return RATEMAP_ROLE
    if match["allocator"]:
        return ALLOCATOR_ROLE
    if match["fleet"]:
        return FLEET_ROLE
    return controller_role(int(match["bs"]))


def topic_bs_id(topic: str) -> int:
    """The BS whose cell control a topic carries (/ccav/bs_<id>/cell_control); -1 for another."""
    match = _SIGNED_TOPIC.search(topic)
    return int(match["bs"]) if match and match["bs"] else -1


class RecordedSignatures:
    """The signature check of a recording (``ccav eval``): each message of a signed topic must
    carry its owner's signature for that topic (``check_bytes``, any size) and a signer_sequence
    above the last genuine one of that topic (a replay records an earlier message again; the
    fleet's AV states are hundreds a second, so a sequence is kept per topic, not every
    signature seen). ``refused`` counts the others by
    topic and reason; ``trust`` None: nothing is verified (``verified`` False).
    ``previous_scheme``: the types recorded without the envelope (a recording made before
    signatures covered the bytes: only the recorder writes a file's schemas), which cannot be
    verified: used, and counted by topic in ``unverifiable``."""

    def __init__(self, trust: TrustStore | None, previous_scheme: frozenset[str] = frozenset()):
        self.trust = trust
        self.previous_scheme = previous_scheme
        self.unverifiable: dict[str, int] = {}
        self.refused: dict[tuple[str, str], int] = {}
        self.checked = 0
        self._last_sequence: dict[str, int] = {}

    @property
    def verified(self) -> bool:
        return self.trust is not None

    def genuine(self, topic: str, raw: bytes, type_name: str = "") -> bool:
        """Whether to believe a recorded message of ``type_name`` (True for unsigned topics,
        or unverified)."""
        role = signer_of_topic(topic)
        if role is None or self.trust is None:
            return True
        if type_name in self.previous_scheme:
            self.unverifiable[topic] = self.unverifiable.get(topic, 0) + 1
            return True
        self.checked += 1
        reason = check_bytes(raw, topic, role, self.trust, len(raw))
        fields = None if reason else signed_fields(raw, role)
        if reason is None and fields is None:
            reason = "wrong_signer"
        elif reason is None and fields[0] <= self._last_sequence.get(topic, -1):
            reason = "replayed"
        if reason:
            self.refused[topic, reason] = self.refused.get((topic, reason), 0) + 1
            return False
        self._last_sequence[topic] = fields[0]
        return True


def signed_data(topic: str, body: bytes) -> bytes:
    """What the signature covers: a domain tag, the topic's full name, the message's bytes."""
    return SIGNED_TAG + text_bytes(topic) + body


def placeholder_signature() -> bytes:
    """The signature field's value when the message is serialized for signing."""
    return bytes(SIGNATURE_BYTES)


def envelope_fields(role: str, sequence: int, expires_ns: int) -> bytes:
    """The CDR of signer_sequence, expires and key_id as a signed message carries them."""
    seconds, nanoseconds = divmod(int(expires_ns), 1_000_000_000)
    name = role.encode("utf-8")
    return struct.pack("<QiII", int(sequence), seconds, nanoseconds, len(name) + 1) + name + b"\0"


def seal(
    serialized: bytes,
    topic: str,
    role: str,
    sequence: int,
    expires_ns: int,
    sign: Callable[[bytes], bytes],
) -> bytes:
    """The bytes to publish: ``serialized`` (a signed kind serialized with these envelope
    fields and ``placeholder_signature()``) cut where the message ends, with the signature of
    its body on ``topic``. (rclpy's serialization may hand back a buffer longer than the
    message; the fresh signer_sequence locates the envelope in it.)"""
    fields = envelope_fields(role, sequence, expires_ns)
    start = serialized.find(fields)
    if start < 0:
        raise ValueError("the serialized message does not carry these envelope fields")
    end = start + len(fields)
    end += -(end - 4) % 4  # the signature's length is 4-aligned in the CDR body
    body = serialized[: end + len(SIGNATURE_PREFIX)]
    if serialized[end : end + TRAILER_BYTES] != SIGNATURE_PREFIX + placeholder_signature():
        raise ValueError("the serialized message does not end in a placeholder signature")
    signature = sign(signed_data(topic, body))
    if len(signature) != SIGNATURE_BYTES:
        raise ValueError(f"signature of {len(signature)} bytes, expected {SIGNATURE_BYTES}")
    return body + signature


def _well_formed(raw: bytes) -> bool:
    return (
        len(raw) >= 4 + TRAILER_BYTES
        and raw[:2] in CDR_LITTLE_ENDIAN
        and raw[-TRAILER_BYTES:-SIGNATURE_BYTES] == SIGNATURE_PREFIX
    )


def check_bytes(raw: bytes, topic: str, role: str, trust: TrustStore, max_bytes: int) -> str | None:
    """None when ``raw`` is at most ``max_bytes`` and signed by ``role`` for ``topic``; else the
    reason (BYTE_REASONS). Decodes nothing."""
    if len(raw) > max_bytes:
        return "oversized"
    if not _well_formed(raw):
        return "unsigned"
    body, signature = raw[:-SIGNATURE_BYTES], raw[-SIGNATURE_BYTES:]
    if not trust.verify(role, signed_data(topic, body), signature):
        return "forged"
    return None


def signed_fields(raw: bytes, role: str) -> tuple[int, int] | None:
    """(signer_sequence, expires in ns) read from the end of a signed message's bytes, without
    decoding it; None when its key_id is not ``role``. (The envelope's layout from the end is
    fixed once the key_id is known: signature, its length, padding, key_id, expires, sequence.)"""
    name = role.encode("utf-8")
    size = 8 + 8 + 4 + len(name) + 1 + (-(len(name) + 1) % 4) + TRAILER_BYTES
    start = len(raw) - size
    if start < 4:
        return None
    sequence, seconds, nanoseconds, length = struct.unpack_from("<QiII", raw, start)
    if length != len(name) + 1 or raw[start + 20 : start + 21 + len(name)] != name + b"\0":
        return None
    return sequence, seconds * 1_000_000_000 + nanoseconds


class Freshness:
    """One subscription's replay rule on signature-checked bytes (``signed_fields``): the key_id
    is the topic's role, signer_sequence rises, ``expires`` is not past."""

    def __init__(self) -> None:
        self.last_sequence = -1

    def admit(self, raw: bytes, role: str, now_ns: int) -> str | None:
        """None (and remembered) when fresh; else the reason (FIELD_REASONS)."""
        fields = signed_fields(raw, role)
        if fields is None:
            return "wrong_signer"
        sequence, expires_ns = fields
        if sequence <= self.last_sequence:
            return "replayed"
        if expires_ns < now_ns:
            return "expired"
        self.last_sequence = sequence
        return None


# ---------------------------------------------------------------------- size bounds
SMALL_MESSAGE_BYTES = 4_096  # a fixed-size message with its strings bounded (MAX_NAME_BYTES)
CELL_MAP_BYTES_PER_ELEMENT = 256  # per (BS, road element): its runs, RIs and core nodes
REPORT_ROW_BYTES = 4 + 64 + 4 + 7 * 8 + 8  # av_id (bounded), BS, 7 numbers, padding
# per road element and per BS of a self-contained scenario (its network file embedded: the
# packaged OSM city takes 139 bytes an element)
SCENARIO_BYTES_PER_ELEMENT = 4_096


def report_array_max_bytes(max_reports: int) -> int:
    """A RateReportArray of at most ``max_reports`` rows, its av ids bounded."""
    return SMALL_MESSAGE_BYTES + REPORT_ROW_BYTES * int(max_reports)


@dataclass(frozen=True)
class MessageSizeBounds:
    """The largest serialized size a genuine message of each kind can have on a scenario of
    ``n_segments`` segments, ``n_intersections`` RIs and ``n_bs`` BSs (docs/security.md);
    receivers refuse larger ones before decoding them."""

    n_segments: int
    n_intersections: int
    n_bs: int
    max_batch_reports: int = DEFAULT_MAX_BATCH_REPORTS

    @classmethod
    def of(cls, network: RoadNetwork, n_bs: int, **options) -> MessageSizeBounds:
        return cls(network.n_segments, network.n_intersections, int(n_bs), **options)

    def max_bytes(self, kind: str) -> int:
        if kind == "GammaCellMap":  # each BS's cells cover each segment and RI at most once
            elements = self.n_segments + self.n_intersections
            return SMALL_MESSAGE_BYTES + CELL_MAP_BYTES_PER_ELEMENT * self.n_bs * elements
        if kind == "EffectiveSpeedMap":  # one (id, speed) per segment
            return SMALL_MESSAGE_BYTES + 16 * self.n_segments
        if kind == "ChannelAllocation":  # three numbers per BS
            return SMALL_MESSAGE_BYTES + 32 * self.n_bs
        if kind == "RateReportArray":
            return report_array_max_bytes(self.max_batch_reports)
        if kind in ("TripResult", "TrackRoute_FeedbackMessage"):  # a route's segments
            return SMALL_MESSAGE_BYTES + 16 * self.n_segments
        if kind in ("CellControl", "RateReport", "AvState", "Clock", "SimClock"):
            return SMALL_MESSAGE_BYTES
        if kind == "Scenario":  # the YAML with its road network embedded
            elements = self.n_segments + self.n_intersections + self.n_bs
            return SMALL_MESSAGE_BYTES + SCENARIO_BYTES_PER_ELEMENT * elements
        if kind == "DiagnosticArray":  # one status per node and its key values
            return 256 * SMALL_MESSAGE_BYTES
        if kind == "GoalStatusArray":  # ~30 bytes per goal: over 30,000 tracked goals
            return 256 * SMALL_MESSAGE_BYTES
        raise ValueError(f"no size bound for message kind {kind!r}")
