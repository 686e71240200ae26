"""CCAV's key files (pure: no rclpy): how a keys directory's files are read and written, and
``provision`` that creates one.

keyring.json (0600: the HMAC keys of every AV, BS relay and route client), <role>.pem (0600: the
Ed25519 private key of each signing role: ratemap, allocator, fleet, cell_controller_<bs>),
trust.json (0644: the public keys of those roles). A secret file readable by group or others is
refused, and every file is written atomically with its mode.
"""

from __future__ import annotations

import json
import os
import pathlib
import secrets
import stat
from collections.abc import Iterable
from dataclasses import dataclass, field

from cryptography.exceptions import InvalidSignature
from cryptography.hazmat.primitives import serialization
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey, Ed25519PublicKey

from ccav_core.errors import CcavError
from ccav_core.trust.identities import CLIENT_IDS, relay_id, signer_roles

KEYRING_FILE = "keyring.json"
TRUST_FILE = "trust.json"
KEYRING_FORMAT = "ccav-keyring-1"
TRUST_FORMAT = "ccav-trust-1"
HMAC_KEY_BYTES = 32
SIGNATURE_BYTES = 64  # Ed25519


class KeyFileError(CcavError):
    """A keys file that is missing, unreadable, malformed or readable by others."""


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
