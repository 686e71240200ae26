"""No silent loss in an ordinary simulated run (the rate map once took in 630 of the fleet's
5,120 trip-phase reports): on the small scenario, the rate map receives every report the fleet
published, DDS reports no lost message, and every report is either accepted or rejected under a
counted reason; in this honest run the only rejections are the per-sender vote cap's (an AV that
reports twice in one bin at one speed class gets one vote: `rejected_duplicate_vote`)."""

from __future__ import annotations

import time

import pytest
import yaml
from conftest import spin_until, start_graph, stop_graph
from diagnostic_msgs.msg import DiagnosticArray

from ccav_bringup.graph import default_params_file

pytestmark = pytest.mark.ros


def test_rate_map_accepts_every_report_the_fleet_sent(ros_probe, tmp_path) -> None:
    params = yaml.safe_load(default_params_file().read_text())
    params["/ccav/fleet"]["ros__parameters"].update(trips_per_algorithm=5, exit_when_done=False)
    params_file = tmp_path / "params.yaml"
    params_file.write_text(yaml.safe_dump(params))
    status: dict[str, dict[str, str]] = {}
    ros_probe.create_subscription(
        DiagnosticArray,
        "/diagnostics",
        lambda m: status.update({s.name: {kv.key: kv.value for kv in s.values} for s in m.status}),
        100,
    )
    launcher = start_graph(
        tmp_path,
        "--simulate",
        "--params-file",
        str(params_file),
        "--bag",
        str(tmp_path / "run.mcap"),
    )
    try:
        spin_until(
            ros_probe,
            lambda: status.get("/ccav/fleet", {}).get("phase") == "done",
            timeout_s=300,
            what="the fleet's trips to finish",
        )
        time.sleep(0.1)
        fleet, ratemap = (lambda: status["/ccav/fleet"]), (lambda: status["/ccav/ratemap"])

        def settled() -> bool:
            return (
                ratemap().get("reports_received") == fleet().get("reports_published")
                and ratemap().get("queued_reports") == "0"
            )

        try:
            spin_until(
                ros_probe, settled, timeout_s=15, what="the rate map to receive every report"
            )
        finally:
            print(
                {
                    k: v
                    for k, v in ratemap().items()
                    if k.startswith(("reports", "rejected", "dropped", "lost"))
                },
                "fleet published",
                fleet().get("reports_published"),
            )
        sent = int(fleet()["reports_published"])
        rejected = {k: int(v) for k, v in ratemap().items() if k.startswith("rejected_") and int(v)}
        assert sent > 0 and int(ratemap()["reports_accepted"]) + sum(rejected.values()) == sent
        assert set(rejected) <= {"rejected_duplicate_vote"}, rejected
        assert int(ratemap()["reports_accepted"]) >= 0.99 * sent
        assert (
            int(ratemap().get("lost_messages", "0")) == 0
            and int(ratemap()["dropped_queue_full"]) == 0
        )
        assert launcher.poll() is None
    finally:
        stop_graph(launcher)
