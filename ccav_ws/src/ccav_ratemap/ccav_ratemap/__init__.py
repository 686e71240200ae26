"""CCAV rate-map node: aggregates AV rate reports into gamma-rate cells."""
