"""Communication-constrained routing (paper, section III): the query facade, the cell graphs, the
two-layer scheme, the baselines, the oracle.
"""
