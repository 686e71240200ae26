"""Communication-constrained traffic control (paper, section IV): the KPI and Lemma 1, Lemma 2's
channel allocation, the ESM, cell geometry.
"""
