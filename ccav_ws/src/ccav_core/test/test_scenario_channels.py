"""Channel plans in scenarios: ``base_stations.channel_reuse`` (lattice pattern) or an explicit
``base_stations.channels`` list; validation, the packaged defaults, self-contained YAML."""

from __future__ import annotations

import numpy as np
import pytest

from ccav_core.model.bs_placement import lattice_channels
from ccav_core.model.scenario import load_scenario, load_scenario_text, self_contained_yaml
from ccav_core.model.scenario_errors import ScenarioError

SMALL = "network: {avenues: 5, streets: 11}\n"


def scenario(stations: str):
    return load_scenario_text(SMALL + f"base_stations: {{{stations}}}\n")


def test_reuse_follows_the_lattice_pattern_and_reaches_the_radio_model() -> None:
    reused = scenario("count: 9, channel_reuse: 3")
    box = reused.network.bounding_box_m()
    np.testing.assert_array_equal(reused.bs_channels, lattice_channels(9, box, 3))
    assert reused.channel_reuse == 3 and reused.radio_model().n_channels == 3
    np.testing.assert_array_equal(reused.radio_model().channels, reused.bs_channels)
    np.testing.assert_array_equal(reused.lattice_channels(9), reused.bs_channels)
    np.testing.assert_array_equal(reused.lattice_channels(13), lattice_channels(13, box, 3))
    default = scenario("count: 9")
    assert default.channel_reuse == 1 and default.radio_model().n_channels == 1
    np.testing.assert_array_equal(default.bs_channels, np.zeros(9))


def test_explicit_channel_list_for_any_placement() -> None:
    explicit = scenario(
        "placement: explicit, positions_m: [[0, 0], [500, 0], [1000, 500]], channels: [4, 2, 4]"
    )
    assert explicit.channel_reuse == 0
    np.testing.assert_array_equal(explicit.radio_model().channels, [4, 2, 4])
    assert explicit.radio_model().n_channels == 2
    np.testing.assert_array_equal(explicit.lattice_channels(4), np.zeros(4))  # reuse 1


@pytest.mark.parametrize(
    "stations, message",
    [
        ("count: 9, channel_reuse: 0", r"^base_stations.channel_reuse: must be an integer >= 1"),
        ("count: 9, channel_reuse: 2.5", r"^base_stations.channel_reuse: must be an integer"),
        ("count: 9, channel_reuse: true", r"^base_stations.channel_reuse: must be an integer"),
        (
            "placement: random, count: 9, channel_reuse: 3",
            r"^base_stations.channel_reuse: a reuse pattern needs placement lattice",
        ),
        ("count: 3, channels: [0, 1]", r"^base_stations.channels: must be 3 integer channel ids"),
        ("count: 3, channels: [0, 1, -2]", r"^base_stations.channels: ids must be >= 0"),
        ("count: 3, channels: [0, 1, 1.5]", r"^base_stations.channels: must be a list of integer"),
        ("count: 3, channels: [0, 1, true]", r"^base_stations.channels: must be a list of integer"),
        ("count: 3, channels: 3", r"^base_stations.channels: must be a list of integer"),
        (
            "count: 3, channels: [0, 1, 2], channel_reuse: 3",
            r"^base_stations.channels: give channel_reuse or channels, not both",
        ),
        ("count: 3, chanels: [0, 1, 2]", r"^base_stations.chanels: unknown key \(did you mean"),
    ],
)
def test_bad_channel_settings_name_the_key(stations: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        scenario(stations)


def test_packaged_defaults_and_self_contained_yaml_keep_the_plan() -> None:
    manhattan = load_scenario(None)
    assert manhattan.channel_reuse == 3
    copy = load_scenario_text(self_contained_yaml(manhattan))
    np.testing.assert_array_equal(copy.bs_channels, manhattan.bs_channels)
    xy = manhattan.bs_xy_m[4] + [0.0, 150.0]
    assert copy.radio_model().rate_mbps(4, xy, 20.0) == manhattan.radio_model().rate_mbps(
        4, xy, 20.0
    )
