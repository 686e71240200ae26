"""The signature check of a recording (`ccav eval`, `ccav view BAG`): the run's trust file and
the one line that says what was verified."""

from __future__ import annotations

import pathlib

from ccav_bringup.bag import recorded_definitions
from ccav_core.trust.envelope import RecordedSignatures
from ccav_core.trust.key_files import TRUST_FILE, load_trust


def run_trust_file(bag: pathlib.Path | str) -> pathlib.Path:
    """Where a recorded run keeps its trust file: ``<bag>.keys/trust.json``."""
    return pathlib.Path(bag).with_suffix(".keys") / TRUST_FILE


def recorded_signatures(
    bag: pathlib.Path | str, trust_file: pathlib.Path | None = None
) -> RecordedSignatures:
    """The check with ``trust_file`` (default: the run's, when it exists; else nothing is
    verified). Raises KeyFileError for a trust file that is not one."""
    trust_file = trust_file or run_trust_file(bag)
    previous = frozenset(  # consulted on signed topics only (e.g. a scenario recorded as a String)
        name
        for name, definition in recorded_definitions(bag).items()
        if "signer_sequence" not in definition
    )
    return RecordedSignatures(load_trust(trust_file) if trust_file.exists() else None, previous)


def format_signatures(signatures: RecordedSignatures) -> str:
    if not signatures.verified:
        return (
            "signatures: UNVERIFIED: no trust file for this recording (a secure run keeps it in "
            "<bag>.keys/trust.json; --trust FILE): forged maps, trip results, AV states and scenarios "
            "would be believed"
        )
    refused = sum(signatures.refused.values())
    line = (
        f"signatures: {signatures.checked - refused} of {signatures.checked} signed "
        "messages genuine"
    )
    if refused:
        line += "; ignored: " + ", ".join(
            f"{topic} {reason} {n}" for (topic, reason), n in sorted(signatures.refused.items())
        )
    if signatures.unverifiable:
        line += (
            f"; {sum(signatures.unverifiable.values())} messages of "
            f"{len(signatures.unverifiable)} topics recorded before signatures covered the "
            "bytes: used UNVERIFIED"
        )
    return line
