"""CCAV ROS shell helpers shared by the nodes: runtime guard (loopback discovery), signal handling,
QoS profiles, message conversions.
"""
