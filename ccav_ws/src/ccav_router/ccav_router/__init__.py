"""CCAV router node: communication-constrained routes (two-layer scheme and baselines) over
GetRoute.
"""
