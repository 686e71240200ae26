"""The digest of the ccav_core sources: the code version that caches of what this code computes
are keyed on (the offline cell cache, numba's cache directory), so a change of any module
invalidates them."""

from __future__ import annotations

import functools
import hashlib
import pathlib


@functools.cache
def sources_digest() -> str:
    """sha256 of every ccav_core module's path and text, as read on the first call."""
    package = pathlib.Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()
