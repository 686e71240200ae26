"""Load SUMO ``.net.xml`` road networks (e.g. imported from OpenStreetMap) as a RoadNetwork.

Only normal edges are kept: internal junction edges, crossings, walking areas and connectors are
dropped, and so are edges the given vehicle class may not use (default ``passenger``; OSM imports
hold footpaths and rail). Every kept edge becomes one RS: length and speed limit from the file (the
first lane's length, the edge speed), lanes = the lanes the vehicle class may use (sidewalks and bus
lanes do not count), polyline = the edge shape (SUMO's centre line of the edge's lanes, so the two
directions of a road are a few metres apart). RIs are the junctions the kept edges join. An edge's
reverse is an edge joining the same junctions the other way (the first such edge in file order),
else -1.

Allowed moves are the file's ``<connection>``s between kept edges whose lanes the vehicle class
may use (any lane pair suffices): a vehicle arriving on edge s may continue on edge t exactly
when some connection leads from a lane of s to a lane of t. A U-turn is allowed only where the
file has that connection (netconvert writes turnarounds only where it allows them).

Bad files raise ``SumoNetError`` with one line naming the file and the problem: missing file,
unreadable or truncated XML (the whole file is checked first), a root that is not a versioned
``<net>``, no edges the vehicle class may use.
The loader needs no ``<location>`` (positions are taken in the file's metric x/y as they are).
"""

from __future__ import annotations

import gzip
import xml.sax
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import sumolib

from ccav_core.errors import CcavError
from ccav_core.model.roadnet import RoadNetwork


class SumoNetError(CcavError):
    """A SUMO network file that cannot be used; the message names the file or field."""


def load_sumo_net(path: str | Path, vclass: str | None = "passenger") -> RoadNetwork:
    """Read ``path`` (.net.xml or .net.xml.gz) into a RoadNetwork (see the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise SumoNetError(f"path: no such SUMO network file: {path}")
    _check_root(path)
    try:
        net = sumolib.net.readNet(str(path), withInternal=False)
    except xml.sax.SAXParseException as error:
        raise SumoNetError(
            f"path: {path} is not valid XML (truncated?): line {error.getLineNumber()}: "
            f"{error.getMessage()}"
        ) from None
    # sumolib raises parser-specific errors (e.g. KeyError of an attribute)
    except Exception as error:
        raise SumoNetError(
            f"path: cannot read SUMO network {path}: {type(error).__name__}: {error}"
        ) from None
    edges = [
        edge
        for edge in net.getEdges(withInternal=False)
        if edge.getFunction() == "" and (vclass is None or edge.allows(vclass))
    ]
    if not edges:
        raise SumoNetError(f"path: {path} has no normal edges usable by vclass {vclass!r}")
    nodes = {
        node.getID(): node for edge in edges for node in (edge.getFromNode(), edge.getToNode())
    }
    junction_ids = {name: i for i, name in enumerate(nodes)}
    xy = np.array([node.getCoord()[:2] for node in nodes.values()], dtype=np.float64)
    seg_from = np.array([junction_ids[e.getFromNode().getID()] for e in edges], dtype=np.int64)
    seg_to = np.array([junction_ids[e.getToNode().getID()] for e in edges], dtype=np.int64)
    shapes = [np.asarray(e.getShape(), dtype=np.float64).reshape(-1, 2) for e in edges]
    shapes = [s if len(s) >= 2 else xy[[f, t]] for s, f, t in zip(shapes, seg_from, seg_to)]
    first_by_pair: dict[tuple[int, int], int] = {}
    for i, pair in enumerate(zip(seg_from.tolist(), seg_to.tolist())):
        first_by_pair.setdefault(pair, i)
    reverse = np.array(
        [first_by_pair.get((t, f), -1) for f, t in zip(seg_from.tolist(), seg_to.tolist())],
        dtype=np.int64,
    )
    # Keep mutual pairs only (parallel edges could pair asymmetrically); loops have no reverse.
    reverse[(reverse >= 0) & (reverse[np.maximum(reverse, 0)] != np.arange(len(edges)))] = -1
    reverse[seg_from == seg_to] = -1
    segment_of = {edge.getID(): i for i, edge in enumerate(edges)}
    moves = sorted(
        {
            (i, segment_of[target.getID()])
            for i, edge in enumerate(edges)
            for target, connections in edge.getOutgoing().items()
            if target.getID() in segment_of and any(_usable(c, vclass) for c in connections)
        }
    )
    move_array = np.array(moves, dtype=np.int64).reshape(-1, 2)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=seg_from,
        segment_to=seg_to,
        segment_length_m=np.array([e.getLength() for e in edges], dtype=np.float64),
        segment_lanes=np.array([_usable_lanes(e, vclass) for e in edges], dtype=np.int32),
        segment_speed_limit_mps=np.array([e.getSpeed() for e in edges], dtype=np.float64),
        segment_reverse=reverse,
        shape_xy_m=np.vstack(shapes),
        shape_offsets=np.concatenate([[0], np.cumsum([len(s) for s in shapes])]).astype(np.int64),
        intersection_names=tuple(junction_ids),
        segment_names=tuple(e.getID() for e in edges),
        move_from_segment=move_array[:, 0],
        move_to_segment=move_array[:, 1],
    )


def _usable_lanes(edge, vclass: str | None) -> int:
    """Lanes of ``edge`` that ``vclass`` may use (all of them when no class is given)."""
    lanes = edge.getLanes()
    return len(lanes) if vclass is None else sum(lane.allows(vclass) for lane in lanes)


def _usable(connection, vclass: str | None) -> bool:
    """A connection the vehicle class may drive: both its lanes allow the class."""
    return vclass is None or (
        connection.getFromLane().allows(vclass) and connection.getToLane().allows(vclass)
    )


def _check_root(path: Path) -> None:
    """Raise SumoNetError unless the whole file is well-formed XML with a versioned ``<net>``
    root (sumolib itself fails on those with parser errors that name neither file nor cause)."""
    opener = gzip.open if path.suffix == ".gz" else open
    root, tag, versioned = None, "", False
    try:
        with opener(path, "rb") as stream:
            for event, element in ElementTree.iterparse(stream, events=("start", "end")):
                if root is None:
                    root, tag, versioned = element, element.tag, "version" in element.attrib
                elif event == "end" and element is not root:
                    root.clear()  # keep memory flat on large files
    except ElementTree.ParseError as error:
        raise SumoNetError(f"path: {path} is not valid XML (truncated?): {error}") from None
    except (OSError, EOFError) as error:
        raise SumoNetError(f"path: cannot read {path}: {error}") from None
    if tag != "net":
        raise SumoNetError(
            f"path: {path} is not a SUMO network (root element <{tag}>, expected <net>)"
        )
    if not versioned:
        raise SumoNetError(f"path: {path} is not a netconvert network (<net> has no version)")
