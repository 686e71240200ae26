"""Application-level authentication of CCAV messages (issue 9): keys, canonical encodings,
replay rules. Pure Python (no rclpy); the ROS shell (ccav_ros.auth) applies it to messages.

DDS Security is not in the Fast DDS build used here, so CCAV authenticates above DDS:

- rate reports: HMAC-SHA256 with the AV's own secret key (the *keyring*, shared by the AV and
  the rate map) over `report_bytes`, every field of the report and its sequence number;
- batches relayed by a BS (RateReportArray): HMAC-SHA256 with that BS's relay key over
  `batch_bytes`, every column, the header, the relay id and the sequence number;
- maps (GammaCellMap, EffectiveSpeedMap, ChannelAllocation, CellControl) and trip results: an
  Ed25519 signature (the `cryptography` library) by the node that owns them over their bytes
  (ccav_core.trust.envelope), checked against the *trust file* (public keys per publisher
  role); `expected_signer` says which role signs which message;
- tracked routes (TrackRoute goals and /ccav/track_progress AvStates): HMAC-SHA256 with the
  AV's keyring key over the message's canonical encoding; a goal binds its track to that key,
  and `TrackAuthenticator` accepts progress only under the key of its goal;
- route requests (GetRoute, GetRoutes): HMAC-SHA256 with a *client's* keyring key (CLIENT_IDS:
  the simulated fleet and the CLI) over the request's canonical encoding and its service name,
  checked by `ClientAuthenticator` (anonymous requests only where the router allows them);
- replays: `ReplayGuard` accepts a sender's message only when its sequence number is above the
  last one accepted from that sender and its stamp is not older, by more than a window, than
  the last accepted stamp nor than the receiver's clock (so recorded traffic cannot be replayed
  to a restarted receiver either; simulated time runs ahead of the clock, never behind).

Keys directory (`provision`): keyring.json (0600: the HMAC keys of every AV, BS relay and route
client),
<role>.pem (0600: the Ed25519 private key of each signing role: ratemap, allocator, fleet,
cell_controller_<bs>), trust.json (0644: the public keys of those roles).
"""

from __future__ import annotations

import hashlib
import hmac
import json
import os
import pathlib
import secrets
import stat
import struct
import time
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from cryptography.exceptions import InvalidSignature
from cryptography.hazmat.primitives import serialization
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey, Ed25519PublicKey

from ccav_core.errors import CcavError

KEYRING_FILE = "keyring.json"
TRUST_FILE = "trust.json"
KEYRING_FORMAT = "ccav-keyring-1"
TRUST_FORMAT = "ccav-trust-1"
HMAC_KEY_BYTES = 32
MAC_BYTES = 32  # HMAC-SHA256
SIGNATURE_BYTES = 64  # Ed25519
RATEMAP_ROLE = "ratemap"
ALLOCATOR_ROLE = "allocator"
FLEET_ROLE = "fleet"  # signs the trip results (what ccav eval counts)
REJECTION_REASONS = ("unknown_sender", "bad_mac", "replayed", "stale")
TRACK_REJECTION_REASONS = ("unsigned", "wrong_key", *REJECTION_REASONS)
CLIENT_REJECTION_REASONS = ("unsigned", *REJECTION_REASONS)
FLEET_CLIENT, CLI_CLIENT = "client_fleet", "client_cli"  # the simulated fleet, `ccav route --live`
CLIENT_IDS = (FLEET_CLIENT, CLI_CLIENT)  # route clients provisioned


class KeyFileError(CcavError):
    """A keys file that is missing, unreadable, malformed or readable by others."""


def av_ids(count: int) -> list[str]:
    """The AV ids a generated keyring holds: av_0000, av_0001, ..."""
    return [f"av_{i:04d}" for i in range(count)]


def relay_id(bs_id: int) -> str:
    return f"bs_{bs_id}"


def controller_role(bs_id: int) -> str:
    return f"cell_controller_{bs_id}"


def signer_roles(bs_ids: Iterable[int]) -> list[str]:
    return [RATEMAP_ROLE, ALLOCATOR_ROLE, FLEET_ROLE, *(controller_role(b) for b in bs_ids)]


def expected_signer(kind: str, bs_id: int = -1) -> str:
    """The only role whose signature a message of `kind` may carry (CellControl: its BS's
    controller)."""
    if kind == "GammaCellMap":
        return RATEMAP_ROLE
    if kind in ("EffectiveSpeedMap", "ChannelAllocation"):
        return ALLOCATOR_ROLE
    if kind == "CellControl":
        return controller_role(bs_id)
    if kind == "TripResult":
        return FLEET_ROLE
    raise ValueError(f"no signer for message kind {kind!r}")


# ---------------------------------------------------------------------- canonical encodings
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


# ---------------------------------------------------------------------- key files
@dataclass(frozen=True)
class Keyring:
    """Secret HMAC keys: per AV id, per BS relay id (bs_<id>) and per route client id."""

    avs: dict[str, bytes]
    relays: dict[str, bytes]
    clients: dict[str, bytes] = field(default_factory=dict)


class TrustStore:
    """Ed25519 public keys per publisher role (the trust file)."""

    def __init__(self, public_keys: dict[str, bytes]) -> None:
        self.roles = {
            role: Ed25519PublicKey.from_public_bytes(raw) for role, raw in public_keys.items()
        }

    def verify(self, role: str, data: bytes, signature: bytes) -> bool:
        key = self.roles.get(role)
        if key is None or len(signature) != SIGNATURE_BYTES:
            return False
        try:
            key.verify(signature, data)
        except InvalidSignature:
            return False
        return True


def read_private_file(path: pathlib.Path) -> bytes:
    """A secret file's bytes; refused when group or others may read it (like ssh does)."""
    try:
        mode = path.stat().st_mode
        if mode & (stat.S_IRWXG | stat.S_IRWXO):
            raise KeyFileError(
                f"{path}: permissions {stat.S_IMODE(mode):04o}, must be 0600 (owner only)"
            )
        return path.read_bytes()
    except OSError as error:
        raise KeyFileError(f"{path}: {error.strerror or error}") from error


def _hex_keys(table: object, what: str, size: int) -> dict[str, bytes]:
    if not isinstance(table, dict):
        raise KeyFileError(f"{what}: must be a mapping of id to hex key")
    try:
        keys = {str(k): bytes.fromhex(v) for k, v in table.items()}
    except (TypeError, ValueError) as error:
        raise KeyFileError(f"{what}: a key is not hex: {error}") from error
    if any(len(k) != size for k in keys.values()):
        raise KeyFileError(f"{what}: every key must be {size} bytes")
    return keys


def load_keyring(path: str | os.PathLike) -> Keyring:
    try:
        document = json.loads(read_private_file(pathlib.Path(path)), object_pairs_hook=_unique)
    except json.JSONDecodeError as error:
        raise KeyFileError(f"{path}: not JSON: {error}") from error
    except KeyFileError as error:
        raise KeyFileError(f"{path}: {error}") from None
    if not isinstance(document, dict) or document.get("format") != KEYRING_FORMAT:
        raise KeyFileError(f"{path}: not a {KEYRING_FORMAT} file")
    return Keyring(
        _hex_keys(document.get("avs"), f"{path}: avs", HMAC_KEY_BYTES),
        _hex_keys(document.get("relays"), f"{path}: relays", HMAC_KEY_BYTES),
        _hex_keys(document.get("clients", {}), f"{path}: clients", HMAC_KEY_BYTES),
    )


def load_trust(path: str | os.PathLike) -> TrustStore:
    try:
        document = json.loads(pathlib.Path(path).read_text(), object_pairs_hook=_unique)
    except (OSError, json.JSONDecodeError, KeyFileError) as error:
        raise KeyFileError(f"{path}: {error}") from error
    if not isinstance(document, dict) or document.get("format") != TRUST_FORMAT:
        raise KeyFileError(f"{path}: not a {TRUST_FORMAT} file")
    publishers = _hex_keys(document.get("publishers"), f"{path}: publishers", 32)
    if len(set(publishers.values())) != len(publishers):
        raise KeyFileError(f"{path}: one public key listed for two roles")
    try:
        return TrustStore(publishers)
    except ValueError as error:
        raise KeyFileError(f"{path}: {error}") from error


def load_signing_key(path: str | os.PathLike) -> Ed25519PrivateKey:
    try:
        key = serialization.load_pem_private_key(
            read_private_file(pathlib.Path(path)), password=None
        )
    except (ValueError, TypeError) as error:
        raise KeyFileError(f"{path}: not a PEM private key: {error}") from error
    if not isinstance(key, Ed25519PrivateKey):
        raise KeyFileError(f"{path}: not an Ed25519 key")
    return key


def signing_key_path(keys_dir: str | os.PathLike, role: str) -> pathlib.Path:
    return pathlib.Path(keys_dir) / f"{role}.pem"


def _unique(pairs: list[tuple[str, object]]) -> dict:
    """A JSON object whose keys are distinct (json keeps the last of a repeated one silently)."""
    keys = [key for key, _ in pairs]
    if len(set(keys)) != len(keys):
        repeated = next(key for key in keys if keys.count(key) > 1)
        raise KeyFileError(f"{repeated!r} listed twice")
    return dict(pairs)


def write_key_file(path: pathlib.Path, data: bytes, mode: int) -> None:
    """Atomically (rename) write `data` to `path`, created with `mode` (never wider)."""
    temporary = path.with_name(f".{path.name}.tmp")
    descriptor = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, mode)
    with os.fdopen(descriptor, "wb") as file:
        os.fchmod(file.fileno(), mode)
        file.write(data)
    os.replace(temporary, path)


def new_signing_key(directory: pathlib.Path, role: str) -> str:
    """A fresh Ed25519 key for ``role``, written to its ``<role>.pem`` (0600); returns its
    public key in hex (the trust file's entry)."""
    key = Ed25519PrivateKey.generate()
    write_key_file(
        signing_key_path(directory, role),
        key.private_bytes(
            serialization.Encoding.PEM,
            serialization.PrivateFormat.PKCS8,
            serialization.NoEncryption(),
        ),
        0o600,
    )
    return key.public_key().public_bytes_raw().hex()


def provision(
    keys_dir: str | os.PathLike, avs: Iterable[str], bs_ids: Iterable[int]
) -> pathlib.Path:
    """Fresh keys for a deployment: the keyring (AVs, BS relays, route clients), one Ed25519 key per
    signing role
    and the trust file, in `keys_dir` (created 0700). Returns the directory."""
    directory = pathlib.Path(keys_dir)
    directory.mkdir(parents=True, exist_ok=True, mode=0o700)
    bs = list(bs_ids)
    keyring = {
        "format": KEYRING_FORMAT,
        "avs": {av: secrets.token_hex(HMAC_KEY_BYTES) for av in avs},
        "relays": {relay_id(b): secrets.token_hex(HMAC_KEY_BYTES) for b in bs},
        "clients": {client: secrets.token_hex(HMAC_KEY_BYTES) for client in CLIENT_IDS},
    }
    write_key_file(directory / KEYRING_FILE, json.dumps(keyring, indent=1).encode(), 0o600)
    public = {role: new_signing_key(directory, role) for role in signer_roles(bs)}
    write_key_file(
        directory / TRUST_FILE,
        json.dumps({"format": TRUST_FORMAT, "publishers": public}, indent=1).encode(),
        0o644,
    )
    return directory


# ---------------------------------------------------------------------- replay and sequences
class ReplayGuard:
    """Per sender: the sequence number must rise, and the stamp must not lie more than
    `window_ns` below the last accepted one, nor below the receiver's clock `now_ns` (when
    given). Holds one entry per sender that passed its MAC."""

    def __init__(self, window_ns: int) -> None:
        self.window_ns = int(window_ns)
        self._last: dict[str, tuple[int, int]] = {}

    def admit(
        self, sender: str, sequence: int, stamp_ns: int, now_ns: int | None = None
    ) -> str | None:
        """None (and remembered) when fresh; else the rejection reason."""
        if now_ns is not None and stamp_ns < now_ns - self.window_ns:
            return "stale"
        last = self._last.get(sender)
        if last is not None:
            if sequence <= last[0]:
                return "replayed"
            if stamp_ns < last[1] - self.window_ns:
                return "stale"
        self._last[sender] = (sequence, max(stamp_ns, last[1]) if last else stamp_ns)
        return None


class SequenceCounter:
    """Strictly increasing sequence numbers, above every earlier run's (wall-clock nanoseconds),
    so a restarted sender is not taken for a replay."""

    def __init__(self) -> None:
        self._last = 0

    def next(self) -> int:
        self._last = max(self._last + 1, time.time_ns())
        return self._last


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
