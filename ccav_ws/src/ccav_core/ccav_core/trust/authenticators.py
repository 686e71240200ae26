"""The receivers' checks of HMAC-tagged messages (pure: no rclpy): known sender, valid tag,
fresh (ccav_core.trust.replay), with every rejection counted by reason.

- ``ReportAuthenticator``: the rate map's check of rate reports and relayed batches
  (ccav_core.trust.canonical);
- ``TrackAuthenticator``: tracked routes (TrackRoute goals and /ccav/track_progress AvStates),
  tagged with the AV's keyring key; a goal binds its track to that key, and progress is accepted
  only under the key of its goal;
- ``ClientAuthenticator``: route requests (GetRoute, GetRoutes), tagged with a route client's
  keyring key (ccav_core.trust.identities.CLIENT_IDS: the simulated fleet and the CLI) over the
  request's canonical encoding and its service name (anonymous requests only where the router
  allows them).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from ccav_core.trust.canonical import hmac_ok, text_bytes
from ccav_core.trust.key_files import Keyring
from ccav_core.trust.replay import ReplayGuard

REJECTION_REASONS = ("unknown_sender", "bad_mac", "replayed", "stale", "future")
TRACK_REJECTION_REASONS = ("unsigned", "wrong_key", *REJECTION_REASONS)
CLIENT_REJECTION_REASONS = ("unsigned", *REJECTION_REASONS)


class ReportAuthenticator:
    """The rate map's check of reports and relayed batches: known sender, valid HMAC, fresh.
    Rejections are counted in `rejections` by reason (REJECTION_REASONS)."""

    def __init__(self, keyring: Keyring, replay_window_s: float = 60.0) -> None:
        self.keyring = keyring
        self.guard = ReplayGuard(int(replay_window_s * 1e9))
        self.rejections: Counter[str] = Counter({reason: 0 for reason in REJECTION_REASONS})

    def _check(
        self,
        table: dict[str, bytes],
        sender: str,
        data: bytes,
        tag: bytes,
        sequence: int,
        stamp_ns: int,
        now_ns: int | None,
        weight: int,
    ) -> str | None:
        key = table.get(sender)
        reason = (
            "unknown_sender"
            if key is None
            else "bad_mac"
            if not hmac_ok(key, data, tag)
            else self.guard.admit(sender, sequence, stamp_ns, now_ns)
        )
        if reason:
            self.rejections[reason] += weight
        return reason

    def check_report(
        self,
        av_id: str,
        data: bytes,
        mac: bytes,
        sequence: int,
        stamp_ns: int,
        now_ns: int | None = None,
    ) -> str | None:
        """None when the report (canonical `data`) is authentic and fresh, else the reason."""
        return self._check(self.keyring.avs, av_id, data, mac, sequence, stamp_ns, now_ns, 1)

    def check_batch(
        self,
        relay: str,
        data: bytes,
        mac: bytes,
        sequence: int,
        stamp_ns: int,
        senders: Sequence[str],
        now_ns: int | None = None,
    ) -> str | None:
        """The same for a batch relayed by BS `relay`, whose rows must all name keyring AVs; a
        rejection counts every row."""
        rows = max(len(senders), 1)
        reason = self._check(
            self.keyring.relays, relay, data, mac, sequence, stamp_ns, now_ns, rows
        )
        if reason is None and not self.keyring.avs.keys() >= set(senders):
            self.rejections[reason := "unknown_sender"] += rows
        return reason


class TrackAuthenticator:
    """The router's check of tracked routes: a goal must carry a keyring AV's HMAC (its
    sequence number, the sender's wall-clock nanoseconds from `SequenceCounter`, is also its
    stamp), and a progress message the HMAC of the key its goal named, a rising sequence number
    and a fresh stamp. Rejections are counted in `rejections` by reason
    (TRACK_REJECTION_REASONS), goals and progress apart."""

    def __init__(self, keyring: Keyring, replay_window_s: float = 60.0) -> None:
        self._goals = ReportAuthenticator(keyring, replay_window_s)
        self._progress = ReportAuthenticator(keyring, replay_window_s)
        self.rejections: dict[str, Counter[str]] = {
            kind: Counter({reason: 0 for reason in TRACK_REJECTION_REASONS})
            for kind in ("goal", "progress")
        }

    def set_keyring(self, keyring: Keyring) -> None:
        """The keyring after a rotation or revocation (replay state kept)."""
        self._goals.keyring = self._progress.keyring = keyring

    def check_goal(
        self, key_id: str, data: bytes, mac: bytes, sequence: int, now_ns: int | None = None
    ) -> str | None:
        """None when the goal (canonical `data`) is signed by keyring AV `key_id` and fresh."""
        reason = (
            "unsigned"
            if not key_id or not mac
            else self._goals.check_report(key_id, data, mac, sequence, sequence, now_ns)
        )
        return self._count("goal", reason)

    def check_progress(
        self,
        bound_key_id: str,
        key_id: str,
        data: bytes,
        mac: bytes,
        sequence: int,
        stamp_ns: int,
        now_ns: int | None = None,
    ) -> str | None:
        """None when the progress is signed with `bound_key_id` (its goal's key) and fresh."""
        reason = (
            "unsigned"
            if not key_id or not mac
            else "wrong_key"
            if key_id != bound_key_id
            else self._progress.check_report(key_id, data, mac, sequence, stamp_ns, now_ns)
        )
        return self._count("progress", reason)

    def _count(self, kind: str, reason: str | None) -> str | None:
        if reason:
            self.rejections[kind][reason] += 1
        return reason


class ClientAuthenticator:
    """The router's check of route requests: a keyring client's HMAC over the request's
    canonical bytes (with its service's name), a sequence number above the client's last one
    on that service (the client's wall-clock nanoseconds, `SequenceCounter`, also its stamp:
    at most `replay_window_s` old). Rejections counted in `rejections` (CLIENT_REJECTION_REASONS)."""

    def __init__(self, keyring: Keyring, replay_window_s: float = 60.0) -> None:
        self._checks: dict[str, ReportAuthenticator] = {}
        self._keyring, self._window_s = keyring, replay_window_s
        self.rejections: Counter[str] = Counter({r: 0 for r in CLIENT_REJECTION_REASONS})

    def set_keyring(self, keyring: Keyring) -> None:
        """The keyring after a rotation or revocation (replay state kept)."""
        self._keyring = keyring
        for check in self._checks.values():
            check.keyring = keyring

    def check(
        self, service: str, client_id: str, data: bytes, mac: bytes, sequence: int, now_ns: int
    ) -> str | None:
        """None when the request (canonical ``data``) on ``service`` is signed by keyring client
        ``client_id`` and fresh; else the reason."""
        if not client_id or not mac:
            reason = "unsigned"
        else:
            check = self._checks.get(service)
            if check is None:
                check = self._checks[service] = ReportAuthenticator(self._keyring, self._window_s)
            reason = check._check(
                self._keyring.clients,
                client_id,
                text_bytes(service) + data,
                mac,
                sequence,
                sequence,
                now_ns,
                1,
            )
        if reason:
            self.rejections[reason] += 1
        return reason
