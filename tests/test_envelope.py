"""ccav_core.trust.envelope: signed map messages are refused on their bytes (size, form,
signature bound to the topic and the role) before decoding, and replays after decoding."""

from __future__ import annotations

import struct
import time

import pytest
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from cryptography.hazmat.primitives.serialization import Encoding, PublicFormat
from hypothesis import given
from hypothesis import strategies as st

from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps
from ccav_core.trust import envelope, key_files
from ccav_core.trust.envelope import Freshness, MessageSizeBounds

TOPIC = "/ccav/cell_maps/gamma_55"
KEYS = {role: Ed25519PrivateKey.generate() for role in ("ratemap", "allocator")}
TRUST = key_files.TrustStore(
    {
        role: key.public_key().public_bytes(Encoding.Raw, PublicFormat.Raw)
        for role, key in KEYS.items()
    }
)
BIG = 10**9


SEQUENCE, EXPIRES_NS = 1_700_000_000_123_456_789, 1_800_000_000_000_000_000


def serialized(
    body: bytes,
    role: str = "ratemap",
    tail: bytes = b"",
    sequence: int = SEQUENCE,
    expires_ns: int = EXPIRES_NS,
) -> bytes:
    """A little-endian CDR message (``body`` 8-aligned) ending in the envelope fields and the
    placeholder signature, then ``tail`` (rclpy may return a buffer longer than the message)."""
    return (
        b"\x00\x01\x00\x00"
        + body
        + envelope.envelope_fields(role, sequence, expires_ns)
        + bytes(-(len(role) + 1) % 4)  # padding to the signature's length
        + envelope.SIGNATURE_PREFIX
        + envelope.placeholder_signature()
        + tail
    )


def sealed(body: bytes = b"cells123" * 10, topic: str = TOPIC, role: str = "ratemap") -> bytes:
    return envelope.seal(serialized(body, role), topic, role, SEQUENCE, EXPIRES_NS, KEYS[role].sign)


@pytest.mark.parametrize("role", ["ratemap", "allocator"])  # two paddings
def test_a_sealed_message_passes_and_keeps_its_body(role: str) -> None:
    message = serialized(b"abcdefgh", role, tail=b"\xff" * 100)
    raw = envelope.seal(message, TOPIC, role, SEQUENCE, EXPIRES_NS, KEYS[role].sign)
    assert envelope.check_bytes(raw, TOPIC, role, TRUST, BIG) is None
    assert len(raw) == len(message) - 100  # cut where the message ends
    assert raw[:-64] == message[: len(raw) - 64]  # only the signature's bytes changed


@given(st.integers(min_value=0), st.integers(min_value=1, max_value=255))
def test_any_changed_byte_is_a_forgery(position: int, flip: int) -> None:
    raw = bytearray(sealed())
    position %= len(raw)
    raw[position] ^= flip
    assert envelope.check_bytes(bytes(raw), TOPIC, "ratemap", TRUST, BIG) in ("forged", "unsigned")


def test_a_genuine_message_replayed_on_another_topic_or_under_another_role_is_forged() -> None:
    raw = sealed(topic="/ccav/cell_maps/gamma_40")
    assert envelope.check_bytes(raw, TOPIC, "ratemap", TRUST, BIG) == "forged"
    assert envelope.check_bytes(sealed(role="allocator"), TOPIC, "ratemap", TRUST, BIG) == "forged"
    assert envelope.check_bytes(sealed(), TOPIC, "nobody", TRUST, BIG) == "forged"


def test_size_and_form_are_refused_without_a_signature_check() -> None:
    class NoVerify:
        def verify(self, *_args) -> bool:
            raise AssertionError("verified a message that its size or form refuses")

    raw = sealed(b"x" * 1000)
    assert envelope.check_bytes(raw, TOPIC, "ratemap", NoVerify(), len(raw) - 1) == "oversized"
    unsigned = b"\x00\x01\x00\x00" + b"body" + struct.pack("<I", 0)  # signature empty
    assert envelope.check_bytes(unsigned, TOPIC, "ratemap", NoVerify(), BIG) == "unsigned"
    big_endian = b"\x00\x00" + raw[2:]
    assert envelope.check_bytes(big_endian, TOPIC, "ratemap", NoVerify(), BIG) == "unsigned"
    assert envelope.check_bytes(raw[:20], TOPIC, "ratemap", NoVerify(), BIG) == "unsigned"
    with pytest.raises(ValueError):
        envelope.seal(unsigned, TOPIC, "ratemap", SEQUENCE, EXPIRES_NS, KEYS["ratemap"].sign)


def signed_with(sequence: int, expires_ns: int, role: str = "ratemap") -> bytes:
    return envelope.seal(
        serialized(b"cells123", role, b"\xff" * 7, sequence, expires_ns),
        TOPIC,
        role,
        sequence,
        expires_ns,
        KEYS[role].sign,
    )


def test_the_envelope_fields_are_read_from_the_bytes() -> None:
    assert envelope.signed_fields(sealed(), "ratemap") == (SEQUENCE, EXPIRES_NS)
    assert envelope.signed_fields(sealed(role="allocator"), "allocator") == (SEQUENCE, EXPIRES_NS)
    assert envelope.signed_fields(sealed(), "allocator") is None  # another role's key_id
    assert envelope.signed_fields(b"\x00\x01\x00\x00", "ratemap") is None


def test_freshness_refuses_another_signer_a_replay_and_an_expired_message() -> None:
    now_ns = time.time_ns()
    fresh = Freshness()
    assert fresh.admit(signed_with(5, now_ns + 10, "allocator"), "ratemap", now_ns) == (
        "wrong_signer"
    )
    assert fresh.admit(signed_with(5, now_ns - 1), "ratemap", now_ns) == "expired"
    assert fresh.admit(signed_with(5, now_ns + 10), "ratemap", now_ns) is None
    assert fresh.admit(signed_with(5, now_ns + 10), "ratemap", now_ns) == "replayed"
    assert fresh.admit(signed_with(4, now_ns + 10), "ratemap", now_ns) == "replayed"
    assert fresh.admit(signed_with(6, now_ns + 10), "ratemap", now_ns) is None
    assert fresh.last_sequence == 6


@pytest.mark.ros
@pytest.mark.parametrize("name", ["manhattan", "city"])
def test_genuine_maps_fit_their_bounds_and_the_reported_forgery_does_not(name: str) -> None:
    """Every packaged scenario's model cell maps serialize within the GammaCellMap bound (with
    their placeholder signature); the issue's forged map of 21 x 50,000 segments exceeds
    Manhattan's, so it is refused before any decoding or hashing."""
    from builtin_interfaces.msg import Time
    from rclpy.serialization import serialize_message

    from ccav_msgs.action import TrackRoute
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage
    from ccav_ros.conversions import cell_map_to_msg, esm_to_msg

    scenario = load_scenario(None if name == "manhattan" else name)
    bounds = MessageSizeBounds.of(scenario.network, len(scenario.bs_xy_m))

    for cell_map in model_cell_maps(scenario, scenario.gamma_levels_mbps):
        message = cell_map_to_msg(cell_map, Time(sec=1), scenario.bin_length_m, 0)
        message.key_id, message.signature = "ratemap", envelope.placeholder_signature()
        size = len(serialize_message(message))
        assert size <= bounds.max_bytes("GammaCellMap") / 4, (cell_map.gamma_mbps, size)
    esm = esm_to_msg(scenario.esm_speeds_mps, 1, Time(sec=1))
    esm.key_id, esm.signature = "allocator", envelope.placeholder_signature()
    assert len(serialize_message(esm)) <= bounds.max_bytes("EffectiveSpeedMap")
    feedback = TrackRoute.Impl.FeedbackMessage()  # a route through every segment
    feedback.feedback.segment_ids = list(range(scenario.network.n_segments))
    assert len(serialize_message(feedback)) <= bounds.max_bytes("TrackRoute_FeedbackMessage")
    if name == "manhattan":
        forged = GammaCellMap(
            cells=[
                GammaCell(
                    cell_id=i,
                    segments=[SegmentCoverage(segment_id=s, end_m=1.0) for s in range(50_000)],
                )
                for i in range(21)
            ]
        )
        assert len(serialize_message(forged)) > bounds.max_bytes("GammaCellMap")


@pytest.mark.ros
def test_a_map_of_thousands_of_pockets_fits_the_bound(tmp_path) -> None:
    """Shadowing noise flips 10 % of every BS's bins on an OSM net (DRT): thousands of covered
    runs, each its own cell or run; the map still serializes within the GammaCellMap bound, so
    the bound refuses forgeries, not the rate map's real maps."""
    import numpy as np
    import sumo
    from builtin_interfaces.msg import Time
    from rclpy.serialization import serialize_message

    from ccav_core.cells.bins import BinLayout
    from ccav_core.cells.builder import CellBuilder
    from ccav_core.cells.model_cells import model_covered_bins
    from ccav_ros.conversions import cell_map_to_msg

    scenario_file = tmp_path / "drt.yaml"
    scenario_file.write_text(
        f"network: {{kind: sumo, path: '{sumo.SUMO_HOME}/tools/game/DRT/osm.net.xml'}}\n"
        "base_stations: {count: 9}\nesm: {kind: random}\n"
    )
    scenario = load_scenario(str(scenario_file))
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    clean = model_covered_bins(
        layout,
        scenario.radio_model(),
        scenario.esm_speeds_mps,
        scenario.gamma_mbps,
        scenario.epsilon,
    )
    noisy = clean ^ (np.random.default_rng(7).random(clean.shape) < 0.1)
    builder = CellBuilder(layout, scenario.bs_xy_m)
    assert len(builder.covered_runs(noisy).bs) > 3000
    cells = builder.build(noisy, scenario.gamma_mbps, scenario.epsilon)
    message = cell_map_to_msg(cells, Time(sec=1), scenario.bin_length_m, 0)
    message.key_id, message.signature = "ratemap", envelope.placeholder_signature()
    bounds = MessageSizeBounds.of(scenario.network, len(scenario.bs_xy_m))
    assert len(serialize_message(message)) <= bounds.max_bytes("GammaCellMap")
