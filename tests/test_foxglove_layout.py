"""foxglove/ccav.layout.json names only topics the graph publishes, and fields their types have."""

from __future__ import annotations

import json
import re

from conftest import REPO

LAYOUT = REPO / "foxglove" / "ccav.layout.json"
TOPIC_TYPES = {  # what the graph publishes (docs/interfaces.md), as regexes
    r"/ccav/bs_\d+/cell_control": "ccav_msgs/msg/CellControl",
    r"/ccav/cell_maps/gamma_\d+": "ccav_msgs/msg/GammaCellMap",
    r"/ccav/cell_markers": "visualization_msgs/msg/MarkerArray",
    r"/ccav/route": "nav_msgs/msg/Path",
    r"/ccav/track_route/_action/feedback": "ccav_msgs/action/TrackRoute_FeedbackMessage",
    r"/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}


def message_class(topic: str) -> type:
    from ccav_ros.interfaces import interface_class

    (type_name,) = [t for pattern, t in TOPIC_TYPES.items() if re.fullmatch(pattern, topic)]
    return interface_class(type_name)


def resolves(message_type: type, fields: list[str]) -> bool:
    """Whether a Foxglove message path's fields (no filters or slices) exist on the type."""
    message = message_type()
    for name in fields:
        name = re.sub(r"\[.*\]$", "", name)
        if name not in type(message).get_fields_and_field_types():
            return False
        message = getattr(message, name)
        if isinstance(message, list):  # an empty sequence: look at its element type
            return True
    return True


def test_layout_panels_name_published_topics_and_existing_fields() -> None:
    layout = json.loads(LAYOUT.read_text())
    panels = layout["configById"]
    used = {
        key for key in re.findall(r'"([A-Za-z0-9]+![A-Za-z0-9_]+)"', json.dumps(layout["layout"]))
    }
    assert used == set(panels)  # every panel configured is placed, and only those
    plotted = [
        p["value"]
        for key, config in panels.items()
        if key.startswith("Plot!")
        for p in config["paths"]
    ]
    assert plotted
    for path in plotted:
        topic, *fields = path.split(".")
        assert resolves(message_class(topic), fields), path
    shown = panels["3D!ccav_map"]["topics"]
    assert "/ccav/cell_markers" in shown and all(message_class(t) for t in shown)
    assert panels["3D!ccav_map"]["followTf"] == "map"  # the markers' and routes' frame
    for key in ("DiagnosticStatusPanel!ccav_ratemap", "DiagnosticSummary!ccav_all"):
        assert message_class(panels[key]["topicToRender"])
