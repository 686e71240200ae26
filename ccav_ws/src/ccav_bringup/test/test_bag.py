"""BagWriter, message definitions, torn-file reading and recovery (no DDS)."""

from __future__ import annotations

import pathlib

import pytest
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from ccav_bringup.bag import (
    BagWriter,
    NotAnMcapFile,
    bag_info,
    bag_info_document,
    format_bag_info,
    iter_raw_messages,
    message_definition,
    qos_profiles_yaml,
    recover,
)
from ccav_bringup.evaluate import NotAnEvaluableBag, evaluate
from ccav_bringup.recorder_node import qos_map
from ccav_msgs.msg import GammaCell, GammaCellMap, RateReport, SegmentCoverage
from ccav_ros.qos import MAP_QOS, STREAM_QOS

REPORT = "ccav_msgs/msg/RateReport"


def test_definition_lists_each_dependency_once_depth_first() -> None:
    text = message_definition("ccav_msgs/msg/GammaCellMap")
    headers = [line for line in text.splitlines() if line.startswith("MSG: ")]
    assert headers[:2] == ["MSG: std_msgs/Header", "MSG: builtin_interfaces/Time"]
    assert len(headers) == len(set(headers))
    assert {
        "MSG: ccav_msgs/GammaCell",
        "MSG: ccav_msgs/SegmentCoverage",
        "MSG: ccav_msgs/CoreNode",
        "MSG: geometry_msgs/Point",
    } <= set(headers)
    assert text.startswith(
        pathlib.Path(__file__)
        .parents[2]
        .joinpath("ccav_msgs", "msg", "GammaCellMap.msg")
        .read_text()
        .rstrip("\n")
    )


def test_service_event_definition_names_request_and_response() -> None:
    text = message_definition("ccav_msgs/srv/GetRoute_Event")
    assert text.splitlines()[:3] == [
        "service_msgs/ServiceEventInfo info",
        "ccav_msgs/GetRoute_Request[<=1] request",
        "ccav_msgs/GetRoute_Response[<=1] response",
    ]
    assert "MSG: ccav_msgs/GetRoute_Response" in text and "uint8 STATUS_OK = 0" in text


def write_reports(writer: BagWriter, first: int, count: int) -> None:
    for index in range(first, first + count):
        data = serialize_message(RateReport(av_id="a", offset_m=float(index), rate_mbps=50.0))
        writer.write("/ccav/rate_reports", data, 1_000 + index, 900 + index)


def test_written_bag_decodes_with_rosbags(tmp_path) -> None:
    path = tmp_path / "b.mcap"
    writer = BagWriter(path)
    writer.add_topic("/ccav/rate_reports", REPORT, qos_profiles_yaml([qos_map(STREAM_QOS)]))
    cell_map = GammaCellMap(
        revision=4,
        gamma_mbps=55.0,
        cells=[
            GammaCell(
                bs_id=2,
                intersection_ids=[3, 4],
                segments=[SegmentCoverage(segment_id=1, end_m=5.0)],
            )
        ],
    )
    writer.add_topic(
        "/ccav/cell_maps/gamma_55",
        "ccav_msgs/msg/GammaCellMap",
        qos_profiles_yaml([qos_map(MAP_QOS)]),
    )
    writer.write("/ccav/cell_maps/gamma_55", serialize_message(cell_map), 5, 5)
    write_reports(writer, 0, 10)
    writer.close()
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        decoded = {
            c.topic: [reader.deserialize(raw, c.msgtype) for c2, _t, raw in reader.messages([c])]
            for c in reader.connections
        }
    assert [m.offset_m for m in decoded["/ccav/rate_reports"]] == [float(i) for i in range(10)]
    assert decoded["/ccav/cell_maps/gamma_55"][0].cells[0].segments[0].end_m == 5.0
    info = bag_info(path)
    assert (
        info.complete
        and info.message_count == 11
        and info.duration_s == pytest.approx((1009 - 5) / 1e9)
    )


def test_torn_bag_keeps_every_flushed_chunk(tmp_path) -> None:
    """A killed writer loses at most the chunk it had not flushed."""
    path = tmp_path / "torn.mcap"
    writer = BagWriter(path)
    writer.add_topic("/ccav/rate_reports", REPORT, qos_profiles_yaml([qos_map(STREAM_QOS)]))
    write_reports(writer, 0, 40)
    writer.flush()
    write_reports(writer, 40, 25)
    writer.flush()
    flushed_size = path.stat().st_size
    write_reports(writer, 65, 30)
    writer.flush()
    # the third chunk is cut in the middle, as a kill -9 during a write would leave it
    torn = tmp_path / "cut.mcap"
    third_chunk_bytes = path.stat().st_size - flushed_size
    assert third_chunk_bytes > 200
    torn.write_bytes(path.read_bytes()[: flushed_size + 100])
    info = bag_info(torn)
    assert not info.complete and info.message_count == 65
    fixed = tmp_path / "fixed.mcap"
    assert recover(torn, fixed) == 65
    with AnyReader([fixed], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        offsets = [reader.deserialize(raw, c.msgtype).offset_m for c, _t, raw in reader.messages()]
    assert offsets == [float(i) for i in range(65)]


def write_control_bag(path: pathlib.Path) -> None:
    """Topics /ccav/bs_<i> for i = 10, 2, 1 (in that order) and a service event topic."""
    writer = BagWriter(path)
    topics = [f"/ccav/bs_{i}/reports" for i in (10, 2, 1)]
    for topic in topics:
        writer.add_topic(topic, REPORT, qos_profiles_yaml([qos_map(STREAM_QOS)]))
    writer.add_topic(
        "/ccav/get_route/_service_event",
        "ccav_msgs/srv/GetRoute_Event",
        qos_profiles_yaml([qos_map(MAP_QOS)]),
    )
    for index in range(4):
        for topic in topics:
            writer.write(
                topic,
                serialize_message(RateReport(av_id="a")),
                1_765_761_825_000_000_000 + index * 10**9,
                0,
            )
    writer.close()


def test_bag_info_has_what_ros2_bag_info_shows_in_natural_topic_order(tmp_path) -> None:
    path = tmp_path / "good.mcap"
    write_control_bag(path)
    info = bag_info(path)
    assert info.complete and info.message_count == 12 and info.duration_s == 3.0
    assert [t.topic for t in info.topics] == [
        "/ccav/bs_1/reports",
        "/ccav/bs_2/reports",
        "/ccav/bs_10/reports",
        "/ccav/get_route/_service_event",
    ]
    text = format_bag_info(info).splitlines()
    assert text[:4] == [
        "Files:             good.mcap",
        f"Bag size:          {path.stat().st_size / 1024:.1f} KiB",
        "Storage id:        mcap",
        "Duration:          3.000000000s",
    ]
    assert text[4].startswith("Start:") and text[4].endswith("(1765761825.000000000)")
    assert text[5].endswith("(1765761828.000000000)") and text[6] == "Messages:          12"
    assert text[7] == (
        "Topic information: Topic: /ccav/bs_1/reports | Type: ccav_msgs/msg/RateReport | Count: 4 | "
        "Serialization Format: cdr"
    )
    assert text[9].startswith("                   Topic: /ccav/bs_10/reports |")
    assert text[10:] == [
        "Service:           1",
        "Service information: Service: /ccav/get_route | "
        "Type: ccav_msgs/srv/GetRoute | Event Count: 0 | Serialization Format: cdr",
    ]
    verbose = format_bag_info(info, verbose=True)
    assert (
        verbose.count("Offered QoS: reliability reliable, durability volatile, history keep_last")
        == 3
    )
    assert (
        "Offered QoS: reliability reliable, durability transient_local, history keep_last, depth 1"
        in verbose
    )
    document = bag_info_document(info)
    assert (
        document["storage_id"] == "mcap"
        and document["complete"]
        and document["message_count"] == 12
    )
    assert document["topics"][0]["offered_qos_profiles"][0]["reliability"] == "reliable"


def test_a_torn_bag_is_reported_incomplete_with_the_recover_hint(tmp_path) -> None:
    path = tmp_path / "good.mcap"
    write_control_bag(path)
    torn = tmp_path / "torn.mcap"
    torn.write_bytes(path.read_bytes()[:-200])  # the summary and footer cut off
    info = bag_info(torn)
    assert not info.complete and [t.topic for t in info.topics][:2] == [
        "/ccav/bs_1/reports",
        "/ccav/bs_2/reports",
    ]
    assert "INCOMPLETE: no summary or footer (recorder killed?)" in format_bag_info(info)
    assert f"`ccav bag recover {torn}`" in format_bag_info(info)
    with pytest.raises(NotAnEvaluableBag, match=f"torn recording .*`ccav bag recover {torn}`"):
        evaluate(torn, tmp_path / "out")
    with pytest.raises(
        NotAnEvaluableBag, match=r"needs /ccav/trip_results .*record a `ccav demo` run"
    ):
        evaluate(path, tmp_path / "out")  # complete, but not a demo recording: no recover hint


@pytest.mark.parametrize("content", [b"not a bag\n", b"", b"\x89MCAP1\r\n" + bytes(40)])
def test_a_file_without_the_mcap_magic_is_not_an_mcap_file(tmp_path, content) -> None:
    path = tmp_path / "x.mcap"
    path.write_bytes(content)
    for read in (
        bag_info,
        lambda p: list(iter_raw_messages(p)),
        lambda p: recover(p, tmp_path / "r.mcap"),
    ):
        with pytest.raises(NotAnMcapFile, match="x.mcap: not an MCAP file"):
            read(path)
    assert not (tmp_path / "r.mcap").exists()


def test_bag_info_shows_the_ros_distro_rosbag2_recorded(tmp_path) -> None:
    path = tmp_path / "rosbag2.mcap"
    writer = BagWriter(path)
    writer.add_topic("/ccav/rate_reports", REPORT)
    write_reports(writer, 0, 2)
    writer._writer.add_metadata(
        "rosbag2", {"serialized_metadata": "", "ROS_DISTRO": "jazzy"}
    )  # as rosbag2 writes
    writer.close()
    info = bag_info(path)
    assert (
        info.ros_distro == "jazzy"
        and "ROS Distro:        jazzy" in format_bag_info(info).splitlines()
    )
    assert bag_info_document(info)["ros_distro"] == "jazzy"


ACTION_TOPICS = {  # topic -> type, as the router's action server and its introspection publish
    "/ccav/track_route/_action/feedback": "ccav_msgs/action/TrackRoute_FeedbackMessage",
    "/ccav/track_route/_action/send_goal/_service_event": "ccav_msgs/action/TrackRoute_SendGoal_Event",
    "/ccav/track_route/_action/get_result/_service_event": "ccav_msgs/action/TrackRoute_GetResult_Event",
}


def test_action_feedback_goals_and_results_have_ros2msg_schemas_that_decode(tmp_path) -> None:
    """The recorder can record /ccav/track_route (it logged "unsupported interface type"): each
    part's schema comes from TrackRoute.action, parses in rosbags' ros2msg reader with the
    fields of the generated class, and the recorded CDR decodes."""
    from rclpy.serialization import deserialize_message

    from ccav_msgs.action import TrackRoute
    from ccav_ros.interfaces import interface_class

    feedback = TrackRoute.Impl.FeedbackMessage()
    feedback.goal_id.uuid = [9] * 16
    feedback.feedback.route_revision, feedback.feedback.segment_ids = 2, [4, 5]
    goal = TrackRoute.Impl.SendGoalService.Event()
    request = TrackRoute.Impl.SendGoalService.Request()
    request.goal.av_id, request.goal.algorithm = "av_3", "greedy_cc"
    goal.request = [request]
    result = TrackRoute.Impl.GetResultService.Event()
    response = TrackRoute.Impl.GetResultService.Response(status=4)
    response.result.reroutes = 2
    result.response = [response]
    path = tmp_path / "action.mcap"
    writer = BagWriter(path)
    for (topic, type_name), message in zip(ACTION_TOPICS.items(), (feedback, goal, result)):
        writer.add_topic(topic, type_name)
        writer.write(topic, serialize_message(message), 1, 1)
    writer.close()
    definition = message_definition(ACTION_TOPICS["/ccav/track_route/_action/feedback"])
    assert definition.splitlines()[:2] == [
        "unique_identifier_msgs/UUID goal_id",
        "ccav_msgs/TrackRoute_Feedback feedback",
    ]
    assert "MSG: ccav_msgs/TrackRoute_Feedback" in definition
    assert "uint8 REASON_FASTER = 2" in definition
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        fields = {
            c.msgtype: [name for name, _ in reader.typestore.fielddefs[c.msgtype][1]]
            for c in reader.connections
        }
        nested = [n for n, _ in reader.typestore.fielddefs["ccav_msgs/msg/TrackRoute_Feedback"][1]]
    for type_name in ACTION_TOPICS.values():
        assert fields[type_name] == list(interface_class(type_name).get_fields_and_field_types())
    assert nested == list(TrackRoute.Feedback.get_fields_and_field_types())
    decoded = {
        topic: deserialize_message(data, interface_class(type_name))
        for topic, type_name, data, _log, _publish in iter_raw_messages(path)
    }
    topics = list(ACTION_TOPICS)
    assert list(decoded[topics[0]].feedback.segment_ids) == [4, 5]
    assert decoded[topics[1]].request[0].goal.algorithm == "greedy_cc"
    assert decoded[topics[2]].response[0].result.reroutes == 2
