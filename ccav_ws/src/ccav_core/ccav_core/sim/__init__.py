"""Simulated AVs: driving a route, what it measures, the fleet's state."""
