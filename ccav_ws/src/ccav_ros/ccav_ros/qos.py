"""QoS profiles of the CCAV topics (one place, so publishers and subscribers agree)."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Map-like state (cell maps, ESM, cell control, allocation): a late joiner gets the latest.
MAP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Event streams (rate reports, AV states, trip results): reliable, no history for late joiners.
STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
# Services: a deep request queue, so a burst of route requests (a fleet, 8 clients) is queued,
# never dropped, while the router is busy (the default depth is 10).
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
