"""Resolve ROS interface type names ('pkg/msg/Name', 'pkg/srv/Name_Event',
'pkg/action/Name_FeedbackMessage') to Python classes.

`rosidl_runtime_py` is not among the PyPI wheels, so this mirrors its `get_message`.
"""

from __future__ import annotations

import importlib

SERVICE_PARTS = ("Request", "Response", "Event")
ACTION_PARTS = ("Goal", "Result", "Feedback")  # attributes of the action class
ACTION_SERVICES = ("SendGoal", "GetResult")  # <Action>_<service>_<part>: Impl.<service>Service


def interface_class(type_name: str) -> type:
    """The message class of `type_name`, including service parts such as GetRoute_Event and
    action parts such as TrackRoute_FeedbackMessage (the action's feedback topic) or
    TrackRoute_SendGoal_Event (its goal service's introspection)."""
    try:
        package, kind, name = type_name.split("/")
    except ValueError:
        raise ValueError(f"not a 'pkg/kind/Name' type name: {type_name!r}") from None
    module = importlib.import_module(f"{package}.{kind}")
    if kind == "srv":
        service, _, part = name.rpartition("_")
        if part in SERVICE_PARTS and hasattr(module, service):
            return getattr(getattr(module, service), part)
    if kind == "action":
        action_name, _, part = name.partition("_")
        action = getattr(module, action_name, None)
        service, _, service_part = part.partition("_")
        if action is not None and part in ACTION_PARTS:
            return getattr(action, part)
        if action is not None and part == "FeedbackMessage":
            return action.Impl.FeedbackMessage
        if action is not None and service in ACTION_SERVICES and service_part in SERVICE_PARTS:
            return getattr(getattr(action.Impl, f"{service}Service"), service_part)
    return getattr(module, name)
