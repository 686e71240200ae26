"""Signed diagnostic statuses: a node's /diagnostics entry signed by its role (pure: no rclpy).

``diagnostic_msgs/DiagnosticStatus`` is a standard message, so the signature travels in its own
key/value list, where every diagnostics tool shows it: the last four values are
``signer_sequence`` (the signer's strictly increasing wall-clock nanoseconds), ``expires_ns``,
``key_id`` (the role) and ``signature`` (Ed25519, hex) over STATUS_TAG, the topic, the status's
name, level, message and hardware id and every value before the four, each length-prefixed.
A consumer that acts on another node's status (the fleet waits for the rate map's to start its
trips) takes it only when ``check_status`` finds it signed by the role it expects, fresh (a
sequence above the last one it took) and unexpired; a forged, replayed or unsigned status is
ignored and counted.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence

from ccav_core.trust.canonical import text_bytes
from ccav_core.trust.key_files import SIGNATURE_BYTES, TrustStore

STATUS_TAG = b"ccav/signed-status/1\0"
SIGNATURE_KEYS = ("signer_sequence", "expires_ns", "key_id", "signature")
# reasons a status is refused (counters rejected_<reason>_DiagnosticStatus)
STATUS_REASONS = ("unsigned", "wrong_signer", "forged", "replayed", "expired")

KeyValues = Sequence[tuple[str, str]]


def status_bytes(
    topic: str, name: str, level: int, message: str, hardware_id: str, values: KeyValues
) -> bytes:
    """What a status's signature covers (the values up to and including ``key_id``)."""
    parts = [STATUS_TAG, text_bytes(topic), text_bytes(name), struct.pack("<B", level & 0xFF)]
    parts += [text_bytes(message), text_bytes(hardware_id), struct.pack("<I", len(values))]
    for key, value in values:
        parts += [text_bytes(key), text_bytes(value)]
    return b"".join(parts)


def sign_status(
    topic: str,
    name: str,
    level: int,
    message: str,
    hardware_id: str,
    values: KeyValues,
    role: str,
    sequence: int,
    expires_ns: int,
    sign: Callable[[bytes], bytes],
) -> list[tuple[str, str]]:
    """``values`` followed by the four SIGNATURE_KEYS values."""
    signed = [*values, ("signer_sequence", str(sequence)), ("expires_ns", str(expires_ns))]
    signed.append(("key_id", role))
    signature = sign(status_bytes(topic, name, level, message, hardware_id, signed))
    return [*signed, ("signature", signature.hex())]


class StatusFreshness:
    """One consumer's replay rule per status name: its signer_sequence rises."""

    def __init__(self) -> None:
        self._last_sequence: dict[str, int] = {}

    def check_status(
        self,
        topic: str,
        name: str,
        level: int,
        message: str,
        hardware_id: str,
        values: KeyValues,
        role: str,
        trust: TrustStore,
        now_ns: int,
    ) -> str | None:
        """None (and the sequence remembered) when the status is ``role``'s, genuine, fresh and
        unexpired; else the reason (STATUS_REASONS)."""
        if (
            len(values) < len(SIGNATURE_KEYS)
            or tuple(key for key, _ in values[-len(SIGNATURE_KEYS) :]) != SIGNATURE_KEYS
        ):
            return "unsigned"
        sequence_text, expires_text, key_id, signature_hex = (v for _, v in values[-4:])
        if key_id != role:
            return "wrong_signer"
        try:
            signature = bytes.fromhex(signature_hex)
            sequence, expires_ns = int(sequence_text), int(expires_text)
        except ValueError:
            return "forged"
        signed = status_bytes(topic, name, level, message, hardware_id, values[:-1])
        if len(signature) != SIGNATURE_BYTES or not trust.verify(role, signed, signature):
            return "forged"
        if sequence <= self._last_sequence.get(name, -1):
            return "replayed"
        if expires_ns < now_ns:
            return "expired"
        self._last_sequence[name] = sequence
        return None
