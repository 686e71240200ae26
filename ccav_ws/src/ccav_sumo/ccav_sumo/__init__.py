"""CCAV SUMO co-simulation: the fleet driven by SUMO (docs/sumo.md)."""
