"""Scenario files (YAML): network, BS deployment, radio, gamma levels, epsilon, bins, ESM, seed.

The packaged default, ``scenarios/manhattan.yaml``, is the paper's Manhattan setup (section
III-B): 11 avenues x 51 streets, blocks 250 m x 100 m, all roads two-way, 21 BSs with 128
antennas placed uniformly, gamma = 55 Mbit/s, ESM speeds drawn from {10, 20, 30} m/s.
Every key is checked: unknown keys and bad values raise ScenarioError naming the key path (e.g.
``network.avenues``). See the default file for the full key set with comments.

Seeds: the radio model's shadowing uses ``seed``; random ESM speeds use
``default_rng((esm.seed, 1))`` (``esm.seed`` defaults to ``seed``); random BS placement uses
``default_rng((seed, 2))``.

Road networks: ``network.kind`` grid (the paper's Manhattan generator), sumo (a SUMO
``.net.xml``, e.g. imported from OpenStreetMap) or nav2 (a nav2_route GeoJSON graph, with
``lanes`` and ``speed_limit_mps`` for its edges).

Packaged scenarios (``scenarios/<name>.yaml``: ``manhattan``, ``city``) load by name as well as
by path. BS sites: a lattice over the network's bounding box, random points, or explicit sites
(``positions_m`` inline, or ``sites_file``: a CSV ``x_m,y_m[,name]`` or a GeoJSON file of
Points in the network's metre frame, as nav2_route keeps its graphs, ``model.site_files``; an
explicit site with no road within ``base_stations.max_road_distance_m``, default
``MAX_SITE_ROAD_DISTANCE_M`` = 500 m, is refused, null turns the check off); snapped sites go
to distinct intersections, and a
placement that degenerates is logged and kept in ``Scenario.warnings``: a BS moved off its
nearest RI, one snapped far from its position, and two snapped BSs closer than
``snapped_min_distance_m`` (half the smallest distance between their placement positions);
the placement itself is ``model.bs_placement``.
``require_usable`` refuses a scenario no fleet can drive (no strongly connected component of
two RIs or more, fewer RIs than snapped BSs); the CLI calls it before starting any node.

Frequency channels (only co-channel BSs interfere, ``model.channel_plan``):
``base_stations.channel_reuse`` k (lattice placement: ``lattice_channels``; 1, every BS on one
channel, for any placement) or ``base_stations.channels``, one id per BS; the packaged Manhattan
scenario uses reuse 3. ``self_contained_yaml`` writes a scenario as one YAML document that
embeds its road network file (gzip + base64, with its sha256) and its resolved BS sites, so that
a recording evaluates anywhere (``load_scenario_text``).

Cells (``cell_rule``, optional): ``coverage`` (the default: every connected covered region of a
BS is one of its cells, so every covered metre is usable) or ``paper`` (the paper's definition:
only the region holding the BS); ``model.cell_rule``. ``handover_tolerance_m`` (optional, default
0, ``coverage`` rule only): two cells connect on a segment where their covered runs end at most
this far apart (0: where they touch); ``model.cell_rule.handover_tolerance``.

Scripted radio events (``events``, optional): a list of ``{t_s, bs, tx_power_change_db}``, each
changing BS ``bs``'s (index in the BS list) transmit power by that many dB (at most
``MAX_POWER_CHANGE_DB`` either way, not 0) at ``t_s`` simulated seconds after the fleet's trips
begin (``model.radio.RadioSchedule``; ``Scenario.radio_schedule``), e.g. a cell that shrinks
while AVs drive through it (``scenarios/manhattan_shrink.yaml``).
"""

from __future__ import annotations

import base64
import difflib
import gzip
import hashlib
import logging
import math
import re
import tempfile
from dataclasses import dataclass, fields
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import yaml
from numpy.typing import NDArray

from ccav_core.model.bs_placement import (
    MAX_SITE_ROAD_DISTANCE_M,
    lattice_channels,
    lattice_positions,
    require_distinct_sites,
    require_roads_near,
    snap_to_distinct_intersections,
    snapped_min_distance_m,
)
from ccav_core.model.cell_rule import DEFAULT_CELL_RULE, CellRule, handover_tolerance
from ccav_core.model.channel_plan import ChannelPlanError, validate_channels
from ccav_core.model.demand import Demand, Region
from ccav_core.model.radio import (
    RadioModel,
    RadioModelError,
    RadioParameters,
    RadioSchedule,
    TxPowerEvent,
)
from ccav_core.model.roadnet import RoadNetwork, RoadNetworkError, manhattan_grid
from ccav_core.model.scenario_errors import PlacementError, ScenarioError, UnusableNetworkError
from ccav_core.model.site_files import read_sites_file

DEFAULT_SCENARIO = "manhattan.yaml"
EMBEDDED_ENCODING = "gzip+base64"
ESM_KINDS = ("constant", "per_segment", "random", "speed_limit")
PLACEMENTS = ("lattice", "random", "explicit")
NETWORK_KINDS = ("grid", "sumo", "nav2")  # nav2: a nav2_route GeoJSON graph file
MAX_POWER_CHANGE_DB = 60.0  # a scripted transmit power change, either way
MIN_TRIP_RIS = 2  # a usable network has a strongly connected component of at least this many RIs
LOGGER = logging.getLogger(__name__)


class _Loader(yaml.SafeLoader):
    """Safe YAML loader that also reads exponent floats without a dot or exponent sign (1e9,
    2.0e9), which YAML 1.1 would leave as strings."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


@dataclass(frozen=True)
class EsmSpec:
    """How the effective speed map is made: ``constant`` (speeds_mps = (v,)), ``per_segment``
    (one speed per segment), ``random`` (uniform choice from speeds_mps per segment, with
    ``seed``) or ``speed_limit`` (each segment's limit)."""

    kind: str
    speeds_mps: tuple[float, ...] = ()
    seed: int = 0

    def speeds(self, network: RoadNetwork, seed: int | None = None) -> NDArray[np.float64]:
        """ESM speeds (m,) for ``network``; ``seed`` overrides the spec's seed (random only)."""
        m = network.n_segments
        if self.kind == "constant":
            speeds = np.full(m, self.speeds_mps[0])
        elif self.kind == "per_segment":
            if len(self.speeds_mps) != m:
                raise ScenarioError(
                    f"esm.speeds_mps: per_segment needs {m} speeds, got {len(self.speeds_mps)}"
                )
            speeds = np.array(self.speeds_mps)
        elif self.kind == "random":
            rng = np.random.default_rng((self.seed if seed is None else seed, 1))
            speeds = rng.choice(np.array(self.speeds_mps), size=m)
        else:
            speeds = network.segment_speed_limit_mps.copy()
        speeds.flags.writeable = False
        return speeds


@dataclass(frozen=True, eq=False)
class Scenario:
    """A loaded scenario; ``radio_model()`` builds (once) the radio ground truth."""

    name: str
    seed: int
    network: RoadNetwork
    bs_xy_m: NDArray[np.float64]
    radio: RadioParameters
    gamma_levels_mbps: tuple[float, ...]
    gamma_mbps: float
    epsilon: float
    bin_length_m: float
    speed_classes_mps: tuple[float, ...]
    min_samples: int
    esm: EsmSpec
    esm_speeds_mps: NDArray[np.float64]
    source: str
    text: str = ""  # the YAML the scenario was loaded from
    network_file: Path | None = None  # the SUMO network file (kind sumo)
    network_sha256: str = ""  # of the SUMO network file's bytes as loaded
    bs_names: tuple[str, ...] = ()  # from a sites file; empty when unnamed
    warnings: tuple[str, ...] = ()  # degenerate placement, already logged
    channel_reuse: int = 1  # base_stations.channel_reuse; 0: an explicit channels list
    bs_channels: NDArray[np.int64] | None = None  # channel id per BS; None: all on one channel
    events: tuple[TxPowerEvent, ...] = ()  # scripted transmit power changes, by time
    cell_rule: CellRule = DEFAULT_CELL_RULE  # which covered components are cells
    handover_tolerance_m: float = 0.0  # longest uncovered gap two touching cells may leave
    snap_to_intersection: bool = False  # base_stations.snap_to_intersection as loaded
    bs_min_distance_m: float = 0.0  # snapped BSs closer than this are warned about (0: not snapped)
    demand: Demand | None = None  # the trips a demo drives (``demand``, optional)

    @cached_property
    def _radio_model(self) -> RadioModel:
        return RadioModel(self.network, self.bs_xy_m, self.radio, self.seed, self.bs_channels)

    def radio_model(self) -> RadioModel:
        """The nominal radio model (no event applied)."""
        return self._radio_model

    def radio_schedule(self) -> RadioSchedule:
        """The radio model over simulated time, with this scenario's events (a new schedule
        each call: its origin is set by whoever drives it)."""
        return RadioSchedule(self._radio_model, self.events)

    def lattice_channels(self, count: int) -> NDArray[np.int64]:
        """Channel ids of ``count`` BSs on the network's lattice (``lattice_positions`` order)
        under this scenario's reuse (1 when it gives an explicit channel list), e.g. for a
        sweep over BS counts."""
        return lattice_channels(count, self.network.bounding_box_m(), max(self.channel_reuse, 1))


def packaged_scenarios() -> list[str]:
    """Names of the scenarios shipped in ``ccav_core/scenarios`` (``ccav demo --scenario NAME``)."""
    folder = resources.files("ccav_core") / "scenarios"
    return sorted(
        entry.name[: -len(".yaml")] for entry in folder.iterdir() if entry.name.endswith(".yaml")
    )


def scenario_path(spec: str | None) -> Path:
    """The file a scenario argument names: an existing path, else a packaged scenario's name
    (``city`` or ``city.yaml``); None is the packaged default."""
    if spec is None:
        spec = DEFAULT_SCENARIO
    file = Path(spec)
    if file.is_file():
        return file
    name = spec if spec.endswith(".yaml") else f"{spec}.yaml"
    packaged = Path(str(resources.files("ccav_core") / "scenarios" / name))
    if "/" not in spec and packaged.is_file():
        return packaged
    close = difflib.get_close_matches(spec.removesuffix(".yaml"), packaged_scenarios(), n=1)
    raise ScenarioError(
        f"path: no such scenario file or packaged scenario: {spec} "
        f"(packaged: {', '.join(packaged_scenarios())})"
        + (f" (did you mean {close[0]}?)" if close else "")
    )


def load_scenario(path: str | None = None) -> Scenario:
    """Load a scenario YAML file or packaged scenario name (None: the default, Manhattan)."""
    file = scenario_path(path)
    return load_scenario_text(file.read_text(encoding="utf-8"), str(file), file.parent)


def load_scenario_text(text: str, source: str = "<text>", base_dir: Path | None = None) -> Scenario:
    """Load a scenario from its YAML text; relative file paths in it resolve against
    ``base_dir`` (None: only absolute paths and embedded networks work)."""
    try:
        data = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as error:
        raise ScenarioError(f"path: {source} is not valid YAML: {error}") from error
    return _parse(_Section(data, ""), source, base_dir, text)


def self_contained_yaml(scenario: Scenario) -> str:
    """The scenario as one YAML document that needs no other file: the SUMO network embedded
    (gzip + base64 of the file's bytes, with their sha256) and the BS sites as resolved
    explicit positions. ``load_scenario_text`` of it gives the same network, BSs and ESM."""
    data = yaml.load(scenario.text, Loader=_Loader) if scenario.text else {}
    data = dict(data or {})
    if scenario.network_file is not None:
        raw = scenario.network_file.read_bytes()
        digest = hashlib.sha256(raw).hexdigest()
        if digest != scenario.network_sha256:
            raise ScenarioError(
                f"network.path: {scenario.network_file} changed since the scenario was loaded"
            )
        network = {
            key: value for key, value in dict(data.get("network") or {}).items() if key != "path"
        }
        network["embedded"] = {
            "name": scenario.network_file.name,
            "encoding": EMBEDDED_ENCODING,
            "sha256": digest,
            "data": base64.b64encode(gzip.compress(raw, mtime=0)).decode("ascii"),
        }
        data["network"] = network
    stations = dict(data.get("base_stations") or {})
    for key in (
        "count",
        "placement",
        "positions_m",
        "sites_file",
        "snap_to_intersection",
        "names",
        "channel_reuse",
        "channels",
        "max_road_distance_m",
    ):
        stations.pop(key, None)
    stations.update(
        placement="explicit",
        snap_to_intersection=False,
        max_road_distance_m=None,  # the sites as resolved, whatever the original placement
        positions_m=scenario.bs_xy_m.tolist(),
    )
    if scenario.bs_channels is not None:
        stations["channels"] = scenario.bs_channels.tolist()
    if scenario.bs_names:
        stations["names"] = list(scenario.bs_names)
    data["base_stations"] = stations
    return yaml.safe_dump(data, sort_keys=False)


# ---------------------------------------------------------------------- parsing
class _Section:
    """A mapping under a key path; every key must be read (unknown keys are errors)."""

    def __init__(self, data: Any, path: str) -> None:
        if not isinstance(data, dict):
            raise ScenarioError(f"{path or 'scenario'}: must be a mapping")
        self.data, self.path, self.read = data, path, set()

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default: Any = ...) -> Any:
        self.read.add(name)
        if name not in self.data:
            if default is ...:
                raise ScenarioError(f"{self.key(name)}: missing")
            return default
        return self.data[name]

    def section(self, name: str) -> _Section:
        return _Section(self.raw(name, {}), self.key(name))

    def number(
        self, name: str, default: Any = ..., minimum: float = -math.inf, strict: bool = False
    ) -> float:
        value = self.raw(name, default)
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or value < minimum
            or (strict and value == minimum)
        ):
            bound = f"> {minimum}" if strict else f">= {minimum}"
            raise ScenarioError(f"{self.key(name)}: must be a finite number {bound}, got {value!r}")
        return float(value)

    def integer(self, name: str, default: Any = ..., minimum: int = 0) -> int:
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise ScenarioError(f"{self.key(name)}: must be an integer >= {minimum}, got {value!r}")
        return value

    def numbers(
        self, name: str, default: Any = ..., minimum: float = 0.0, strict: bool = False
    ) -> tuple[float, ...]:
        values = self.raw(name, default)
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{self.key(name)}: must be a non-empty list of numbers")
        holder = _Section({str(i): v for i, v in enumerate(values)}, self.key(name))
        return tuple(
            holder.number(str(i), minimum=minimum, strict=strict) for i in range(len(values))
        )

    def choice(self, name: str, options: tuple[str, ...], default: Any = ...) -> str:
        value = self.raw(name, default)
        if value not in options:
            raise ScenarioError(f"{self.key(name)}: must be one of {list(options)}, got {value!r}")
        return value

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.read, key=str)
        if unknown:
            close = difflib.get_close_matches(str(unknown[0]), sorted(self.read), n=1)
            hint = f" (did you mean {self.key(close[0])}?)" if close else ""
            raise ScenarioError(f"{self.key(str(unknown[0]))}: unknown key{hint}")


def _parse(root: _Section, source: str, base_dir: Path | None, text: str) -> Scenario:
    name = root.raw("name", "scenario")
    if not isinstance(name, str):
        raise ScenarioError("name: must be a string")
    seed = root.integer("seed", 0)
    network, network_file = _parse_network(root.section("network"), base_dir)
    bs_section = root.section("base_stations")
    sites = _parse_bs(bs_section, network, seed, base_dir)
    bs_xy, bs_names, warnings = sites.xy_m, sites.names, sites.warnings
    channel_reuse, bs_channels = _parse_channels(bs_section, network, len(bs_xy))
    radio = _parse_radio(root.section("radio"), bs_section.integer("antennas", 128, minimum=1))
    bs_section.done()
    gammas = root.numbers("gamma_levels_mbps", [40.0, 55.0, 70.0], strict=True)
    if sorted(set(gammas)) != list(gammas):
        raise ScenarioError("gamma_levels_mbps: must be strictly increasing")
    gamma = root.number("gamma_mbps", 55.0, minimum=0.0, strict=True)
    if gamma not in gammas:
        raise ScenarioError(f"gamma_mbps: {gamma} must be one of gamma_levels_mbps {list(gammas)}")
    epsilon = root.number("epsilon", 0.05, minimum=0.0, strict=True)
    if epsilon >= 1.0:
        raise ScenarioError(f"epsilon: must lie in (0, 1), got {epsilon}")
    bin_length = root.number("bin_length_m", 10.0, minimum=0.0, strict=True)
    speed_classes = root.numbers("speed_classes_mps", [10.0, 20.0, 30.0])
    if sorted(set(speed_classes)) != list(speed_classes):
        raise ScenarioError("speed_classes_mps: must be strictly increasing")
    min_samples = root.integer("min_samples", 10, minimum=1)
    rule = CellRule(
        root.choice("cell_rule", tuple(r.value for r in CellRule), DEFAULT_CELL_RULE.value)
    )
    tolerance_m = handover_tolerance(root.number("handover_tolerance_m", 0.0), rule, ScenarioError)
    esm = _parse_esm(root.section("esm"), seed)
    events = _parse_events(root, len(bs_xy))
    demand = _parse_demand(root) if root.has("demand") else None
    root.done()
    return Scenario(
        name=name,
        seed=seed,
        network=network,
        bs_xy_m=bs_xy,
        radio=radio,
        gamma_levels_mbps=gammas,
        gamma_mbps=gamma,
        epsilon=epsilon,
        bin_length_m=bin_length,
        speed_classes_mps=speed_classes,
        min_samples=min_samples,
        esm=esm,
        esm_speeds_mps=esm.speeds(network),
        source=source,
        text=text,
        network_file=network_file,
        network_sha256=_sha256(network_file),
        bs_names=bs_names,
        warnings=warnings,
        snap_to_intersection=sites.snapped,
        bs_min_distance_m=sites.min_distance_m,
        channel_reuse=channel_reuse,
        bs_channels=bs_channels,
        events=events,
        cell_rule=rule,
        handover_tolerance_m=tolerance_m,
        demand=demand,
    )


def _parse_demand(root: _Section) -> Demand:
    """``demand``: the trips a demo drives (ccav_core.model.demand)."""
    section = root.section("demand")
    algorithms = section.raw("algorithms", None)
    if algorithms is not None and (
        not isinstance(algorithms, list)
        or not algorithms
        or not all(isinstance(a, str) and a for a in algorithms)
    ):
        raise ScenarioError("demand.algorithms: must be a non-empty list of algorithm names")
    regions = {}
    for name in ("origins", "goals"):
        if section.has(name):
            region = section.section(name)
            center = region.numbers("center_m", minimum=-math.inf)
            if len(center) != 2:
                raise ScenarioError(f"{region.key('center_m')}: must be [x, y]")
            regions[name] = Region(
                (center[0], center[1]), region.number("radius_m", minimum=0.0, strict=True)
            )
            region.done()
    counts = {
        name: section.integer(name, minimum=1)
        for name in ("trips_per_algorithm", "max_concurrent_trips")
        if section.has(name)
    }
    demand = Demand(algorithms=tuple(algorithms) if algorithms else None, **counts, **regions)
    section.done()
    return demand


def _parse_events(root: _Section, n_bs: int) -> tuple[TxPowerEvent, ...]:
    """``events``: scripted transmit power changes (module docstring), sorted by time."""
    values = root.raw("events", [])
    if not isinstance(values, list):
        raise ScenarioError("events: must be a list of {t_s, bs, tx_power_change_db}")
    events = []
    for index, value in enumerate(values):
        section = _Section(value, f"events[{index}]")
        t_s = section.number("t_s", minimum=0.0)
        bs = section.integer("bs")
        if bs >= n_bs:
            raise ScenarioError(f"{section.key('bs')}: must be a BS index < {n_bs}, got {bs}")
        change_db = section.number("tx_power_change_db", minimum=-MAX_POWER_CHANGE_DB)
        if change_db == 0.0 or change_db > MAX_POWER_CHANGE_DB:
            raise ScenarioError(
                f"{section.key('tx_power_change_db')}: must be non-zero and within "
                f"±{MAX_POWER_CHANGE_DB:g} dB, got {change_db:g}"
            )
        section.done()
        events.append(TxPowerEvent(t_s, bs, change_db))
    return tuple(sorted(events, key=lambda event: event.t_s))


def _parse_network(section: _Section, base_dir: Path | None) -> tuple[RoadNetwork, Path | None]:
    """The road network, and the file it came from (None: a grid or an embedded network)."""
    kind = section.choice("kind", NETWORK_KINDS, "grid")
    if kind == "grid":
        kwargs = dict(
            avenues=section.integer("avenues", 11, minimum=2),
            streets=section.integer("streets", 51, minimum=2),
            block_length_m=section.number("block_length_m", 250.0, minimum=0.0, strict=True),
            block_width_m=section.number("block_width_m", 100.0, minimum=0.0, strict=True),
            lanes=section.integer("lanes", 2, minimum=1),
            speed_limit_mps=section.number("speed_limit_mps", 30.0, minimum=0.0, strict=True),
        )
        two_way = section.raw("two_way", True)
        if not isinstance(two_way, bool):
            raise ScenarioError(f"{section.key('two_way')}: must be true or false")
        section.done()
        try:
            return manhattan_grid(two_way=two_way, **kwargs), None
        except RoadNetworkError as error:
            raise ScenarioError(f"{section.path}.{error}") from error
    if kind == "sumo":
        vclass = section.raw("vclass", "passenger")
        if vclass is not None and not isinstance(vclass, str):
            raise ScenarioError(f"{section.key('vclass')}: must be a SUMO vehicle class name")
        options: dict[str, Any] = {"vclass": vclass}
    else:
        options = {
            "lanes": section.integer("lanes", 1, minimum=1),
            "speed_limit_mps": section.number("speed_limit_mps", 13.89, minimum=0.0, strict=True),
        }
    if section.has("embedded"):
        embedded = section.section("embedded")
        section.done()
        name, raw = _embedded_bytes(embedded)
        with tempfile.TemporaryDirectory(prefix="ccav_net_") as folder:
            file = Path(folder) / name
            file.write_bytes(raw)
            return _load_network_file(section, kind, file, options), None
    path = section.raw("path")
    section.done()
    if not isinstance(path, str) or not path:
        raise ScenarioError(f"{section.key('path')}: must be a file path")
    file = Path(path)
    if not file.is_absolute():
        if base_dir is None:
            raise ScenarioError(
                f"{section.key('path')}: relative path {path!r} in a scenario read "
                "from text: give an absolute path or embed the network"
            )
        file = base_dir / path
    if not file.is_file():
        what = "SUMO network" if kind == "sumo" else "Nav2 graph"
        raise ScenarioError(f"{section.key('path')}: no such {what} file: {file}")
    return _load_network_file(section, kind, file, options), file.resolve()


def _sha256(file: Path | None) -> str:
    return hashlib.sha256(file.read_bytes()).hexdigest() if file is not None else ""


def _load_network_file(
    section: _Section, kind: str, file: Path, options: dict[str, Any]
) -> RoadNetwork:
    """A SUMO .net.xml or a nav2_route GeoJSON graph; the loader's error prefixed with the section."""
    if kind == "sumo":
        from ccav_core.model.sumo_net import SumoNetError as LoaderError  # needs sumolib
        from ccav_core.model.sumo_net import load_sumo_net as load
    else:
        from .nav2_graph import Nav2GraphError as LoaderError
        from .nav2_graph import load_nav2_graph as load
    try:
        return load(file, **options)
    except LoaderError as error:
        raise ScenarioError(f"{section.path}.{error}") from error


def _embedded_bytes(section: _Section) -> tuple[str, bytes]:
    """(file name, bytes) of ``network.embedded``, checked against its sha256."""
    name = section.raw("name", "network.net.xml")
    encoding = section.choice("encoding", (EMBEDDED_ENCODING,), EMBEDDED_ENCODING)
    digest, data = section.raw("sha256"), section.raw("data")
    section.done()
    if not isinstance(name, str) or Path(name).name != name or name in ("", ".", ".."):
        raise ScenarioError(f"{section.key('name')}: must be a plain file name, got {name!r}")
    try:
        raw = gzip.decompress(base64.b64decode(str(data), validate=True))
    except (ValueError, OSError, EOFError) as error:
        raise ScenarioError(f"{section.key('data')}: not {encoding} data: {error}") from error
    if hashlib.sha256(raw).hexdigest() != digest:
        raise ScenarioError(
            f"{section.key('sha256')}: does not match the embedded network's content"
        )
    return name, raw


class _Sites(NamedTuple):
    """Resolved BS sites (``_parse_bs``)."""

    xy_m: NDArray[np.float64]
    names: tuple[str, ...]  # explicit sites only; empty when unnamed
    warnings: tuple[str, ...]
    snapped: bool
    min_distance_m: float  # snapped_min_distance_m of the placement positions (0: not snapped)


def _parse_bs(section: _Section, network: RoadNetwork, seed: int, base_dir: Path | None) -> _Sites:
    """BS positions, their names (explicit sites only), placement warnings and the snapping."""
    placement = section.choice("placement", PLACEMENTS, "lattice")
    snap = section.raw("snap_to_intersection", True)
    if not isinstance(snap, bool):
        raise ScenarioError(f"{section.key('snap_to_intersection')}: must be true or false")
    max_road_m = (
        None
        if section.raw("max_road_distance_m", MAX_SITE_ROAD_DISTANCE_M) is None
        else section.number("max_road_distance_m", MAX_SITE_ROAD_DISTANCE_M, 0.0, strict=True)
    )
    names: tuple[str, ...] = ()
    if placement == "explicit":
        if section.has("sites_file") == section.has("positions_m"):
            raise ScenarioError(
                f"{section.key('positions_m')}: explicit placement needs exactly one of "
                "positions_m and sites_file"
            )
        if section.has("sites_file"):
            xy, names = read_sites_file(
                section.raw("sites_file"), section.key("sites_file"), base_dir, network
            )
        else:
            xy = _positions(section, "positions_m")
            names = _names(section, len(xy))
        key = section.key("sites_file" if section.has("sites_file") else "positions_m")
        if max_road_m is not None:
            require_roads_near(network, xy, max_road_m, key)
    else:
        count = section.integer("count", 21, minimum=1)
        box = network.bounding_box_m()
        if placement == "lattice":
            xy = lattice_positions(count, box)
        else:
            xy = np.random.default_rng((seed, 2)).uniform(box[:2], box[2:], size=(count, 2))
        key = section.key("count")
    warnings: list[str] = []
    min_distance_m = 0.0
    if snap:
        try:
            ids, notes = snap_to_distinct_intersections(network, xy)
        except PlacementError as error:
            raise PlacementError(f"{key}: {error}") from error
        warnings += [f"{key}: {note}" for note in notes]
        min_distance_m = snapped_min_distance_m(xy)
        xy = network.intersection_xy_m[ids]
    else:
        require_distinct_sites(xy, key)
    x0, y0, x1, y1 = network.bounding_box_m()
    outside = np.flatnonzero((xy[:, 0] < x0) | (xy[:, 0] > x1) | (xy[:, 1] < y0) | (xy[:, 1] > y1))
    warnings += [
        f"{key}: BS {b} at ({xy[b, 0]:.1f}, {xy[b, 1]:.1f}) m lies outside the road network's "
        f"bounding box"
        for b in outside.tolist()
    ]
    for warning in warnings:
        LOGGER.warning("BS placement: %s", warning)
    xy = np.array(xy, dtype=np.float64)
    xy.flags.writeable = False
    return _Sites(xy, names, tuple(warnings), snap, min_distance_m)


def _parse_channels(
    section: _Section, network: RoadNetwork, n_bs: int
) -> tuple[int, NDArray[np.int64]]:
    """The channel reuse factor (0 for an explicit plan) and each BS's channel id:
    ``channel_reuse`` k (lattice placement, ``lattice_channels``; 1 for any placement) or an
    explicit ``channels`` list, one id per BS."""
    if section.has("channels") and section.has("channel_reuse"):
        raise ScenarioError(f"{section.key('channels')}: give channel_reuse or channels, not both")
    if section.has("channels"):
        values = section.raw("channels")
        try:
            if not isinstance(values, list) or not all(
                isinstance(v, int) and not isinstance(v, bool) for v in values
            ):
                raise ChannelPlanError("must be a list of integer channel ids, one per BS")
            return 0, validate_channels(values, n_bs)
        except ChannelPlanError as error:
            message = str(error).removeprefix("channels: ")
            raise ScenarioError(f"{section.key('channels')}: {message}") from error
    reuse = section.integer("channel_reuse", 1, minimum=1)
    placement = section.raw("placement", "lattice")
    if reuse > 1 and placement != "lattice":
        raise ScenarioError(
            f"{section.key('channel_reuse')}: a reuse pattern needs placement lattice; "
            f"give {section.key('channels')} (one id per BS) for {placement} sites"
        )
    return reuse, lattice_channels(n_bs, network.bounding_box_m(), reuse)


def _positions(section: _Section, name: str) -> NDArray[np.float64]:
    positions = section.raw(name)
    xy = np.array(positions, dtype=object)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) == 0:
        raise ScenarioError(f"{section.key(name)}: must be a non-empty list of [x, y]")
    holder = _Section({str(i): v for i, v in enumerate(xy.ravel().tolist())}, section.key(name))
    return np.array([holder.number(str(i)) for i in range(xy.size)]).reshape(-1, 2)


def _names(section: _Section, count: int) -> tuple[str, ...]:
    names = section.raw("names", [])
    if (
        not isinstance(names, list)
        or not all(isinstance(n, str) for n in names)
        or len(names) not in (0, count)
    ):
        raise ScenarioError(
            f"{section.key('names')}: must be a list of {count} strings (one per site)"
        )
    return tuple(names)


def require_usable(scenario: Scenario) -> None:
    """UnusableNetworkError when no fleet can use the scenario: no strongly connected component
    of at least ``MIN_TRIP_RIS`` RIs (no trip is possible: every trip is drawn inside the
    largest, ``RoadNetwork.largest_component``), or fewer RIs than BSs when the BSs are snapped
    to distinct intersections. Sites with no road near them are refused at loading."""
    network = scenario.network
    n_bs = len(scenario.bs_xy_m)
    if scenario.snap_to_intersection and network.n_intersections < n_bs:
        raise UnusableNetworkError(
            f"base_stations: {n_bs} BSs but only {network.n_intersections} intersections to "
            "snap them to (snap_to_intersection: false keeps the sites as given)"
        )
    _, sizes = network.components
    largest = int(sizes[0]) if len(sizes) else 0
    if largest < MIN_TRIP_RIS:
        what = "no RI lies on a cycle" if largest == 0 else f"the largest holds {largest} RI"
        raise UnusableNetworkError(
            f"network: no trip is possible: no strongly connected component holds "
            f"{MIN_TRIP_RIS} or more of its {network.n_intersections} RIs ({what}; a trip needs "
            "two RIs each reachable from the other by allowed moves)"
        )


def _parse_radio(section: _Section, antennas: int) -> RadioParameters:
    values: dict[str, float] = {"antennas": antennas}
    for f in fields(RadioParameters):
        if f.name != "antennas" and section.has(f.name):
            values[f.name] = (
                section.integer(f.name, minimum=1) if f.type == "int" else section.number(f.name)
            )
    section.done()
    try:
        return RadioParameters(**values)
    except RadioModelError as error:
        owner = "base_stations" if str(error).startswith("antennas") else section.path
        raise ScenarioError(f"{owner}.{error}") from error


def _parse_esm(section: _Section, seed: int) -> EsmSpec:
    kind = section.choice("kind", ESM_KINDS, "random")
    if kind == "constant":
        spec = EsmSpec(kind, (section.number("speed_mps", minimum=0.0),))
    elif kind in ("per_segment", "random"):
        default = ... if kind == "per_segment" else [10.0, 20.0, 30.0]
        spec = EsmSpec(
            kind,
            section.numbers("speeds_mps", default),
            section.integer("seed", seed) if kind == "random" else 0,
        )
    else:
        spec = EsmSpec(kind)
    section.done()
    return spec
