"""Resolve ROS interface type names ('pkg/msg/Name', 'pkg/srv/Name_Event') to Python classes.

`rosidl_runtime_py` is not among the PyPI wheels, so this mirrors its `get_message`.
"""

from __future__ import annotations

import importlib

SERVICE_PARTS = ("Request", "Response", "Event")


def interface_class(type_name: str) -> type:
    """The message class of `type_name`, including service parts such as GetRoute_Event."""
    try:
        package, kind, name = type_name.split("/")
    except ValueError:
        raise ValueError(f"not a 'pkg/kind/Name' type name: {type_name!r}") from None
    module = importlib.import_module(f"{package}.{kind}")
    if kind == "srv":
        service, _, part = name.rpartition("_")
        if part in SERVICE_PARTS and hasattr(module, service):
            return getattr(getattr(module, service), part)
    return getattr(module, name)
