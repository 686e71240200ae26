"""CCTC in one cell (paper section IV-A and IV-C): the KPI N_Gamma^v(B), cell sum traffic flow, Lemma 1.

Model: a BS serves its AVs on B frequency channels; one channel is shared by slotted TDD with
L-user MIMO. An AV at speed v has Doppler frequency f_D(v) = v f_c / c and must send a
T_pilot-long uplink pilot at least every T_v = 1 / (alpha f_D(v)) (optionally rounded down to
whole slots of T_slot); it receives lambda_m downlink messages per second, each T_m long, with at
most L AVs per downlink slot (q = lambda_m T_m < 1 is the message load).

KPI N_Gamma^v(1), the most AVs one channel controls at speed v, is the largest integer N with
    ceil(N (T/T_v) T_pilot / T_slot) T_slot + ceil(N/L) lambda_m T T_m <= T        eq. (gL)
over a horizon T; as T -> infinity (or for small T_slot) this becomes
    N T_pilot / T_v + ceil(N/L) lambda_m T_m <= 1                                 eq. (gL22)
whose solution is the paper's closed form eq. (gL2), written here as
    N = max_k min(k L, floor((1 - k q) T_v / T_pilot)),  k = 1, 2, ... (groups of L AVs).
Linearity: N_Gamma^v(B) = B N_Gamma^v(1) (B < B_m, always assumed). A fractional B (subchannels)
controls floor(B N_Gamma^v(1)) whole AVs.

Cell sum traffic flow, for a cell with `lanes` lanes (script L) and road area C (m^2), lane
width W, minimum headway D (0: neglected), in AVs per minute with v in m/s:
    F_m = 60 lanes v / max(D, C / (W N))                                          eq. (Fm)
    F_m = 60 lanes W N v / C                              (D = 0)                 eq. (flow)
Lemma 1 with eq. (gL2): F_m peaks where N_Gamma^v(1) = L, at
    v* = min(v_l, c (1 - q) / (alpha f_c T_pilot L)),   F_m* = 60 lanes W N(v*) v* / C.
`maximise_cell_flow` finds the optimum numerically, also where the closed form does not hold (a
binding speed limit, slot rounding of T_v, a finite horizon, D > 0).

Units: SI throughout (s, Hz, m, m^2, m/s, m/s^2); flows in AVs per minute.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ccav_core.errors import CcavError

SPEED_OF_LIGHT_MPS = 299_792_458.0
SECONDS_PER_MINUTE = 60.0
COMFORTABLE_ACCELERATION_MPS2 = 1.5
# Relative tolerance for floors, ceilings and threshold comparisons, so that points that are
# exact in real arithmetic (e.g. N_Gamma^{v*}(1) = L) are not lost to floating-point rounding.
_REL_TOL = 1e-9


class InvalidCctcParameters(CcavError):
    """A CCTC model parameter or argument is outside its valid range."""


def _require(condition: bool, name: str, requirement: str, value: object) -> None:
    if not condition:
        raise InvalidCctcParameters(f"{name} must be {requirement}, got {value!r}")


def _require_positive(name: str, value: float) -> None:
    _require(math.isfinite(value) and value > 0, name, "finite and > 0", value)


def _require_count(name: str, value: object, minimum: int) -> None:
    is_integer = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    _require(is_integer and value >= minimum, name, f"an integer >= {minimum}", value)


def _floor(x: np.ndarray | float) -> np.ndarray:
    return np.floor(np.asarray(x, dtype=float) * (1 + _REL_TOL) + _REL_TOL)


def _ceil(x: np.ndarray | float) -> np.ndarray:
    return np.ceil(np.asarray(x, dtype=float) * (1 - _REL_TOL) - _REL_TOL)


def _output(values: np.ndarray) -> float | np.ndarray:
    """A Python scalar for 0-d results, the array otherwise."""
    return values.item() if values.ndim == 0 else values


@dataclass(frozen=True)
class CctcParameters:
    """A cell's TDD MIMO traffic-control parameters (fields as ccav_msgs/CctcParameters)."""

    carrier_frequency_hz: float  # f_c
    alpha: float  # pilot-rate scaling factor, > 1
    t_pilot_s: float  # T_pilot
    t_slot_s: float  # T_slot
    message_rate_hz: float  # lambda_m
    t_message_s: float  # T_m
    mimo_users: int  # L
    lane_width_m: float  # W
    min_headway_m: float = 0.0  # D (0: neglected, eq. (flow))
    speed_limit_mps: float = math.inf  # v_l (inf: no limit)

    def __post_init__(self) -> None:
        _require_positive("carrier_frequency_hz", self.carrier_frequency_hz)
        _require(
            math.isfinite(self.alpha) and self.alpha > 1, "alpha", "finite and > 1", self.alpha
        )
        for name in ("t_pilot_s", "t_slot_s", "message_rate_hz", "t_message_s", "lane_width_m"):
            _require_positive(name, getattr(self, name))
        _require(
            self.message_load < 1,
            "message_rate_hz * t_message_s",
            "< 1 (lambda_m T_m < 1)",
            self.message_load,
        )
        _require_count("mimo_users", self.mimo_users, 1)
        _require(
            math.isfinite(self.min_headway_m) and self.min_headway_m >= 0,
            "min_headway_m",
            "finite and >= 0",
            self.min_headway_m,
        )
        _require(
            not math.isnan(self.speed_limit_mps) and self.speed_limit_mps > 0,
            "speed_limit_mps",
            "> 0 (inf for no limit)",
            self.speed_limit_mps,
        )

    @property
    def message_load(self) -> float:
        """q = lambda_m T_m, the share of downlink time one group of L AVs needs."""
        return self.message_rate_hz * self.t_message_s


# The cell controllers' model defaults: their parameter rows (ccav_ros.parameter_table) and the
# in-process loop's (ccav_core.cctc.esm_loop users); the carrier is the scenario's
CONTROLLER_DEFAULTS: Mapping[str, float] = MappingProxyType(
    {
        "alpha": 2.0,
        "t_pilot_s": 0.0005,
        "t_slot_s": 0.0001,
        "message_rate_hz": 50.0,
        "t_message_s": 0.005,
        "mimo_users": 10,
        "lane_width_m": 3.0,
        "min_headway_m": 0.0,
        "speed_limit_mps": 30.0,
    }
)


def controller_parameters(carrier_frequency_hz: float) -> CctcParameters:
    """A cell controller's CctcParameters at its defaults."""
    return CctcParameters(carrier_frequency_hz=carrier_frequency_hz, **CONTROLLER_DEFAULTS)


@dataclass(frozen=True)
class CellGeometry:
    """The roads a cell covers: lanes into (= out of) the cell and their surface area C."""

    lanes: int
    road_area_m2: float

    def __post_init__(self) -> None:
        _require_count("lanes", self.lanes, 1)
        _require_positive("road_area_m2", self.road_area_m2)


@dataclass(frozen=True)
class OperatingPoint:
    """A cell's traffic-control operating point: the common AV speed and what it yields."""

    speed_mps: float
    avs_per_channel: int  # N_Gamma^v(1)
    controllable_avs: int  # N_Gamma^v(B)
    flow_av_per_min: float  # F_m, eq. (Fm)


@dataclass(frozen=True)
class AdmissionState:
    """How many AVs a cell controls now and how many more it can accept."""

    capacity_avs: int  # N_Gamma^v(B) at the cell's operating speed
    active_avs: int
    remaining_avs: int  # max(0, capacity - active)

    @property
    def accepting(self) -> bool:
        return self.remaining_avs > 0


def _speeds(speed_mps: float | np.ndarray) -> np.ndarray:
    speeds = np.asarray(speed_mps, dtype=float)
    _require(
        bool(np.all(np.isfinite(speeds) & (speeds >= 0))), "speed_mps", "finite and >= 0", speed_mps
    )
    return speeds


def doppler_frequency_hz(
    speed_mps: float | np.ndarray, carrier_frequency_hz: float
) -> float | np.ndarray:
    """f_D(v) = v f_c / c."""
    _require_positive("carrier_frequency_hz", carrier_frequency_hz)
    return _output(_speeds(speed_mps) * carrier_frequency_hz / SPEED_OF_LIGHT_MPS)


def pilot_interval_s(
    speed_mps: float | np.ndarray, params: CctcParameters, *, whole_slots: bool = False
) -> float | np.ndarray:
    """T_v = 1 / (alpha f_D(v)), inf at v = 0; `whole_slots` rounds it down to whole T_slot."""
    doppler_hz = np.asarray(doppler_frequency_hz(speed_mps, params.carrier_frequency_hz))
    with np.errstate(divide="ignore", over="ignore"):  # v -> 0: T_v -> inf
        interval_s = 1.0 / (params.alpha * doppler_hz)
        if whole_slots:
            interval_s = _floor(interval_s / params.t_slot_s) * params.t_slot_s
    return _output(interval_s)


def _speed_at_pilot_interval_mps(interval_s: np.ndarray, params: CctcParameters) -> np.ndarray:
    """The inverse of T_v(v) = c / (alpha f_c v): the speed whose pilot interval is `interval_s`."""
    with np.errstate(divide="ignore"):
        return SPEED_OF_LIGHT_MPS / (params.alpha * params.carrier_frequency_hz * interval_s)


def _max_group_count(params: CctcParameters) -> int:
    """The most groups of L AVs whose messages fit at all: k q <= 1."""
    return int(_floor(1.0 / params.message_load))


def required_pilot_interval_s(
    n_avs: int | np.ndarray, params: CctcParameters, *, horizon_s: float | None = None
) -> float | np.ndarray:
    """The shortest pilot interval T_v at which `n_avs` AVs fit into one channel.

    Eq. (gL22) when `horizon_s` is None (the T -> infinity limit of eq. (gL)); eq. (gL) over the
    horizon T = `horizon_s` otherwise. inf where n AVs fit only at v = 0 (no time left for
    pilots), nan where they never fit (their messages alone exceed the channel).
    """
    n = np.asarray(n_avs)
    _require(
        np.issubdtype(n.dtype, np.integer) and bool(np.all(n >= 1)), "n_avs", "integers >= 1", n_avs
    )
    groups = -(-n // params.mimo_users)  # ceil(N / L)
    message_share = 1.0 - groups * params.message_load  # time share left for pilots
    message_share = np.where(np.abs(message_share) <= _REL_TOL, 0.0, message_share)
    with np.errstate(divide="ignore", invalid="ignore"):
        if horizon_s is None:
            # eq. (gL22): N T_pilot / T_v <= 1 - ceil(N/L) lambda_m T_m
            interval_s = n * params.t_pilot_s / message_share
        else:
            _require_positive("horizon_s", horizon_s)
            # eq. (gL): ceil(N (T/T_v) T_pilot / T_slot) <= s, the pilot slots left after the
            # messages, s = floor((T - ceil(N/L) lambda_m T T_m) / T_slot)
            pilot_slots = _floor(horizon_s * message_share / params.t_slot_s)
            interval_s = n * horizon_s * params.t_pilot_s / (pilot_slots * params.t_slot_s)
        # no pilot time left: x / 0 = inf (only v = 0 fits); messages overflow: never fits
        interval_s = np.where(message_share < 0, np.nan, interval_s)
    return _output(interval_s)


def _pilot_interval_thresholds_s(params: CctcParameters, horizon_s: float | None) -> np.ndarray:
    """required_pilot_interval_s for N = 1 .. L * (most groups); strictly increasing in N."""
    n = np.arange(1, _max_group_count(params) * params.mimo_users + 1)
    return np.asarray(required_pilot_interval_s(n, params, horizon_s=horizon_s))


def max_avs_per_channel(
    speed_mps: float | np.ndarray,
    params: CctcParameters,
    *,
    horizon_s: float | None = None,
    whole_slots: bool = False,
) -> int | np.ndarray:
    """N_Gamma^v(1): the largest N satisfying eq. (gL) (horizon given) or eq. (gL22) (None)."""
    thresholds_s = _pilot_interval_thresholds_s(params, horizon_s)
    interval_s = np.asarray(pilot_interval_s(speed_mps, params, whole_slots=whole_slots))
    # N fits iff T_v >= its threshold; thresholds increase with N, so N is a count.
    return _output(np.searchsorted(thresholds_s, interval_s * (1 + _REL_TOL), side="right"))


def max_avs_closed_form(speed_mps: float, params: CctcParameters) -> int:
    """N_Gamma^v(1) by the paper's closed form, eq. (gL2), for v > 0.

    The branch for j L < N <= (j+1) L is floor((1 - (j+1) q) T_v / T_pilot); the branch N = i L
    is the cap k L of k groups: N = max_k min(k L, floor((1 - k q) T_v / T_pilot)). (Read
    literally, that branch's floor(1 / (T_pilot/T_v + q/L)) is right only when it is a multiple
    of L; e.g. T_pilot/T_v = 0.06, q = 0.25, L = 10 gives 11 where N = 10.)
    """
    _require(math.isfinite(speed_mps) and speed_mps > 0, "speed_mps", "finite and > 0", speed_mps)
    groups = np.arange(1, _max_group_count(params) + 1)
    pilot_bound = _floor(
        (1 - groups * params.message_load) * pilot_interval_s(speed_mps, params) / params.t_pilot_s
    )
    return int(max(0, np.max(np.minimum(groups * params.mimo_users, pilot_bound))))


def _avs_on_channels(channels: float, avs_per_channel: int | np.ndarray) -> np.ndarray:
    """Linearity: N_Gamma^v(B) = floor(B N_Gamma^v(1)), whole AVs on B (possibly fractional) channels."""
    _require(math.isfinite(channels) and channels >= 0, "channels", "finite and >= 0", channels)
    return _floor(channels * np.asarray(avs_per_channel)).astype(int)


def max_controllable_avs(
    speed_mps: float | np.ndarray,
    params: CctcParameters,
    channels: float,
    *,
    horizon_s: float | None = None,
    whole_slots: bool = False,
) -> int | np.ndarray:
    """N_Gamma^v(B) = floor(B N_Gamma^v(1)) (linearity; fractional B are subchannels)."""
    per_channel = max_avs_per_channel(
        speed_mps, params, horizon_s=horizon_s, whole_slots=whole_slots
    )
    return _output(_avs_on_channels(channels, per_channel))


def cell_sum_flow_av_per_min(
    n_avs: float | np.ndarray,
    speed_mps: float | np.ndarray,
    geometry: CellGeometry,
    params: CctcParameters,
) -> float | np.ndarray:
    """F_m, AVs per minute entering (= leaving) the cell: eq. (Fm), eq. (flow) when D = 0."""
    n = np.asarray(n_avs, dtype=float)
    _require(bool(np.all(n >= 0)), "n_avs", ">= 0", n_avs)
    # AVs per metre of lane: W N / C (eq. (flow)), capped at 1 / D by the headway (eq. (Fm)).
    density_per_m = params.lane_width_m * n / geometry.road_area_m2
    if params.min_headway_m > 0:
        density_per_m = np.minimum(density_per_m, 1.0 / params.min_headway_m)
    return _output(SECONDS_PER_MINUTE * geometry.lanes * _speeds(speed_mps) * density_per_m)


def lemma1_optimal_speed_mps(params: CctcParameters) -> float:
    """v* = min(v_l, c (1 - lambda_m T_m) / (alpha f_c T_pilot L)) (Lemma 1 with eq. (gL2))."""
    unlimited_mps = (
        SPEED_OF_LIGHT_MPS
        * (1 - params.message_load)
        / (params.alpha * params.carrier_frequency_hz * params.t_pilot_s * params.mimo_users)
    )
    return min(params.speed_limit_mps, unlimited_mps)


def _operating_point(
    speed_mps: float,
    params: CctcParameters,
    geometry: CellGeometry,
    channels: float,
    horizon_s: float | None,
    whole_slots: bool,
) -> OperatingPoint:
    per_channel = int(
        max_avs_per_channel(speed_mps, params, horizon_s=horizon_s, whole_slots=whole_slots)
    )
    controllable = int(_avs_on_channels(channels, per_channel))
    return OperatingPoint(
        speed_mps=float(speed_mps),
        avs_per_channel=per_channel,
        controllable_avs=controllable,
        flow_av_per_min=float(cell_sum_flow_av_per_min(controllable, speed_mps, geometry, params)),
    )


def lemma1_operating_point(
    params: CctcParameters, geometry: CellGeometry, channels: float = 1.0
) -> OperatingPoint:
    """The cell at the closed-form v*: N_Gamma^{v*}(B) and F_m* (eq. (flow)/(Fm))."""
    return _operating_point(
        lemma1_optimal_speed_mps(params), params, geometry, channels, None, False
    )


def maximise_cell_flow(
    params: CctcParameters,
    geometry: CellGeometry,
    channels: float = 1.0,
    *,
    horizon_s: float | None = None,
    whole_slots: bool = False,
) -> OperatingPoint:
    """The speed <= v_l maximising F_m, found exactly over the breakpoints of N_Gamma^v.

    N_Gamma^v(B) is a non-increasing step function of v, constant on intervals closed on the right,
    so F_m (increasing in v on each interval) peaks at a right end: the fastest speed at which N
    AVs still fit, for some N, or v_l. Among equal flows the slowest speed (most AVs) is chosen,
    which reproduces the paper's v* when its assumptions hold.
    """
    thresholds_s = _pilot_interval_thresholds_s(params, horizon_s)
    if whole_slots:
        thresholds_s = _ceil(thresholds_s / params.t_slot_s) * params.t_slot_s
    candidates_mps = np.minimum(
        _speed_at_pilot_interval_mps(thresholds_s, params), params.speed_limit_mps
    )
    candidates_mps = np.unique(np.append(candidates_mps, params.speed_limit_mps))
    candidates_mps = candidates_mps[np.isfinite(candidates_mps) & (candidates_mps > 0)]
    per_channel = max_avs_per_channel(
        candidates_mps, params, horizon_s=horizon_s, whole_slots=whole_slots
    )
    avs = _avs_on_channels(channels, per_channel)
    flows = np.asarray(cell_sum_flow_av_per_min(avs, candidates_mps, geometry, params))
    if flows.size == 0 or flows.max() <= 0:
        raise InvalidCctcParameters(
            "no speed in (0, speed_limit_mps] lets the cell control a whole AV with these channels "
            "(too few channels, or horizon_s too short)"
        )
    best = int(np.argmax(flows >= flows.max() * (1 - _REL_TOL)))  # slowest of the (near-)ties
    return _operating_point(
        float(candidates_mps[best]), params, geometry, channels, horizon_s, whole_slots
    )


def controller_operating_point(
    params: CctcParameters, geometry: CellGeometry, channels: float
) -> OperatingPoint:
    """A cell controller's operating point: v* by Lemma 1 on one channel (v* does not depend on
    B, since N_Gamma^v(B) = floor(B N_Gamma^v(1))), then N and F_m* on its ``channels``, 0
    included: a cell without channels keeps its v* and N_Gamma^v(1), which Lemma 2 needs to give
    it channels again."""
    speed_mps = maximise_cell_flow(params, geometry, 1.0).speed_mps
    return _operating_point(speed_mps, params, geometry, channels, None, False)


def boundary_speed_profile_mps(
    offset_from_boundary_m: float | np.ndarray,
    speed_before_mps: float,
    speed_after_mps: float,
    *,
    max_acceleration_mps2: float = COMFORTABLE_ACCELERATION_MPS2,
    max_deceleration_mps2: float = COMFORTABLE_ACCELERATION_MPS2,
) -> float | np.ndarray:
    """Remark 3: the speed at a signed offset from a cell boundary (< 0 before it, >= 0 after).

    The AV never drives faster than the v* of the cell it is in, so a cell always controls it at or
    below its own optimal speed: it slows down before the boundary, reaching `speed_after_mps` at
    it, and speeds up only after it, at the given maximum rates (v^2 = v0^2 + 2 a d).
    """
    for name, value in (
        ("speed_before_mps", speed_before_mps),
        ("speed_after_mps", speed_after_mps),
    ):
        _require(math.isfinite(value) and value >= 0, name, "finite and >= 0", value)
    _require_positive("max_acceleration_mps2", max_acceleration_mps2)
    _require_positive("max_deceleration_mps2", max_deceleration_mps2)
    offset_m = np.asarray(offset_from_boundary_m, dtype=float)
    _require(
        bool(np.all(np.isfinite(offset_m))),
        "offset_from_boundary_m",
        "finite",
        offset_from_boundary_m,
    )
    before = np.sqrt(speed_after_mps**2 + 2 * max_deceleration_mps2 * np.maximum(-offset_m, 0))
    after = np.sqrt(speed_before_mps**2 + 2 * max_acceleration_mps2 * np.maximum(offset_m, 0))
    return _output(
        np.where(
            offset_m < 0, np.minimum(speed_before_mps, before), np.minimum(speed_after_mps, after)
        )
    )


def cell_admission(capacity_avs: int, active_avs: int) -> AdmissionState:
    """The cell's admission state: it accepts new AVs while it controls fewer than N_Gamma^v(B)."""
    _require_count("capacity_avs", capacity_avs, 0)
    _require_count("active_avs", active_avs, 0)
    return AdmissionState(
        capacity_avs=int(capacity_avs),
        active_avs=int(active_avs),
        remaining_avs=max(0, int(capacity_avs) - int(active_avs)),
    )
