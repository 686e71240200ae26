"""The signature check of a recording (`ccav eval`, `ccav view BAG`): the run's trust file and
the one line that says what was verified."""

from __future__ import annotations

import pathlib

from ccav_core.trust.auth import TRUST_FILE, load_trust
from ccav_core.trust.envelope import RecordedSignatures


def run_trust_file(bag: pathlib.Path | str) -> pathlib.Path:
    """Where a recorded run keeps its trust file: ``<bag>.keys/trust.json``."""
    return pathlib.Path(bag).with_suffix(".keys") / TRUST_FILE


def recorded_signatures(
    bag: pathlib.Path | str, trust_file: pathlib.Path | None = None
) -> RecordedSignatures:
    """The check with ``trust_file`` (default: the run's, when it exists; else nothing is
    verified). Raises KeyFileError for a trust file that is not one."""
    trust_file = trust_file or run_trust_file(bag)
    return RecordedSignatures(load_trust(trust_file) if trust_file.exists() else None)


def format_signatures(signatures: RecordedSignatures) -> str:
    if not signatures.verified:
        return (
            "signatures: UNVERIFIED: no trust file for this recording (a secure run keeps it in "
            "<bag>.keys/trust.json; --trust FILE): forged maps would be believed"
        )
    refused = sum(signatures.refused.values())
    line = (
        f"signatures: {signatures.checked - refused} of {signatures.checked} signed map "
        "messages genuine"
    )
    if refused:
        line += "; ignored: " + ", ".join(
            f"{topic} {reason} {n}" for (topic, reason), n in sorted(signatures.refused.items())
        )
    return line
