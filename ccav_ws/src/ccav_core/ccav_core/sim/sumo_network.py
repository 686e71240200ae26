"""The scenario's road network as a SUMO network: the file, CCAV segment <-> SUMO edge ids, and
the moves SUMO allows (for checking a route before SUMO drives it).

- A scenario read from a SUMO ``.net.xml`` (``network.kind: sumo``, e.g. ``city``) is driven on
  that very file: segment i is the edge named ``network.segment_names[i]``
  (ccav_core.model.sumo_net keeps the edge ids).
- A network CCAV generates (the Manhattan grid) is written as SUMO plain XML (nodes at the RIs,
  edge ``rs<i>`` for segment i, with its lanes, speed limit and polyline) and converted with
  netconvert (traffic lights guessed at the intersections, turnarounds everywhere, as the grid
  allows every move). The result is cached under ``cache_dir`` by the sha256 of its inputs.
- Other generated networks (Nav2 graphs, grids with turn restrictions) are refused with a
  ``SumoNetworkError``: plain XML would lose their move rules.

A route is a list of segment ids; SUMO accepts it when consecutive edges are joined by a
connection usable by passenger cars (``check_route``; SUMO's own ``vehicle.add`` is the second
judge, ccav_core.sim.sumo_cosim).
"""

from __future__ import annotations

import hashlib
import subprocess
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import sumo
import sumolib

from ccav_core.errors import CcavError
from ccav_core.model.roadnet import RoadNetwork

NETCONVERT_OPTIONS = (
    "--tls.guess",
    "true",
    "--junctions.join",
    "false",
    "--geometry.remove",
    "false",
    "--no-turnarounds.geometry",
    "false",  # the grid's corners are geometry-like nodes; it allows U-turns there too
    "--no-warnings",
    "true",
)
VCLASS = "passenger"
GENERATED_PREFIX = "rs"


class SumoNetworkError(CcavError):
    """A network SUMO cannot drive, or an edge / segment id that does not exist."""


class RouteRejected(SumoNetworkError):
    """A route SUMO would not drive (unknown edge, consecutive edges without a connection)."""


@dataclass(frozen=True)
class EdgeMap:
    """CCAV segment id <-> SUMO edge id."""

    edge_ids: tuple[str, ...]  # per segment id

    def __post_init__(self) -> None:
        object.__setattr__(self, "_segment_of", {e: i for i, e in enumerate(self.edge_ids)})

    def edges(self, segment_ids) -> list[str]:
        """The SUMO edges of a route given as segment ids."""
        ids = [int(s) for s in segment_ids]
        bad = [s for s in ids if not 0 <= s < len(self.edge_ids)]
        if bad:
            raise RouteRejected(
                f"segment_ids: {bad[0]} is no segment id in [0, {len(self.edge_ids)})"
            )
        return [self.edge_ids[s] for s in ids]

    def segment(self, edge_id: str) -> int:
        """The segment of a SUMO edge; -1 for a junction-internal edge (``:...``) or any edge
        that is not a CCAV segment."""
        return self._segment_of.get(edge_id, -1)  # type: ignore[attr-defined]


@dataclass(frozen=True)
class SumoNet:
    """A SUMO network file for a RoadNetwork, its edge map and its usable connections."""

    path: Path
    edge_map: EdgeMap
    connections: frozenset[tuple[str, str]]  # (from edge, to edge) a passenger car may drive

    def check_route(self, segment_ids) -> list[str]:
        """The route's SUMO edges; RouteRejected naming the first break when SUMO cannot drive it."""
        edges = self.edge_map.edges(segment_ids)
        if not edges:
            raise RouteRejected("segment_ids: an empty route")
        for a, b in zip(edges, edges[1:]):
            if (a, b) not in self.connections:
                raise RouteRejected(f"no SUMO connection from edge {a!r} to edge {b!r}")
        return edges


def sumo_binary(name: str) -> str:
    """A SUMO executable (sumo, sumo-gui, netconvert) of the pinned eclipse-sumo wheel."""
    return str(Path(sumo.SUMO_HOME) / "bin" / name)


def sumo_tool(name: str) -> Path:
    """A script of SUMO's tools directory (e.g. randomTrips.py)."""
    return Path(sumo.SUMO_HOME) / "tools" / name


def sumo_network(network: RoadNetwork, network_file: Path | None, cache_dir: Path) -> SumoNet:
    """The SUMO network for ``network`` (see the module docstring)."""
    if network_file is not None and network_file.name.endswith((".net.xml", ".net.xml.gz")):
        if len(network.segment_names) != network.n_segments:
            raise SumoNetworkError(f"network: {network_file} loaded without edge ids")
        path, edge_ids = network_file, network.segment_names
    elif network_file is None and not network.segment_names:
        if network.move_from_segment is not None:
            raise SumoNetworkError(
                "network: a generated network with turn restrictions cannot be converted to SUMO"
            )
        path = _generated_net(network, cache_dir)
        edge_ids = tuple(f"{GENERATED_PREFIX}{i}" for i in range(network.n_segments))
    else:
        raise SumoNetworkError(
            "network: only grids and SUMO .net.xml networks run in SUMO"
            + (
                f" (not {network_file})"
                if network_file
                else " (an embedded network: give its file)"
            )
        )
    net = sumolib.net.readNet(str(path), withInternal=False)
    missing = [e for e in edge_ids if not net.hasEdge(e)]
    if missing:
        raise SumoNetworkError(f"network: {path} has no edge {missing[0]!r}")
    connections = frozenset(
        (edge.getID(), target.getID())
        for edge in net.getEdges(withInternal=False)
        for target, links in edge.getOutgoing().items()
        if any(c.getFromLane().allows(VCLASS) and c.getToLane().allows(VCLASS) for c in links)
    )
    return SumoNet(path, EdgeMap(tuple(edge_ids)), connections)


def plain_xml(network: RoadNetwork) -> tuple[str, str]:
    """SUMO plain XML (nodes, edges) of a generated network: node ``ri<j>`` at RI j, edge
    ``rs<i>`` for segment i with its lanes, speed limit and polyline."""
    nodes = "".join(
        f'  <node id="ri{j}" x="{x!r}" y="{y!r}"/>\n'
        for j, (x, y) in enumerate(network.intersection_xy_m.tolist())
    )
    edges = []
    for i in range(network.n_segments):
        shape = " ".join(f"{x!r},{y!r}" for x, y in network.segment_shape(i).tolist())
        edges.append(
            f'  <edge id="{GENERATED_PREFIX}{i}" from="ri{network.segment_from[i]}" '
            f'to="ri{network.segment_to[i]}" numLanes="{network.segment_lanes[i]}" '
            f'speed="{float(network.segment_speed_limit_mps[i])!r}" shape={quoteattr(shape)}/>\n'
        )
    return (
        f'<nodes version="1.20">\n{nodes}</nodes>\n',
        f'<edges version="1.20">\n{"".join(edges)}</edges>\n',
    )


def _generated_net(network: RoadNetwork, cache_dir: Path) -> Path:
    nodes, edges = plain_xml(network)
    digest = hashlib.sha256(
        "\0".join((nodes, edges, *NETCONVERT_OPTIONS, sumo_binary("netconvert"))).encode()
    ).hexdigest()[:16]
    cache_dir.mkdir(parents=True, exist_ok=True)
    path = cache_dir / f"ccav_{digest}.net.xml"
    if path.is_file():
        return path
    node_file, edge_file = (
        cache_dir / f"ccav_{digest}.nod.xml",
        cache_dir / f"ccav_{digest}.edg.xml",
    )
    node_file.write_text(nodes)
    edge_file.write_text(edges)
    partial = path.with_suffix(".partial.xml")
    result = subprocess.run(
        [
            sumo_binary("netconvert"),
            "--node-files",
            str(node_file),
            "--edge-files",
            str(edge_file),
            *NETCONVERT_OPTIONS,
            "--output-file",
            str(partial),
        ],
        capture_output=True,
        text=True,
    )
    if result.returncode != 0:
        raise SumoNetworkError(f"network: netconvert failed: {result.stderr.strip()[-500:]}")
    partial.replace(path)  # whole files only in the cache
    return path
