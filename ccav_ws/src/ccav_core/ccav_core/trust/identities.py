"""Who holds CCAV's keys: the ids of the AVs, BS relays and route clients (HMAC keys in the
keyring), the signing roles (an Ed25519 key each), and which role signs which message kind."""

from __future__ import annotations

from collections.abc import Iterable

RATEMAP_ROLE = "ratemap"
ALLOCATOR_ROLE = "allocator"
FLEET_ROLE = "fleet"  # the trip results (what ccav eval counts), AV states, scenario, sim clock
FLEET_CLIENT, CLI_CLIENT = "client_fleet", "client_cli"  # the simulated fleet, `ccav route --live`
CLIENT_IDS = (FLEET_CLIENT, CLI_CLIENT)  # route clients provisioned


def av_ids(count: int) -> list[str]:
    """The AV ids a generated keyring holds: av_0000, av_0001, ..."""
    return [f"av_{i:04d}" for i in range(count)]


def relay_id(bs_id: int) -> str:
    return f"bs_{bs_id}"


def controller_role(bs_id: int) -> str:
    return f"cell_controller_{bs_id}"


def signer_roles(bs_ids: Iterable[int]) -> list[str]:
    return [RATEMAP_ROLE, ALLOCATOR_ROLE, FLEET_ROLE, *(controller_role(b) for b in bs_ids)]


def expected_signer(kind: str, bs_id: int = -1) -> str:
    """The only role whose signature a message of `kind` may carry (CellControl: its BS's
    controller)."""
    if kind == "GammaCellMap":
        return RATEMAP_ROLE
    if kind in ("EffectiveSpeedMap", "ChannelAllocation"):
        return ALLOCATOR_ROLE
    if kind == "CellControl":
        return controller_role(bs_id)
    if kind in ("TripResult", "AvState", "Scenario", "SimClock"):
        return FLEET_ROLE
    raise ValueError(f"no signer for message kind {kind!r}")
