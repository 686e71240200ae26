"""The CCAV node graph: which nodes run, with which parameters."""

from __future__ import annotations

import os
import pathlib
import time
from collections.abc import Iterable
from dataclasses import replace

from ccav_bringup.launcher import NAMESPACE, NodeSpec

PARAMS_FILE_NAME = "ccav.params.yaml"
RATEMAP_CHECKPOINT = "ratemap_estimator.ckpt"
SIMULATORS = {  # who drives the fleet's trips: package, executable, plugin
    "kinematic": ("ccav_sim", "fleet_node", "ccav_sim.fleet_node:FleetNode"),
    "sumo": ("ccav_sumo", "sumo_fleet_node", "ccav_sumo.sumo_fleet_node:SumoFleetNode"),
}


def share_file(package: str, relative: str) -> pathlib.Path:
    """A file installed in `<prefix>/share/<package>/` (ament_index_python's share directory)."""
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        candidate = pathlib.Path(prefix, "share", package, relative)
        if prefix and candidate.is_file():
            return candidate
    raise FileNotFoundError(f"{package}/share/{relative} not found on AMENT_PREFIX_PATH")


NODES_FASTDDS_PROFILES = "config/nodes_fastdds.xml"
# glibc's allocator: a fixed mmap threshold (glibc raises it after each large free, so later large
# buffers come from the heap, which is not returned to the system), a trim threshold, and
# transparent huge pages asked for its mmapped buffers (glibc.malloc.hugetlb=1: madvise), so that
# filling a fresh large buffer (Fast DDS reassembling a 24 MB message, rmw copying it) faults
# 2 MiB pages, not 4 KiB ones: a third of the CPU (scripts/bench_forged_map.py)
ALLOCATOR_ENVIRONMENT = {
    "MALLOC_MMAP_THRESHOLD_": str(1 << 20),
    "MALLOC_TRIM_THRESHOLD_": str(4 << 20),
    "GLIBC_TUNABLES": "glibc.malloc.hugetlb=1",
}


def bounded_memory_environment() -> dict[str, str]:
    """The nodes' environment for memory that large refused messages do not keep: Fast DDS
    readers that free each payload once taken (nodes_fastdds.xml, read by rmw_fastrtps with
    RMW_FASTRTPS_USE_QOS_FROM_XML) and ALLOCATOR_ENVIRONMENT (scripts/bench_memory_attack.py)."""
    return {
        **ALLOCATOR_ENVIRONMENT,
        "RMW_FASTRTPS_USE_QOS_FROM_XML": "1",
        "FASTRTPS_DEFAULT_PROFILES_FILE": str(share_file("ccav_bringup", NODES_FASTDDS_PROFILES)),
    }


def default_params_file() -> pathlib.Path:
    return share_file("ccav_bringup", f"config/{PARAMS_FILE_NAME}")


def fleet_journal_name() -> str:
    """This run's fleet trip journal file name: its start time and the launcher's PID."""
    return f"fleet_trips_{time.strftime('%Y%m%dT%H%M%S')}_{os.getpid()}.jsonl"


def ccav_graph(
    bs_ids: Iterable[int],
    params_file: pathlib.Path | str,
    bag_path: pathlib.Path | str | None = None,
    scenario: str = "",
    fleet: dict | None = None,
    security: dict | None = None,
    state_dir: pathlib.Path | str | None = None,
    sim: str = "kinematic",
    view_port: int | None = None,
    foxglove_port: int | None = None,
    quiet: bool = False,
) -> list[NodeSpec]:
    """Rate map, router, allocator, one controller per BS, (when bag_path) the recorder, and
    (when `fleet` is given: its parameter overrides) the simulated fleet, whose clean end ends the
    graph (restarted, as every node, when it dies: ccav_bringup.launcher).

    `scenario` (a scenario YAML path) overrides the parameter files' `scenario` for every node;
    `security` (`security`, `keys_dir`: ccav_ros.security) is given to every node but the recorder
    and the Foxglove bridge (the web view verifies what it draws);
    `state_dir` is where the run keeps the state that survives a node's restart (the rate map's
    estimator checkpoint, the fleet's trip journal, named after this run so that a reused
    `state_dir` never resumes another run's trips); `sim` (SIMULATORS) is who drives the
    fleet's trips: CCAV's kinematic model (ccav_sim) or SUMO (ccav_sumo, the same node with SUMO
    moving the AVs); `view_port`
    (not None) adds the live web view's node serving on 127.0.0.1:`view_port`, `foxglove_port`
    the Foxglove bridge serving ws://127.0.0.1:`foxglove_port`; `quiet`: every
    node but the fleet logs warnings and errors only (the fleet's info lines are the run's
    milestones), as the CLI runs the graph without --verbose.
    """
    if sim not in SIMULATORS:
        raise ValueError(f"sim must be one of {tuple(SIMULATORS)}, not {sim!r}")
    files = (str(params_file),)
    shared = {**({"scenario": scenario} if scenario else {}), **(security or {})}
    specs = [*_service_specs(files, shared, state_dir), *_controller_specs(bs_ids, files, shared)]
    if fleet is not None:
        specs.append(_fleet_spec(sim, files, shared, fleet, state_dir, bag_path is not None))
    specs += _observer_specs(files, shared, bag_path, view_port, foxglove_port)
    if quiet:
        specs = [spec if spec.ends_graph else replace(spec, log_level="warn") for spec in specs]
    return specs


def _service_specs(
    files: tuple[str, ...], shared: dict, state_dir: pathlib.Path | str | None
) -> list[NodeSpec]:
    """The rate map (its estimator checkpointed in `state_dir`), the router and the allocator."""
    ratemap = (
        {**shared, "checkpoint_path": str(pathlib.Path(state_dir, RATEMAP_CHECKPOINT))}
        if state_dir
        else shared
    )
    return [
        NodeSpec(
            "ccav_ratemap",
            "ratemap_node",
            "ccav_ratemap.ratemap_node:RateMapNode",
            "ratemap",
            NAMESPACE,
            files,
            ratemap,
            standby=True,
        ),
        NodeSpec(
            "ccav_router",
            "router_node",
            "ccav_router.router_node:RouterNode",
            "router",
            NAMESPACE,
            files,
            shared,
            standby=True,
        ),
        NodeSpec(
            "ccav_cell_controller",
            "allocator_node",
            "ccav_cell_controller.allocator_node:AllocatorNode",
            "allocator",
            NAMESPACE,
            files,
            shared,
        ),
    ]


def _controller_specs(
    bs_ids: Iterable[int], files: tuple[str, ...], shared: dict
) -> list[NodeSpec]:
    """One cell controller per BS, in the BS's namespace."""
    return [
        NodeSpec(
            "ccav_cell_controller",
            "cell_controller_node",
            "ccav_cell_controller.cell_controller_node:CellControllerNode",
            "cell_controller",
            f"{NAMESPACE}/bs_{bs_id}",
            files,
            {**shared, "bs_id": bs_id},
        )
        for bs_id in bs_ids
    ]


def _fleet_spec(
    sim: str,
    files: tuple[str, ...],
    shared: dict,
    fleet: dict,
    state_dir: pathlib.Path | str | None,
    recorded: bool,
) -> NodeSpec:
    """The fleet `sim` drives (its trip journal in `state_dir`; `recorded`: the recorder also
    subscribes to its reports), whose clean end ends the graph."""
    return NodeSpec(
        *SIMULATORS[sim],
        "fleet",
        NAMESPACE,
        files,
        {
            **shared,
            "report_subscribers": 1 + recorded,
            **(
                {"trip_journal_path": str(pathlib.Path(state_dir, fleet_journal_name()))}
                if state_dir
                else {}
            ),
            **fleet,
        },
        ends_graph=True,
    )


def _observer_specs(
    files: tuple[str, ...],
    shared: dict,
    bag_path: pathlib.Path | str | None,
    view_port: int | None,
    foxglove_port: int | None,
) -> list[NodeSpec]:
    """The nodes that only watch the graph, each when asked for: the web view, the Foxglove
    bridge and the recorder."""
    specs = []
    if view_port is not None:
        specs.append(
            NodeSpec(
                "ccav_bringup",
                "view_node",
                "ccav_bringup.view_node:ViewNode",
                "view",
                NAMESPACE,
                files,
                {**shared, "port": view_port},
            )
        )
    if foxglove_port is not None:
        specs.append(
            NodeSpec(
                "ccav_bringup",
                "foxglove_node",
                "ccav_bringup.foxglove_node:FoxgloveBridgeNode",
                "foxglove_bridge",
                NAMESPACE,
                files,
                {**shared, "port": foxglove_port},
            )
        )
    if bag_path is not None:
        specs.append(
            NodeSpec(
                "ccav_bringup",
                "recorder_node",
                "ccav_bringup.recorder_node:RecorderNode",
                "recorder",
                NAMESPACE,
                files,
                {"output": str(bag_path)},
            )
        )
    return specs
