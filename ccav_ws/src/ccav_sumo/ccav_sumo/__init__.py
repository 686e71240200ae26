"""CCAV SUMO co-simulation: the fleet driven by SUMO (issue 11)."""
