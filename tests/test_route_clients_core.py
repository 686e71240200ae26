"""Route clients in the core (docs/security.md): their HMAC (ClientAuthenticator) and their
routing budgets (ClientBudgets), with the fairness bound they give."""

from __future__ import annotations

import math
import time

import pytest

from ccav_core.routing.client_budget import (
    ANONYMOUS,
    ClientBudgetError,
    ClientBudgets,
    WorkBudget,
)
from ccav_core.trust.authenticators import ClientAuthenticator
from ccav_core.trust.canonical import hmac_tag, text_bytes
from ccav_core.trust.identities import CLI_CLIENT, FLEET_CLIENT
from ccav_core.trust.key_files import Keyring

KEY = bytes(range(32))
KEYRING = Keyring(avs={"av_0001": bytes(32)}, relays={}, clients={FLEET_CLIENT: KEY})
SERVICE = "/ccav/get_routes"


def tag(data: bytes, key: bytes = KEY, service: str = SERVICE) -> bytes:
    return hmac_tag(key, text_bytes(service) + data)


def test_a_client_request_passes_once_and_only_signed_by_its_key() -> None:
    check = ClientAuthenticator(KEYRING)
    now = time.time_ns()
    assert check.check(SERVICE, FLEET_CLIENT, b"batch", tag(b"batch"), now, now) is None
    assert check.check(SERVICE, FLEET_CLIENT, b"batch", tag(b"batch"), now, now) == "replayed"
    assert check.check(SERVICE, FLEET_CLIENT, b"other", tag(b"batch"), now + 1, now) == "bad_mac"
    other_service = tag(b"batch", service="/ccav/get_route")
    assert check.check(SERVICE, FLEET_CLIENT, b"batch", other_service, now + 2, now) == "bad_mac"
    assert check.check(SERVICE, CLI_CLIENT, b"batch", tag(b"batch"), now + 3, now) == (
        "unknown_sender"
    )
    # an AV's key is no route client's
    av_tag = hmac_tag(bytes(32), text_bytes(SERVICE) + b"batch")
    assert check.check(SERVICE, "av_0001", b"batch", av_tag, now + 4, now) == "unknown_sender"
    assert check.check(SERVICE, "", b"batch", b"", now + 5, now) == "unsigned"
    old = now - 120 * 10**9
    assert check.check(SERVICE, FLEET_CLIENT, b"late", tag(b"late"), old, now) == "stale"
    # sequences are per service: the same client on the other service starts afresh
    single = tag(b"one", service="/ccav/get_route")
    assert check.check("/ccav/get_route", FLEET_CLIENT, b"one", single, now, now) is None
    assert check.rejections["replayed"] == 1 and check.rejections["bad_mac"] == 2


def test_a_revoked_client_is_refused_after_the_keyring_changes() -> None:
    check = ClientAuthenticator(KEYRING)
    now = time.time_ns()
    assert check.check(SERVICE, FLEET_CLIENT, b"a", tag(b"a"), now, now) is None
    check.set_keyring(Keyring(avs={}, relays={}, clients={}))
    assert check.check(SERVICE, FLEET_CLIENT, b"b", tag(b"b"), now + 1, now) == "unknown_sender"


def test_a_budget_refills_at_its_rate_up_to_its_burst() -> None:
    budgets = ClientBudgets(WorkBudget(rate=0.5, burst_s=10.0))
    assert budgets.available_s("attacker", 0.0) == 10.0
    budgets.spend("attacker", 14.0, 0.0)  # a batch that overran: the bucket goes below zero
    assert budgets.available_s("attacker", 0.0) == -4.0
    assert budgets.wait_s("attacker", 0.0) == 8.0
    assert budgets.available_s("attacker", 8.0) == 0.0
    assert budgets.available_s("attacker", 100.0) == 10.0
    assert budgets.available_s(FLEET_CLIENT, 0.0) == 10.0  # one client's spending is its own


def test_a_client_sending_without_pause_gets_its_rate_and_delays_another_by_its_burst() -> None:
    """The fairness bound: a serial server, an attacker that sends a batch as soon as it may (each
    batch takes all its budget, up to the node's bound of 10 s, and at least one request's work:
    the node stops a batch once its budget is spent), retrying every 0.1 s when deferred, and the
    fleet asking once a minute for 0.1 s of work: over an hour the attacker gets at most
    rate x T + burst of routing (and one request beyond), and the fleet never waits for more than
    one attacker batch (<= burst)."""
    request_s, retry_s = 0.05, 0.1
    budget = WorkBudget(rate=0.5, burst_s=10.0)
    budgets = ClientBudgets(budget)
    now_s, attacker_s, fleet_waits = 0.0, 0.0, []
    next_fleet_s = 60.0
    while now_s < 3600.0:
        if now_s >= next_fleet_s:  # the fleet's batch waited since next_fleet_s
            fleet_waits.append(now_s - next_fleet_s)
            assert budgets.available_s(FLEET_CLIENT, now_s) > 0
            budgets.spend(FLEET_CLIENT, 0.1, now_s)
            now_s += 0.1
            next_fleet_s += 60.0
            continue
        available_s = budgets.available_s(ANONYMOUS, now_s)
        if available_s <= 0:  # deferred at once: no routing
            now_s += retry_s
            continue
        work_s = max(request_s, min(10.0, available_s))
        budgets.spend(ANONYMOUS, work_s, now_s)
        attacker_s += work_s
        now_s += work_s
    assert attacker_s <= budget.rate * now_s + budget.burst_s + request_s + 1e-6
    assert max(fleet_waits) <= budget.burst_s + 1e-6


@pytest.mark.parametrize(
    "bad",
    [
        {"rate": 0.0},
        {"rate": math.inf},
        {"burst_s": -1.0},
        {"burst_s": math.nan},
        {"max_clients": 0},
    ],
)
def test_bad_budgets_are_refused(bad) -> None:
    with pytest.raises(ClientBudgetError):
        WorkBudget(**bad)


def test_budgets_forget_the_fullest_beyond_max_clients() -> None:
    budgets = ClientBudgets(WorkBudget(max_clients=3))
    for i in range(10):
        budgets.spend(f"claimed_{i}", 1.0 + i, float(i))
    assert budgets.clients == 3
    assert budgets.available_s("claimed_9", 9.0) < 10.0  # the emptiest are kept


@pytest.mark.parametrize(
    "clients", ["not a table", {"client_cli": "zz"}, {"client_cli": "00" * 8}, [1, 2]]
)
def test_a_malformed_clients_table_is_refused(tmp_path, clients) -> None:
    """The keyring's route clients are keys like the others: a table that is not id -> 32-byte
    hex key refuses the whole keyring (nodes then keep their previous keys)."""
    import json

    from ccav_core.trust import identities, key_files

    keys = key_files.provision(tmp_path / "keys", identities.av_ids(1), range(1))
    document = json.loads((keys / key_files.KEYRING_FILE).read_text())
    document["clients"] = clients
    key_files.write_key_file(keys / key_files.KEYRING_FILE, json.dumps(document).encode(), 0o600)
    with pytest.raises(key_files.KeyFileError, match="clients"):
        key_files.load_keyring(keys / key_files.KEYRING_FILE)
