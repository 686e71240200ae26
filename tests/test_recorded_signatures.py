"""`ccav eval` and `ccav view BAG` trust only what is signed (docs/security.md): with the run's
trust file, a recorded map, trip result, AV state or scenario that is forged or unsigned, or a
genuine one recorded again (a replay), is ignored and counted by topic and reason; without one
the evaluation says UNVERIFIED."""

from __future__ import annotations

from conftest import SMALL_SCENARIO, ccav_in_process
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from view_bag import AV_COUNT, _messages

from ccav_core.model.scenario import load_scenario
from ccav_core.trust import identities, key_files
from ccav_core.trust.envelope import signer_of_topic

TRIPS = 2
# its scenario, map, cell controls, AV states (at two times) and trip results
GENUINE = 2 + len(load_scenario(str(SMALL_SCENARIO)).bs_xy_m) + 2 * AV_COUNT + TRIPS
# and the forged map, the replayed control, two forged trip results, a forged, an unsigned and
# a replayed AV state, a forged scenario
RECORDED = GENUINE + 8
AV_STATES, SCENARIO_TOPIC = "/ccav/av_states", "/ccav/scenario"


def write_signed_bag(path, keys) -> str:
    """A small run's recording, its scenario, maps, cell controls, AV states and trip results
    signed by their owners' keys, then a forged last cell map, a cell control recorded again,
    two forged trip results (unsigned, signed by a rogue key), a forged, an unsigned and a
    replayed AV state and a forged scenario (one that cannot be loaded); returns the cell map
    topic."""
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter
    from ccav_msgs.msg import AvState, Scenario, TripResult
    from ccav_ros.message_signing import signed_map_bytes

    writer = BagWriter(path)
    start_ns = 1_800_000_000_000_000_000
    records = []
    for topic, type_name, message, time_s in _messages(True, True):
        role = signer_of_topic(topic)
        data = (
            signed_map_bytes(
                message,
                topic,
                role,
                key_files.load_signing_key(key_files.signing_key_path(keys, role)),
            )
            if role
            else serialize_message(message)
        )
        records.append((topic, type_name, data, time_s))
    gamma = next(r for r in records if r[0].startswith("/ccav/cell_maps/"))
    control = next(r for r in records if r[0] == "/ccav/bs_0/cell_control")
    forged = signed_map_bytes(
        serialize_cells_everywhere(), gamma[0], "ratemap", Ed25519PrivateKey.generate()
    )
    records += [(gamma[0], gamma[1], forged, 4.0), (*control[:3], 4.5)]
    fleet_key = key_files.load_signing_key(key_files.signing_key_path(keys, identities.FLEET_ROLE))
    rogue = Ed25519PrivateKey.generate()
    state_type = "ccav_msgs/msg/AvState"
    first_state = next(r for r in records if r[0] == AV_STATES)
    records += [
        (
            AV_STATES,
            state_type,
            signed_map_bytes(AvState(av_id="av_forged"), AV_STATES, "fleet", rogue),
            5.0,
        ),
        (AV_STATES, state_type, serialize_message(AvState(av_id="av_unsigned")), 5.1),
        (*first_state[:3], 5.2),
        (
            SCENARIO_TOPIC,
            "ccav_msgs/msg/Scenario",
            signed_map_bytes(Scenario(data="not: a scenario"), SCENARIO_TOPIC, "fleet", rogue),
            5.3,
        ),
    ]
    for trip in range(TRIPS + 2):
        result = TripResult(
            av_id=f"av_{trip}",
            trip_id=trip,
            algorithm="two_layer",
            route_found=True,
            success=True,
            gamma_mbps=float(gamma[0].rsplit("_", 1)[1]),
            trip_duration_s=100.0,
            covered_fraction=1.0,
            segment_ids=[0, 1],
        )
        topic = "/ccav/trip_results"
        data = (
            signed_map_bytes(result, topic, identities.FLEET_ROLE, fleet_key)
            if trip < TRIPS
            else serialize_message(result)
            if trip == TRIPS
            else signed_map_bytes(result, topic, identities.FLEET_ROLE, rogue)
        )
        records.append((topic, "ccav_msgs/msg/TripResult", data, 3.0))
    for topic, type_name, data, time_s in sorted(records, key=lambda r: r[3]):
        writer.add_topic(topic, type_name)
        writer.write(topic, data, start_ns + int(time_s * 1e9), start_ns + int(time_s * 1e9))
    writer.close()
    return gamma[0]


def serialize_cells_everywhere():
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage

    return GammaCellMap(
        revision=99,
        cells=[GammaCell(cell_id=0, segments=[SegmentCoverage(segment_id=0, end_m=1.0)])],
    )


def test_forged_and_replayed_recorded_maps_are_ignored_and_counted(tmp_path) -> None:
    bag = tmp_path / "run.mcap"
    keys = key_files.provision(bag.with_suffix(".keys"), identities.av_ids(2), range(3))
    gamma_topic = write_signed_bag(bag, keys)
    result = ccav_in_process("eval", str(bag), "--output", str(tmp_path / "out"))
    assert result.returncode == 0, result.stderr
    line = next(x for x in result.stdout.splitlines() if x.startswith("signatures:"))
    assert line.startswith(
        f"signatures: {GENUINE} of {RECORDED} signed messages genuine; ignored: "
    )
    assert f"{gamma_topic} forged 1" in line and "/ccav/bs_0/cell_control replayed 1" in line
    assert "/ccav/trip_results forged 1" in line and "/ccav/trip_results unsigned 1" in line
    assert f"{AV_STATES} forged 1" in line and f"{AV_STATES} unsigned 1" in line
    assert f"{AV_STATES} replayed 1" in line and f"{SCENARIO_TOPIC} forged 1" in line
    assert f", {TRIPS} trips" in result.stdout.splitlines()[0]  # the forged ones not counted
    # the view of the recording leaves them out too: its last cell map is the genuine one
    from ccav_bringup.commands.view import bag_records
    from ccav_bringup.recorded_trust import recorded_signatures

    signatures = recorded_signatures(bag)
    records = list(bag_records(bag, signatures))
    maps = [m for topic, m, _ in records if topic == gamma_topic]
    assert len(maps) == 1
    states = [m.av_id for topic, m, _ in records if topic == AV_STATES]
    assert sorted(states) == sorted(f"av_{i}" for i in range(AV_COUNT) for _ in range(2))
    assert sum(signatures.refused.values()) == 6  # map, control, AV states, scenario


def test_without_a_trust_file_the_evaluation_says_unverified(tmp_path) -> None:
    bag = tmp_path / "run.mcap"
    keys = key_files.provision(tmp_path / "elsewhere", identities.av_ids(2), range(3))
    write_signed_bag(bag, keys)
    result = ccav_in_process("eval", str(bag), "--output", str(tmp_path / "out"))
    # the forged scenario, recorded last, is believed
    assert result.returncode == 2 and "the recorded scenario cannot be loaded" in result.stderr
    assert "signatures: UNVERIFIED" in result.stderr
    verified = ccav_in_process(
        "eval",
        str(bag),
        "--trust",
        str(keys / key_files.TRUST_FILE),
        "--output",
        str(tmp_path / "o"),
    )
    assert f"signatures: {GENUINE} of {RECORDED} signed messages genuine" in verified.stdout
    wrong = key_files.provision(
        tmp_path / "other", identities.av_ids(2), range(3)
    )  # another run's keys
    refused = ccav_in_process(
        "eval",
        str(bag),
        "--trust",
        str(wrong / key_files.TRUST_FILE),
        "--output",
        str(tmp_path / "w"),
    )
    assert refused.returncode == 2 and "no genuine trip result" in refused.stderr
    assert f"signatures: 0 of {RECORDED} signed messages genuine" in refused.stderr


def test_a_recording_of_a_previous_message_layout_is_read_by_its_own_definition(tmp_path) -> None:
    """Cell controls recorded before the signature envelope existed (their schema in the file
    lacks signer_sequence and expires) decode by the recorded layout, not as malformed; with a
    trust file they cannot be verified: used, counted as unverifiable, not called forged."""
    from mcap_ros2._dynamic import serialize_dynamic
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter, MessageDecoder, message_definition, recorded_definitions
    from ccav_bringup.evaluate import read_recording
    from ccav_bringup.recorded_trust import recorded_signatures
    from ccav_msgs.msg import TripResult

    type_name = "ccav_msgs/msg/CellControl"
    current = message_definition(type_name)
    old = "\n".join(
        line
        for line in current.splitlines()
        if not line.startswith(("uint64 signer_sequence", "builtin_interfaces/Time expires"))
    )
    encode = serialize_dynamic(type_name, old)[type_name]
    bag = tmp_path / "old.mcap"
    writer = BagWriter(bag)
    writer.add_topic("/ccav/bs_0/cell_control", type_name, definition=old)
    writer.add_topic("/ccav/trip_results", "ccav_msgs/msg/TripResult")  # this build's layout
    control = {"bs_id": 0, "optimal_speed_mps": 12.5, "max_controllable_avs": 7, "lanes": 2}
    writer.write("/ccav/bs_0/cell_control", encode(control), 1, 1)
    writer.write("/ccav/trip_results", serialize_message(TripResult(trip_id=3)), 2, 2)
    writer.close()
    assert "signer_sequence" not in recorded_definitions(bag)[type_name]
    recording = read_recording([bag])
    assert not recording.decoder.malformed
    assert recording.decoder.by_recorded_layout[type_name] == 1
    decoded = MessageDecoder(recorded_definitions(bag)).decode(
        "/ccav/bs_0/cell_control", type_name, encode(control)
    )
    assert (decoded.bs_id, decoded.max_controllable_avs, decoded.lanes) == (0, 7, 2)
    assert recording.trips[0].trip_id == 3  # an unchanged type: this build's decoder
    key_files.provision(bag.with_suffix(".keys"), identities.av_ids(1), range(1))
    signatures = recorded_signatures(bag)
    read_recording([bag], signatures=signatures)
    assert signatures.unverifiable == {"/ccav/bs_0/cell_control": 1}
    assert signatures.refused == {("/ccav/trip_results", "unsigned"): 1}  # this build's: signed
