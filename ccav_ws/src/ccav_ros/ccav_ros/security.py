"""A node's message security (``Security``): its parameters, its keys (reloaded live), and the
signing and checking of what it publishes and receives.

ccav_core.trust holds the rules (encodings, key files, replay guard, authenticators) and
ccav_ros.message_signing the ROS messages' signed bytes; this is the node's side (docs/security.md).
Every node declares `security` ("on" | "off") and `keys_dir` (the layout of
ccav_core.trust.key_files.provision) through `Security`. Security off is loud: a warning at start
and `security: OFF ...` among the node's /diagnostics values.

Maps (GammaCellMap, EffectiveSpeedMap, ChannelAllocation, CellControl) and the fleet's trip
results, AV states, scenario and simulated clock are published as signed bytes
(`Security.publish`, ccav_core.trust.envelope: Ed25519 over the topic and the serialized
message) and received raw (`Security.subscribe`, ccav_ros.bounded: one above its kind's size
bound is dropped by rmw uncopied): a message above its kind's size bound,
unsigned or not signed by the topic's owner (ccav_core.trust.identities.expected_signer) for
this topic is refused before it is decoded; a decoded one whose signer_sequence does not rise or
whose expiry has passed is refused as a replay. Refusals are counted
(`rejected_<reason>_<Kind>`), logged (throttled) and ignored. Rate reports and relayed batches
carry HMAC-SHA256 tags (ccav_core.trust.canonical.report_bytes / batch_bytes); tracked-route
goals and progress carry one of the AV's key over canonical_bytes (`sign_av_message`). With
security on, a node also refuses parameter changes once it runs (`rejected_parameter_change`):
ROS parameter services answer any DDS participant, which could otherwise retune a controller's
v* and so the ESM and the routes; restart the node with new parameters instead."""

from __future__ import annotations

import hashlib
import os
import pathlib
import time
from collections.abc import Callable

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile

from ccav_core.trust import (
    authenticators,
    envelope,
    identities,
    key_admin,
    key_files,
    replay,
    status_signature,
)
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_msgs.msg import RateReport, RateReportArray
from ccav_ros.bounded import decode, refuse, subscribe_bytes
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.message_signing import (
    batch_bytes,
    mac_av_message,
    mac_batch,
    report_bytes,
    sign_client_request,
    signed_map_bytes,
    stamp_ns,
)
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
KEYS_POLL_PERIOD_S = 1.0  # the keys dir is checked this often for rotated or revoked keys


class SecurityConfigError(ValueError):
    """Bad security parameters or key files: the node refuses to start, with the reason."""


class Security:
    """One node's keys: the trust file always, its own signing key (`role`), the keyring
    (`keyring=True`: the rate map, which checks reports, the fleet, which makes them and signs its
    tracked routes, and the router, which checks those). ``size_bounds``: the scenario's message
    size bounds (refused above them before decoding, with security on or off)."""

    def __init__(
        self,
        node: Node,
        diagnostics: DiagnosticCounters,
        size_bounds: MessageSizeBounds,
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
        self.size_bounds = size_bounds
        self.enabled = mode == "on"
        self.keyring: key_files.Keyring | None = None
        self.authenticator: authenticators.ReportAuthenticator | None = None
        self._sequence = replay.SequenceCounter()
        self._latest: dict[Publisher, object] = {}  # the last map of each publisher (refresh)
        self._key_listeners: list[Callable[[], None]] = []  # never called with security off
        if role:  # a signer (declared with security off too: one table of parameters)
            self._lifetime_s = float(declare(node, "signature_lifetime_s"))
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
        self._keys_dir = directory = pathlib.Path(keys_dir)
        self._with_keyring = keyring
        self._watch = key_admin.KeysWatch(*self._key_files())
        try:
            self.trust, self.keyring, self._signing_key = self._load_keys()
        except key_files.KeyFileError as error:
            raise SecurityConfigError(str(error)) from None
        if role and self._signing_key is None:
            raise SecurityConfigError(f"no signing key for {role} in {directory} (revoked?)")
        if keyring:
            self.authenticator = authenticators.ReportAuthenticator(self.keyring)
        self.keys_revision = 1
        diagnostics.values["security"] = "on"
        diagnostics.values["keys_revision"] = "1"
        node.create_timer(KEYS_POLL_PERIOD_S, self._reload_keys_if_changed)
        if role:
            node.create_timer(self._lifetime_s / 2, self._refresh)
            diagnostics.signer = self._sign_status
        parameters.guard(self._refuse_changes)
        self._running = False
        self._started = node.create_timer(
            0.0, self._on_start
        )  # the first spin: construction is over
        node.get_logger().info(
            f"security on: keys from {directory}" + (f", signing as {role}" if role else "")
        )

    # ------------------------------------------------------------------ keys, live
    def _key_files(self) -> list[pathlib.Path]:
        files = [self._keys_dir / key_files.TRUST_FILE]
        if self._with_keyring:
            files.append(self._keys_dir / key_files.KEYRING_FILE)
        if self.role:
            files.append(key_files.signing_key_path(self._keys_dir, self.role))
        return files

    def _load_keys(self):
        """(trust store, keyring or None, signing key or None: revoked) from the keys dir."""
        trust = key_files.load_trust(self._keys_dir / key_files.TRUST_FILE)
        keyring = (
            key_files.load_keyring(self._keys_dir / key_files.KEYRING_FILE)
            if self._with_keyring
            else None
        )
        key = None
        if self.role:
            path = key_files.signing_key_path(self._keys_dir, self.role)
            key = key_files.load_signing_key(path) if path.exists() else None
        return trust, keyring, key

    def on_keys_changed(self, listener: Callable[[], None]) -> None:
        """``listener()`` runs after each reload of the keys (e.g. to rebuild a checker)."""
        self._key_listeners.append(listener)

    def _reload_keys_if_changed(self) -> None:
        """Reloads the keys dir when one of its files changed (ccav keys rotate|revoke): the
        trust file, the keyring, this node's signing key. A malformed file keeps the previous
        keys (counted); a revoked signing key stops this node's publishing (counted); a new one
        re-signs and publishes again its latest maps at once and after KEYS_POLL_PERIOD_S x 3
        (consumers may reload the trust file after it)."""
        if not self._watch.changed():
            return
        logger = self._node.get_logger()
        try:
            trust, keyring, key = self._load_keys()
        except key_files.KeyFileError as error:
            self._diagnostics.increment("rejected_keys_reload")
            logger.error(f"kept the previous keys: {error}")
            return
        new_signer = _public_bytes(key) != _public_bytes(self._signing_key)
        self.trust, self._signing_key = trust, key
        if keyring is not None:
            self.keyring = self.authenticator.keyring = keyring
        self.keys_revision += 1
        self._diagnostics.values["keys_revision"] = str(self.keys_revision)
        logger.warn(f"keys reloaded from {self._keys_dir} (revision {self.keys_revision})")
        for listener in self._key_listeners:
            listener()
        if self.role and key is None:
            logger.error(f"{self.role}'s signing key was revoked: this node publishes no map")
        elif new_signer:
            self._refresh()

            def again() -> None:
                self._node.destroy_timer(timer)
                self._refresh()

            timer = self._node.create_timer(3 * KEYS_POLL_PERIOD_S, again)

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
    def publish(self, publisher: Publisher, message, refresh: bool = True) -> None:
        """Publishes a map message: with security on, signed for the publisher's topic
        (ccav_core.trust.envelope) and re-signed and published again every half
        signature_lifetime_s, so that it never expires while it is the topic's latest. A
        message above its kind's size bound is not published (counted, logged). ``refresh``
        False: a stream's message (a trip result, an AV state), published once."""
        kind = type(message).__name__
        if not self.enabled:
            self._diagnostics.publish_on(publisher, message)
            return
        if refresh:
            self._latest[publisher] = message
        if self._signing_key is None:
            self._diagnostics.increment(f"error_unsigned_{kind}")
            return
        raw = signed_map_bytes(
            message,
            publisher.topic_name,
            self.role,
            self._signing_key,
            self._sequence.next(),
            self._lifetime_s,
        )
        bound = self.size_bounds.max_bytes(kind)
        if len(raw) > bound:
            self._diagnostics.increment(f"error_oversized_{kind}")
            self._node.get_logger().error(
                f"not publishing a {len(raw):,}-byte {kind} on {publisher.topic_name}: above "
                f"its size bound of {bound:,} bytes (docs/security.md)",
                throttle_duration_sec=LOG_THROTTLE_S,
            )
            return
        self._diagnostics.publish_on(publisher, raw)

    def _refresh(self) -> None:
        """Re-signs and publishes again each publisher's latest message (a new sequence and
        expiry, the same content)."""
        for publisher, message in list(self._latest.items()):
            self.publish(publisher, message)

    def _sign_status(
        self, topic: str, name: str, level: int, message: str, hardware_id: str, values
    ) -> list[tuple[str, str]]:
        """A diagnostics status's values signed as this node's role (unsigned, and counted, once
        its key is revoked)."""
        if self._signing_key is None:
            self._diagnostics.increment("error_unsigned_DiagnosticStatus")
            return values
        expires_ns = time.time_ns() + int(self._lifetime_s * 1e9)
        return status_signature.sign_status(
            topic,
            name,
            level,
            message,
            hardware_id,
            values,
            self.role,
            self._sequence.next(),
            expires_ns,
            self._signing_key.sign,
        )

    def status_checker(self, role: str) -> Callable[[str, DiagnosticStatus], bool]:
        """``check(topic, status)``: True when ``status`` is ``role``'s, signed, fresh and
        unexpired (always with security off); refusals counted as
        rejected_<reason>_DiagnosticStatus and logged."""
        if not self.enabled:
            return lambda _topic, _status: True
        freshness = status_signature.StatusFreshness()

        def check(topic: str, status: DiagnosticStatus) -> bool:
            reason = freshness.check_status(
                topic,
                status.name,
                status_level(status),
                status.message,
                status.hardware_id,
                [(kv.key, kv.value) for kv in status.values],
                role,
                self.trust,
                time.time_ns(),
            )
            if reason:
                refuse((self._diagnostics,), "DiagnosticStatus", reason, topic, status.name)
            return reason is None

        return check

    def signer_of(
        self, message_type: type, bs_id: int = -1, owner_signed: bool = True
    ) -> str | None:
        """The role that signs messages of ``message_type`` (on BS ``bs_id``'s topic); None for
        a kind that is not signed, or with ``owner_signed`` False: a topic whose messages of a
        signed kind carry another tag, checked once decoded (the tracked routes' progress
        AvStates: the HMAC of the AV's key, TrackAuthenticator)."""
        kind = message_type.__name__
        if not owner_signed or kind not in envelope.SIGNED_KINDS:
            return None
        return identities.expected_signer(kind, bs_id)

    def screen(
        self,
        raw: bytes,
        message_type: type,
        topic: str,
        bs_id: int = -1,
        owner_signed: bool = True,
    ) -> str | None:
        """None when serialized ``raw`` may be decoded: within its kind's size bound and, for a
        signed kind with security on, signed by its owner for ``topic``; else the reason
        (envelope.BYTE_REASONS). Decodes nothing."""
        kind = message_type.__name__
        bound = self.size_bounds.max_bytes(kind)
        role = self.signer_of(message_type, bs_id, owner_signed)
        if not self.enabled or role is None:
            return "oversized" if len(raw) > bound else None
        return envelope.check_bytes(raw, topic, role, self.trust, bound)

    def admitter(
        self, message_type: type, bs_id: int = -1, owner_signed: bool = True
    ) -> Callable[[bytes, str], bool]:
        """One subscription's freshness check of screened bytes (``admit(raw, topic)``, still
        undecoded): for a signed kind with security on, its key_id the owner's, its
        signer_sequence above the last one admitted and not expired; refusals counted, logged."""
        role = self.signer_of(message_type, bs_id, owner_signed)
        if not self.enabled or role is None:
            return lambda _raw, _topic: True
        freshness, kind = envelope.Freshness(), message_type.__name__

        def admit(raw: bytes, topic: str) -> bool:
            reason = freshness.admit(raw, role, time.time_ns())
            if reason:
                refuse((self._diagnostics,), kind, reason, topic)
            return reason is None

        return admit

    def subscribe(
        self,
        message_type: type,
        topic: str,
        callback: Callable[..., None],
        qos: QoSProfile,
        bs_id: int = -1,
        owner_signed: bool = True,
        with_bytes: bool = False,
        delivered: dict[str, bytes] | None = None,
        **options,
    ):
        """A bounded subscription (ccav_ros.bounded: one above the kind's size bound is dropped
        by rmw uncopied) whose callback gets only messages that pass ``screen`` and the
        ``admitter``, both before decoding; every refusal is counted as
        rejected_<reason>_<Kind> and logged. ``bs_id``: a CellControl topic's BS;
        ``owner_signed``: see ``signer_of``; ``with_bytes``: the callback also gets the bytes
        the message was decoded from, ``callback(message, raw)``; ``delivered``: the sha256 of
        the last message handed to ``callback`` by topic, kept up to date here (a warm standby
        hands it to the node it wakes as): a message with that digest, admitted, is neither
        decoded nor handed over again (counted as repeated_<Kind>); ``options``:
        ccav_ros.bounded.subscribe_bytes's."""
        accepts = self.acceptor(message_type, bs_id, owner_signed)
        kind, counters = message_type.__name__, (self._diagnostics,)
        subscription = None

        def on_bytes(raw: bytes) -> None:
            name = subscription.topic_name
            if accepts(raw, name):
                if delivered is not None:
                    digest = hashlib.sha256(raw).digest()
                    if delivered.get(name) == digest:
                        self._diagnostics.increment(f"repeated_{kind}")
                        return
                    delivered[name] = digest
                message = decode(raw, message_type, name, counters)
                if message is not None:
                    callback(message, raw) if with_bytes else callback(message)

        subscription = subscribe_bytes(
            self._node,
            message_type,
            topic,
            on_bytes,
            qos,
            lambda: self.size_bounds.max_bytes(kind),
            lambda: counters,
            **options,
        )
        return subscription

    def acceptor(
        self, message_type: type, bs_id: int = -1, owner_signed: bool = True
    ) -> Callable[[bytes, str], bool]:
        """One subscription's check of undecoded bytes (``accepts(raw, topic)``): ``screen``,
        then the ``admitter``; refusals counted and logged. For consumers that read the bytes
        themselves (the web view's cell maps and AV states)."""
        kind = message_type.__name__
        admit = self.admitter(message_type, bs_id, owner_signed)

        def accepts(raw: bytes, topic: str) -> bool:
            reason = self.screen(raw, message_type, topic, bs_id, owner_signed)
            if reason:
                refuse((self._diagnostics,), kind, reason, topic)
                return False
            return admit(raw, topic)

        return accepts

    @property
    def diagnostics(self) -> DiagnosticCounters:
        return self._diagnostics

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
        sequence (an AvState's signer_sequence) and the HMAC-SHA256 of its key over
        canonical_bytes in ``signature`` (no-op with security off); returns ``message``."""
        if not self.enabled:
            return message
        key = self.keyring.avs.get(av_key_id)
        if key is None:  # revoked while this node runs: sent unsigned, the receiver refuses it
            self._diagnostics.increment("error_revoked_av_key")
            return message
        return mac_av_message(message, av_key_id, self._sequence.next(), key)

    def sign_client_request(self, request, client_id: str, service: str):
        """A GetRoute or GetRoutes request signed as keyring route client ``client_id`` for
        ``service`` (its full name): key_id, sequence, HMAC-SHA256 over the service name and
        canonical_bytes (no-op with security off); returns ``request``."""
        if not self.enabled:
            return request
        key = self.keyring.clients.get(client_id)
        if key is None:  # revoked while this node runs: sent unsigned, the router refuses it
            self._diagnostics.increment("error_revoked_client_key")
            return request
        return sign_client_request(request, client_id, service, self._sequence.next(), key)

    def revoked(self, av_key_ids) -> np.ndarray:
        """Per keyring AV id: True where it is no longer in the keyring (revoked while this
        node runs); all False with security off."""
        if not self.enabled:
            return np.zeros(len(av_key_ids), dtype=bool)
        return np.fromiter(
            (a not in self.keyring.avs for a in av_key_ids), dtype=bool, count=len(av_key_ids)
        )

    def sign_batch(self, batch: RateReportArray, relay: str) -> RateReportArray:
        """The BS side: key_id, sequence and HMAC of relay `relay`'s key."""
        if not self.enabled:
            return batch
        key = self.keyring.relays.get(relay)
        if key is None:  # revoked while this node runs: sent unsigned, the rate map refuses it
            self._diagnostics.increment("error_revoked_relay_key")
            return batch
        return mac_batch(batch, relay, self._sequence.next(), key)


def _public_bytes(key) -> bytes | None:
    return None if key is None else key.public_key().public_bytes_raw()


def status_level(status: DiagnosticStatus) -> int:
    """A status's level as an int (rclpy gives a byte field as bytes)."""
    level = status.level
    return level[0] if isinstance(level, bytes) else int(level)
