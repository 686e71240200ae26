"""`ccav eval` of a recording with malformed messages on every topic it decodes: each is skipped
and counted by topic (one line), the rest is evaluated, and the command never crashes."""

from __future__ import annotations

from conftest import ccav_in_process
from view_bag import _messages

BAD_CDR = b"\x00\x01\x00\x00" + b"\xff" * 7  # a CDR header, then nothing a message can hold
TRIPS = 3
MALFORMED = {  # topic -> (its type, how many malformed copies)
    "/ccav/trip_results": ("ccav_msgs/msg/TripResult", 2),
    "/ccav/bs_0/cell_control": ("ccav_msgs/msg/CellControl", 1),
    "/ccav/track_route/_action/feedback": ("ccav_msgs/action/TrackRoute_FeedbackMessage", 1),
    "/ccav/scenario": ("ccav_msgs/msg/Scenario", 1),
}


def write_bag(path) -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter
    from ccav_msgs.msg import TripResult

    writer = BagWriter(path)
    start_ns = 1_800_000_000_000_000_000
    records = [(t, ty, serialize_message(m), s) for t, ty, m, s in _messages(True, True)]
    gamma = next(topic for topic, *_ in records if topic.startswith("/ccav/cell_maps/"))
    records.append((gamma, "ccav_msgs/msg/GammaCellMap", BAD_CDR, 4.0))  # the last map: bad
    for trip in range(TRIPS):
        result = TripResult(
            av_id=f"av_{trip}",
            trip_id=trip,
            algorithm="two_layer",
            route_found=True,
            success=True,
            gamma_mbps=float(gamma.rsplit("_", 1)[1]),
            trip_duration_s=100.0 + trip,
            covered_fraction=1.0,
            segment_ids=[0, 1],
        )
        records.append(
            ("/ccav/trip_results", "ccav_msgs/msg/TripResult", serialize_message(result), 3.0)
        )
    for topic, (type_name, copies) in MALFORMED.items():
        records += [(topic, type_name, BAD_CDR, 5.0 + i) for i in range(copies)]
    for topic, type_name, data, time_s in sorted(records, key=lambda r: r[3]):
        writer.add_topic(topic, type_name)
        writer.write(topic, data, start_ns + int(time_s * 1e9), start_ns + int(time_s * 1e9))
    writer.close()


def test_malformed_messages_are_skipped_counted_and_the_rest_evaluated(tmp_path) -> None:
    bag = tmp_path / "malformed.mcap"
    write_bag(bag)
    result = ccav_in_process("eval", str(bag), "--output", str(tmp_path / "out"))
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr
    assert f", {TRIPS} trips" in result.stdout.splitlines()[0]  # the genuine ones only
    skipped = next(
        line for line in result.stdout.splitlines() if line.startswith("malformed messages")
    )
    gamma_topic = "/ccav/cell_maps/gamma_"
    assert gamma_topic in skipped  # the last map was bad: the one before it was used
    for topic, (_type, copies) in MALFORMED.items():
        assert f"{topic} {copies}" in skipped, skipped
    # the cell map before the bad last one was used: the route map is drawn on it
    assert (tmp_path / "out" / "route_map.png").exists()
