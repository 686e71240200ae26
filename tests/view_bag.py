"""A small recording for the web view's tests: written with the project's BagWriter and real CDR.

small_grid (2 BSs), one cell map (two cells), cell control of both BSs, rate-map diagnostics,
one tracked route re-routed once, and 3 AVs at START_S and, moved, at MOVED_S.
"""

from __future__ import annotations

import pathlib

from conftest import SMALL_SCENARIO

START_S, MOVED_S = 0.5, 2.5  # seconds after the recording's first message
AV_COUNT = 3
CELL_SEGMENTS = ((0, 1, 2, 3), (10, 11))  # covered segments of cell 0 (BS 0) and cell 1 (BS 1)


def _messages(with_cells: bool, with_avs: bool):
    """(topic, type, message, time_s) of the recording."""
    from action_msgs.msg import GoalStatusArray
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    from ccav_core.model.scenario import load_scenario
    from ccav_msgs.action import TrackRoute
    from ccav_msgs.msg import (
        AvState,
        CellControl,
        GammaCell,
        GammaCellMap,
        Scenario,
        SegmentCoverage,
    )

    scenario = load_scenario(str(SMALL_SCENARIO))
    network = scenario.network
    yield "/ccav/scenario", "ccav_msgs/msg/Scenario", Scenario(data=SMALL_SCENARIO.read_text()), 0.0
    if with_cells:
        cells = [
            GammaCell(
                cell_id=i,
                bs_id=i,
                gamma_mbps=scenario.gamma_mbps,
                segments=[
                    SegmentCoverage(
                        segment_id=s, start_m=0.0, end_m=float(network.segment_length_m[s])
                    )
                    for s in segments
                ],
                covered_length_m=float(sum(network.segment_length_m[s] for s in segments)),
            )
            for i, segments in enumerate(CELL_SEGMENTS)
        ]
        yield (
            f"/ccav/cell_maps/gamma_{scenario.gamma_mbps:g}",
            "ccav_msgs/msg/GammaCellMap",
            GammaCellMap(revision=3, gamma_mbps=scenario.gamma_mbps, cells=cells),
            0.1,
        )
    for bs_id in range(len(scenario.bs_xy_m)):
        yield (
            f"/ccav/bs_{bs_id}/cell_control",
            "ccav_msgs/msg/CellControl",
            CellControl(
                bs_id=bs_id, optimal_speed_mps=12.5, max_controllable_avs=20, active_avs=bs_id + 1
            ),
            0.1,
        )
    status = DiagnosticStatus(
        name="/ccav/ratemap",
        values=[
            KeyValue(key="reports_received", value="1000"),
            KeyValue(key="reports_accepted", value="990"),
        ],
    )
    yield (
        "/diagnostics",
        "diagnostic_msgs/msg/DiagnosticArray",
        DiagnosticArray(status=[status]),
        0.2,
    )
    goal = [7] * 16
    for revision, segments in enumerate(((0, 1, 2), (0, 10, 11))):
        feedback = TrackRoute.Impl.FeedbackMessage()
        feedback.goal_id.uuid = goal
        feedback.feedback.route_revision = revision
        feedback.feedback.reason = revision  # REASON_INITIAL, then REASON_INFEASIBLE
        feedback.feedback.segment_ids = list(segments)
        yield (
            "/ccav/track_route/_action/feedback",
            "ccav_msgs/action/TrackRoute_FeedbackMessage",
            feedback,
            0.3 + revision,
        )
    if with_avs:
        for time_s, offset_m in ((START_S, 10.0), (MOVED_S, 60.0)):  # on 100 m segments
            for i in range(AV_COUNT):
                segment = CELL_SEGMENTS[0][i] if i < 2 else 20  # the third AV outside the cells
                x, y = network.point_at(segment, offset_m)
                state = AvState(
                    av_id=f"av_{i}",
                    segment_id=segment,
                    offset_m=offset_m,
                    speed_mps=10.0,
                    serving_bs_id=0 if i < 2 else -1,
                )
                state.pose.position.x, state.pose.position.y = float(x), float(y)
                yield "/ccav/av_states", "ccav_msgs/msg/AvState", state, time_s
    # no goal has ended: the route is still drawn at the end
    yield (
        "/ccav/track_route/_action/status",
        "action_msgs/msg/GoalStatusArray",
        GoalStatusArray(),
        MOVED_S + 1.0,
    )


def write_view_bag(
    path: pathlib.Path, with_cells: bool = True, with_avs: bool = True
) -> pathlib.Path:
    """Write the recording to `path` (MCAP, ros2msg schemas); return the path."""
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter

    writer = BagWriter(path)
    start_ns = 1_800_000_000_000_000_000
    for topic, type_name, message, time_s in sorted(
        _messages(with_cells, with_avs), key=lambda record: record[3]
    ):  # in log-time order, as a recorder writes
        writer.add_topic(topic, type_name)
        stamp_ns = start_ns + int(time_s * 1e9)
        writer.write(topic, serialize_message(message), stamp_ns, stamp_ns)
    writer.close()
    return path
