"""Scenario arguments of the CLI: packaged names, and one clear line for a bad scenario."""

from __future__ import annotations

import pytest
from conftest import ccav


@pytest.mark.slow
def test_cells_of_the_packaged_city_by_name() -> None:
    result = ccav("cells", "--scenario", "city", "--gamma", "55")
    assert result.returncode == 0, result.stderr
    assert (
        result.stdout.startswith("scenario city: gamma 55 Mbit/s") and "G_BS has" in result.stdout
    )


@pytest.mark.slow
def test_a_scenario_whose_network_file_is_missing_or_broken_gives_one_line(tmp_path) -> None:
    (tmp_path / "broken.net.xml").write_text("<net version='1.20'><edge id='a' from='x'")
    for name, network, expected in (
        (
            "missing",
            "{kind: sumo, path: nothere.net.xml}",
            "network.path: no such SUMO network file",
        ),
        ("broken", "{kind: sumo, path: broken.net.xml}", "network."),  # the loader words it
        (
            "relative",
            "{kind: sumo, path: ../elsewhere/x.net.xml}",
            "network.path: no such SUMO network file",
        ),
    ):
        (tmp_path / f"{name}.yaml").write_text(f"network: {network}\n")
        result = ccav("cells", "--scenario", f"{name}.yaml", cwd=tmp_path)
        assert result.returncode == 2, result.stderr
        assert result.stderr.startswith(f"ccav: scenario: {expected}"), result.stderr
        assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
