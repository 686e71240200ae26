"""CCAV bring-up: launcher, component container, MCAP recorder, the ccav CLI, parameter files and
scenarios.
"""
