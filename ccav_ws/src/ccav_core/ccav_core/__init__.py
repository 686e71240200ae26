"""CCAV functional core: road networks, radio model, gamma-rate cells, routing, CCTC (Lemmas 1 and
2), metrics. Plain Python, no ROS imports.
"""
