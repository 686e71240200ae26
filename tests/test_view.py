"""The web view's core (scene layers from a recording) and server (bounded, read-only WebSocket)."""

from __future__ import annotations

import asyncio
import base64
import json
import os
import socket

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from view_bag import AV_COUNT, CELL_SEGMENTS, MOVED_S, START_S, write_view_bag

from ccav_bringup.commands.view import bag_records
from ccav_bringup.view_scene import LAYERS, Timeline, changed_layers
from ccav_bringup.view_server import ViewServer


@pytest.fixture(scope="module")
def timeline(tmp_path_factory) -> Timeline:
    bag = write_view_bag(tmp_path_factory.mktemp("view") / "view.mcap")
    return Timeline(bag_records(bag), step_s=0.5)


def document(layers, layer: str) -> dict:
    return json.loads(layers[layer][1])


def test_timeline_holds_roads_cells_bss_avs_routes_at_each_time(timeline) -> None:
    end = timeline.at(timeline.duration_s)
    scene, cells, routes, state = (document(end, layer) for layer in LAYERS)
    network = timeline.state.scenario.network
    # a two-way grid: each road's two segments coincide and are drawn once
    assert len(scene["roads"]) == network.n_segments // 2
    assert len(scene["bss"]) == len(timeline.state.scenario.bs_xy_m) == 2
    assert [len(c["runs"]) for c in cells["cells"]] == [len(s) for s in CELL_SEGMENTS]
    assert len(state["avs"]) == AV_COUNT
    assert [av["in_cell"] for av in state["avs"]] == [True, True, False]
    assert [load["active_avs"] for load in state["load"]] == [1, 2]  # as CellControl says
    assert [load["served_avs"] for load in state["load"]] == [2, 0]  # from the AV states
    assert state["diagnostics"]["reports_received"] == "1000"
    (route,) = routes["routes"]
    assert route["reroutes"] == 1 and [r["revision"] for r in route["revisions"]] == [0, 1]
    assert state["missing"] == []
    before = document(timeline.at(START_S), "state")["avs"]
    after = document(timeline.at(MOVED_S), "state")["avs"]
    assert len(before) == len(after) == AV_COUNT
    assert all((a["x_m"], a["y_m"]) != (b["x_m"], b["y_m"]) for a, b in zip(before, after))
    assert document(timeline.at(0.0), "state")["avs"] == []  # before the first AV state


def test_a_recording_without_cells_or_avs_says_what_is_missing(tmp_path) -> None:
    bag = write_view_bag(tmp_path / "bare.mcap", with_cells=False, with_avs=False)
    state = document(Timeline(bag_records(bag)).at(1e9), "state")
    assert any(note.startswith("no cell map") for note in state["missing"])
    assert any(note.startswith("no AVs") for note in state["missing"])


def test_a_recording_without_any_view_topic_still_serves_a_page_that_says_so(tmp_path) -> None:
    from ccav_bringup.bag import BagWriter

    writer = BagWriter(tmp_path / "empty.mcap")
    writer.close()
    timeline = Timeline(bag_records(tmp_path / "empty.mcap"))
    state = document(timeline.at(0.0), "state")
    assert state["missing"][0].startswith("no scenario")
    assert document(timeline.at(0.0), "scene") == {"layer": "scene", "version": 0}


def test_changed_layers_sends_only_what_a_client_has_not_seen(timeline) -> None:
    early, late = timeline.at(START_S), timeline.at(MOVED_S)
    sent = {layer: version for layer, version, _ in changed_layers(early, {})}
    assert set(sent) == set(LAYERS)
    again = [layer for layer, _, _ in changed_layers(late, sent)]
    assert "state" in again and "scene" not in again


# ------------------------------------------------------------------------------ the server
async def _receive_until(socket_, predicate, limit: int = 1000) -> list[dict]:
    received = []
    for _ in range(limit):
        message = await socket_.read_message()
        assert message is not None, "the server closed the connection"
        received.append(json.loads(message))
        if predicate(received[-1]):
            return received
    raise AssertionError(f"no awaited message among {limit}")


def _connect(server: ViewServer):
    from tornado.websocket import websocket_connect

    return websocket_connect(f"ws://127.0.0.1:{server.port}/ws")


def _layers(version: int) -> dict:
    return {
        layer: (
            version if layer == "state" else 1,
            json.dumps({"layer": layer, "version": version}),
        )
        for layer in LAYERS
    }


def test_a_recording_server_answers_a_seek_and_counts_a_malformed_message(timeline) -> None:
    server = ViewServer(port=0, seek=timeline.at, info={"mode": "recording"}).start()

    async def scenario() -> None:
        client = await _connect(server)
        first = await _receive_until(client, lambda m: m["layer"] == "stats")
        assert {m["layer"] for m in first} >= set(LAYERS)
        for garbage in (
            "not json",
            json.dumps({"at_s": "soon"}),
            json.dumps({"at_s": float("nan")}),
        ):
            await client.write_message(garbage)
            (error,) = await _receive_until(client, lambda m: True, limit=1)
            assert error["layer"] == "error"
        await client.write_message(json.dumps({"at_s": MOVED_S}))
        answer = await _receive_until(client, lambda m: m["layer"] == "seeked")
        (state,) = [m for m in answer if m["layer"] == "state"]
        assert len(state["avs"]) == AV_COUNT
        client.close()

    try:
        asyncio.run(scenario())
        assert server.counts["malformed_messages"] == 3
    finally:
        server.stop()


def _raw_viewer(port: int) -> socket.socket:
    """A WebSocket client that completes the handshake and then never reads."""
    raw = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    raw.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # before connect: a small window
    raw.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    raw.sendall(
        (
            f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
        ).encode()
    )
    return raw


async def _until_viewers(server: ViewServer, count: int) -> None:
    """Until the server's loop registered `count` viewers (each step yields to it)."""
    while server.viewers < count:
        await asyncio.sleep(0.01)


async def _close(viewer) -> None:
    viewer.close()
    while await viewer.read_message() is not None:  # until the server saw the close
        pass


def test_a_viewer_that_never_reads_skips_versions_and_holds_one_message() -> None:
    server = ViewServer(port=0, info={"mode": "live"}).start()
    big = "x" * 8_000_000  # each version alone more than loopback's socket buffers hold (4 MB)
    stuck = _raw_viewer(server.port)

    async def scenario() -> None:
        reader = await _connect(server)
        await _until_viewers(server, 2)
        for version in range(1, 51):
            layers = _layers(version)
            layers["state"] = (
                version,
                json.dumps({"layer": "state", "version": version, "pad": big}),
            )
            server.publish(layers)
            await asyncio.sleep(0)
        await _receive_until(reader, lambda m: m.get("layer") == "state" and m["version"] == 50)
        await _close(reader)

    try:
        asyncio.run(scenario())
        (stuck_client,) = server.clients
        stream = stuck_client.ws_connection.stream
        pending_bytes = stream._total_write_index - stream._total_write_done_index
        assert stuck_client.sent["state"] < 50  # it skipped versions...
        assert stuck_client.dropped_frames > 0 and server.counts["dropped_frames"] > 0
        assert pending_bytes <= len(big) + 1024  # ...and holds at most one message
    finally:
        stuck.close()
        server.stop()


def test_100_viewers_and_a_malformed_frame_all_served() -> None:
    """100 viewers each get the newest version; a raw garbage frame (reserved opcode, unmasked)
    closes that one connection only."""
    server = ViewServer(port=0, max_viewers=128, info={"mode": "live"}).start()
    garbage = _raw_viewer(server.port)

    async def scenario() -> None:
        viewers = [await _connect(server) for _ in range(100)]
        await _until_viewers(server, 101)
        garbage.recv(4096)  # the handshake's answer
        garbage.sendall(b"\x8f\x05hello")
        for version in range(1, 21):
            server.publish(_layers(version))
            await asyncio.sleep(0)
        for viewer in viewers:
            await _receive_until(viewer, lambda m: m.get("layer") == "state" and m["version"] == 20)
        for viewer in viewers:
            await _close(viewer)

    try:
        asyncio.run(scenario())
        assert server.viewers == 0  # the garbage frame's connection was closed too
    finally:
        garbage.close()
        server.stop()


def test_viewers_beyond_max_viewers_are_refused_and_counted() -> None:
    server = ViewServer(port=0, max_viewers=2, info={"mode": "live"}).start()
    server.publish(_layers(1))

    async def scenario() -> None:
        kept = [await _connect(server) for _ in range(2)]
        refused = await _connect(server)
        assert await refused.read_message() is None
        assert refused.close_code == 1013
        for viewer in kept:
            assert (await viewer.read_message()) is not None

    try:
        asyncio.run(scenario())
        assert server.counts["refused_viewers"] == 1
    finally:
        server.stop()


def test_the_server_binds_loopback_by_default() -> None:
    server = ViewServer(port=0).start()
    try:
        assert server.host == "127.0.0.1" and server.url.startswith("http://127.0.0.1:")
    finally:
        server.stop()


@settings(max_examples=60, deadline=None)
@given(
    av_id=st.text(max_size=20),
    frame_id=st.text(max_size=8),
    trip_id=st.integers(0, 2**64 - 1),
    xy=st.tuples(*[st.floats(allow_nan=False, width=64)] * 2),
    segment_id=st.integers(-(2**63), 2**63 - 1),
    floats=st.tuples(*[st.floats(allow_nan=False)] * 2),
    serving=st.integers(-(2**31), 2**31 - 1),
    signature=st.binary(max_size=70),
)
def test_av_state_read_from_cdr_equals_the_deserialised_one(
    av_id, frame_id, trip_id, xy, segment_id, floats, serving, signature
) -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.view_scene import av_sample, av_sample_from_cdr
    from ccav_msgs.msg import AvState

    state = AvState(
        av_id=av_id,
        trip_id=trip_id,
        segment_id=segment_id,
        offset_m=floats[0],
        speed_mps=floats[1],
        serving_bs_id=serving,
        key_id="k" * (len(av_id) % 5),
        signature=list(signature),
    )
    state.header.frame_id = frame_id
    state.pose.position.x, state.pose.position.y = xy
    assert av_sample_from_cdr(serialize_message(state)) == av_sample(state)


def test_a_truncated_or_foreign_av_state_is_a_typed_error() -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.view_scene import MalformedAvState, av_sample_from_cdr
    from ccav_msgs.msg import AvState

    data = serialize_message(AvState(av_id="av_1"))
    for bad in (
        data[:30],
        b"",
        b"\x01\x00\x00\x00" + data[4:],
        data[:12] + b"\xff" * 4 + data[16:],
    ):
        with pytest.raises(MalformedAvState):
            av_sample_from_cdr(bad)


def test_ccav_view_of_a_file_that_is_no_recording_is_one_line_and_status_2(
    tmp_path, capsys
) -> None:
    from ccav_bringup.cli import main

    text = tmp_path / "notes.mcap"
    text.write_text("not a recording")
    with pytest.raises(SystemExit) as exit_info:
        main(["view", str(text)])
    assert exit_info.value.code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("ccav: ") and "not an MCAP file" in line


@settings(max_examples=40, deadline=None)
@given(
    cells=st.lists(
        st.tuples(
            st.integers(-(2**31), 2**31 - 1),  # bs_id
            st.lists(st.integers(-(2**63), 2**63 - 1), max_size=4),  # intersection_ids
            st.lists(
                st.tuples(st.integers(0, 10**6), st.floats(0, 1e4), st.floats(0, 1e4)), max_size=5
            ),
            st.lists(
                st.tuples(st.integers(-1, 50), st.integers(-1, 10**6)), max_size=3
            ),  # core nodes
            st.integers(0, 2**64 - 1),  # revision
        ),
        max_size=5,
    ),
    frame_id=st.text(max_size=5),
    key_id=st.text(max_size=7),
    signature=st.binary(max_size=9),
)
def test_cell_map_read_from_cdr_equals_the_deserialised_one(
    cells, frame_id, key_id, signature
) -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.view_scene import cell_map_from_cdr, cell_map_sample
    from ccav_msgs.msg import CoreNode, GammaCell, GammaCellMap, SegmentCoverage

    message = GammaCellMap(
        revision=7,
        reports_used=12345,
        key_id=key_id,
        signature=list(signature),
        cells=[
            GammaCell(
                cell_id=i,
                bs_id=bs_id,
                intersection_ids=ids,
                segments=[SegmentCoverage(segment_id=s, start_m=a, end_m=b) for s, a, b in runs],
                core_nodes=[
                    CoreNode(neighbour_cell_id=n, segment_id=s, offset_m=0.5) for n, s in core
                ],
                covered_length_m=float(len(runs)),
                revision=revision,
            )
            for i, (bs_id, ids, runs, core, revision) in enumerate(cells)
        ],
    )
    message.header.frame_id = frame_id
    read, expected = cell_map_from_cdr(serialize_message(message)), cell_map_sample(message)
    assert (read.revision, read.reports_used, len(read.cells)) == (7, 12345, len(cells))
    for got, want in zip(read.cells, expected.cells):
        assert (got.cell_id, got.bs_id, got.revision, got.covered_length_m) == (
            want.cell_id,
            want.bs_id,
            want.revision,
            want.covered_length_m,
        )
        for field in ("segment_ids", "start_m", "end_m"):
            assert np.array_equal(getattr(got, field), getattr(want, field))


def test_a_truncated_cell_map_is_a_typed_error() -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.view_scene import MalformedCellMap, cell_map_from_cdr
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage

    data = serialize_message(
        GammaCellMap(cells=[GammaCell(segments=[SegmentCoverage(segment_id=1)] * 3)])
    )
    for cut in (10, 60, len(data) // 2, len(data) - 20):
        with pytest.raises(MalformedCellMap):
            cell_map_from_cdr(data[:cut])


def test_the_graph_has_the_view_node_only_with_view_port() -> None:
    from ccav_bringup.graph import ccav_graph

    with_view = {
        s.name: s for s in ccav_graph(range(2), "p.yaml", view_port=8123, scenario="s.yaml")
    }
    assert with_view["view"].parameters == {"scenario": "s.yaml", "port": 8123}
    assert with_view["view"].executable == "view_node" and not with_view["view"].ends_graph
    assert "view" not in {s.name for s in ccav_graph(range(2), "p.yaml")}
