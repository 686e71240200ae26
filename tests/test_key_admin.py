"""ccav_core.trust.key_admin and `ccav keys rotate|revoke`: a rotated key replaces the old one
(which is refused from then on), a revoked identity leaves the keys, bad key files are refused;
and running nodes apply both live (docs/security.md#keys)."""

from __future__ import annotations

import json
import math
import stat

import numpy as np
import pytest
from conftest import ccav_in_process, spin_until
from diagnostic_msgs.msg import DiagnosticArray

from ccav_core.trust import identities, key_admin, key_files

BS_COUNT = 3


@pytest.fixture
def keys(tmp_path):
    return key_files.provision(tmp_path / "keys", identities.av_ids(3), range(BS_COUNT))


def mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_rotating_an_av_key_changes_only_that_key(keys) -> None:
    before = key_files.load_keyring(keys / key_files.KEYRING_FILE)
    key_admin.rotate(keys, "av_0001")
    after = key_files.load_keyring(keys / key_files.KEYRING_FILE)
    assert after.avs["av_0001"] != before.avs["av_0001"]
    assert {k: v for k, v in after.avs.items() if k != "av_0001"} == {
        k: v for k, v in before.avs.items() if k != "av_0001"
    }
    assert after.relays == before.relays and mode(keys / key_files.KEYRING_FILE) == 0o600
    key_admin.rotate(keys, "bs_2")
    assert (
        key_files.load_keyring(keys / key_files.KEYRING_FILE).relays["bs_2"]
        != before.relays["bs_2"]
    )


def test_a_rotated_signing_key_is_trusted_and_the_old_one_refused(keys) -> None:
    old = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    key_admin.rotate(keys, "ratemap")
    new = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    trust = key_files.load_trust(keys / key_files.TRUST_FILE)
    assert trust.verify("ratemap", b"map", new.sign(b"map"))
    assert not trust.verify("ratemap", b"map", old.sign(b"map"))  # a stolen key stops working
    allocator = key_files.load_signing_key(key_files.signing_key_path(keys, "allocator"))
    assert trust.verify("allocator", b"esm", allocator.sign(b"esm"))  # the others unchanged
    assert mode(key_files.signing_key_path(keys, "ratemap")) == 0o600
    assert mode(keys / key_files.TRUST_FILE) == 0o644


def test_revoked_identities_leave_the_keys(keys) -> None:
    key_admin.revoke(keys, "av_0002")
    assert "av_0002" not in key_files.load_keyring(keys / key_files.KEYRING_FILE).avs
    controller = identities.controller_role(1)
    signature = key_files.load_signing_key(key_files.signing_key_path(keys, controller)).sign(
        b"control"
    )
    key_admin.revoke(keys, controller)
    assert not key_files.signing_key_path(keys, controller).exists()
    assert not key_files.load_trust(keys / key_files.TRUST_FILE).verify(
        controller, b"control", signature
    )
    for identity in ("av_0002", "nobody"):
        with pytest.raises(
            key_files.KeyFileError, match="no AV, relay, route client or signing role"
        ):
            key_admin.rotate(keys, identity)


def test_a_key_listed_twice_and_loose_permissions_are_refused(keys) -> None:
    trust_file = keys / key_files.TRUST_FILE
    text = trust_file.read_text()
    publishers = json.loads(text)["publishers"]
    twice = text.replace('"publishers": {', f'"publishers": {{\n  "ratemap": "{"00" * 32}",', 1)
    trust_file.write_text(twice)
    with pytest.raises(key_files.KeyFileError, match="'ratemap' listed twice"):
        key_files.load_trust(trust_file)
    publishers["allocator"] = publishers["ratemap"]  # one key for two roles
    trust_file.write_text(json.dumps({"format": key_files.TRUST_FORMAT, "publishers": publishers}))
    with pytest.raises(key_files.KeyFileError, match="one public key listed for two roles"):
        key_files.load_trust(trust_file)
    keyring = keys / key_files.KEYRING_FILE
    keyring.chmod(0o644)
    with pytest.raises(key_files.KeyFileError, match="must be 0600"):
        key_admin.rotate(keys, "av_0000")


def test_the_watch_sees_a_rewritten_file(keys) -> None:
    watch = key_admin.KeysWatch(keys / key_files.TRUST_FILE, keys / key_files.KEYRING_FILE)
    assert not watch.changed()
    key_admin.rotate(keys, "av_0000")
    assert watch.changed() and not watch.changed()
    key_admin.revoke(keys, "ratemap")
    assert watch.changed()


def test_ccav_keys_rotate_and_revoke(keys) -> None:
    rotated = ccav_in_process("keys", "rotate", "ratemap", "--keys", str(keys))
    assert rotated.returncode == 0 and rotated.stdout.startswith("ratemap: new Ed25519 key")
    revoked = ccav_in_process("keys", "revoke", "av_0001", "--keys", str(keys))
    assert revoked.returncode == 0 and "av_0001: revoked" in revoked.stdout
    missing = ccav_in_process("keys", "revoke", "av_0001", "--keys", str(keys))
    assert (
        missing.returncode == 2
        and "no AV, relay, route client or signing role 'av_0001'" in missing.stderr
    )
    empty = ccav_in_process("keys", "rotate", "av_0000", "--keys", str(keys.parent / "none"))
    assert empty.returncode == 2 and "no keys there" in empty.stderr


@pytest.mark.ros
def test_a_running_rate_map_applies_a_revocation_live(ros_probe, tmp_path) -> None:
    """A keyring AV's signed reports are taken; once it is revoked (the rate map reloads its
    keyring within a second: keys_revision 2), its past report's vote is taken back from the
    estimate and its next reports are refused as unknown."""
    from test_security_ros import SCENARIO, counters, now_stamp, start_node, stop_node

    from ccav_msgs.msg import RateReport
    from ccav_ros.message_signing import mac_report
    from ccav_ros.qos import STREAM_QOS

    process, keys_dir = start_node(tmp_path, "ccav_ratemap", "ratemap_node", "ratemap", "on")
    try:
        keyring = key_files.load_keyring(keys_dir / key_files.KEYRING_FILE)
        diagnostics = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        single = ros_probe.create_publisher(RateReport, "/ccav/rate_reports", STREAM_QOS)
        spin_until(ros_probe, single.get_subscription_count, what="the rate map's subscription")
        x, y = SCENARIO.network.intersection_xy_m[5] + np.array([40.0, 0.0])

        def report(sequence: int) -> RateReport:
            message = RateReport(
                av_id="av_0001", bs_id=0, segment_id=-1, offset_m=math.nan, rate_mbps=80.0
            )
            message.position.x, message.position.y = float(x), float(y)
            message.speed_mps, message.header.stamp = 10.0, now_stamp()
            return mac_report(message, sequence, keyring.avs["av_0001"])

        def ratemap(key: str) -> int:
            return int(counters(diagnostics, "/ccav/ratemap").get(key, -1))

        single.publish(report(1))
        spin_until(ros_probe, lambda: ratemap("reports_accepted") == 1, what="the report taken")
        key_admin.revoke(keys_dir, "av_0001")
        spin_until(ros_probe, lambda: ratemap("keys_revision") == 2, what="the keys reloaded")
        spin_until(  # its past report leaves the estimate: its vote (and its twin's) taken back
            ros_probe,
            lambda: ratemap("revoked_votes_taken_back") in (1, 2),
            what="the revoked AV's vote taken back",
        )
        single.publish(report(2))
        spin_until(
            ros_probe,
            lambda: ratemap("rejected_auth_unknown_sender") == 1,
            what="the revoked AV's report refused",
        )
        assert ratemap("reports_accepted") == 1
    finally:
        stop_node(process, tmp_path, "ratemap")


@pytest.mark.ros
def test_a_running_router_applies_a_rotated_signing_key_live(ros_probe, tmp_path) -> None:
    """The router takes the rate map's signed cell maps; once the rate map's key is rotated
    (the router reloads the trust file: keys_revision 2), a map signed with the old (stolen)
    key is refused as forged and one signed with the new key is taken."""
    from builtin_interfaces.msg import Time
    from test_security_ros import SCENARIO, counters, start_node, stop_node

    from ccav_core.offline import model_cell_maps
    from ccav_msgs.msg import GammaCellMap
    from ccav_msgs.srv import GetRoute
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS

    process, keys_dir = start_node(
        tmp_path, "ccav_router", "router_node", "router", "on", anonymous_clients=True
    )
    try:
        diagnostics = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        client = ros_probe.create_client(GetRoute, "/ccav/get_route")
        assert spin_until(ros_probe, client.service_is_ready, what="the router service")
        topic = f"/ccav/{gamma_topic(55.0)}"
        publisher = ros_probe.create_publisher(GammaCellMap, topic, MAP_QOS)
        (cells,) = model_cell_maps(SCENARIO, [55.0])
        old_key = key_files.load_signing_key(key_files.signing_key_path(keys_dir, "ratemap"))

        def publish(revision: int, key) -> None:
            message = cell_map_to_msg(cells, Time(sec=revision), SCENARIO.bin_length_m, 0)
            message.revision = revision
            publisher.publish(signed_map_bytes(message, topic, "ratemap", key))

        def revision_served() -> int:
            future = client.call_async(
                GetRoute.Request(start_intersection=0, goal_intersection=1, gamma_mbps=55.0)
            )
            return spin_until(
                ros_probe, lambda: future.done() and future.result()
            ).cell_map_revision

        def router(key: str) -> int:
            return int(counters(diagnostics, "/ccav/router").get(key, -1))

        publish(1, old_key)
        spin_until(ros_probe, lambda: revision_served() == 1, what="the first map")
        key_admin.rotate(keys_dir, "ratemap")
        spin_until(ros_probe, lambda: router("keys_revision") == 2, what="the keys reloaded")
        publish(2, old_key)
        spin_until(
            ros_probe,
            lambda: router("rejected_forged_GammaCellMap") == 1,
            what="the old key's map refused",
        )
        publish(3, key_files.load_signing_key(key_files.signing_key_path(keys_dir, "ratemap")))
        spin_until(ros_probe, lambda: revision_served() == 3, what="the new key's map")
    finally:
        stop_node(process, tmp_path, "router")
