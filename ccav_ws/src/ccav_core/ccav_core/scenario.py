"""Scenario files (YAML): network, BS deployment, radio, gamma levels, epsilon, bins, ESM, seed.

The packaged default, ``scenarios/manhattan.yaml``, is the paper's Manhattan setup (section
III-B): 11 avenues x 51 streets, blocks 250 m x 100 m, all roads two-way, 21 BSs with 128
antennas placed uniformly, gamma = 55 Mbit/s, ESM speeds drawn from {10, 20, 30} m/s.
Every key is checked: unknown keys and bad values raise ScenarioError naming the key path (e.g.
``network.avenues``). See the default file for the full key set with comments.

Seeds: the radio model's shadowing uses ``seed``; random ESM speeds use
``default_rng((esm.seed, 1))`` (``esm.seed`` defaults to ``seed``); random BS placement uses
``default_rng((seed, 2))``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from .radio import RadioModel, RadioModelError, RadioParameters
from .roadnet import RoadNetwork, RoadNetworkError, manhattan_grid

DEFAULT_SCENARIO = "manhattan.yaml"
ESM_KINDS = ("constant", "per_segment", "random", "speed_limit")
PLACEMENTS = ("lattice", "random", "explicit")


class _Loader(yaml.SafeLoader):
    """Safe YAML loader that also reads exponent floats without a dot or exponent sign (1e9,
    2.0e9), which YAML 1.1 would leave as strings."""


_Loader.add_implicit_resolver("tag:yaml.org,2002:float",
                              re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$"),
                              list("-+0123456789."))


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message starts with the offending key path."""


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
                raise ScenarioError(f"esm.speeds_mps: per_segment needs {m} speeds, "
                                    f"got {len(self.speeds_mps)}")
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

    @cached_property
    def _radio_model(self) -> RadioModel:
        return RadioModel(self.network, self.bs_xy_m, self.radio, self.seed)

    def radio_model(self) -> RadioModel:
        return self._radio_model


def load_scenario(path: str | None = None) -> Scenario:
    """Load a scenario YAML file (None: the packaged default Manhattan scenario)."""
    if path is None:
        resource = resources.files("ccav_core") / "scenarios" / DEFAULT_SCENARIO
        text, source, base_dir = resource.read_text(encoding="utf-8"), str(resource), None
    else:
        file = Path(path)
        if not file.is_file():
            raise ScenarioError(f"path: no such scenario file: {path}")
        text, source, base_dir = file.read_text(encoding="utf-8"), str(file), file.parent
    try:
        data = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as error:
        raise ScenarioError(f"path: {source} is not valid YAML: {error}") from error
    return _parse(_Section(data, ""), source, base_dir)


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

    def number(self, name: str, default: Any = ..., minimum: float = -math.inf,
               strict: bool = False) -> float:
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or value < minimum or (strict and value == minimum):
            bound = f"> {minimum}" if strict else f">= {minimum}"
            raise ScenarioError(f"{self.key(name)}: must be a finite number {bound}, got {value!r}")
        return float(value)

    def integer(self, name: str, default: Any = ..., minimum: int = 0) -> int:
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise ScenarioError(f"{self.key(name)}: must be an integer >= {minimum}, got {value!r}")
        return value

    def numbers(self, name: str, default: Any = ..., minimum: float = 0.0,
                strict: bool = False) -> tuple[float, ...]:
        values = self.raw(name, default)
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{self.key(name)}: must be a non-empty list of numbers")
        holder = _Section({str(i): v for i, v in enumerate(values)}, self.key(name))
        return tuple(holder.number(str(i), minimum=minimum, strict=strict) for i in range(len(values)))

    def choice(self, name: str, options: tuple[str, ...], default: Any = ...) -> str:
        value = self.raw(name, default)
        if value not in options:
            raise ScenarioError(f"{self.key(name)}: must be one of {list(options)}, got {value!r}")
        return value

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.read, key=str)
        if unknown:
            raise ScenarioError(f"{self.key(str(unknown[0]))}: unknown key")


def _parse(root: _Section, source: str, base_dir: Path | None) -> Scenario:
    name = root.raw("name", "scenario")
    if not isinstance(name, str):
        raise ScenarioError("name: must be a string")
    seed = root.integer("seed", 0)
    network = _parse_network(root.section("network"), base_dir)
    bs_section = root.section("base_stations")
    bs_xy = _parse_bs(bs_section, network, seed)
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
    min_samples = root.integer("min_samples", 20, minimum=1)
    esm = _parse_esm(root.section("esm"), seed)
    root.done()
    return Scenario(name=name, seed=seed, network=network, bs_xy_m=bs_xy, radio=radio,
                    gamma_levels_mbps=gammas, gamma_mbps=gamma, epsilon=epsilon,
                    bin_length_m=bin_length, speed_classes_mps=speed_classes,
                    min_samples=min_samples, esm=esm, esm_speeds_mps=esm.speeds(network),
                    source=source)


def _parse_network(section: _Section, base_dir: Path | None) -> RoadNetwork:
    kind = section.choice("kind", ("grid", "sumo"), "grid")
    if kind == "grid":
        kwargs = dict(avenues=section.integer("avenues", 11, minimum=2),
                      streets=section.integer("streets", 51, minimum=2),
                      block_length_m=section.number("block_length_m", 250.0, minimum=0.0, strict=True),
                      block_width_m=section.number("block_width_m", 100.0, minimum=0.0, strict=True),
                      lanes=section.integer("lanes", 2, minimum=1),
                      speed_limit_mps=section.number("speed_limit_mps", 30.0, minimum=0.0, strict=True))
        two_way = section.raw("two_way", True)
        if not isinstance(two_way, bool):
            raise ScenarioError(f"{section.key('two_way')}: must be true or false")
        section.done()
        try:
            return manhattan_grid(two_way=two_way, **kwargs)
        except RoadNetworkError as error:
            raise ScenarioError(f"{section.path}.{error}") from error
    from .sumo_net import SumoNetError, load_sumo_net  # sumolib is needed for SUMO networks only

    path = section.raw("path")
    vclass = section.raw("vclass", "passenger")
    section.done()
    if not isinstance(path, str):
        raise ScenarioError(f"{section.key('path')}: must be a file path")
    file = Path(path) if Path(path).is_absolute() or base_dir is None else base_dir / path
    try:
        return load_sumo_net(file, vclass)
    except SumoNetError as error:
        raise ScenarioError(f"{section.path}.{error}") from error


def _parse_bs(section: _Section, network: RoadNetwork, seed: int) -> NDArray[np.float64]:
    placement = section.choice("placement", PLACEMENTS, "lattice")
    snap = section.raw("snap_to_intersection", True)
    if not isinstance(snap, bool):
        raise ScenarioError(f"{section.key('snap_to_intersection')}: must be true or false")
    x0, y0, x1, y1 = network.bounding_box_m()
    if placement == "explicit":
        positions = section.raw("positions_m")
        xy = np.array(positions, dtype=object)
        if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) == 0:
            raise ScenarioError(f"{section.key('positions_m')}: must be a non-empty list of [x, y]")
        holder = _Section({str(i): v for i, v in enumerate(xy.ravel().tolist())},
                          section.key("positions_m"))
        xy = np.array([holder.number(str(i)) for i in range(xy.size)]).reshape(-1, 2)
    else:
        count = section.integer("count", 21, minimum=1)
        if placement == "lattice":
            xy = lattice_positions(count, (x0, y0, x1, y1))
        else:
            xy = np.random.default_rng((seed, 2)).uniform((x0, y0), (x1, y1), size=(count, 2))
    if snap:
        xy = network.intersection_xy_m[network.nearest_intersection(xy)]
    xy = np.array(xy, dtype=np.float64)
    xy.flags.writeable = False
    return xy


def lattice_positions(count: int, bounding_box_m: tuple[float, float, float, float]) -> NDArray[np.float64]:
    """``count`` positions spread uniformly over a box: centres of a cols x rows lattice with
    rows = ceil(count / cols) and cols chosen so the lattice cells are closest to square; a
    partial last row is spread evenly (21 BSs on the paper's grid: 3 x 7)."""
    x0, y0, x1, y1 = bounding_box_m
    width, height = max(x1 - x0, 1e-9), max(y1 - y0, 1e-9)
    cols = min(range(1, count + 1),
               key=lambda c: abs(math.log((width / c) / (height / math.ceil(count / c)))))
    rows = math.ceil(count / cols)
    positions = []
    for r in range(rows):
        in_row = min(cols, count - r * cols)
        positions += [(x0 + width * (c + 0.5) / in_row, y0 + height * (r + 0.5) / rows)
                      for c in range(in_row)]
    return np.array(positions)


def _parse_radio(section: _Section, antennas: int) -> RadioParameters:
    values: dict[str, float] = {"antennas": antennas}
    for f in fields(RadioParameters):
        if f.name != "antennas" and section.has(f.name):
            values[f.name] = (section.integer(f.name, minimum=1) if f.type == "int"
                              else section.number(f.name))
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
        spec = EsmSpec(kind, section.numbers("speeds_mps", default),
                       section.integer("seed", seed) if kind == "random" else 0)
    else:
        spec = EsmSpec(kind)
    section.done()
    return spec
