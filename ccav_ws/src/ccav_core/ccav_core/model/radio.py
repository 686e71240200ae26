r"""Radio model: massive-MIMO downlink rate with channel aging over WINNER II urban macro (C2).

It generates what AVs would measure (the simulator) and is the ground truth in evaluation; the
rate-map estimator never uses it. Units: metres, Hz, seconds, dB / dBm, Mbit/s.

Path loss, WINNER II D1.1.2 (2007) Table 4-4, scenario C2, f = carrier in GHz, d = 3-D BS-AV
distance in m (clamped below at 10 m LOS, 50 m NLOS; no upper clamp), h' = h - 1 m::

    LOS,  d < d'_BP:  PL = 26 log10 d + 39 + 20 log10(f / 5)                          sigma = 4 dB
    LOS,  d >= d'_BP: PL = 40 log10 d + 13.47 - 14 log10 h'_BS - 14 log10 h'_MS + 6 log10(f / 5)
                                                                                       sigma = 6 dB
    NLOS:             PL = (44.9 - 6.55 log10 h_BS) log10 d + 34.46 + 5.83 log10 h_BS
                           + 23 log10(f / 5)                                           sigma = 8 dB
    d'_BP = 4 h'_BS h'_MS f_c / c

LOS rule (street canyon, documented simplification): an AV position p and BS b are LOS when they
lie on a common street line, i.e. (a) b is within ``los_half_width_m`` of the straight line
through p along p's nearest road piece, or (b) p is within ``los_half_width_m`` of the line of a
road piece passing within ``los_half_width_m`` of b; positions farther than ``los_half_width_m``
from every road (inside blocks) are NLOS. Exact for straight streets such as the Manhattan grid
(a BS at an RI sees its avenue and its street); an approximation on curved networks.

Shadowing: log-normal, sigma from the table above times ``shadowing_scale``, fixed per location:
one unit Gaussian field per BS on a ``shadowing_grid_m`` grid over the network (white noise
smoothed with a Gaussian kernel of std d_c / 2, so the correlation is exp(-d^2 / d_c^2), 1/e at
the decorrelation distance d_c = ``shadowing_decorrelation_m``, 50 m as for C2 NLOS in WINNER II
D1.1.2 Table 4-5), interpolated bilinearly; fields of different BSs are independent, a given
seed always gives the same field.

Channel aging (Truong & Heath, JCN 2013; Papazafeiropoulos, IEEE TVT 2017): Gauss-Markov channel
with CSI correlation rho = J0(2 pi f_D tau), f_D = v f_c / c, tau = ``csi_delay_s`` (1 ms, the
paper's slot); rho is set to 0 beyond the first zero of J0 (v > 57 m/s at 2 GHz) so the rate
never rises with speed. Downlink zero-forcing precoding with M antennas, K users per BS, equal
power P / K, CSI perfect at the pilot instant and no pilot contamination (a documented
simplification of the cited deterministic equivalents)::

    SINR_b = (M - K) rho^2 P beta_b / (K [(1 - rho^2) P beta_b + P sum_{j in I_b} beta_j + N0 B F])
    R_b    = B log2(1 + SINR_b)                                            (mean rate, Mbit/s)

beta_j = 10^((-PL_j + S_j) / 10) is the large-scale gain from BS j (path loss and shadowing);
N0 = -174 dBm/Hz, F the noise figure. Co-channel interference: I_b is the set of the other BSs
on BS b's frequency channel (``channels``, one id per BS; ``model.channel_plan``), each
transmitting at full power; BSs on other channels do not interfere (paper, CCTC and Lemma 2:
cells get frequency channels). Without a plan every BS is on one channel (reuse 1: I_b is every
other BS). B is the bandwidth of one channel: under reuse k the operator's spectrum is k B, and
every BS keeps a full channel.

Fluctuation (channel hardening residual plus measurement noise): a measurement is log-normal
around the mean, R = R_b exp(s xi - s^2 / 2), xi ~ N(0, 1), with
s^2 = (h kappa / sqrt(M - K + 1))^2 + s_m^2, where 1 / sqrt(M - K + 1) is the relative std of
the ZF effective gain (Gamma(M - K + 1) distributed), kappa = SINR / ((1 + SINR) ln(1 + SINR))
the rate's elasticity to SINR, h = ``hardening_scale`` and s_m = ``measurement_noise_std``. Hence
in closed form P(R > gamma) = Phi((ln(R_b / gamma) - s^2 / 2) / s) (a step when s = 0).

Defaults (calibrated on the packaged Manhattan scenario: 11 x 51 grid, 21 BSs on a 3 x 7
lattice snapped to RIs, 128 antennas, channel reuse 3): f_c = 2 GHz, B = 20 MHz, P = 46 dBm,
K = 6, F = 9 dB, h_BS = 25 m, h_MS = 1.5 m. With them (seed 1) the union of the 55 Mbit/s cells
(epsilon = 0.05, 10 m bins, ``cells.model_cells.cells_from_model``) covers 96.0 % / 92.5 % /
78.8 % of the road length at a uniform ESM of 10 / 20 / 30 m/s (91.2 % at the scenario's random
{10, 20, 30} m/s ESM); on one channel (reuse 1, every BS interferes) 62.6 % / 56.0 % / 38.7 %
(54.3 %), under reuse 7 99.2 % / 98.0 % / 91.9 % (97.4 %).

Scripted power changes (``TxPowerEvent``, a scenario's ``events``): a BS's transmit power offset
o_j (dB, 0 by default) scales its signal and the interference it causes alike, so it enters as
beta_j 10^(o_j / 10) everywhere (``large_scale_gain_db`` includes it, hence also the choice of the
strongest BSs). ``RadioSchedule`` is the model over simulated time: before the first event the
nominal model, from each event's time on the model with every event so far applied.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError
from ccav_core.model.channel_plan import ChannelPlanError, validate_channels
from ccav_core.model.roadnet import RoadNetwork

SPEED_OF_LIGHT_MPS = 299_792_458.0
THERMAL_NOISE_DBM_PER_HZ = -174.0
J0_FIRST_ZERO = 2.404825557695773


class RadioModelError(CcavError):
    """Invalid radio parameter or query; the message names the field."""


@dataclass(frozen=True)
class RadioParameters:
    """Radio model parameters (units in the names); see the module docstring."""

    carrier_frequency_hz: float = 2.0e9
    bandwidth_hz: float = 20.0e6
    tx_power_dbm: float = 46.0
    antennas: int = 128
    users_per_bs: int = 6
    noise_figure_db: float = 9.0
    bs_height_m: float = 25.0
    ms_height_m: float = 1.5
    csi_delay_s: float = 1.0e-3
    los_half_width_m: float = 10.0
    shadowing_scale: float = 1.0
    shadowing_decorrelation_m: float = 50.0
    shadowing_grid_m: float = 10.0
    hardening_scale: float = 1.0
    measurement_noise_std: float = 0.02

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float, np.number))
                or not np.isfinite(value)
            ):
                raise RadioModelError(f"{f.name}: must be a finite number")
            if f.type == "int":
                if int(value) != value:
                    raise RadioModelError(f"{f.name}: must be an integer")
                object.__setattr__(self, f.name, int(value))
        positive = (
            "carrier_frequency_hz",
            "bandwidth_hz",
            "antennas",
            "users_per_bs",
            "csi_delay_s",
            "los_half_width_m",
            "shadowing_decorrelation_m",
            "shadowing_grid_m",
        )
        for name in positive:
            if getattr(self, name) <= 0:
                raise RadioModelError(f"{name}: must be > 0")
        for name in (
            "shadowing_scale",
            "hardening_scale",
            "measurement_noise_std",
            "noise_figure_db",
        ):
            if getattr(self, name) < 0:
                raise RadioModelError(f"{name}: must be >= 0")
        for name in ("bs_height_m", "ms_height_m"):
            if getattr(self, name) <= 1.0:
                raise RadioModelError(f"{name}: must be > 1 m (WINNER II uses h - 1 m)")
        if self.users_per_bs >= self.antennas:
            raise RadioModelError("users_per_bs: must be smaller than antennas (zero forcing)")


class RadioModel:
    """Deterministic (for a seed) radio environment of the BSs at ``bs_xy_m`` over ``network``.

    Query methods take ``bs_index`` (serving BS), ``xy_m`` (..., 2) and ``speed_mps``, broadcast
    against each other over ``xy_m.shape[:-1]``, and return arrays of the broadcast shape.
    """

    def __init__(
        self,
        network: RoadNetwork,
        bs_xy_m: ArrayLike,
        parameters: RadioParameters = RadioParameters(),
        seed: int = 0,
        channels: ArrayLike | None = None,
    ) -> None:
        bs_xy = np.array(bs_xy_m, dtype=np.float64)
        if (
            bs_xy.ndim != 2
            or bs_xy.shape[1] != 2
            or len(bs_xy) == 0
            or not np.isfinite(bs_xy).all()
        ):
            raise RadioModelError("bs_xy_m: must be a finite (K, 2) array with K >= 1")
        bs_xy.flags.writeable = False
        self.network = network
        self.bs_xy_m = bs_xy
        self.parameters = parameters
        self.seed = int(seed)
        self._set_channels(channels)
        self.tx_power_offset_db = np.zeros(self.n_bs)
        self._street_lines = self._bs_street_lines()
        self._shadow_origin_m, self._shadow_fields = self._shadowing_fields()

    @property
    def n_bs(self) -> int:
        return len(self.bs_xy_m)

    def _set_channels(self, channels: ArrayLike | None) -> None:
        try:
            plan = validate_channels(
                np.zeros(self.n_bs, dtype=np.int64) if channels is None else channels, self.n_bs
            )
        except ChannelPlanError as error:
            raise RadioModelError(str(error)) from error
        ids, dense = np.unique(plan, return_inverse=True)
        self.channels = plan
        self._dense_channel = dense.reshape(-1)
        # (K, C) one-hot: BS j on channel c; None when every BS shares one channel (reuse 1)
        self._channel_members = None if len(ids) == 1 else np.eye(len(ids))[self._dense_channel]

    @property
    def n_channels(self) -> int:
        """Number of distinct channels in the plan (1: every BS interferes with every other)."""
        return 1 if self._channel_members is None else self._channel_members.shape[1]

    def with_channels(self, channels: ArrayLike) -> RadioModel:
        """The same radio environment (network, BSs, parameters, shadowing) under another
        channel plan, one id per BS, e.g. the allocator's actual assignment in the live graph;
        the shadowing fields are shared, not recomputed."""
        model = copy.copy(self)
        model._set_channels(channels)
        return model

    def with_tx_power_offsets_db(self, offsets_db: ArrayLike) -> RadioModel:
        """The same environment with BS j transmitting ``offsets_db[j]`` dB above its nominal
        power (module docstring); the shadowing fields are shared, not recomputed."""
        offsets = np.array(offsets_db, dtype=np.float64)
        if offsets.shape != (self.n_bs,) or not np.isfinite(offsets).all():
            raise RadioModelError(f"tx_power_offset_db: must be {self.n_bs} finite numbers (dB)")
        offsets.flags.writeable = False
        model = copy.copy(self)
        model.tx_power_offset_db = offsets
        return model

    # ------------------------------------------------------------------ large-scale fading
    def _bs_street_lines(self) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """Per BS, the lines (points (c, 2), unit directions (c, 2)) of the road segments passing
        within the LOS half width, at their points closest to the BS."""
        net, width = self.network, self.parameters.los_half_width_m
        lines = []
        for xy in self.bs_xy_m:
            segment, offset, _ = net.segments_near(xy, width)
            lines.append((net.point_at(segment, offset), net.heading_at(segment, offset)))
        return lines

    def _shadowing_fields(self) -> tuple[NDArray[np.float64], NDArray[np.float32]]:
        p = self.parameters
        x0, y0, x1, y1 = self.network.bounding_box_m()
        bs_x0, bs_y0 = self.bs_xy_m.min(axis=0)
        bs_x1, bs_y1 = self.bs_xy_m.max(axis=0)
        margin = 2.0 * p.shadowing_decorrelation_m
        origin = np.array([min(x0, bs_x0) - margin, min(y0, bs_y0) - margin])
        size = np.array([max(x1, bs_x1) + margin, max(y1, bs_y1) + margin]) - origin
        nx_, ny_ = (np.ceil(size / p.shadowing_grid_m).astype(int) + 1).tolist()
        noise = (
            np.random.default_rng(self.seed)
            .standard_normal((self.n_bs, ny_, nx_))
            .astype(np.float32)
        )
        kernel_std = 0.5 * p.shadowing_decorrelation_m / p.shadowing_grid_m
        from scipy.ndimage import gaussian_filter

        smooth = gaussian_filter(noise, sigma=(0.0, kernel_std, kernel_std), mode="reflect")
        smooth /= smooth.std(axis=(1, 2), keepdims=True)
        fields_ = np.ascontiguousarray(smooth.transpose(1, 2, 0))  # (ny, nx, K): K values per node
        fields_.flags.writeable = False
        return origin, fields_

    def _unit_shadowing(self, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """Bilinear interpolation of the unit fields: (..., K)."""
        f = self._shadow_fields
        g = (xy - self._shadow_origin_m) / self.parameters.shadowing_grid_m
        g = np.clip(g, 0.0, np.array(f.shape[1::-1]) - 1.000001)  # inside (nx - 1, ny - 1)
        i0 = np.floor(g).astype(np.int64)
        w = g - i0
        ix, iy, wx, wy = i0[..., 0], i0[..., 1], w[..., 0, None], w[..., 1, None]
        return (1 - wy) * ((1 - wx) * f[iy, ix] + wx * f[iy, ix + 1]) + wy * (
            (1 - wx) * f[iy + 1, ix] + wx * f[iy + 1, ix + 1]
        )

    def los(self, xy_m: ArrayLike) -> NDArray[np.bool_]:
        """Line of sight from each position (..., 2) to each BS: (..., K) (street-canyon rule)."""
        xy = _as_points(xy_m)
        width = self.parameters.los_half_width_m
        segment, offset, distance = self.network.project(xy)
        on_road = segment >= 0
        heading = self.network.heading_at(
            np.where(on_road, segment, 0), np.where(on_road, offset, 0.0)
        )
        to_bs = self.bs_xy_m - xy[..., None, :]  # (..., K, 2)
        along_point = np.abs(_cross(heading[..., None, :], to_bs)) <= width  # rule (a)
        along_bs = np.stack(
            [
                (np.abs(_cross(direction, xy[..., None, :] - foot)) <= width).any(axis=-1)
                for foot, direction in self._street_lines
            ],
            axis=-1,
        )  # rule (b)
        return (along_point | along_bs) & (distance <= width)[..., None]

    def path_loss_db(self, xy_m: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """WINNER II C2 median path loss and shadowing std (dB), each (..., K)."""
        p = self.parameters
        xy = _as_points(xy_m)
        d2 = np.hypot(*np.moveaxis(xy[..., None, :] - self.bs_xy_m, -1, 0))
        d = np.hypot(d2, p.bs_height_m - p.ms_height_m)
        f_ghz = p.carrier_frequency_hz / 1e9
        h_bs, h_ms = p.bs_height_m - 1.0, p.ms_height_m - 1.0
        breakpoint_m = 4.0 * h_bs * h_ms * p.carrier_frequency_hz / SPEED_OF_LIGHT_MPS
        d_los = np.maximum(d, 10.0)  # WINNER II D1.1.2 Table 4-4, scenario C2
        los_near = 26.0 * np.log10(d_los) + 39.0 + 20.0 * np.log10(f_ghz / 5.0)
        los_far = (
            40.0 * np.log10(d_los)
            + 13.47
            - 14.0 * np.log10(h_bs)
            - 14.0 * np.log10(h_ms)
            + 6.0 * np.log10(f_ghz / 5.0)
        )
        nlos = (
            (44.9 - 6.55 * np.log10(p.bs_height_m)) * np.log10(np.maximum(d, 50.0))
            + 34.46
            + 5.83 * np.log10(p.bs_height_m)
            + 23.0 * np.log10(f_ghz / 5.0)
        )
        los = self.los(xy)
        far = d_los >= breakpoint_m
        loss = np.where(los, np.where(far, los_far, los_near), nlos)
        sigma = np.where(los, np.where(far, 6.0, 4.0), 8.0)
        return loss, sigma

    def large_scale_gain_db(self, xy_m: ArrayLike) -> NDArray[np.float64]:
        """beta_j in dB, -(path loss) + shadowing (+ the BS's transmit power offset), from each
        BS to each position: (..., K)."""
        xy = _as_points(xy_m)
        loss, sigma = self.path_loss_db(xy)
        shadowing = self.parameters.shadowing_scale * sigma * self._unit_shadowing(xy)
        return -loss + shadowing + self.tx_power_offset_db

    # ------------------------------------------------------------------ rate
    def csi_correlation(self, speed_mps: ArrayLike) -> NDArray[np.float64]:
        """rho = J0(2 pi f_D tau), f_D = v f_c / c; 0 beyond J0's first zero."""
        p = self.parameters
        x = (
            2.0
            * np.pi
            * np.abs(np.asarray(speed_mps, dtype=np.float64))
            * p.carrier_frequency_hz
            / SPEED_OF_LIGHT_MPS
            * p.csi_delay_s
        )
        from scipy.special import j0

        return np.where(x < J0_FIRST_ZERO, j0(x), 0.0)

    def _link(
        self,
        bs_index: ArrayLike,
        xy_m: ArrayLike,
        speed_mps: ArrayLike,
        gain_db: NDArray[np.float64] | None = None,
    ):
        """Mean rate (Mbit/s) and log-std s of the measurement, broadcast shape; ``gain_db``:
        ``large_scale_gain_db(xy_m)`` when the caller has it already."""
        p = self.parameters
        xy = _as_points(xy_m)
        bs = np.asarray(bs_index)
        if not np.issubdtype(bs.dtype, np.integer) or ((bs < 0) | (bs >= self.n_bs)).any():
            raise RadioModelError(f"bs_index: must be integers in [0, {self.n_bs})")
        speed = np.asarray(speed_mps, dtype=np.float64)
        if not (np.isfinite(speed) & (speed >= 0)).all():
            raise RadioModelError("speed_mps: must be finite and >= 0")
        shape = np.broadcast_shapes(xy.shape[:-1], bs.shape, speed.shape)
        if gain_db is None:
            gain_db = self.large_scale_gain_db(xy)
        gain = 10.0 ** (gain_db / 10.0)  # (..., K)
        tx_w = 10.0 ** ((p.tx_power_dbm - 30.0) / 10.0)
        noise_w = 10.0 ** (
            (THERMAL_NOISE_DBM_PER_HZ + 10.0 * np.log10(p.bandwidth_hz) + p.noise_figure_db - 30.0)
            / 10.0
        )
        own = np.take_along_axis(
            np.broadcast_to(gain, shape + gain.shape[-1:]),
            np.broadcast_to(bs, shape)[..., None],
            axis=-1,
        )[..., 0]
        others = self._co_channel_gain(gain, bs, shape) - own
        rho2 = self.csi_correlation(speed) ** 2
        m, k = p.antennas, p.users_per_bs
        # ZF downlink SINR with aged CSI (Truong & Heath 2013; Papazafeiropoulos 2017), simplified
        sinr = (
            (m - k)
            * rho2
            * tx_w
            * own
            / (k * ((1.0 - rho2) * tx_w * own + tx_w * others + noise_w))
        )
        rate = p.bandwidth_hz * np.log2(1.0 + sinr) / 1e6
        with np.errstate(divide="ignore", invalid="ignore"):
            elasticity = np.where(sinr > 1e-12, sinr / ((1.0 + sinr) * np.log1p(sinr)), 1.0)
        log_std = np.hypot(
            p.hardening_scale * elasticity / np.sqrt(m - k + 1), p.measurement_noise_std
        )
        return rate, log_std

    def _co_channel_gain(
        self, gain: NDArray[np.float64], bs: NDArray[np.integer], shape: tuple[int, ...]
    ) -> NDArray[np.float64]:
        """sum_j beta_j over the BSs j on the serving BS's channel (own included), broadcast
        shape; with one channel, the sum over all BSs (reuse 1, the same arithmetic as before
        channel plans)."""
        if self._channel_members is None:
            return np.broadcast_to(gain.sum(axis=-1), shape)
        per_channel = gain @ self._channel_members  # (..., C)
        serving = np.broadcast_to(self._dense_channel[bs], shape)[..., None]
        return np.take_along_axis(
            np.broadcast_to(per_channel, shape + per_channel.shape[-1:]), serving, axis=-1
        )[..., 0]

    def rate_mbps(
        self, bs_index: ArrayLike, xy_m: ArrayLike, speed_mps: ArrayLike
    ) -> NDArray[np.float64]:
        """Deterministic mean downlink rate R_b (Mbit/s) from BS ``bs_index``."""
        return self._link(bs_index, xy_m, speed_mps)[0]

    def sample_rate_mbps(
        self,
        bs_index: ArrayLike,
        xy_m: ArrayLike,
        speed_mps: ArrayLike,
        rng: np.random.Generator,
        gain_db: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """One measured rate per query: R_b exp(s xi - s^2 / 2), xi ~ N(0, 1) (``gain_db``: as
        for the mean rate, ``large_scale_gain_db(xy_m)`` if already computed)."""
        rate, log_std = self._link(bs_index, xy_m, speed_mps, gain_db)
        return rate * np.exp(log_std * rng.standard_normal(rate.shape) - 0.5 * log_std**2)

    def coverage_probability(
        self, bs_index: ArrayLike, xy_m: ArrayLike, speed_mps: ArrayLike, gamma_mbps: ArrayLike
    ) -> NDArray[np.float64]:
        """P(measured rate > gamma) under the sampler's fluctuation model (closed form)."""
        rate, log_std = self._link(bs_index, xy_m, speed_mps)
        gamma = np.asarray(gamma_mbps, dtype=np.float64)
        if not (np.isfinite(gamma) & (gamma > 0)).all():
            raise RadioModelError("gamma_mbps: must be finite and > 0")
        from scipy.special import ndtr

        with np.errstate(divide="ignore", invalid="ignore"):
            margin = np.log(rate) - np.log(gamma) - 0.5 * log_std**2
            probability = ndtr(margin / log_std)
        return np.where(log_std > 0, probability, (rate > gamma).astype(np.float64))


@dataclass(frozen=True)
class TxPowerEvent:
    """At simulated time ``t_s`` (seconds after the trips begin), BS ``bs_id``'s transmit power
    changes by ``change_db`` dB (a scenario's ``events``)."""

    t_s: float
    bs_id: int
    change_db: float


class RadioSchedule:
    """The radio model over simulated time: epoch k (k = 0, 1, ...) is the model after the k
    earliest events, in force from their time on; ``origin_s`` is the simulated time the event
    times count from (the fleet sets it when its trips begin; infinite: not yet, epoch 0)."""

    def __init__(self, nominal: RadioModel, events: Sequence[TxPowerEvent] = ()) -> None:
        ordered = sorted(events, key=lambda event: event.t_s)
        for event in ordered:
            if not 0 <= event.bs_id < nominal.n_bs:
                raise RadioModelError(f"event bs_id {event.bs_id}: not in [0, {nominal.n_bs})")
        self.events = tuple(ordered)
        self.origin_s = math.inf
        offsets = np.zeros(nominal.n_bs)
        self._models = [nominal]
        for event in self.events:
            offsets[event.bs_id] += event.change_db
            self._models.append(nominal.with_tx_power_offsets_db(offsets))

    @property
    def nominal(self) -> RadioModel:
        return self._models[0]

    def epoch(self, t_s: ArrayLike) -> NDArray[np.int64]:
        """Epoch in force at each simulated time (an event applies from its time on)."""
        times = np.array([self.origin_s + event.t_s for event in self.events])
        return np.searchsorted(times, np.asarray(t_s, dtype=np.float64), side="right")

    def model(self, epoch: int) -> RadioModel:
        return self._models[int(epoch)]

    def at(self, t_s: float) -> RadioModel:
        """The model in force at simulated time ``t_s``."""
        return self._models[int(self.epoch(t_s))]


def _as_points(xy_m: ArrayLike) -> NDArray[np.float64]:
    xy = np.asarray(xy_m, dtype=np.float64)
    if xy.shape[-1:] != (2,) or not np.isfinite(xy).all():
        raise RadioModelError("xy_m: must be finite with a last axis of length 2")
    return xy


def _cross(u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
