"""visualization_msgs markers of gamma-rate cells for RViz/Foxglove: one colour per BS, shared
by all its cells (marker id = cell id), and one sphere per BS."""

from __future__ import annotations

import colorsys

import numpy as np
from builtin_interfaces.msg import Time
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork
from ccav_ros.conversions import MAP_FRAME, point


def _colour(index: int, count: int) -> ColorRGBA:
    red, green, blue = colorsys.hsv_to_rgb(index / max(count, 1), 0.8, 0.9)
    return ColorRGBA(r=red, g=green, b=blue, a=0.9)


def cell_markers(network: RoadNetwork, cell_map: CellMap, stamp: Time) -> MarkerArray:
    """Per cell: its covered road pieces (LINE_LIST); per BS with a cell: a SPHERE."""
    markers = MarkerArray(markers=[Marker(action=Marker.DELETEALL)])
    n_bs = 1 + max((cell.bs_id for cell in cell_map.cells), default=0)
    stations = set()
    for cell in cell_map.cells:
        colour = _colour(cell.bs_id, n_bs)
        lines = Marker(
            ns=f"cells_gamma_{cell_map.gamma_mbps:g}",
            id=cell.cell_id,
            type=Marker.LINE_LIST,
            action=Marker.ADD,
            color=colour,
        )
        lines.scale.x = 4.0
        if cell.segments:  # each covered run as 2 lines: its ends and midpoint, one lookup
            covers = np.array([(c.segment_id, c.start_m, c.end_m) for c in cell.segments])
            offsets = np.linspace(covers[:, 1], covers[:, 2], 3, axis=1)
            xy = network.point_at(np.repeat(covers[:, 0].astype(np.int64), 3), offsets.ravel())
            lines.points = [point(a) for a in xy.reshape(-1, 3, 2)[:, [0, 1, 1, 2]].reshape(-1, 2)]
        new = []
        if cell.bs_id not in stations:
            stations.add(cell.bs_id)
            station = Marker(
                ns="base_stations", id=cell.bs_id, type=Marker.SPHERE, action=Marker.ADD
            )
            station.color = colour
            station.pose.position = point(cell.bs_xy_m)
            station.pose.orientation.w = 1.0
            station.scale.x = station.scale.y = station.scale.z = 40.0
            new.append(station)
        for marker in (lines, *new):
            marker.header.frame_id = MAP_FRAME
            marker.header.stamp = stamp
            markers.markers.append(marker)
    return markers
