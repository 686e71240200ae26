"""The recorder records real traffic from separate processes; mcap and rosbags decode it."""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess

import pytest
import yaml
from conftest import private_domain, run_helper, wait_for
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.serialization import deserialize_message
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from ccav_bringup.bag import bag_info, iter_raw_messages, recover
from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_msgs.srv import GetRoute
from ccav_ros.interfaces import interface_class

pytestmark = pytest.mark.ros
REPORTS = 200
CALLS = 3


def start_node(spec: NodeSpec, log: pathlib.Path) -> subprocess.Popen:
    return subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=open(log, "w"),
        stderr=subprocess.STDOUT,
    )


def start_recorder(path: pathlib.Path, tmp_path: pathlib.Path) -> subprocess.Popen:
    return start_node(
        NodeSpec(
            "ccav_bringup",
            "recorder_node",
            "",
            "recorder",
            parameters={"output": str(path), "flush_period_s": 0.5},
        ),
        tmp_path / "recorder.log",
    )


def wait_done(process: subprocess.Popen) -> list[str]:
    lines = []
    for line in process.stdout:
        lines.append(line.strip())
        if line.strip() in ("done", "no router"):
            return lines
    raise AssertionError(f"helper ended early: {lines}")


@pytest.fixture(scope="module")
def recorded_bag(tmp_path_factory):
    """A bag of a publisher process, a router process and the recorder process, recorded once
    for the tests that read it (on a private domain, as ``ros_domain`` gives a test)."""
    with private_domain() as domain_id, pytest.MonkeyPatch.context() as environment:
        environment.setenv("ROS_DOMAIN_ID", str(domain_id))
        return record_traffic(tmp_path_factory.mktemp("recorded"))


def record_traffic(tmp_path: pathlib.Path) -> pathlib.Path:
    bag = tmp_path / "traffic.mcap"
    # transient-local data published before the recorder exists must still be recorded
    publisher = run_helper(
        "publisher",
        str(REPORTS),
        "--calls",
        str(CALLS),
        "--rate-hz",
        "400",
        stdout=subprocess.PIPE,
        text=True,
    )
    router = start_node(
        NodeSpec("ccav_router", "router_node", "", "router"), tmp_path / "router.log"
    )
    recorder = start_recorder(bag, tmp_path)
    try:
        lines = wait_done(publisher)
        assert lines[-1] == "done", lines

        def recorded(topic: str) -> int:  # read from the flushed chunks of the open file
            return {t.topic: t.message_count for t in bag_info(bag).topics}.get(topic, 0)

        wait_for(
            lambda: (
                recorded("/ccav/get_route/_service_event") >= 2 * CALLS
                and recorded("/ccav/rate_reports") >= REPORTS
            ),
            what="every message flushed",
        )
        recorder.send_signal(signal.SIGINT)
        assert recorder.wait(timeout=30) == 0
    finally:
        for process in (publisher, router, recorder):
            process.send_signal(signal.SIGINT)
            process.wait(timeout=30)
    return bag


def test_the_recorder_loads_its_fast_dds_profile(recorded_bag) -> None:
    """Fast DDS parses config/recorder_fastdds.xml (a malformed profile is logged and ignored:
    its readers would wait 5 ms before acknowledging a heartbeat)."""
    log = (recorded_bag.parent / "recorder.log").read_text()
    assert "recording /ccav/**" in log
    assert "XMLPARSER" not in log, log


def test_bag_is_rosbag2_shaped(recorded_bag) -> None:
    with open(recorded_bag, "rb") as stream:
        reader = make_reader(stream)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    channels = {c.topic: c for c in summary.channels.values()}
    assert {c.message_encoding for c in channels.values()} == {"cdr"}
    qos = yaml.safe_load(channels["/ccav/bs_7/cell_control"].metadata["offered_qos_profiles"])
    assert qos[0]["durability"] == "transient_local" and qos[0]["reliability"] == "reliable"
    info = bag_info(recorded_bag)
    counts = {t.topic: t.message_count for t in info.topics}
    assert counts["/ccav/rate_reports"] == REPORTS and counts["/ccav/bs_7/cell_control"] == 1
    assert counts["/ccav/get_route/_service_event"] == 2 * CALLS  # request received + response sent


def test_mcap_reader_decodes_what_was_published(recorded_bag) -> None:
    """mcap's reader yields the raw CDR; rclpy decodes every message, mcap_ros2 the topics."""
    with open(recorded_bag, "rb") as stream:
        records = [
            (schema.name, channel.topic, message)
            for schema, channel, message in make_reader(stream).iter_messages()
        ]
    decoded = {}
    for type_name, topic, message in records:
        assert message.publish_time > 0 and message.log_time >= message.publish_time - 10**9
        decoded.setdefault(topic, []).append(
            deserialize_message(message.data, interface_class(type_name))
        )
    assert [m.offset_m for m in decoded["/ccav/rate_reports"]] == [float(i) for i in range(REPORTS)]
    fifth = decoded["/ccav/rate_reports"][5]
    assert (fifth.segment_id, fifth.offset_m, fifth.rate_mbps, fifth.av_id) == (
        5,
        5.0,
        60.0,
        "av_1",
    )
    events = decoded["/ccav/get_route/_service_event"]
    assert sorted(e.request[0].start_intersection for e in events if e.request) == list(
        range(CALLS)
    )
    assert {e.response[0].status for e in events if e.response} == {
        GetRoute.Response.STATUS_NO_CELL_MAP
    }
    # mcap_ros2 builds its decoders from the recorded ros2msg schemas alone (it rejects the
    # underscore in service event type names, so it is used on the message topics)
    with open(recorded_bag, "rb") as stream:
        dynamic = [
            d.offset_m
            for _s, _c, _m, d in make_reader(
                stream, decoder_factories=[DecoderFactory()]
            ).iter_decoded_messages(topics=["/ccav/rate_reports"])
        ]
    assert dynamic == [float(i) for i in range(REPORTS)]


def test_rosbags_decodes_what_was_published(recorded_bag) -> None:
    with AnyReader([recorded_bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        topics = {c.topic: c for c in reader.connections}
        assert topics["/ccav/rate_reports"].msgcount == REPORTS
        decoded = [
            reader.deserialize(raw, c.msgtype)
            for c, _t, raw in reader.messages(connections=[topics["/ccav/rate_reports"]])
        ]
        assert [m.offset_m for m in decoded] == [float(i) for i in range(REPORTS)]
        control = [
            reader.deserialize(raw, c.msgtype)
            for c, _t, raw in reader.messages(connections=[topics["/ccav/bs_7/cell_control"]])
        ]
        assert control[0].bs_id == 7 and control[0].optimal_speed_mps == 12.5
        # rosbags registers the service event type under "ccav_msgs/srv/msg/GetRoute_Event"
        event_type = next(k for k in reader.typestore.fielddefs if k.endswith("/GetRoute_Event"))
        events = [
            reader.typestore.deserialize_cdr(raw, event_type)
            for _c, _t, raw in reader.messages(
                connections=[topics["/ccav/get_route/_service_event"]]
            )
        ]
        assert sorted(e.request[0].start_intersection for e in events if len(e.request)) == list(
            range(CALLS)
        )


def test_kill_9_recording_is_readable_and_recoverable(ros_domain, tmp_path) -> None:
    bag = tmp_path / "killed.mcap"
    publisher = run_helper(
        "publisher", "300", "--rate-hz", "600", stdout=subprocess.PIPE, text=True
    )
    recorder = start_recorder(bag, tmp_path)
    try:
        assert wait_done(publisher)[-1] == "done"
        wait_for(
            lambda: bag_info(bag).message_count >= 301,
            timeout_s=10,
            what="a flush of every message",
        )
        recorder.send_signal(signal.SIGKILL)
        recorder.wait(timeout=10)
    finally:
        for process in (publisher, recorder):
            process.send_signal(signal.SIGINT)
            process.wait(timeout=30)
    torn = bag_info(bag)
    assert not torn.complete
    fixed = tmp_path / "fixed.mcap"
    assert recover(bag, fixed) == torn.message_count
    info = bag_info(fixed)
    assert (
        info.complete
        and {t.topic: t.message_count for t in info.topics}["/ccav/rate_reports"] == 300
    )
    with AnyReader([fixed], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        assert sum(1 for _ in reader.messages()) == torn.message_count


class InProcess:
    """A RecorderNode, a source node for publishers, and an executor spun only on demand (so a
    test decides when the recorder takes its messages)."""

    def __init__(self, context, path: pathlib.Path, parameters: dict) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter

        from ccav_bringup.recorder_node import RecorderNode

        self.path = path
        overrides = [Parameter(k, value=v) for k, v in {"output": str(path), **parameters}.items()]
        self.recorder = RecorderNode(
            context=context, namespace="/ccav", parameter_overrides=overrides
        )
        self.source = rclpy.create_node("source", namespace="/ccav", context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.recorder)
        self._closed = False

    def report_publishers(self, count: int) -> list:
        from ccav_msgs.msg import RateReport
        from ccav_ros.qos import REPORT_QOS

        writers = [
            self.source.create_publisher(RateReport, "rate_reports", REPORT_QOS)
            for _ in range(count)
        ]
        assert self.spin_until(lambda: all(w.get_subscription_count() for w in writers))
        return writers

    def spin_until(self, condition, timeout_s: float = 30.0) -> bool:
        return wait_for(
            lambda: self.executor.spin_once(timeout_sec=0.05) or condition(), timeout_s=timeout_s
        )

    def recorded(self) -> dict[str, int]:
        """Messages per topic in the finished bag (closes the recorder)."""
        self.close()
        return {t.topic: t.message_count for t in bag_info(self.path).topics}

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.recorder.close()
            self.executor.shutdown()
            self.recorder.destroy_node()
            self.source.destroy_node()


@pytest.fixture
def in_process(ros_context, tmp_path):
    """`start(**parameters)` -> an InProcess recorder writing tmp_path/run.mcap; closed after."""
    started: list[InProcess] = []

    def start(**parameters) -> InProcess:
        started.append(InProcess(ros_context, tmp_path / "run.mcap", parameters))
        return started[-1]

    yield start
    for recording in started:
        recording.close()


def test_oversized_messages_are_counted_not_recorded(in_process) -> None:
    """A hostile 50 MB request reaches the introspection topic before the router refuses it: the
    recorder keeps the bag small and counts what it left out."""
    recording = in_process(max_service_event_bytes=1000)
    node = recording.recorder
    node._writer.add_topic("/ccav/get_route/_service_event", "ccav_msgs/srv/GetRoute_Event")
    node._writer.add_topic("/ccav/esm", "ccav_msgs/msg/EffectiveSpeedMap")
    events, esm = (node._make_record(t) for t in ("/ccav/get_route/_service_event", "/ccav/esm"))
    events(b"x" * 1000, 0, 0)
    events(b"x" * 1001, 0, 0)
    esm(b"x" * 5000, 0, 0)  # other topics: max_message_bytes (64 MiB)
    assert node._diagnostics.counts["skipped_oversized"] == 1
    counts = recording.recorded()
    assert (counts["/ccav/get_route/_service_event"], counts["/ccav/esm"]) == (1, 1)


def test_one_wake_up_records_every_ready_message(in_process) -> None:
    """A burst queued while the recorder was busy is taken in a few wake-ups (each takes all
    ready messages), every message is written and none is counted lost."""
    import time

    from ccav_msgs.msg import RateReport

    recording = in_process()
    recorder = recording.recorder
    wake_ups = []
    drain = recorder._drain
    recorder._drain = lambda *args: (wake_ups.append(1), drain(*args))[1]  # drain calls
    (publisher,) = recording.report_publishers(1)
    wake_ups.clear()
    for index in range(500):
        publisher.publish(RateReport(av_id="av", bs_id=1, segment_id=index, rate_mbps=55.0))
    time.sleep(1.0)  # queued at the recorder's reader while it does not spin
    assert recording.spin_until(lambda: recorder._writer.message_count >= 500)
    assert recorder._writer.message_count == 500
    assert 1 <= len(wake_ups) < 500
    assert recorder._diagnostics.counts["lost"] == 0
    assert recording.recorded()["/ccav/rate_reports"] == 500


@pytest.mark.parametrize("writers", [1, 2])
def test_every_lost_message_is_counted(in_process, writers: int) -> None:
    """One writer, and two on one topic, overflow a 10-deep reader history while the recorder
    does not spin: the recorder counts, from each writer's sequence numbers, exactly the
    messages that were sent and not recorded."""
    import time

    from rclpy.serialization import serialize_message

    from ccav_msgs.msg import RateReport

    burst = 300
    recording = in_process(queue_depth=10)
    recorder = recording.recorder
    publishers = recording.report_publishers(writers)
    report = serialize_message(RateReport(av_id="av", bs_id=1, rate_mbps=55.0))
    for writer in publishers:  # each writer's first message: where its sequence starts
        writer.publish(report)
    assert recording.spin_until(lambda: recorder._writer.message_count == writers)
    for _ in range(burst):  # interleaved, while the recorder does not take anything
        for writer in publishers:
            writer.publish(report)
    time.sleep(0.5)
    assert recording.spin_until(
        lambda: sorted(recorder._last_sequence.values()) == [burst + 1] * writers
    )
    sent, recorded = writers * (burst + 1), recorder._writer.message_count
    assert recorded < sent  # the history overflowed: a real loss
    assert recorder._diagnostics.counts["lost"] == sent - recorded
    gids = {
        bytes(p.endpoint_gid)
        for p in recording.source.get_publishers_info_by_topic(publishers[0].topic_name)
    }
    assert set(recorder._last_sequence) == gids  # the writers as DDS names them
    assert recording.recorded()["/ccav/rate_reports"] == recorded


def test_a_message_larger_than_the_kept_take_buffer_is_recorded_whole(in_process) -> None:
    """A 2 MiB message grows the reused take buffer, which is shrunk back after it; the messages
    before and after it are recorded byte for byte too."""
    from rclpy.serialization import serialize_message

    from ccav_msgs.msg import RateReport
    from ccav_ros.raw_take import KEPT_BUFFER_BYTES

    recording = in_process()
    (publisher,) = recording.report_publishers(1)
    sent = [
        serialize_message(RateReport(av_id=name, bs_id=1))
        for name in ("small", "x" * (2 * KEPT_BUFFER_BYTES), "after")
    ]
    for data in sent:
        publisher.publish(data)
    assert recording.spin_until(lambda: recording.recorder._writer.message_count >= 3)
    recording.close()
    recorded = iter_raw_messages(recording.path)
    assert [
        data for topic, _type, data, _l, _p in recorded if topic == "/ccav/rate_reports"
    ] == sent
