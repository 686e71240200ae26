"""rcl's raw take, now ccav_ros.raw_take (the shared subscriptions take through it too); this name
stays for view_node's import."""

from ccav_ros.raw_take import RawTaker, TakenGroup

__all__ = ["RawTaker", "TakenGroup"]
