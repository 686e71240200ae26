"""An action server's goals and results on the topics rosbag2 records an action from.

rosbag2 records an action as its feedback and status topics plus the introspection events of
its goal and result services (`<action>/_action/send_goal/_service_event`,
`<action>/_action/get_result/_service_event`, types `pkg/action/Name_SendGoal_Event` and
`Name_GetResult_Event`). rclpy (Jazzy) has no introspection for action servers, so a server
publishes those events itself: the goal when it is accepted (REQUEST_RECEIVED, then
RESPONSE_SENT accepted), the result when the goal ends (RESPONSE_SENT). Reliable, volatile,
like service introspection; contents always (a client's goal is what the recording is for).
"""

from __future__ import annotations

from rclpy.node import Node
from service_msgs.msg import ServiceEventInfo

from ccav_ros.qos import STREAM_QOS


class ActionIntrospection:
    """Publishes the send_goal and get_result service events of one action server."""

    def __init__(self, node: Node, action_type, action_name: str) -> None:
        impl = action_type.Impl
        self._node = node
        self._goal_event = impl.SendGoalService.Event
        self._result_event = impl.GetResultService.Event
        self._goal_request = impl.SendGoalService.Request
        self._goal_response = impl.SendGoalService.Response
        self._result_response = impl.GetResultService.Response
        base = f"{action_name}/_action"
        self._goals = node.create_publisher(
            self._goal_event, f"{base}/send_goal/_service_event", STREAM_QOS
        )
        self._results = node.create_publisher(
            self._result_event, f"{base}/get_result/_service_event", STREAM_QOS
        )
        self._sequence = 0

    def _info(self, event_type: int) -> ServiceEventInfo:
        self._sequence += 1
        return ServiceEventInfo(
            event_type=event_type,
            stamp=self._node.get_clock().now().to_msg(),
            sequence_number=self._sequence,
        )

    def goal_accepted(self, goal_id, goal) -> None:
        """The accepted goal (its request event) and the acceptance (its response event)."""
        request = self._goal_request(goal_id=goal_id, goal=goal)
        self._goals.publish(
            self._goal_event(info=self._info(ServiceEventInfo.REQUEST_RECEIVED), request=[request])
        )
        response = self._goal_response(accepted=True, stamp=self._node.get_clock().now().to_msg())
        self._goals.publish(
            self._goal_event(info=self._info(ServiceEventInfo.RESPONSE_SENT), response=[response])
        )

    def result_sent(self, status: int, result) -> None:
        """The goal's end: its action_msgs GoalStatus code and result."""
        response = self._result_response(status=status, result=result)
        self._results.publish(
            self._result_event(info=self._info(ServiceEventInfo.RESPONSE_SENT), response=[response])
        )
