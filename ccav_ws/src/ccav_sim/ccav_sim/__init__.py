"""CCAV simulated AV fleet."""
