"""BagWriter's message path writes the file mcap's own Writer.add_message writes."""

from __future__ import annotations

import pathlib
import random

from mcap.reader import make_reader
from mcap.writer import Writer

from ccav_bringup.bag import PROFILE, BagWriter, bag_info

TOPICS = ("/ccav/rate_reports", "/ccav/esm")
TYPE = "ccav_msgs/msg/RateReport"


def messages(count: int) -> list[tuple[str, bytes, int, int]]:
    """Two topics, sizes from 0 to 3 kB, log times out of order (as two readers deliver)."""
    generator = random.Random(7)
    return [
        (
            TOPICS[generator.random() < 0.3],
            generator.randbytes(generator.choice((0, 8, 60, 3000))),
            10**18 + index * 1000 + generator.randint(-5000, 5000),
            10**18 + index * 1000 - generator.randint(0, 10**6),
        )
        for index in range(count)
    ]


def test_bag_writer_writes_what_mcap_add_message_writes(tmp_path: pathlib.Path) -> None:
    """Byte for byte, over several chunks (64 kB), with a topic added after messages."""
    written = messages(3000)
    ours = BagWriter(tmp_path / "ours.mcap", chunk_size_bytes=64 * 1024)
    with open(tmp_path / "mcap.mcap", "wb") as stream:
        reference = Writer(stream, chunk_size=64 * 1024, compression=ours.compression)
        reference.start(profile=PROFILE, library="ccav_recorder")
        schema = reference.register_schema(TYPE, "ros2msg", b"")
        channels, sequence, recorded = {}, dict.fromkeys(TOPICS, 0), []
        for index, (topic, data, log_ns, publish_ns) in enumerate(written):
            if index in (0, 1000):  # the second topic appears mid-recording
                new = TOPICS[index > 0]
                ours.add_topic(new, TYPE, "qos", definition="")
                channels[new] = reference.register_channel(
                    new, "cdr", schema, {"offered_qos_profiles": "qos", "topic_type_hash": ""}
                )
            if topic not in channels:
                continue
            ours.write(topic, data, log_ns, publish_ns)
            recorded.append((topic, data))
            reference.add_message(channels[topic], log_ns, data, publish_ns, sequence[topic])
            sequence[topic] += 1
        ours.flush()  # a flush mid-way closes the open chunk in both
        reference.flush()
        ours.close()
        reference.finish()
    assert (tmp_path / "ours.mcap").read_bytes() == (tmp_path / "mcap.mcap").read_bytes()
    info = bag_info(tmp_path / "ours.mcap")
    assert info.complete and info.message_count == ours.message_count == len(recorded) > 2000
    with open(tmp_path / "ours.mcap", "rb") as stream:
        reader = make_reader(stream)
        assert reader.get_summary().statistics.chunk_count > 3
        read = [(c.topic, m.data) for _s, c, m in reader.iter_messages(log_time_order=False)]
    assert read == recorded
