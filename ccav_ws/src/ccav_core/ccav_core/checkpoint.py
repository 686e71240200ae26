"""Crash-safe checkpoints of numpy state: one file, replaced atomically, versioned, checksummed.

File format (``FORMAT_VERSION`` 1): one JSON header line, then an uncompressed ``.npz`` payload::

    {"format": "ccav-checkpoint", "version": 1, "kind": "...", "payload_bytes": N,
     "sha256": "<hex of the payload>", "metadata": {...}}\\n<N bytes of npz>

`save` writes a temporary file in the target's directory, fsyncs it, renames it over the target
(atomic on POSIX) and fsyncs the directory, so a reader (or a process killed mid-write) sees the
old file or the new one, never a mix. `load` checks the header, the kind, the version, the
length and the checksum before it parses a single array (and never unpickles), so a torn,
corrupt, foreign or wrong-version file raises `CheckpointError` with a reason and nothing of it
is used.

Signed checkpoints (``signer``/``verifier``, e.g. the rate map's Ed25519 key with security on):
the header also carries ``signature``, the signer's signature of the canonical header without it
(sorted keys, so it binds the kind, the version, the metadata and, through its sha256, the
payload). A verifying `load` refuses a file without a signature or with one that does not
verify (reason ``signature``), so a checkpoint written by another local process is not loaded.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import pathlib
import tempfile
import zipfile
import zlib
from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import NDArray

Signer = Callable[[bytes], bytes]  # data -> signature
Verifier = Callable[[bytes, bytes], bool]  # (data, signature) -> whether it verifies
FORMAT = "ccav-checkpoint"
FORMAT_VERSION = 1
MAX_HEADER_BYTES = 65536


class CheckpointError(ValueError):
    """A checkpoint that must be ignored; `reason` is one of missing, unreadable, corrupt,
    kind, version, checksum, signature, content."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


def save(
    path: pathlib.Path | str,
    kind: str,
    arrays: Mapping[str, NDArray],
    metadata: Mapping[str, object] | None = None,
    signer: Signer | None = None,
) -> int:
    """Write `arrays` (and JSON-serialisable `metadata`) to `path` atomically, signed by
    `signer` when given; return its size."""
    path = pathlib.Path(path)
    buffer = io.BytesIO()
    np.savez(buffer, **{name: np.asarray(value) for name, value in arrays.items()})
    payload = buffer.getvalue()
    fields = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "kind": kind,
        "payload_bytes": len(payload),
        "sha256": hashlib.sha256(payload).hexdigest(),
        "metadata": dict(metadata or {}),
    }
    if signer is not None:
        fields["signature"] = signer(_signed_bytes(fields)).hex()
    header = json.dumps(fields, sort_keys=True).encode()
    path.parent.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=".tmp", dir=path.parent
    )
    try:
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(header + b"\n")
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        pathlib.Path(temporary).unlink(missing_ok=True)
        raise
    directory = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(directory)
    finally:
        os.close(directory)
    return len(header) + 1 + len(payload)


def _signed_bytes(header: Mapping[str, object]) -> bytes:
    """What a checkpoint's signature covers: its canonical header without the signature."""
    unsigned = {key: value for key, value in header.items() if key != "signature"}
    return json.dumps(unsigned, sort_keys=True).encode()


def load(
    path: pathlib.Path | str, kind: str, verifier: Verifier | None = None
) -> tuple[dict[str, NDArray], dict]:
    """The arrays and metadata of a checkpoint of `kind` (signed, when `verifier` is given);
    `CheckpointError` if it is not valid whole."""
    path = pathlib.Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise CheckpointError("missing", f"{path}: no checkpoint") from None
    except OSError as error:
        raise CheckpointError("unreadable", f"{path}: {error}") from None
    end = data.find(b"\n", 0, MAX_HEADER_BYTES)
    try:
        header = json.loads(data[:end]) if end > 0 else None
    except (UnicodeDecodeError, json.JSONDecodeError):
        header = None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise CheckpointError("corrupt", f"{path}: not a {FORMAT} file (no valid header line)")
    if header.get("kind") != kind:
        raise CheckpointError("kind", f"{path}: holds {header.get('kind')!r}, not {kind!r}")
    if header.get("version") != FORMAT_VERSION:
        raise CheckpointError(
            "version",
            f"{path}: format version {header.get('version')!r}, "
            f"this build reads version {FORMAT_VERSION}",
        )
    if verifier is not None:
        signature = header.get("signature")
        try:
            genuine = isinstance(signature, str) and verifier(
                _signed_bytes(header), bytes.fromhex(signature)
            )
        except ValueError:  # not hex
            genuine = False
        if not genuine:
            raise CheckpointError(
                "signature",
                f"{path}: {'no' if signature is None else 'a forged'} signature by the expected "
                "key (written by another process?)",
            )
    payload = data[end + 1 :]
    if len(payload) != header.get("payload_bytes"):
        raise CheckpointError(
            "corrupt",
            f"{path}: payload is {len(payload)} bytes, the header says "
            f"{header.get('payload_bytes')} (torn or truncated file)",
        )
    if hashlib.sha256(payload).hexdigest() != header.get("sha256"):
        raise CheckpointError(
            "checksum", f"{path}: sha256 of the payload does not match the header"
        )
    try:
        with np.load(io.BytesIO(payload), allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except (ValueError, OSError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as error:
        raise CheckpointError(
            "corrupt", f"{path}: payload is not a valid npz archive: {error}"
        ) from None
    metadata = header.get("metadata")
    return arrays, metadata if isinstance(metadata, dict) else {}
