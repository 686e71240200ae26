"""What a scenario is refused for: ``ScenarioError`` (its message starts with the offending key
path) and its kinds, raised by the scenario parser (``scenario``), the BS placement
(``bs_placement``) and the site files (``site_files``)."""

from __future__ import annotations

from ccav_core.errors import CcavError


class ScenarioError(CcavError):
    """A scenario file that cannot be used; the message starts with the offending key path."""


class PlacementError(ScenarioError):
    """BS sites that cannot be placed (more BSs than intersections, two BSs on one site, an
    explicit site with no road near it)."""


class UnusableNetworkError(ScenarioError):
    """A scenario no fleet can drive (``require_usable``): no trip is possible on its road
    network, or its BSs cannot be snapped to distinct intersections."""
