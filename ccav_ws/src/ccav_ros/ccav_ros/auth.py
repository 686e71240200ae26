"""Message authentication for the CCAV nodes (issue 9): parameters, keys, sign and verify.

ccav_core.trust.auth holds the rules (encodings, key files, replay guard); this is the ROS side.
Every node declares `security` ("on" | "off") and `keys_dir` (the layout of
ccav_core.trust.auth.provision) through `Security`. Security off is loud: a warning at start and
`security: OFF ...` among the node's /diagnostics values.

Maps (GammaCellMap, EffectiveSpeedMap, ChannelAllocation, CellControl) are signed with Ed25519 over
`canonical_bytes`: the message type and every field but `signature`, nested ones included, in
declaration order. (Not the CDR serialization: Fast CDR leaves alignment padding uninitialised, so
two processes serialize the same message to different bytes.) A verified map must also carry the
owner's role as key_id (ccav_core.trust.auth.expected_signer) and a stamp not older than the last
one accepted on its stream (so an old genuine map cannot be replayed). Forged maps are counted
(`rejected_forged_<Kind>`), logged (throttled) and ignored. Rate reports and relayed batches carry
HMAC-SHA256 tags (ccav_core.trust.auth.report_bytes / batch_bytes); tracked-route goals and
progress carry one of the AV's key over canonical_bytes (`sign_av_message`). With security on, a node also
refuses parameter changes once it runs (`rejected_parameter_change`): ROS parameter services answer
any DDS participant, which could otherwise retune a controller's v* and so the ESM and the routes;
restart the node with new parameters instead."""

from __future__ import annotations

import array
import os
import pathlib
import struct
from collections.abc import Callable

import numpy as np
from rclpy.node import Node

from ccav_core.trust import auth
from ccav_msgs.msg import RateReport, RateReportArray
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare, parameters_of

SECURITY_MODES = ("on", "off")
OFF_WARNING = (
    "SECURITY OFF: messages are neither signed nor verified; any participant on the "
    "DDS domain can inject rate reports and forge maps (unauthenticated mode, for "
    "quick local runs only)"
)
# set to "1" by a launcher that has itself warned that the whole graph runs with security off:
# each node then logs its own notice at info, not one warning per node
OFF_ANNOUNCED_VARIABLE = "CCAV_SECURITY_OFF_ANNOUNCED"
LOG_THROTTLE_S = 5.0


class SecurityConfigError(ValueError):
    """Bad security parameters or key files: the node refuses to start, with the reason."""


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def report_bytes(report: RateReport) -> bytes:
    p = report.position
    return auth.report_bytes(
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
    return auth.batch_bytes(
        batch.key_id,
        batch.header.frame_id,
        stamp_ns(batch.header.stamp),
        batch.sequence,
        batch.av_ids,
        {name: getattr(batch, name) for name, _ in auth.BATCH_COLUMNS},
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
        parts.append(auth.text_bytes(value))
    elif isinstance(value, (bytes, array.array, np.ndarray)):
        data = value.tobytes() if not isinstance(value, bytes) else value
        parts += [struct.pack("<I", len(data)), data]
    else:  # a sequence of strings or messages
        parts.append(struct.pack("<I", len(value)))
        for item in value:
            _encode(item, parts)


def sign_map(message, role: str, key) -> object:
    """Sets key_id = `role` and the Ed25519 signature of `key` (a private key); returns `message`."""
    message.key_id = role
    message.signature = key.sign(canonical_bytes(message))
    return message


def mac_report(report: RateReport, sequence: int, key: bytes) -> RateReport:
    report.sequence = sequence
    report.mac = auth.hmac_tag(key, report_bytes(report))
    return report


def mac_batch(batch: RateReportArray, relay: str, sequence: int, key: bytes) -> RateReportArray:
    batch.key_id, batch.sequence = relay, sequence
    batch.mac = auth.hmac_tag(key, batch_bytes(batch))
    return batch


class Security:
    """One node's keys: the trust file always, its own signing key (`role`), the keyring
        (`keyring=True`: the rate map, which checks reports, the fleet, which makes them and signs its
    tracked routes, and the router, which checks those)."""

    def __init__(
        self,
        node: Node,
        diagnostics: DiagnosticCounters,
        role: str | None = None,
        keyring: bool = False,
    ) -> None:
        parameters = parameters_of(node)
        parameters.diagnostics = diagnostics
        mode = str(declare(node, "security")).strip().lower()
        keys_dir = str(declare(node, "keys_dir"))
        if mode not in SECURITY_MODES:
            raise SecurityConfigError(f"security: must be one of {SECURITY_MODES}, not {mode!r}")
        self._node, self._diagnostics, self.role = node, diagnostics, role
        self.enabled = mode == "on"
        self.keyring: auth.Keyring | None = None
        self.authenticator: auth.ReportAuthenticator | None = None
        self._sequence = auth.SequenceCounter()
        self._last_stamp_ns: dict[tuple, int] = {}
        if not self.enabled:
            if os.environ.get(OFF_ANNOUNCED_VARIABLE) == "1":  # the launcher warned once for all
                node.get_logger().info(OFF_WARNING)
            else:
                node.get_logger().warn(OFF_WARNING)
            diagnostics.values["security"] = "OFF (unauthenticated)"
            return
        if not keys_dir:
            raise SecurityConfigError(
                "security is on but keys_dir is empty (ccav keys generate --out DIR)"
            )
        directory = pathlib.Path(keys_dir)
        try:
            self.trust = auth.load_trust(directory / auth.TRUST_FILE)
            self._signing_key = (
                auth.load_signing_key(auth.signing_key_path(directory, role)) if role else None
            )
            if keyring:
                self.keyring = auth.load_keyring(directory / auth.KEYRING_FILE)
                self.authenticator = auth.ReportAuthenticator(self.keyring)
        except auth.KeyFileError as error:
            raise SecurityConfigError(str(error)) from None
        diagnostics.values["security"] = "on"
        parameters.guard(self._refuse_changes)
        self._running = False
        self._started = node.create_timer(
            0.0, self._on_start
        )  # the first spin: construction is over
        node.get_logger().info(
            f"security on: keys from {directory}" + (f", signing as {role}" if role else "")
        )

    def _on_start(self) -> None:
        self._running = True
        self._started.cancel()
        self._node.destroy_timer(self._started)

    def _refuse_changes(self, parameters) -> str | None:
        """A ccav_ros.parameters guard (it counts and logs the refusal)."""
        if not self._running:  # declarations while the node is constructed
            return None
        return (
            f"security on: parameters are fixed at start-up (parameter services answer any DDS "
            f"participant); restart the node to change {', '.join(p.name for p in parameters)}"
        )

    # ------------------------------------------------------------------ maps
    def sign(self, message):
        """Sets key_id and the Ed25519 signature (no-op with security off); returns `message`."""
        return sign_map(message, self.role, self._signing_key) if self.enabled else message

    def verify(self, message) -> bool:
        """Whether to accept a map message: security off, or signed by its owner and fresh."""
        if not self.enabled:
            return True
        kind = type(message).__name__
        bs_id = int(getattr(message, "bs_id", -1))
        signer = auth.expected_signer(kind, bs_id)
        stream = (kind, bs_id, float(getattr(message, "gamma_mbps", 0.0)))
        stamp = stamp_ns(message.header.stamp)
        if message.key_id != signer:
            reason = f"key_id {message.key_id!r}, expected {signer!r}"
        elif not self.trust.verify(signer, canonical_bytes(message), bytes(message.signature)):
            reason = "bad signature"
        elif stamp < self._last_stamp_ns.get(stream, stamp):
            reason = "older than the last accepted (replay)"
        else:
            self._last_stamp_ns[stream] = stamp
            return True
        self._diagnostics.increment(f"rejected_forged_{kind}")
        self._node.get_logger().error(
            f"ignoring a forged {kind}: {reason}", throttle_duration_sec=LOG_THROTTLE_S
        )
        return False

    # ------------------------------------------------------------------ own files
    def file_signer(self) -> Callable[[bytes], bytes] | None:
        """Signs bytes with this node's key (files it writes, e.g. checkpoints); None when
        security is off or the node has no key."""
        if not self.enabled or self._signing_key is None:
            return None
        return self._signing_key.sign

    def file_verifier(self) -> Callable[[bytes, bytes], bool] | None:
        """Verifies a signature by this node's role (its own files); None when security is off."""
        if not self.enabled or not self.role:
            return None
        return lambda data, signature: self.trust.verify(self.role, data, signature)

    # ------------------------------------------------------------------ rate reports
    def verify_report(self, report: RateReport) -> bool:
        if not self.enabled:
            return True
        return self._counted(
            self.authenticator.check_report(
                report.av_id,
                report_bytes(report),
                bytes(report.mac),
                report.sequence,
                stamp_ns(report.header.stamp),
                self._now_ns(),
            ),
            f"report from {report.av_id!r}",
        )

    def verify_batch(self, batch: RateReportArray) -> bool:
        if not self.enabled:
            return True
        return self._counted(
            self.authenticator.check_batch(
                batch.key_id,
                batch_bytes(batch),
                bytes(batch.mac),
                batch.sequence,
                stamp_ns(batch.header.stamp),
                batch.av_ids,
                self._now_ns(),
            ),
            f"batch relayed by {batch.key_id!r}",
        )

    def _now_ns(self) -> int:
        return self._node.get_clock().now().nanoseconds

    def _counted(self, reason: str | None, what: str) -> bool:
        for name, count in self.authenticator.rejections.items():
            self._diagnostics.counts[f"rejected_auth_{name}"] = count
        if reason:
            self._node.get_logger().warn(
                f"rejected a {what}: {reason}", throttle_duration_sec=LOG_THROTTLE_S
            )
        return reason is None

    # ------------------------------------------------------------------ tracked routes
    def sign_av_message(self, message, av_key_id: str):
        """A TrackRoute goal or a progress AvState signed by keyring AV ``av_key_id``: key_id,
        sequence and the HMAC-SHA256 of its key over canonical_bytes in ``signature`` (no-op
        with security off); returns ``message``."""
        if not self.enabled:
            return message
        message.key_id, message.sequence = av_key_id, self._sequence.next()
        message.signature = auth.hmac_tag(self.keyring.avs[av_key_id], canonical_bytes(message))
        return message

    def sign_batch(self, batch: RateReportArray, relay: str) -> RateReportArray:
        """The BS side: key_id, sequence and HMAC of relay `relay`'s key."""
        if not self.enabled:
            return batch
        return mac_batch(batch, relay, self._sequence.next(), self.keyring.relays[relay])


def relay_of(bs_ids) -> str:
    """The BS that relays a batch: the one most of its rows measured."""
    counts = np.bincount(np.asarray(bs_ids, dtype=np.int64).clip(0))
    return auth.relay_id(int(counts.argmax()) if len(counts) else 0)
