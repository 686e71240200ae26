"""Key rotation and revocation in a keys directory, and noticing that it changed (pure: no rclpy).

A keys directory (ccav_core.trust.key_files.provision) holds the keyring (HMAC keys of the AVs and
BS relays), one Ed25519 key per signing role and the trust file (their public keys). Here:

- ``rotate(keys_dir, identity)``: a fresh key for an AV, a relay (``bs_<id>``), a route client
  (``client_fleet``, ``client_cli``) or a signing role
  (its ``<role>.pem`` and its public key in the trust file). Whoever held the old one is refused
  from then on: a stolen key stops working.
- ``revoke(keys_dir, identity)``: the identity leaves the keyring or the trust file (a role's
  private key file is deleted); its messages, old and new, are refused. A revoked AV's past
  reports stay in the rate map's estimate (votes are not kept per sender); new ones are not
  taken.

Every file is rewritten atomically with its mode (ccav_core.trust.key_files), so a node reading the
directory meanwhile sees the old file or the new one. Running nodes reload the directory when it
changes (``KeysWatch``: the files' size, mtime and inode), within ccav_ros.security's poll period.
"""

from __future__ import annotations

import json
import os
import pathlib
import secrets

from ccav_core.trust.key_files import (
    HMAC_KEY_BYTES,
    KEYRING_FILE,
    KEYRING_FORMAT,
    TRUST_FILE,
    TRUST_FORMAT,
    KeyFileError,
    load_keyring,
    load_trust,
    new_signing_key,
    read_private_file,
    signing_key_path,
    write_key_file,
)


def _keyring_document(directory: pathlib.Path) -> dict:
    load_keyring(directory / KEYRING_FILE)  # refuses a malformed or world-readable one
    return json.loads(read_private_file(directory / KEYRING_FILE))


def _trust_document(directory: pathlib.Path) -> dict:
    load_trust(directory / TRUST_FILE)
    return json.loads((directory / TRUST_FILE).read_text())


def _write_keyring(directory: pathlib.Path, document: dict) -> None:
    document["format"] = KEYRING_FORMAT
    write_key_file(directory / KEYRING_FILE, json.dumps(document, indent=1).encode(), 0o600)


def _write_trust(directory: pathlib.Path, document: dict) -> None:
    document["format"] = TRUST_FORMAT
    write_key_file(directory / TRUST_FILE, json.dumps(document, indent=1).encode(), 0o644)


def _holder(directory: pathlib.Path, identity: str) -> tuple[str, dict, dict]:
    """Which table holds ``identity``: ("avs" | "relays" | "clients" | "publishers", that table,
    its document); KeyFileError when none does."""
    keyring = _keyring_document(directory)
    for table in ("avs", "relays", "clients"):
        if identity in keyring.get(table, {}):
            return table, keyring[table], keyring
    trust = _trust_document(directory)
    if identity in trust.get("publishers", {}):
        return "publishers", trust["publishers"], trust
    raise KeyFileError(
        f"{directory}: no AV, relay, route client or signing role {identity!r} in its keys"
    )


def rotate(keys_dir: str | os.PathLike, identity: str) -> str:
    """A fresh key for ``identity`` (see the module docstring); returns what was done."""
    directory = pathlib.Path(keys_dir)
    table, keys, document = _holder(directory, identity)
    if table != "publishers":
        keys[identity] = secrets.token_hex(HMAC_KEY_BYTES)
        _write_keyring(directory, document)
        return f"{identity}: new HMAC key in {KEYRING_FILE}"
    # the private key first: the signer may reload before the consumers
    keys[identity] = new_signing_key(directory, identity)
    _write_trust(directory, document)
    return f"{identity}: new Ed25519 key ({identity}.pem, {TRUST_FILE})"


def revoke(keys_dir: str | os.PathLike, identity: str) -> str:
    """``identity`` leaves the keys (see the module docstring); returns what was done."""
    directory = pathlib.Path(keys_dir)
    table, keys, document = _holder(directory, identity)
    del keys[identity]
    if table != "publishers":
        _write_keyring(directory, document)
        return f"{identity}: revoked (removed from {KEYRING_FILE})"
    _write_trust(directory, document)
    signing_key_path(directory, identity).unlink(missing_ok=True)
    return f"{identity}: revoked (removed from {TRUST_FILE}, {identity}.pem deleted)"


class KeysWatch:
    """Whether any of ``paths`` changed (appeared, vanished, rewritten) since the last call."""

    def __init__(self, *paths: pathlib.Path) -> None:
        self.paths = paths
        self._seen = self._state()

    def _state(self) -> tuple:
        state = []
        for path in self.paths:
            try:
                info = path.stat()
                state.append((info.st_ino, info.st_size, info.st_mtime_ns))
            except OSError:
                state.append(None)
        return tuple(state)

    def changed(self) -> bool:
        state = self._state()
        changed, self._seen = state != self._seen, state
        return changed
