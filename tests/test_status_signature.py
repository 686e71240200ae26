"""Signed diagnostic statuses (ccav_core.trust.status_signature): every signed field matters."""

from __future__ import annotations

import time

import pytest
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from cryptography.hazmat.primitives.serialization import Encoding, PublicFormat

from ccav_core.trust.key_files import TrustStore
from ccav_core.trust.status_signature import SIGNATURE_KEYS, StatusFreshness, sign_status

KEY = Ed25519PrivateKey.generate()
TRUST = TrustStore({"ratemap": KEY.public_key().public_bytes(Encoding.Raw, PublicFormat.Raw)})
FIELDS = {
    "topic": "/diagnostics",
    "name": "/ccav/ratemap",
    "level": 0,
    "message": "ok",
    "hardware_id": "",
}
VALUES = [("queued_reports", "0"), ("reports_judged", "500")]


def signed(sequence: int = 1) -> list[tuple[str, str]]:
    expires_ns = time.time_ns() + 10**10
    return sign_status(*FIELDS.values(), VALUES, "ratemap", sequence, expires_ns, KEY.sign)


def check(values, freshness: StatusFreshness | None = None, **fields) -> str | None:
    return (freshness or StatusFreshness()).check_status(
        *{**FIELDS, **fields}.values(), values, "ratemap", TRUST, time.time_ns()
    )


def test_a_signed_status_passes_and_carries_its_signature_last() -> None:
    values = signed()
    assert [k for k, _ in values[-4:]] == list(SIGNATURE_KEYS) and values[:2] == VALUES
    assert check(values) is None


@pytest.mark.parametrize(
    "field, value",
    [
        ("topic", "/other"),
        ("name", "/ccav/router"),
        ("level", 1),
        ("message", "fine"),
        ("hardware_id", "x"),
    ],
)
def test_any_changed_field_is_forged(field, value) -> None:
    assert check(signed(), **{field: value}) == "forged"


def test_a_changed_value_or_a_malformed_signature_is_forged() -> None:
    values = signed()
    assert check([("queued_reports", "9"), *values[1:]]) == "forged"
    assert check([*values[:-1], ("signature", "zz")]) == "forged"
    assert check([*values[:-1], ("signature", "00" * 64)]) == "forged"
    assert check(VALUES) == "unsigned"
    assert check([*values[:-2], ("key_id", "fleet"), values[-1]]) == "wrong_signer"


def test_a_replay_is_refused_per_status_name() -> None:
    freshness = StatusFreshness()
    first, second = signed(5), signed(6)
    assert check(second, freshness) is None
    assert check(first, freshness) == "replayed"
    assert check(second, freshness) == "replayed"
